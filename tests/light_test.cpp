// Tests of light.hpp: constructors and their validation, incident L and att * spot of each light
// type, attenuation 1/(k0 + k1 d + k2 d^2), the spot cone and exponent.
#include <catch2/catch.hpp>

#include "require_invalid.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <illum/light.hpp>

using namespace illum;

namespace {
double rad(double degrees) { return degrees * std::numbers::pi / 180; }
const float nan_f = std::numeric_limits<float>::quiet_NaN();
const float inf_f = std::numeric_limits<float>::infinity();
} // namespace

static_assert(Light<ambient_light<rgb_f>> && Light<point_light<rgb<double>>, double>);
static_assert(at_infinity_v<directional_light<rgb_f>> && !at_infinity_v<point_light<rgb_f>> &&
              !at_infinity_v<spot_light<rgb_f>>);

TEST_CASE("attenuation: 1 / (k0 + k1 d + k2 d^2) at known distances", "[light][attenuation]") {
    const attenuation att(1, 0.5f, 0.25f);
    CHECK(att(0.f) == 1.f);
    CHECK(att(2.0) == Approx(1.0 / 3.0).epsilon(1e-12));  // 1 + 1 + 1
    CHECK(att(4.0) == Approx(1.0 / 7.0).epsilon(1e-12));  // 1 + 2 + 4
    CHECK(att(10.f) == Approx(1.0 / 31.0).epsilon(1e-6)); // 1 + 5 + 25
    CHECK(attenuation(0, 0, 1)(3.0) == Approx(1.0 / 9.0).epsilon(1e-12));
    CHECK(attenuation(2, 0, 0)(1e6) == 0.5);
    CHECK(attenuation{}.is_none());
    CHECK_FALSE(attenuation(1, 0, 0.001f).is_none());
    CHECK(attenuation(1, 0, 0).is_none());
}

TEST_CASE("attenuation: invalid coefficients throw naming them", "[light][attenuation][errors]") {
    require_invalid([] { attenuation(-1, 0, 0); }, {"attenuation", "constant (k0)"});
    require_invalid([] { attenuation(1, nan_f, 0); }, {"linear (k1)"});
    require_invalid([] { attenuation(1, 0, inf_f); }, {"quadratic (k2)"});
    require_invalid([] { attenuation(0, 0, 0); }, {"not all be zero"});
    require_invalid([] { attenuation(0, -0.f, 0); }, {"not all be zero"});
    CHECK_NOTHROW(attenuation(0, 0, 1e-45f));
    // OpenGL's rule (the GL facade): all three zero allowed, the factor is the floor's 1e30
    const attenuation gl_zero = attenuation::allowing_all_zero(0, 0, 0);
    CHECK(gl_zero(2.0) == Approx(1e30).epsilon(1e-6));
    require_invalid([] { attenuation::allowing_all_zero(-1, 0, 0); }, {"attenuation", "constant (k0)"});
    require_invalid([] { attenuation::allowing_all_zero(0, nan_f, 0); }, {"linear (k1)"});
    require_invalid([] { attenuation::allowing_all_zero(0, 0, inf_f); }, {"quadratic (k2)"});
}

namespace {
/// Whether an attenuation's coefficients can be written after its constructor checked them.
template <class A>
concept coefficients_writable = requires(A a) { a.constant = -1.0f; } || requires(A a) { a.linear = -1.0f; } ||
                                requires(A a) { a.quadratic = -1.0f; };
} // namespace

TEST_CASE("attenuation: its checked coefficients cannot be changed afterwards", "[light][attenuation][errors]") {
    // a writable k would reach point_light and spot_light unchecked (a NaN or negative factor,
    // or k0 = k1 = k2 = 0 and the 1e-30 floor everywhere)
    STATIC_REQUIRE_FALSE(coefficients_writable<attenuation>);
    const attenuation att(1, 0.5f, 0.25f);
    CHECK(att.constant() == 1.0f);
    CHECK(att.linear() == 0.5f);
    CHECK(att.quadratic() == 0.25f);
    CHECK(attenuation{}.constant() == 1.0f);
    CHECK(attenuation{}.linear() == 0.0f);
    CHECK(attenuation{}.quadratic() == 0.0f);
}

