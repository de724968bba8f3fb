// Tests of illumination.hpp: the seed's equations (Lambert, ambient, Phong, Blinn-Phong, several
// lights, colour) and OpenGL's (attenuation, spot, f_i, 0^0, viewers, alpha) with hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <cstring>
#include <numbers>
#include <span>
#include <tuple>
#include <vector>

#include <illum/illumination.hpp>

using namespace illum;

namespace {

template <class T>
using v3 = glm::vec<3, T>;

constexpr double pi = std::numbers::pi;
double rad(double degrees) { return degrees * pi / 180; }

/// Light directions and positions are stored as float (glm::vec3), so even a double shader sees
/// directions rounded to float: 2e-6 covers a few float ulps through cos and pow.
constexpr double direction_tolerance = 2e-6;

/// A direction in the xz plane at `degrees` from +z toward +x.
glm::vec3 at_angle(double degrees) { return {float(std::sin(rad(degrees))), 0.f, float(std::cos(rad(degrees)))}; }

template <class C>
C grey(double v) { return C::gray_level(typename C::value_type(v)); }

} // namespace

TEMPLATE_TEST_CASE("Lambert: I = I_p k_d cos(theta), lit only from 0 to 90 degrees", "[illumination][lambert]", float,
                   double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0), T(0.8), T(0), T(0));
    const v3<T> p(0), normal(0, 0, 1);
    // theta: expected 0.8 cos(theta); 90 and 120 degrees give no diffuse light.
    const std::pair<double, double> cases[] = {{0, 0.8}, {60, 0.4}, {89, 0.8 * std::cos(rad(89))}, {90, 0}, {120, 0}};
    for (const auto& [theta, expected] : cases) {
        INFO("theta = " << theta);
        const auto lights = std::tuple{directional_light<C>{at_angle(theta), grey<C>(1)}};
        const C c = make_shader(m, lights, lambert{})(p, normal);
        for (std::size_t i = 0; i < 3; ++i) REQUIRE(double(c[i]) == Approx(expected).epsilon(direction_tolerance).margin(1e-7));
        // Independent of the view direction.
        const C other_view = make_shader(m, lights, lambert{}, infinite_viewer{at_angle(70)})(p, normal);
        REQUIRE(other_view == c);
    }
    // 120 degrees is exactly zero (N.L < 0), not merely small.
    const C behind = make_shader(m, std::tuple{directional_light<C>{at_angle(120), grey<C>(1)}}, lambert{})(p, normal);
    REQUIRE(behind[0] == T(0));
}

TEMPLATE_TEST_CASE("ambient + diffuse: k_a = 0.2 with k_d = 0.4, 0.6, 0.8 (I = 0.2 I_a + k_d I_p cos)",
                   "[illumination][lambert]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    for (const double kd : {0.4, 0.6, 0.8}) {
        for (const double theta : {0.0, 60.0, 100.0}) {
            for (const double ia : {1.0, 0.5}) {
                INFO("k_d " << kd << " theta " << theta << " I_a " << ia);
                const auto m = material<C>::coefficients(T(0.2), T(kd), T(0), T(0));
                const auto lights = std::tuple{ambient_light<C>{grey<C>(ia)}, directional_light<C>{at_angle(theta), grey<C>(1)}};
                const C c = make_shader(m, lights, lambert{})(v3<T>(0), v3<T>(0, 0, 1));
                const double expected = 0.2 * ia + kd * std::max(0.0, std::cos(rad(theta)));
                REQUIRE(double(c[1]) == Approx(expected).epsilon(direction_tolerance));
            }
        }
    }
}

TEMPLATE_TEST_CASE("Phong k_a 0.2, k_d 0.2, k_s 0.6, n 4 at and off the mirror direction", "[illumination][phong]",
                   float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.2), T(0.6), T(4));
    // L at 45 degrees: N.L = cos 45 = 1/sqrt(2); R is at -45 degrees.
    const auto lights = std::tuple{ambient_light<C>{grey<C>(1)}, directional_light<C>{at_angle(45), grey<C>(1)}};
    const v3<T> p(0), normal(0, 0, 1);
    const double diffuse = 0.2 / std::sqrt(2.0);
    auto shade = [&](double view_degrees) {
        return double(make_shader(m, lights, phong{}, infinite_viewer{at_angle(view_degrees)})(p, normal)[0]);
    };
    // V = R: (R.V)^4 = 1.
    CHECK(shade(-45) == Approx(0.2 + diffuse + 0.6).epsilon(direction_tolerance));
    // V = N: R.V = cos 45, (R.V)^4 = 1/4.
    CHECK(shade(0) == Approx(0.2 + diffuse + 0.6 * 0.25).epsilon(direction_tolerance));
    // V 30 degrees from R: cos^4 30 = 9/16.
    CHECK(shade(-15) == Approx(0.2 + diffuse + 0.6 * 9.0 / 16.0).epsilon(direction_tolerance));
    // V 60 degrees from R: cos^4 60 = 1/16.
    CHECK(shade(15) == Approx(0.2 + diffuse + 0.6 / 16.0).epsilon(direction_tolerance));
    // V 90 degrees or more from R: no highlight, only ambient + diffuse.
    CHECK(shade(45) == Approx(0.2 + diffuse).epsilon(direction_tolerance).margin(1e-7));
    CHECK(shade(80) == Approx(0.2 + diffuse).epsilon(direction_tolerance));
    // Diffuse only (the seed's side-by-side demo): the same scene under lambert.
    CHECK(double(make_shader(m, lights, lambert{})(p, normal)[0]) == Approx(0.2 + diffuse).epsilon(direction_tolerance));
}

