// Tests of fast_math.hpp: every policy's documented error bound over dense sweeps and at the
// extremes, the exact cases (0^0 = 1, x^0 = 1, 1^n = 1), finiteness, and the table's checks.
#include <illum/fast_math.hpp>
#include <illum/illum.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

using namespace illum;

namespace {

/// x values: a dense linear grid of [0, 1], a logarithmic grid down to the smallest
/// denormal, the points just below 1 and the brief's extremes.
template <class T>
std::vector<T> x_sweep() {
    std::vector<T> xs;
    constexpr int linear = 20000;
    for (int i = 0; i <= linear; ++i) xs.push_back(T(i) / T(linear));
    for (T x = T(1); x > std::numeric_limits<T>::min(); x *= T(0.93)) xs.push_back(x);
    for (T x = std::numeric_limits<T>::min(); x > std::numeric_limits<T>::denorm_min(); x /= T(2)) xs.push_back(x); // denormals
    for (int i = 1; i <= 64; ++i) xs.push_back(std::nextafter(T(1), T(0)) - T(i) * std::numeric_limits<T>::epsilon());
    for (T x : {T(0), T(1e-30), T(1) - T(1e-7), T(1), std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::min()})
        xs.push_back(x);
    return xs;
}

/// Exponents: the brief's list plus a sweep through (0, 200] with irregular spacing.
template <class T>
std::vector<T> n_sweep() {
    std::vector<T> ns{T(0), T(1e-6), T(1), T(4), T(16), T(64), T(128), T(1e4), T(0.5), T(2), T(1.5), T(1000)};
    for (T n = T(0.013); n < T(200); n = n * T(1.37) + T(0.011)) ns.push_back(n);
    return ns;
}

/// Reference x^n in long double, with 0^0 = 1.
template <class T>
long double reference_pow(T x, T n) {
    return std::pow(static_cast<long double>(x), static_cast<long double>(n));
}

template <class T, class F>
long double max_abs_error(F&& approx, T n, const std::vector<T>& xs, bool& all_finite) {
    long double worst = 0;
    for (T x : xs) {
        const T v = approx(x, n);
        if (!std::isfinite(v)) all_finite = false;
        worst = std::max(worst, std::fabs(static_cast<long double>(v) - reference_pow(x, n)));
    }
    return worst;
}

} // namespace

TEMPLATE_TEST_CASE("fast_pow_math: |pow - x^n| <= 1e-6 over a dense sweep", "[fast_math][pow]", float, double) {
    using T = TestType;
    const auto xs = x_sweep<T>();
    long double worst = 0;
    bool finite = true;
    for (T n : n_sweep<T>()) {
        const long double e = max_abs_error([](T x, T k) { return fast_pow_math::pow(x, k); }, n, xs, finite);
        INFO("n = " << n << " max abs error " << double(e));
        CHECK(e <= 1e-6L);
        worst = std::max(worst, e);
    }
    CHECK(finite);
    // the polynomials do work: the error is well below what a degree-2 fit would give
    CHECK(worst > 1e-9L);
}

TEMPLATE_TEST_CASE("fast_pow_math: exact cases and extremes", "[fast_math][pow]", float, double) {
    using T = TestType;
    for (T x : x_sweep<T>()) {
        CHECK(fast_pow_math::pow(x, T(0)) == T(1)); // includes 0^0 = 1
    }
    for (T n : n_sweep<T>()) {
        CHECK(fast_pow_math::pow(T(1), n) == T(1));
        if (n > 0) CHECK(fast_pow_math::pow(T(0), n) == T(0));
    }
    // 0^1e-6 = 0 but (1e-30)^1e-6 = exp(-6.9e-5): the discontinuity at 0 is kept
    CHECK(fast_pow_math::pow(T(0), T(1e-6)) == T(0));
    CHECK(double(fast_pow_math::pow(T(1e-30), T(1e-6))) == Approx(std::exp(1e-6 * std::log(1e-30))).margin(1e-6));
    CHECK(double(fast_pow_math::pow(T(1) - T(1e-7), T(1e4))) ==
          Approx(double(reference_pow(T(1) - T(1e-7), T(1e4)))).margin(1e-6));
    // slightly outside the domain (N.H a rounding error above 1): finite, close to x^n
    CHECK(std::isfinite(fast_pow_math::pow(T(1.0001), T(1e4))));
    CHECK(std::isfinite(fast_pow_math::pow(T(2), T(1e4))));
    CHECK(fast_pow_math::pow(T(0.25), T(0.5)) == Approx(0.5).margin(1e-6));
}