TEMPLATE_TEST_CASE("ambient_light: I_a, validated", "[light][errors]", float, double) {
    using C = rgb<TestType>;
    const ambient_light<C> a{C::gray_level(TestType(0.4))};
    CHECK(a.ambient()[2] == TestType(0.4));
    STATIC_REQUIRE_FALSE(ambient_light<C>::directional);
    require_invalid([] { ambient_light<C>{C{{1, -1, 1}}}; }, {"ambient_light", "intensity"});
    require_invalid([] { ambient_light<C>{C{{1, std::numeric_limits<TestType>::quiet_NaN(), 1}}}; }, {"ambient_light"});
}

TEMPLATE_TEST_CASE("directional_light: unit L toward the light, factor 1", "[light]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const directional_light<C> l({0, 3, 4}, C::gray_level(T(0.7)));
    CHECK(l.direction().y == Approx(0.6f));
    CHECK(l.direction().z == Approx(0.8f));
    // single-intensity form: I_p for diffuse and specular, no ambient part
    CHECK(l.ambient() == C::zero());
    CHECK(l.diffuse() == C::gray_level(T(0.7)));
    CHECK(l.specular() == C::gray_level(T(0.7)));
    const auto inc = l.incident(glm::vec<3, T>(5, -7, 100));
    CHECK(double(inc.light_vector.y) == Approx(0.6).epsilon(1e-6));
    CHECK(double(inc.light_vector.z) == Approx(0.8).epsilon(1e-6));
    CHECK(inc.factor == T(1));
}

TEMPLATE_TEST_CASE("directional_light: invalid parameters throw", "[light][errors]", float, double) {
    using C = rgb<TestType>;
    const C one = C::gray_level(1);
    require_invalid([&] { directional_light<C>({0, 0, 0}, one); }, {"directional_light", "non-zero length"});
    require_invalid([&] { directional_light<C>({nan_f, 0, 1}, one); }, {"directional_light", "direction must be finite"});
    require_invalid([&] { directional_light<C>({0, inf_f, 1}, one); }, {"direction must be finite"});
    require_invalid([&] { directional_light<C>({0, 0, 1}, one, C{{1, 1, -1}}, one); }, {"intensity"});
    require_invalid([&] { directional_light<C>({0, 0, 1}, one, one, C::splat(std::numeric_limits<TestType>::infinity())); },
                    {"intensity"});
}

TEMPLATE_TEST_CASE("point_light: L = normalize(P_light - P), factor = attenuation at |P_light - P|", "[light]", float,
                   double) {
    using T = TestType;
    using C = gray<T>;
    const point_light<C> l({1, 2, 2}, C::gray_level(1), attenuation(1, 0.5f, 0.25f));
    // From the origin: distance 3, L = (1, 2, 2) / 3, att = 1 / (1 + 1.5 + 2.25).
    const auto inc = l.incident(glm::vec<3, T>(0));
    CHECK(double(inc.light_vector.x) == Approx(1.0 / 3).epsilon(1e-6));
    CHECK(double(inc.light_vector.z) == Approx(2.0 / 3).epsilon(1e-6));
    CHECK(double(inc.factor) == Approx(1 / 4.75).epsilon(1e-6));
    // From (1, 2, -2): distance 4 straight up, att = 1 / (1 + 2 + 4).
    const auto up = l.incident(glm::vec<3, T>(1, 2, -2));
    CHECK(up.light_vector.z == T(1));
    CHECK(double(up.factor) == Approx(1.0 / 7).epsilon(1e-6));
    // No attenuation: factor exactly 1.
    CHECK(point_light<C>({0, 0, 9}, C::gray_level(1)).incident(glm::vec<3, T>(0)).factor == T(1));
    CHECK(l.position() == glm::vec3(1, 2, 2));
    CHECK(l.falloff().linear() == 0.5f);
}

TEMPLATE_TEST_CASE("point_light: invalid parameters throw", "[light][errors]", float, double) {
    using C = rgb<TestType>;
    const C one = C::gray_level(1);
    require_invalid([&] { point_light<C>({nan_f, 0, 0}, one); }, {"point_light", "position must be finite"});
    require_invalid([&] { point_light<C>({0, 0, -inf_f}, one); }, {"point_light", "position must be finite"});
    require_invalid([&] { point_light<C>({0, 0, 0}, C{{-0.5, 0, 0}}); }, {"point_light", "intensity"});
}