TEMPLATE_TEST_CASE("highlight width: the specular falls to half at acos(0.5^(1/n)), narrower for larger n",
                   "[illumination][phong]", float, double) {
    using T = TestType;
    using C = gray<T>;
    double previous_half_angle = 90;
    for (const double n : {4.0, 16.0, 64.0}) {
        const auto m = material<C>::coefficients(T(0), T(0), T(1), T(n));
        // L = N = +z, so R = +z and R.V = cos(angle of V).
        const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, grey<C>(1)}};
        auto spec = [&](double view_degrees) {
            return double(make_shader(m, lights, phong{}, infinite_viewer{at_angle(view_degrees)})(v3<T>(0), v3<T>(0, 0, 1))[0]);
        };
        const double half = std::acos(std::pow(0.5, 1 / n)) * 180 / pi;
        INFO("n = " << n << " half angle " << half);
        CHECK(spec(half) == Approx(0.5).epsilon(1e-5));
        CHECK(spec(half - 0.5) > 0.5);
        CHECK(spec(half + 0.5) < 0.5);
        CHECK(spec(0) == Approx(1).epsilon(1e-6));
        CHECK(half < previous_half_angle);
        previous_half_angle = half;
    }
    // The three half angles: 0.5^(1/4) = 0.840896 -> 32.765 degrees, 0.5^(1/16) = 0.957603 ->
    // 16.744, 0.5^(1/64) = 0.989228 -> 8.417.
    CHECK(std::acos(std::pow(0.5, 1 / 4.0)) * 180 / pi == Approx(32.765).epsilon(1e-4));
    CHECK(std::acos(std::pow(0.5, 1 / 16.0)) * 180 / pi == Approx(16.744).epsilon(1e-4));
    CHECK(std::acos(std::pow(0.5, 1 / 64.0)) * 180 / pi == Approx(8.417).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("Blinn-Phong vs Phong: coplanar N, L, V give R.V = 2 (N.H)^2 - 1", "[illumination][blinn]", float,
                   double) {
    using T = TestType;
    using C = gray<T>;
    // n = 1 and a specular-only material: the shaded value is the bare term.
    const auto m = material<C>::coefficients(T(0), T(0), T(1), T(1));
    const v3<T> p(0), normal(0, 0, 1);
    for (const double light_deg : {10.0, 30.0, 45.0, 60.0}) {
        for (const double view_deg : {-50.0, -30.0, -10.0, 0.0, 20.0}) {
            const auto lights = std::tuple{directional_light<C>{at_angle(light_deg), grey<C>(1)}};
            const double rv = double(make_shader(m, lights, phong{}, infinite_viewer{at_angle(view_deg)})(p, normal)[0]);
            const double nh = double(make_shader(m, lights, blinn_phong{}, infinite_viewer{at_angle(view_deg)})(p, normal)[0]);
            // R at -light_deg; H halfway between L and V, at (light_deg + view_deg) / 2.
            const double angle_rv = rad(std::abs(view_deg + light_deg));
            const double angle_nh = rad(std::abs(light_deg + view_deg) / 2);
            INFO("L " << light_deg << " V " << view_deg);
            CHECK(rv == Approx(std::max(0.0, std::cos(angle_rv))).epsilon(direction_tolerance).margin(1e-6));
            CHECK(nh == Approx(std::cos(angle_nh)).epsilon(direction_tolerance));
            if (std::cos(angle_rv) >= 0) CHECK(rv == Approx(2 * nh * nh - 1).epsilon(1e-5).margin(1e-6));
            CHECK(nh >= rv - 1e-6); // the half-vector term is always the wider one
        }
    }
}

TEMPLATE_TEST_CASE("several lights add: shade{A,B} = shade{A} + shade{B} - the constant term", "[illumination][lights]",
                   float, double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(grey<C>(0.2), C{{T(0.7), T(0.5), T(0.3)}}, grey<C>(0.6), T(12), C{{T(0.05), T(0), T(0.1)}});
    const ambient_light<C> ambient{grey<C>(0.3)};
    const point_light<C> a({1, 2, 3}, grey<C>(0.1), C{{T(0.9), T(0.8), T(0.7)}}, grey<C>(1), attenuation(1, 0.1f, 0.01f));
    const spot_light<C> b({-1, 0, 2}, {0.5f, 0, -1}, 40, 3, grey<C>(0.2), grey<C>(0.6), grey<C>(0.5));
    const directional_light<C> d({0, 1, 1}, grey<C>(0.15), grey<C>(0.4), grey<C>(0.4));
    const auto both = make_shader(m, std::tuple{ambient, a, b, d}, blinn_phong{}, local_viewer{});
    const auto only_a = make_shader(m, std::tuple{ambient, a}, blinn_phong{}, local_viewer{});
    const auto only_b = make_shader(m, std::tuple{ambient, b}, blinn_phong{}, local_viewer{});
    const auto only_d = make_shader(m, std::tuple{ambient, d}, blinn_phong{}, local_viewer{});
    const auto none = make_shader(m, std::tuple{ambient}, blinn_phong{}, local_viewer{});
    // The constant term is e + I_a k_a = (0.05 + 0.06, 0.06, 0.1 + 0.06) with no directional light.
    CHECK(double(none.constant_term()[0]) == Approx(0.11).epsilon(1e-6));
    CHECK(double(none.constant_term()[2]) == Approx(0.16).epsilon(1e-6));
    for (const v3<T>& pos : {v3<T>(0, 0, -2), v3<T>(0.5, -0.3, -3), v3<T>(-1, 1, -1.5)}) {
        for (const v3<T>& n : {v3<T>(0, 0, 1), v3<T>(0.6, 0, 0.8), v3<T>(0, -0.8, 0.6)}) {
            const C sum = only_a(pos, n) + only_b(pos, n) + only_d(pos, n) - none(pos, n) - none(pos, n);
            const C all = both(pos, n);
            for (std::size_t i = 0; i < 3; ++i) CHECK(double(all[i]) == Approx(double(sum[i])).epsilon(1e-5));
        }
    }
}

TEMPLATE_TEST_CASE("coloured object: k_a, k_d carry the colour, a gray k_s gives a highlight of the light's colour",
                   "[illumination][colour]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const C kd{{T(0.8), T(0.2), T(0.1)}}, ka{{T(0.4), T(0.1), T(0.05)}};
    const material<C> m(ka, kd, grey<C>(0.5), T(8));
    const C light{{T(1), T(0.5), T(0.25)}};
    const C ia{{T(0.2), T(0.4), T(0.6)}};
    const auto lights = std::tuple{ambient_light<C>{ia}, directional_light<C>{at_angle(60), light}};
    // V at the mirror direction (-60 degrees): the specular power is 1.
    const auto shade = make_shader(m, lights, phong{}, infinite_viewer{at_angle(-60)});
    const lit_color<C> parts = shade.shade_parts(v3<T>(0), v3<T>(0, 0, 1));
    for (std::size_t i = 0; i < 3; ++i) {
        INFO("channel " << i);
        // primary: I_a k_a + I_p k_d cos 60 on this channel alone.
        CHECK(double(parts.primary[i]) == Approx(double(ia[i] * ka[i]) + double(light[i] * kd[i]) * 0.5).epsilon(direction_tolerance));
        // secondary: k_s I_p = 0.5 x the light's colour.
        CHECK(double(parts.secondary[i]) == Approx(0.5 * double(light[i])).epsilon(direction_tolerance));
    }
    // The highlight has the light's hue: channel ratios 1 : 0.5 : 0.25.
    CHECK(double(parts.secondary[1] / parts.secondary[0]) == Approx(0.5).epsilon(1e-6));
    CHECK(double(parts.secondary[2] / parts.secondary[0]) == Approx(0.25).epsilon(1e-6));
    CHECK(shade(v3<T>(0), v3<T>(0, 0, 1)) == parts.sum());
}

TEMPLATE_TEST_CASE("point light attenuation 1/(k0 + k1 d + k2 d^2) at known distances", "[illumination][attenuation]",
                   float, double) {
    using T = TestType;
    using C = gray<T>;
    const auto m = material<C>::coefficients(T(0.5), T(1), T(0), T(0));
    const attenuation att(1, 0.5f, 0.25f);
    // Light on the normal at distance d: N.L = 1, so I = att (I_a k_a + I_d k_d) = att (0.5 * 0.2 + 1).
    const std::pair<float, double> cases[] = {{0.5f, 1 / (1 + 0.25 + 0.0625)}, {1, 1 / 1.75}, {2, 1 / 3.0},
                                              {4, 1 / 7.0}, {10, 1 / 31.0}};
    for (const auto& [d, factor] : cases) {
        INFO("d = " << d);
        const point_light<C> l({0, 0, d}, grey<C>(0.2), grey<C>(1), grey<C>(1), att);
        const C c = make_shader(m, std::tuple{l}, lambert{})(v3<T>(0), v3<T>(0, 0, 1));
        CHECK(double(c[0]) == Approx(factor * 1.1).epsilon(1e-6));
    }
}

TEMPLATE_TEST_CASE("spot falloff: cos^e inside, 0 outside, the cone edge, cutoff 180", "[illumination][spot]", float,
                   double) {
    using T = TestType;
    using C = gray<T>;
    const auto m = material<C>::coefficients(T(0.5), T(1), T(0), T(0));
    const v3<T> normal(0, 0, 1);
    // The spot at (0, 0, 1) pointing down; a point at angle a from the axis is at (tan a, 0, 0),
    // with N.L = cos a. Diffuse = cos^e(a) cos(a); the light's ambient (0.2 x 0.5) is scaled by spot too.
    auto shade = [&](float cutoff, float exponent, double angle) {
        const spot_light<C> s({0, 0, 1}, {0, 0, -1}, cutoff, exponent, grey<C>(0.2), grey<C>(1), grey<C>(1));
        return double(make_shader(m, std::tuple{s}, lambert{})(v3<T>(T(std::tan(rad(angle))), 0, 0), normal)[0]);
    };
    auto inside = [](double e, double angle) { return std::pow(std::cos(rad(angle)), e) * (0.1 + std::cos(rad(angle))); };
    CHECK(shade(30, 2, 0) == Approx(1.1).epsilon(1e-6));
    CHECK(shade(30, 2, 20) == Approx(inside(2, 20)).epsilon(1e-5));
    CHECK(shade(30, 10, 29.9) == Approx(inside(10, 29.9)).epsilon(1e-5));
    CHECK(shade(30, 10, 30.1) == 0); // outside: not even the ambient part
    CHECK(shade(30, 0, 45) == 0);
    // At the edge the factor jumps from cos^e(cutoff) to 0 (OpenGL): either side is allowed exactly there.
    const double edge = shade(30, 10, 30);
    CHECK((edge == 0 || edge == Approx(inside(10, 30)).epsilon(1e-4)));
    // Cutoff 180: spot = 1 in every direction, the exponent is ignored.
    CHECK(shade(180, 50, 60) == Approx(0.1 + 0.5).epsilon(1e-5));
    const spot_light<C> all_round({0, 0, 1}, {0, 0, 1}, 180, 7, grey<C>(0.2), grey<C>(1), grey<C>(1));
    CHECK(double(make_shader(m, std::tuple{all_round}, lambert{})(v3<T>(0), normal)[0]) == Approx(1.1).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("a light behind the surface: no diffuse, no specular (f_i = 0), the ambient stays",
                   "[illumination][facing]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    for (const T n : {T(0), T(1), T(30)}) { // n = 0 is where a missing f_i would show: 0^0 = 1
        const material<C> m(grey<C>(0.2), grey<C>(0.8), grey<C>(1), n, grey<C>(0.05));
        const auto lights = std::tuple{ambient_light<C>{grey<C>(0.5)},
                                       directional_light<C>{{0, 0, -1}, grey<C>(0.25), grey<C>(1), grey<C>(1)},
                                       point_light<C>({0.5f, 0, -2}, grey<C>(0.25), grey<C>(1), grey<C>(1))};
        // e + 0.5 * 0.2 + directional ambient 0.25 * 0.2 + point ambient 0.25 * 0.2 = 0.05 + 0.1 + 0.1
        for (const auto& c : {make_shader(m, lights, phong{})(v3<T>(0), v3<T>(0, 0, 1)),
                              make_shader(m, lights, blinn_phong{})(v3<T>(0), v3<T>(0, 0, 1)),
                              make_shader(m, lights, blinn_phong{}, local_viewer{{0, 0, 3}})(v3<T>(0), v3<T>(0, 0, 1))}) {
            INFO("n = " << n);
            CHECK(double(c[0]) == Approx(0.25).epsilon(1e-6));
        }
    }
}

TEMPLATE_TEST_CASE("lights behind the surface add exactly their ambient parts: the same bits as ambient lights",
                   "[illumination][facing]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(grey<C>(0.2), grey<C>(0.8), grey<C>(1), T(30), C{{T(0), T(0.05), T(0.3)}});
    // N = +z: the directional light is behind, the second one grazing (N.L = 0), the point light
    // behind at distance sqrt(4.25) without attenuation (factor 1): only their ambient terms
    // remain, which ambient lights of the same I_a add in the same order
    const auto behind = std::tuple{ambient_light<C>{grey<C>(0.5)},
                                   directional_light<C>{{0, 0, -1}, grey<C>(0.25), grey<C>(1), grey<C>(1)},
                                   directional_light<C>{{1, 0, 0}, grey<C>(0.125), grey<C>(1), grey<C>(1)},
                                   point_light<C>({0.5f, 0, -2}, grey<C>(0.375), grey<C>(1), grey<C>(1))};
    const auto ambient = std::tuple{ambient_light<C>{grey<C>(0.5)}, ambient_light<C>{grey<C>(0.25)},
                                    ambient_light<C>{grey<C>(0.125)}, ambient_light<C>{grey<C>(0.375)}};
    const v3<T> p(0), n(0, 0, 1);
    const auto same_bits = [&](const auto& model, const auto& viewer) {
        const auto a = make_shader(m, behind, model, viewer).shade_parts(p, n);
        const auto b = make_shader(m, ambient, model, viewer).shade_parts(p, n);
        CHECK(std::memcmp(&a, &b, sizeof a) == 0);
        CHECK(double(a.primary[1]) == Approx(0.05 + 0.2 * 1.25).epsilon(1e-6));
        CHECK(a.secondary[1] == T(0));
    };
    same_bits(lambert{}, infinite_viewer{});
    same_bits(blinn_phong{}, infinite_viewer{});
    same_bits(phong{}, local_viewer{{0, 0, 3}});
}

TEMPLATE_TEST_CASE("n = 0: 0^0 = 1, so the specular is k_s I_s wherever N.L > 0", "[illumination][phong]", float, double) {
    using T = TestType;
    using C = gray<T>;
    const auto m = material<C>::coefficients(T(0), T(0), T(0.7), T(0));
    const auto lights = std::tuple{directional_light<C>{at_angle(30), grey<C>(1)}};
    for (const double view : {-30.0, 0.0, 60.0, 89.0, 150.0}) { // including R.V < 0 and V below the surface
        for (const auto& c : {make_shader(m, lights, phong{}, infinite_viewer{at_angle(view)})(v3<T>(0), v3<T>(0, 0, 1)),
                              make_shader(m, lights, blinn_phong{}, infinite_viewer{at_angle(view)})(v3<T>(0), v3<T>(0, 0, 1))}) {
            INFO("view " << view);
            CHECK(double(c[0]) == Approx(0.7).epsilon(1e-6));
        }
    }
    // ...and nothing once N.L <= 0.
    const auto grazing = std::tuple{directional_light<C>{at_angle(95), grey<C>(1)}};
    CHECK(make_shader(m, grazing, phong{})(v3<T>(0), v3<T>(0, 0, 1))[0] == T(0));
}

TEMPLATE_TEST_CASE("local vs infinite viewer", "[illumination][viewer]", float, double) {
    using T = TestType;
    using C = gray<T>;
    const T n = 8;
    const auto m = material<C>::coefficients(T(0), T(0), T(1), n);
    const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, grey<C>(1)}}; // R = N = +z
    const auto far = make_shader(m, lights, phong{}, infinite_viewer{});
    const auto near = make_shader(m, lights, phong{}, local_viewer{{0, 0, 1}});
    for (const T x : {T(0), T(0.5), T(1), T(2)}) {
        INFO("x = " << x);
        const v3<T> p(x, 0, 0), normal(0, 0, 1);
        // Infinite: V = +z everywhere, R.V = 1. Local: V = normalize(eye - P), R.V = 1/sqrt(1 + x^2).
        CHECK(double(far(p, normal)[0]) == Approx(1).epsilon(1e-6));
        CHECK(double(near(p, normal)[0]) == Approx(std::pow(1 + double(x) * double(x), -double(n) / 2)).epsilon(1e-5));
    }
    STATIC_REQUIRE(local_viewer::local);
    STATIC_REQUIRE_FALSE(infinite_viewer::local);
}

