// Tests of reflection.hpp: the bare specular terms of Phong (R.V)^n and Blinn-Phong (N.H)^n for
// known geometries, 0^0 = 1, the [0, 1] clamp, and which terms each model declares.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <illum/reflection.hpp>

using namespace illum;

namespace {
double rad(double degrees) { return degrees * std::numbers::pi / 180; }
template <class T>
glm::vec<3, T> at_angle(double degrees) { return {T(std::sin(rad(degrees))), T(0), T(std::cos(rad(degrees)))}; }
template <class T>
constexpr double tol() { return std::is_same_v<T, float> ? 2e-6 : 1e-12; }
} // namespace

static_assert(!lambert::reflects_specular && lambert::reflects_diffuse && lambert::reflects_ambient);
static_assert(phong::reflects_specular && blinn_phong::reflects_specular);
static_assert(!emissive::reflects_ambient && !emissive::reflects_diffuse && !emissive::reflects_specular);
static_assert(ReflectionModel<phong, double> && ReflectionModel<lambert, double>);

TEMPLATE_TEST_CASE("Phong: (R.V)^n with R = 2 (N.L) N - L", "[reflection][phong]", float, double) {
    using T = TestType;
    const auto n = glm::vec<3, T>(0, 0, 1);
    const exact_math math;
    // L at 45 degrees: R at -45.
    const auto l = at_angle<T>(45);
    CHECK(double(phong{}.specular_term(n, l, at_angle<T>(-45), T(4), math)) == Approx(1).epsilon(tol<T>()));
    // V = N: R.V = cos 45, (1/sqrt 2)^4 = 1/4.
    CHECK(double(phong{}.specular_term(n, l, n, T(4), math)) == Approx(0.25).epsilon(tol<T>()));
    // V at -15 (30 from R): cos^4 30 = 9/16; n = 1 gives the cosine itself.
    CHECK(double(phong{}.specular_term(n, l, at_angle<T>(-15), T(4), math)) == Approx(9.0 / 16).epsilon(tol<T>()));
    CHECK(double(phong{}.specular_term(n, l, at_angle<T>(-15), T(1), math)) == Approx(std::cos(rad(30))).epsilon(tol<T>()));
    // R.V < 0 is clamped to 0: the term is 0 (n > 0) or 0^0 = 1 (n = 0).
    CHECK(phong{}.specular_term(n, l, at_angle<T>(80), T(4), math) == T(0));
    CHECK(phong{}.specular_term(n, l, at_angle<T>(80), T(0), math) == T(1));
    // R.V exactly 0 with n = 0: 0^0 = 1 (ARB_vertex_program LIT).
    CHECK(phong{}.specular_term(n, n, glm::vec<3, T>(1, 0, 0), T(0), math) == T(1));
}

TEMPLATE_TEST_CASE("Blinn-Phong: (N.H)^n with H = normalize(L + V)", "[reflection][blinn]", float, double) {
    using T = TestType;
    const auto n = glm::vec<3, T>(0, 0, 1);
    const exact_math math;
    // L at 45, V = N: H at 22.5 degrees, cos^4 22.5 = ((1 + cos 45) / 2)^2.
    const double c45 = std::cos(rad(45));
    CHECK(double(blinn_phong{}.specular_term(n, at_angle<T>(45), n, T(4), math)) ==
          Approx(std::pow((1 + c45) / 2, 2)).epsilon(tol<T>()));
    // L at 60, V at -20: H at 20 degrees.
    CHECK(double(blinn_phong{}.specular_term(n, at_angle<T>(60), at_angle<T>(-20), T(10), math)) ==
          Approx(std::pow(std::cos(rad(20)), 10)).epsilon(5 * tol<T>()));
    // L = -V: H is undefined (zero vector), N.H = 0, so the term is 0 (n > 0) or 0^0 = 1.
    CHECK(blinn_phong{}.specular_term(n, at_angle<T>(60), -at_angle<T>(60), T(5), math) == T(0));
    CHECK(blinn_phong{}.specular_term(n, at_angle<T>(60), -at_angle<T>(60), T(0), math) == T(1));
}

TEMPLATE_TEST_CASE("R.V = 2 (N.H)^2 - 1 for coplanar N, L, V", "[reflection]", float, double) {
    using T = TestType;
    const auto n = glm::vec<3, T>(0, 0, 1);
    const exact_math math;
    for (const double light : {5.0, 25.0, 40.0, 70.0}) {
        for (const double view : {-60.0, -35.0, -5.0, 10.0}) {
            const T rv = phong{}.specular_term(n, at_angle<T>(light), at_angle<T>(view), T(1), math);
            const T nh = blinn_phong{}.specular_term(n, at_angle<T>(light), at_angle<T>(view), T(1), math);
            const double cos_rv = std::cos(rad(light + view));
            INFO("L " << light << " V " << view);
            CHECK(double(rv) == Approx(std::max(0.0, cos_rv)).epsilon(5 * tol<T>()).margin(5 * tol<T>()));
            if (cos_rv > 0) CHECK(double(rv) == Approx(2 * double(nh) * double(nh) - 1).epsilon(1e-5).margin(1e-6));
        }
    }
}

TEMPLATE_TEST_CASE("the bases are clamped to [0, 1] (a non-unit normal cannot blow up the power)", "[reflection]",
                   float, double) {
    using T = TestType;
    const exact_math math;
    const auto z = glm::vec<3, T>(0, 0, 1);
    const auto long_normal = glm::vec<3, T>(0, 0, 3);
    // Phong: R = 2 * 3 * (0,0,3) - z = (0,0,17), R.V = 17 -> 1. Blinn: N.H = 3 -> 1.
    CHECK(phong{}.specular_term(long_normal, z, z, T(1000), math) == T(1));
    CHECK(blinn_phong{}.specular_term(long_normal, z, z, T(1000), math) == T(1));
}