TEMPLATE_TEST_CASE("fast_pow_math::log2 relative error <= 1.6e-6", "[fast_math][pow]", float, double) {
    using T = TestType;
    for (T x : x_sweep<T>()) {
        if (!(x > 0)) continue;
        const long double exact = std::log2(static_cast<long double>(x));
        const long double got = fast_pow_math::log2(x);
        INFO("x = " << x);
        CHECK(std::fabs(got - exact) <= 1.6e-6L * std::fabs(exact));
    }
    CHECK(fast_pow_math::log2(T(1)) == T(0));
    CHECK(fast_pow_math::log2(T(0.5)) == T(-1));
    CHECK(std::isfinite(fast_pow_math::log2(T(0))));
}

TEMPLATE_TEST_CASE("schlick_math: the rational approximation's error", "[fast_math][schlick]", float, double) {
    using T = TestType;
    const auto xs = x_sweep<T>();
    bool finite = true;
    auto schlick = [](T x, T n) { return schlick_math::pow(x, n); };
    // n = 0: x / x = 1 exactly for x > 0; 0^0 = 1
    for (T x : xs) CHECK(schlick(x, T(0)) == T(1));
    // n = 1: x / (1 - x + x) = x up to the rounding of the denominator
    for (T x : xs) CHECK(std::fabs(double(schlick(x, T(1))) - double(x)) <= 2 * std::numeric_limits<T>::epsilon() * double(x));
    // n = 2: sup (x / (2 - x) - x^2) at x = (3 - sqrt 5) / 2 is (5 sqrt 5 - 11) / 2
    CHECK(double(max_abs_error(schlick, T(2), xs, finite)) == Approx((5 * std::sqrt(5.0) - 11) / 2).margin(1e-6));
    // n -> infinity: sup_u (1/(1+u) - e^-u) = 0.2036321888; n = 1e4 is within 1e-4 of it
    CHECK(double(max_abs_error(schlick, T(1e4), xs, finite)) == Approx(0.2036321888).margin(1e-4));
    // the documented bound for n >= 1, and only |error| < 1 (values in [0, 1]) below 1
    for (T n : n_sweep<T>()) {
        const long double e = max_abs_error(schlick, n, xs, finite);
        INFO("n = " << n);
        if (n >= 1) CHECK(e <= 0.2037L);
        else CHECK(e < 1.0L);
        for (T x : xs) {
            const T v = schlick(x, n);
            CHECK((v >= T(0) && v <= T(1)));
        }
    }
    // below n = 1 the bound really is that weak: x << n gives ~x/n while x^n ~ 1
    CHECK(schlick(T(1e-30), T(1e-6)) < T(1e-20));
    CHECK(finite);
    CHECK(schlick(T(0), T(16)) == T(0));
    CHECK(std::isfinite(schlick(T(1.5), T(1e4)))); // denominator < 0 outside the domain
}

namespace {
/// The documented bound of table_pow_math<Size> at exponent n.
double table_bound(double n, std::size_t size) {
    const double h = 1.0 / double(size - 1);
    if (n == 0 || n == 1) return 6e-8;
    if (n < 1) return std::pow(h, n) + 1.2e-7;
    if (n < 2) return std::pow(h, n) / 4 + 1.2e-7;
    return n * (n - 1) * h * h / 8 + 1.2e-7;
}
} // namespace

TEMPLATE_TEST_CASE("table_pow_math<256>: linear interpolation error within n(n-1)h^2/8", "[fast_math][table]", float, double) {
    using T = TestType;
    const auto xs = x_sweep<T>();
    bool finite = true;
    for (T n : n_sweep<T>()) {
        const table_pow_math<> table{double(n)};
        const long double e = max_abs_error([&](T x, T k) { return table.pow(x, k); }, n, xs, finite);
        INFO("n = " << n << " error " << double(e) << " bound " << table_bound(double(n), 256));
        CHECK(double(e) <= table_bound(double(n), 256));
        CHECK(table.pow(T(1), n) == T(1));
    }
    CHECK(finite);
    // the bound is nearly attained in the last interval for large n (it is not a loose bound):
    // there f'' falls from n(n-1) to n(n-1) (254/255)^126 = 0.61 n(n-1), so the error is
    // about 0.79 of 128 * 127 / (8 * 255^2) = 0.0312
    const table_pow_math<> t128{128.0};
    const long double e128 = max_abs_error([&](T x, T k) { return t128.pow(x, k); }, T(128), xs, finite);
    CHECK(double(e128) >= 0.75 * table_bound(128, 256));
    // a larger table is more accurate, quadratically in h
    const table_pow_math<1024> big{128.0};
    const long double e_big = max_abs_error([&](T x, T k) { return big.pow(x, k); }, T(128), xs, finite);
    CHECK(double(e_big) <= table_bound(128, 1024));
    CHECK(double(e_big) < double(e128) / 10);
}