TEST_CASE("viewers: the direction at infinity is normalised, and non-finite or zero input throws", "[illumination][viewer][errors]") {
    using C = gray_f;
    // Phong with the light and V along N: I = k_d + k_s; a half-length direction is the same V
    const auto m = material<C>::coefficients(0, 0.5f, 0.5f, 8);
    const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, grey<C>(1)}};
    const auto shade = [&](const infinite_viewer& v) { return make_shader(m, lights, phong{}, v)(glm::vec3(0), glm::vec3(0, 0, 1))[0]; };
    CHECK(shade(infinite_viewer{}) == 1.0f);
    CHECK(shade(infinite_viewer{{0, 0, 0.5f}}) == 1.0f);
    CHECK(infinite_viewer{{0, 0, 0.5f}}.direction() == glm::vec3(0, 0, 1));
    CHECK(infinite_viewer{{3, 0, 4}}.direction() == glm::vec3(0.6f, 0, 0.8f));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    CHECK_THROWS_WITH(infinite_viewer(glm::vec3(nan, 0, 1)), Catch::Contains("infinite_viewer") && Catch::Contains("finite"));
    CHECK_THROWS_WITH(infinite_viewer(glm::vec3(0, inf, 1)), Catch::Contains("infinite_viewer") && Catch::Contains("finite"));
    CHECK_THROWS_WITH(infinite_viewer(glm::vec3(0)), Catch::Contains("infinite_viewer") && Catch::Contains("non-zero"));
    CHECK_THROWS_WITH(local_viewer(glm::vec3(nan, 0, 0)), Catch::Contains("local_viewer") && Catch::Contains("finite"));
    CHECK(local_viewer{{1, 2, 3}}.eye() == glm::vec3(1, 2, 3));
}