TEMPLATE_TEST_CASE("spot_light: spot = (-L.s)^e inside the cone, 0 outside, 1 with cutoff 180", "[light][spot]", float,
                   double) {
    using T = TestType;
    using C = gray<T>;
    // Spot at the origin pointing -z; a point at depth 1 and angle a: (tan a, 0, -1).
    auto factor = [](float cutoff, float exponent, double angle) {
        const spot_light<C> s({0, 0, 0}, {0, 0, -2}, cutoff, exponent, C::gray_level(1));
        return double(s.incident(glm::vec<3, T>(T(std::tan(rad(angle))), 0, -1)).factor);
    };
    CHECK(factor(45, 0, 0) == 1);
    CHECK(factor(45, 1, 30) == Approx(std::cos(rad(30))).epsilon(1e-6));
    CHECK(factor(45, 4, 30) == Approx(std::pow(std::cos(rad(30)), 4)).epsilon(1e-6));
    CHECK(factor(45, 128, 5) == Approx(std::pow(std::cos(rad(5)), 128)).epsilon(1e-5));
    CHECK(factor(45, 4, 44.9) == Approx(std::pow(std::cos(rad(44.9)), 4)).epsilon(1e-5));
    CHECK(factor(45, 4, 45.1) == 0);
    CHECK(factor(45, 0, 80) == 0);
    const double edge = factor(45, 4, 45);
    CHECK((edge == 0 || edge == Approx(0.25).epsilon(1e-4))); // cos^4 45 = 1/4 or the outside 0
    CHECK(factor(180, 30, 80) == 1);
    // cutoff 180 is lit even behind the light
    const spot_light<C> all({0, 0, 0}, {0, 0, -1}, 180, 30, C::gray_level(1));
    CHECK(all.incident(glm::vec<3, T>(0, 0, 5)).factor == T(1));
    // with attenuation: spot * att
    const spot_light<C> att({0, 0, 0}, {0, 0, -1}, 90, 2, C::gray_level(0), C::gray_level(1), C::gray_level(1),
                            attenuation(0, 0, 1));
    CHECK(double(att.incident(glm::vec<3, T>(T(std::tan(rad(60))), 0, -1)).factor) ==
          Approx(0.25 * 0.25).epsilon(1e-5)); // cos^2 60 = 1/4, d = 2 -> 1/4
    // accessors
    const spot_light<C> s({1, 2, 3}, {0, 0, -5}, 30, 8, C::gray_level(1));
    CHECK(s.direction().z == -1.f);
    CHECK(s.cutoff() == 30.f);
    CHECK(s.exponent() == 8.f);
    CHECK(double(s.cos_cutoff()) == Approx(std::cos(rad(30))).epsilon(1e-7));
}

TEMPLATE_TEST_CASE("spot_light: invalid parameters throw naming them", "[light][spot][errors]", float, double) {
    using C = rgb<TestType>;
    const C one = C::gray_level(1);
    const glm::vec3 p(0), down(0, 0, -1);
    for (const float bad_cutoff : {91.f, -1.f, 179.9f, 180.1f, 90.0001f, nan_f, inf_f}) {
        INFO("cutoff " << bad_cutoff);
        require_invalid([&] { spot_light<C>(p, down, bad_cutoff, 1, one); }, {"spot_light", "cutoff"});
    }
    for (const float good_cutoff : {0.f, 45.f, 90.f, 180.f}) CHECK_NOTHROW(spot_light<C>(p, down, good_cutoff, 1, one));
    for (const float bad_exponent : {-1.f, -1e-30f, nan_f, inf_f}) {
        INFO("exponent " << bad_exponent);
        require_invalid([&] { spot_light<C>(p, down, 45, bad_exponent, one); }, {"spot_light", "exponent"});
    }
    CHECK_NOTHROW(spot_light<C>(p, down, 45, 0, one));
    CHECK_NOTHROW(spot_light<C>(p, down, 45, 1000, one)); // OpenGL stops at 128; this API does not
    require_invalid([&] { spot_light<C>(p, {0, 0, 0}, 45, 1, one); }, {"spot_light", "non-zero length"});
    require_invalid([&] { spot_light<C>(p, {0, nan_f, 1}, 45, 1, one); }, {"direction must be finite"});
    require_invalid([&] { spot_light<C>({nan_f, 0, 0}, down, 45, 1, one); }, {"position must be finite"});
    require_invalid([&] { spot_light<C>(p, down, 45, 1, one, C{{0, -1, 0}}, one); }, {"intensity"});
}