TEMPLATE_TEST_CASE("table_pow_math: other exponents fall back to the exact pow; bad input is safe", "[fast_math][table]", float, double) {
    using T = TestType;
    const table_pow_math<> table{32.0};
    CHECK(table.shininess() == 32.0);
    CHECK(table.table()[0] == 0.0f);
    CHECK(table.table()[255] == 1.0f);
    CHECK(table.table()[256] == 1.0f); // padding
    for (T x : {T(0), T(0.3), T(0.77), T(1)}) {
        CHECK(table.pow(x, T(10)) == exact_math::pow(x, T(10))); // spot exponent: not tabulated
        CHECK(table.pow(x, T(0)) == T(1));
    }
    // clamped before the lookup: no out-of-bounds read, finite, a value of the table's range
    CHECK(table.pow(T(1.5), T(32)) == T(1));
    CHECK(table.pow(T(-0.5), T(32)) == T(0));
    CHECK(table.pow(std::numeric_limits<T>::quiet_NaN(), T(32)) == T(0));
    CHECK(table.pow(std::numeric_limits<T>::infinity(), T(32)) == T(1));
    // 0^0 = 1 in the table too
    const table_pow_math<> zero{0.0};
    CHECK(zero.pow(T(0), T(0)) == T(1));
    CHECK(zero.pow(T(0.5), T(0)) == T(1));
}

TEST_CASE("table_pow_math rejects bad shininess with a message naming it", "[fast_math][table]") {
    CHECK_THROWS_AS(table_pow_math<>{-1.0}, invalid_parameter);
    CHECK_THROWS_AS(table_pow_math<>{std::numeric_limits<double>::quiet_NaN()}, invalid_parameter);
    CHECK_THROWS_AS(table_pow_math<>{std::numeric_limits<double>::infinity()}, invalid_parameter);
    CHECK_THROWS_WITH(table_pow_math<>{-1.0}, Catch::Contains("table_pow_math") && Catch::Contains("shininess"));
    CHECK_NOTHROW(table_pow_math<>{0.0});
    CHECK_NOTHROW(table_pow_math<16>{1e4});
}

namespace {
template <class T, class Policy>
double rsqrt_max_rel_error(std::int64_t steps_per_binade_pair) {
    double worst = 0;
    auto check = [&](T x) {
        const T y = Policy::rsqrt(x);
        worst = std::max(worst, std::fabs(double(static_cast<long double>(y) * std::sqrt(static_cast<long double>(x)) - 1)));
    };
    // a dense (for float: complete) sweep of [1, 4): the error is periodic in pairs of binades
    for (std::int64_t i = 0; i < steps_per_binade_pair; ++i)
        check(T(1) + T(3) * (T(i) / T(steps_per_binade_pair)));
    // and a log sweep of the whole normal range
    for (T x = std::numeric_limits<T>::min(); x < std::numeric_limits<T>::max() / T(1.01); x *= T(1.0137)) check(x);
    check(std::numeric_limits<T>::max());
    return worst;
}
} // namespace

TEST_CASE("rsqrt_newton_math and rsqrt_estimate_math: relative error bounds (float, every float in [1,4))", "[fast_math][rsqrt]") {
    // every float in [1, 4): 2^24 of them
    double newton = 0, estimate = 0;
    for (std::uint32_t b = std::bit_cast<std::uint32_t>(1.0f); b < std::bit_cast<std::uint32_t>(4.0f); ++b) {
        const float x = std::bit_cast<float>(b);
        const double root = std::sqrt(double(x));
        newton = std::max(newton, std::fabs(double(rsqrt_newton_math::rsqrt(x)) * root - 1));
        estimate = std::max(estimate, std::fabs(double(rsqrt_estimate_math::rsqrt(x)) * root - 1));
    }
    CHECK(newton <= 1.76e-3);
    CHECK(estimate <= 3.43e-2);
    // tight: these are the estimates' real worst cases, not loose limits
    CHECK(newton >= 1.74e-3);
    CHECK(estimate >= 3.40e-2);
    CHECK(rsqrt_max_rel_error<float, rsqrt_newton_math>(1 << 16) <= 1.76e-3);
    CHECK(rsqrt_max_rel_error<float, rsqrt_estimate_math>(1 << 16) <= 3.43e-2);
}