TEMPLATE_TEST_CASE("RGBA: the result's alpha is the material's diffuse alpha", "[illumination][alpha]", float, double) {
    using T = TestType;
    using C = rgba<T>;
    const material<C> m(C{{T(0.2), T(0.2), T(0.2), T(0.9)}}, C{{T(0.8), T(0.6), T(0.4), T(0.3)}},
                        C{{T(0.5), T(0.5), T(0.5), T(0.7)}}, T(10), C{{T(0.1), T(0), T(0), T(0.6)}});
    const auto lights = std::tuple{ambient_light<C>{C{{T(1), T(1), T(1), T(0.5)}}},
                                   directional_light<C>{{0, 0, 1}, C{{T(1), T(1), T(1), T(0.25)}}}};
    auto check = [&](const auto& shade_at) {
        const C c = shade_at(v3<T>(0), v3<T>(0, 0, 1));
        CHECK(c[3] == T(0.3));
        CHECK(shade_at.shade_parts(v3<T>(0), v3<T>(0, 0, 1)).primary[3] == T(0.3));
        // the lit channels are untouched by the alpha values: 0.1 + 0.2 + 0.8 + 0.5
        CHECK(double(c[0]) == Approx(1.6).epsilon(1e-6));
    };
    check(make_shader(m, lights, phong{}));
    check(make_shader(m, lights, blinn_phong{}));
    CHECK(make_shader(m, lights, lambert{})(v3<T>(0), v3<T>(0, 0, -1))[3] == T(0.3));
    CHECK(make_shader(m, lights, emissive{})(v3<T>(0), v3<T>(0, 0, 1))[3] == T(0.3));
}