TEST_CASE("rsqrt_newton_math and rsqrt_estimate_math: relative error bounds (double)", "[fast_math][rsqrt]") {
    const double newton = rsqrt_max_rel_error<double, rsqrt_newton_math>(1 << 22);
    const double estimate = rsqrt_max_rel_error<double, rsqrt_estimate_math>(1 << 22);
    CHECK(newton <= 1.76e-3);
    CHECK(newton >= 1.74e-3);
    CHECK(estimate <= 3.43e-2);
    CHECK(estimate >= 3.40e-2);
}

TEMPLATE_TEST_CASE("rsqrt policies: exact ones are exact; pow of the rsqrt policies is exact", "[fast_math][rsqrt]", float, double) {
    using T = TestType;
    for (T x : {T(1), T(2), T(0.25), T(1e-20), T(3e20)}) {
        CHECK(fast_pow_math::rsqrt(x) == T(1) / std::sqrt(x));
        CHECK(schlick_math::rsqrt(x) == T(1) / std::sqrt(x));
        CHECK(table_pow_math<>::rsqrt(x) == T(1) / std::sqrt(x));
        CHECK(no_renormalize_math::rsqrt(x) == T(1) / std::sqrt(x));
        CHECK(std::isfinite(rsqrt_estimate_math::rsqrt(x)));
    }
    for (T x : {T(0), T(0.5), T(1)})
        for (T n : {T(0), T(1e-6), T(7), T(128)}) {
            CHECK(rsqrt_newton_math::pow(x, n) == std::pow(x, n));
            CHECK(rsqrt_estimate_math::pow(x, n) == std::pow(x, n));
            CHECK(no_renormalize_math::pow(x, n) == std::pow(x, n));
        }
}

TEST_CASE("renormalize flags and the MathPolicy concept", "[fast_math]") {
    STATIC_REQUIRE(!no_renormalize_math::renormalize);
    STATIC_REQUIRE(fast_pow_math::renormalize && schlick_math::renormalize && table_pow_math<>::renormalize &&
                   rsqrt_newton_math::renormalize && rsqrt_estimate_math::renormalize);
    STATIC_REQUIRE(MathPolicy<fast_pow_math, double> && MathPolicy<schlick_math, double> &&
                   MathPolicy<rsqrt_estimate_math, double> && MathPolicy<no_renormalize_math, double>);
    STATIC_REQUIRE(!MathPolicy<int> && !MathPolicy<lambert>);
}

TEMPLATE_TEST_CASE("fast policies inside the equation: Blinn-Phong highlight within the pow bound", "[fast_math][shader]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    // N = z, L at 60 degrees in the x-z plane, V = z: N.L = 1/2, H = normalize(L + V) with
    // N.H = cos 30 degrees; I = k_d N.L + k_s (N.H)^n per channel (unit intensities).
    const T s = std::sqrt(T(3)) / 2;
    const auto lights = std::tuple{directional_light<C>{{s, 0, T(0.5)}, C::gray_level(1)}};
    const auto m = material<C>::coefficients(T(0), T(0.5), T(0.5), T(16));
    const double n_dot_h = std::cos(std::acos(-1.0) / 6); // H bisects L (60 degrees) and V (0)
    const double expected = 0.5 * 0.5 + 0.5 * std::pow(n_dot_h, 16.0);
    const glm::vec<3, T> p(0), n(0, 0, 1);
    const double tol = 64 * std::numeric_limits<T>::epsilon();
    CHECK(double(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, exact_math{})(p, n)[1]) == Approx(expected).margin(tol));
    CHECK(double(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, fast_pow_math{})(p, n)[1]) ==
          Approx(expected).margin(0.5 * 1e-6 + tol));
    CHECK(double(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, table_pow_math<>{16.0})(p, n)[1]) ==
          Approx(expected).margin(0.5 * table_bound(16, 256) + tol));
    const double schlick = n_dot_h / (16 - 16 * n_dot_h + n_dot_h);
    CHECK(double(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, schlick_math{})(p, n)[1]) ==
          Approx(0.25 + 0.5 * schlick).margin(tol));
    // approximate rsqrt: H comes out with length (1 + e), |e| <= 1.76e-3, so N.H and the
    // highlight are off by at most a factor (1 + e)^16
    const double rel = std::pow(1 + 1.76e-3, 16) - 1;
    CHECK(double(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, rsqrt_newton_math{})(p, n)[1]) ==
          Approx(expected).margin(0.5 * std::pow(n_dot_h, 16.0) * rel + tol));
}