TEMPLATE_TEST_CASE("spectrum<8> and gray follow the equation channel by channel", "[illumination][colour]", float, double) {
    using T = TestType;
    using S8 = spectrum<T, 8>;
    S8 ka{}, kd{}, ks{}, ia{}, id{}, is{};
    for (std::size_t i = 0; i < 8; ++i) {
        ka[i] = T(0.05 * double(i + 1));
        kd[i] = T(0.9 - 0.1 * double(i));
        ks[i] = T(0.1 + 0.05 * double(i));
        ia[i] = T(1 - 0.1 * double(i));
        id[i] = T(0.3 + 0.08 * double(i));
        is[i] = T(0.5 + 0.05 * double(i));
    }
    const material<S8> m(ka, kd, ks, T(2));
    const auto lights = std::tuple{ambient_light<S8>{ia}, directional_light<S8>{at_angle(60), S8::zero(), id, is}};
    // Blinn-Phong, V = +z: N.L = 0.5, H at 30 degrees: N.H = cos 30, squared 3/4.
    const S8 c = make_shader(m, lights, blinn_phong{})(v3<T>(0), v3<T>(0, 0, 1));
    for (std::size_t i = 0; i < 8; ++i) {
        INFO("band " << i);
        const double expected = double(ia[i]) * double(ka[i]) + 0.5 * double(id[i]) * double(kd[i]) +
                                0.75 * double(is[i]) * double(ks[i]);
        CHECK(double(c[i]) == Approx(expected).epsilon(direction_tolerance));
    }
    using G = gray<T>;
    const material<G> mg(grey<G>(ka[3]), grey<G>(kd[3]), grey<G>(ks[3]), T(2));
    const auto lights_g = std::tuple{ambient_light<G>{grey<G>(ia[3])}, directional_light<G>{at_angle(60), G::zero(), grey<G>(id[3]), grey<G>(is[3])}};
    CHECK(make_shader(mg, lights_g, blinn_phong{})(v3<T>(0), v3<T>(0, 0, 1))[0] == Approx(c[3]).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("light lists: a tuple, a span, a vector and a tuple holding a span agree", "[illumination][lights]",
                   float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.6), T(0.4), T(20));
    const point_light<C> p0({1, 1, 2}, grey<C>(0.1), grey<C>(0.7), grey<C>(0.9));
    const point_light<C> p1({-2, 0, 1}, grey<C>(0.05), grey<C>(0.3), grey<C>(0.4), attenuation(1, 0.2f, 0));
    const point_light<C> p2({0, -1, 3}, grey<C>(0), grey<C>(0.5), grey<C>(0.5));
    const std::vector<point_light<C>> list{p0, p1, p2};
    const ambient_light<C> amb{grey<C>(0.4)};
    const auto by_tuple = make_shader(m, std::tuple{amb, p0, p1, p2}, blinn_phong{}, local_viewer{});
    const auto by_vector = make_shader(m, std::tuple{amb, list}, blinn_phong{}, local_viewer{});
    const auto by_span = make_shader(m, std::tuple{amb, std::span<const point_light<C>>(list)}, blinn_phong{}, local_viewer{});
    const auto bare_span = make_shader(m, std::span<const point_light<C>>(list), blinn_phong{}, local_viewer{});
    const auto bare_vector = make_shader(m, list, blinn_phong{}, local_viewer{});
    const C ambient_only = C::gray_level(T(0.4 * 0.2));
    for (const v3<T>& pos : {v3<T>(0, 0, -1), v3<T>(0.3, 0.2, -2)}) {
        const v3<T> n(0, 0, 1);
        const C expected = by_tuple(pos, n);
        for (std::size_t i = 0; i < 3; ++i) {
            CHECK(double(by_vector(pos, n)[i]) == Approx(double(expected[i])).epsilon(1e-6));
            CHECK(double(by_span(pos, n)[i]) == Approx(double(expected[i])).epsilon(1e-6));
            CHECK(double((bare_span(pos, n) + ambient_only)[i]) == Approx(double(expected[i])).epsilon(1e-6));
            CHECK(double((bare_vector(pos, n) + ambient_only)[i]) == Approx(double(expected[i])).epsilon(1e-6));
        }
    }
    // An empty light set leaves only the emission.
    const material<C> glowing(grey<C>(0.2), grey<C>(0.8), grey<C>(0), T(0), grey<C>(0.3));
    CHECK(make_shader(glowing, std::tuple<>{})(v3<T>(0), v3<T>(0, 0, 1)) == C::gray_level(T(0.3)));
    CHECK(make_shader(glowing, std::vector<point_light<C>>{})(v3<T>(0), v3<T>(0, 0, 1)) == C::gray_level(T(0.3)));
}

TEMPLATE_TEST_CASE("emissive = e only; lambert has no specular", "[illumination][models]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(grey<C>(0.2), grey<C>(0.5), grey<C>(0.9), T(1), C{{T(0.1), T(0.2), T(0.3)}});
    const auto lights = std::tuple{ambient_light<C>{grey<C>(1)}, directional_light<C>{{0, 0, 1}, grey<C>(1)}};
    const C e = make_shader(m, lights, emissive{})(v3<T>(0), v3<T>(0, 0, 1));
    CHECK(e == m.emission());
    CHECK(make_shader(m, lights, emissive{}).constant_term() == m.emission());
    // Lambert at the mirror geometry (where Phong adds k_s = 0.9): e + 0.2 + 0.5 only.
    const lit_color<C> parts = make_shader(m, lights, lambert{}).shade_parts(v3<T>(0), v3<T>(0, 0, 1));
    CHECK(parts.secondary == C::zero());
    CHECK(double(parts.primary[0]) == Approx(0.1 + 0.2 + 0.5).epsilon(1e-6));
    CHECK(double(make_shader(m, lights, phong{})(v3<T>(0), v3<T>(0, 0, 1))[0]) == Approx(0.1 + 0.2 + 0.5 + 0.9).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("constant_term and illuminate()", "[illumination]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(grey<C>(0.5), grey<C>(0.5), grey<C>(0.5), T(4), grey<C>(0.01));
    const auto lights = std::tuple{ambient_light<C>{grey<C>(0.2)}, directional_light<C>{{0, 1, 1}, grey<C>(0.4), grey<C>(1), grey<C>(1)},
                                   point_light<C>({0, 0, 5}, grey<C>(0.8), grey<C>(1), grey<C>(1))};
    // e + ambient light + the directional light's ambient (folded: att = spot = 1); the point
    // light's ambient depends on att, so it is not folded.
    const auto shade = make_shader(m, lights, blinn_phong{});
    CHECK(double(shade.constant_term()[0]) == Approx(0.01 + 0.1 + 0.2).epsilon(1e-6));
    const v3<T> p(0.1, 0.2, 0), n(0, 0, 1);
    CHECK(illuminate(m, lights, p, n, blinn_phong{}) == shade(p, n));
}

namespace {
/// Blinn-Phong that does not split its half vector (the per-point path), and one that counts
/// how often its half vector is computed.
struct unsplit_blinn_phong {
    static constexpr bool reflects_ambient = true;
    static constexpr bool reflects_diffuse = true;
    static constexpr bool reflects_specular = true;
    template <class V, class Math>
    scalar_of<V> specular_term(const V& n, const V& l, const V& v, scalar_of<V> s, const Math& math) const noexcept {
        return blinn_phong{}.specular_term(n, l, v, s, math);
    }
};
inline int half_vector_calls = 0;
struct counting_blinn_phong : blinn_phong {
    template <class V, class Math>
    V half_vector(const V& l, const V& v, const Math& math) const noexcept {
        ++half_vector_calls;
        return blinn_phong::half_vector(l, v, math);
    }
    template <class V, class Math>
    scalar_of<V> specular_term(const V& n, const V& l, const V& v, scalar_of<V> s, const Math& math) const noexcept {
        return specular_from_half(n, half_vector(l, v, math), s, math);
    }
};
} // namespace

TEMPLATE_TEST_CASE("half vectors of directional lights under an infinite viewer are computed once per draw, same bits",
                   "[illumination]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    STATIC_REQUIRE(SplitsHalfVector<blinn_phong, T>);
    STATIC_REQUIRE(!SplitsHalfVector<unsplit_blinn_phong, T>);
    STATIC_REQUIRE(detail::uses_bound_half<directional_light<C>, C, blinn_phong, infinite_viewer, T>);
    STATIC_REQUIRE(!detail::uses_bound_half<point_light<C>, C, blinn_phong, infinite_viewer, T>);   // L varies
    STATIC_REQUIRE(!detail::uses_bound_half<directional_light<C>, C, blinn_phong, local_viewer, T>); // V varies
    STATIC_REQUIRE(!detail::uses_bound_half<directional_light<C>, C, phong, infinite_viewer, T>);   // no H
    const material<C> m(grey<C>(0.2), grey<C>(0.6), grey<C>(0.9), T(37), grey<C>(0.01));
    std::vector<directional_light<C>> dirs{{{0.3f, 0.5f, 1}, grey<C>(0.1), grey<C>(0.7), grey<C>(1)},
                                           {{-1, 0.2f, 0.4f}, grey<C>(0), grey<C>(0.5), grey<C>(0.8)}};
    const auto lights = std::tuple{std::span(dirs), point_light<C>({1, 2, 4}, grey<C>(0), grey<C>(1), grey<C>(1))};
    const infinite_viewer tilted{{0.1f, -0.2f, 0.97f}};
    const auto split = make_shader(m, lights, blinn_phong{}, tilted);
    const auto per_point = make_shader(m, lights, unsplit_blinn_phong{}, tilted);
    // bit-identical over many normals, including ones facing away from a light
    int compared = 0;
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) {
            const T theta = T(i) * T(0.08), phi = T(j) * T(0.157);
            const v3<T> n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            const v3<T> p(T(i) * T(0.01), T(j) * T(-0.02), T(-1));
            const C a = split(p, n), b = per_point(p, n);
            for (std::size_t k = 0; k < 3; ++k) REQUIRE(std::memcmp(&a[k], &b[k], sizeof(T)) == 0);
            ++compared;
        }
    CHECK(compared == 1600);
    // counted: one H per directional light at make_shader, none per shaded point; the point
    // light (L varies) computes its H per point
    half_vector_calls = 0;
    const auto counted = make_shader(m, lights, counting_blinn_phong{}, tilted);
    CHECK(half_vector_calls == 2);
    for (int i = 0; i < 10; ++i) (void)counted(v3<T>(0, 0, -1), v3<T>(0, 0, 1));
    CHECK(half_vector_calls == 2 + 10);
}
