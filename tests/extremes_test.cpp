// Robustness of the core at the extremes (issue 6): degenerate normals, grazing angles, huge and
// tiny shininess, distances and attenuation, spot limits, many lights and overflowing sums.
// Every case asserts no NaN/Inf, the policy's range, and the analytic limit where there is one.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <tuple>
#include <type_traits>
#include <vector>

#include <illum/fast_math.hpp>
#include <illum/illum.hpp>

using namespace illum;

namespace {

template <class T>
using v3 = glm::vec<3, T>;

/// Every channel finite and >= 0.
template <class C>
void require_clean(const C& c) {
    for (std::size_t i = 0; i < C::channels; ++i) {
        INFO("channel " << i << " = " << c[i]);
        REQUIRE(std::isfinite(c[i]));
        REQUIRE(c[i] >= 0);
    }
}

/// Every lit channel within [lo, hi].
template <class C>
void require_range(const C& c, double lo, double hi) {
    for (std::size_t i = 0; i < C::lit_channels; ++i) {
        INFO("channel " << i << " = " << c[i]);
        REQUIRE(std::isfinite(c[i]));
        REQUIRE(c[i] >= lo);
        REQUIRE(c[i] <= hi);
    }
}

/// Relative tolerance for results computed in T: a few hundred ulps of T.
template <class T>
constexpr double tol() { return std::is_same_v<T, float> ? 1e-5 : 1e-12; }

/// k_a 0.2, k_d 0.5, k_s 0.6, shininess n, an ambient light of 1 and a white directional light
/// toward +z: with N = V = +z the ambient part is 0.2 and the lit maximum 0.2 + 0.5 + 0.6.
template <class T>
auto axis_scene(T n) {
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.5), T(0.6), n);
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)},
                                   directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    return std::pair{m, lights};
}

} // namespace

TEMPLATE_TEST_CASE("safe_normalize: zero, NaN and Inf give the zero vector; tiny and huge are rescaled",
                   "[extremes][math]", float, double) {
    using T = TestType;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    const exact_math math;
    for (const v3<T>& bad : {v3<T>(0, 0, 0), v3<T>(nan, 0, 0), v3<T>(0, nan, 1), v3<T>(inf, 0, 0),
                             v3<T>(-inf, inf, 0), v3<T>(1, 2, -inf), v3<T>(nan, nan, nan)}) {
        const v3<T> r = safe_normalize(bad, math);
        INFO(bad.x << " " << bad.y << " " << bad.z << " -> " << r.x << " " << r.y << " " << r.z);
        REQUIRE(r.x == 0);
        REQUIRE(r.y == 0);
        REQUIRE(r.z == 0);
    }
    const T denorm = std::numeric_limits<T>::denorm_min();
    const v3<T> tiny = safe_normalize(v3<T>(0, 0, denorm), math);
    REQUIRE(tiny.z == Approx(1).epsilon(tol<T>()));
    const T big = std::numeric_limits<T>::max() / 2;
    const v3<T> huge = safe_normalize(v3<T>(big, big, 0), math);
    REQUIRE(huge.x == Approx(std::sqrt(0.5)).epsilon(tol<T>()));
    REQUIRE(huge.y == Approx(std::sqrt(0.5)).epsilon(tol<T>()));
    REQUIRE(huge.z == 0);
}

TEMPLATE_TEST_CASE("safe_normalize's unscaled path gives the bits of the scaled path, at and around its bounds",
                   "[extremes][math]", float, double) {
    using T = TestType;
    using U = std::conditional_t<std::is_same_v<T, float>, std::uint32_t, std::uint64_t>;
    const auto same_bits = [](const v3<T>& a, const v3<T>& b) {
        return std::bit_cast<U>(a.x) == std::bit_cast<U>(b.x) && std::bit_cast<U>(a.y) == std::bit_cast<U>(b.y) &&
               std::bit_cast<U>(a.z) == std::bit_cast<U>(b.z);
    };
    // every binary exponent of the type, each with directions along an axis, a diagonal and
    // skewed ones (one component 2^-30 of the others, whose square may be denormal)
    const std::vector<v3<T>> directions{{1, 0, 0},         {0, -1, 0},           {0.6, 0.8, 0},
                                        {-1, 1, 1},        {1, T(0x1p-30), 0.5}, {0.3, -0.2, T(0x1p-30)},
                                        {1.9, -1.7, 1.99}, {T(0x1p-30), 1, 0}};
    std::size_t compared = 0;
    const auto check = [&](const v3<T>& v, const auto& math) {
        const v3<T> fast = safe_normalize(v, math), general = detail::scaled_normalize(v, math);
        INFO(v.x << " " << v.y << " " << v.z << ": " << fast.x << " " << fast.y << " " << fast.z << " vs "
                 << general.x << " " << general.y << " " << general.z);
        REQUIRE(same_bits(fast, general));
        ++compared;
    };
    for (int e = std::numeric_limits<T>::min_exponent - std::numeric_limits<T>::digits;
         e <= std::numeric_limits<T>::max_exponent; ++e)
        for (const v3<T>& d : directions) {
            const v3<T> v(std::ldexp(d.x, e), std::ldexp(d.y, e), std::ldexp(d.z, e));
            check(v, exact_math{});
            check(v, rsqrt_newton_math{});
        }
    // |v|^2 exactly at each bound and one ulp of the component either side
    const int half_bound = std::is_same_v<T, float> ? 50 : 350;
    for (int e : {-half_bound, half_bound})
        for (T x : {std::ldexp(T(1), e), std::nextafter(std::ldexp(T(1), e), T(0)),
                    std::nextafter(std::ldexp(T(1), e), T(1e30))}) {
            check(v3<T>(x, 0, 0), exact_math{});
            check(v3<T>(0, -x, 0), exact_math{});
            check(v3<T>(x / 2, x / 2, x / 2), exact_math{});
        }
    CHECK(compared > 2000);
}

TEMPLATE_TEST_CASE("degenerate normals: zero, denormal, NaN, facing away leave only the ambient term",
                   "[extremes][normal]", float, double) {
    using T = TestType;
    const auto scene = axis_scene<T>(8);
    const auto& m = scene.first;
    const auto& lights = scene.second;
    const T nan = std::numeric_limits<T>::quiet_NaN();
    const T denorm = std::numeric_limits<T>::denorm_min();
    const v3<T> p(0);
    auto check_all_models = [&](const v3<T>& normal, double expected, double tolerance) {
        for (const auto& c : {make_shader(m, lights, phong{})(p, normal), make_shader(m, lights, blinn_phong{})(p, normal),
                              make_shader(m, lights, lambert{})(p, normal),
                              make_shader(m, lights, phong{}, local_viewer{{0, 0, 5}})(p, normal)}) {
            require_clean(c);
            for (std::size_t i = 0; i < 3; ++i) REQUIRE(c[i] == Approx(expected).margin(tolerance));
        }
    };
    // N.L = 0: ambient 0.2 exactly; f_i = 0 removes the specular.
    check_all_models(v3<T>(0, 0, 0), 0.2, 0);
    check_all_models(v3<T>(nan, 0, 0), 0.2, 0);
    check_all_models(v3<T>(nan, nan, nan), 0.2, 0);
    check_all_models(v3<T>(0, 0, -1), 0.2, 0);
    check_all_models(v3<T>(0, -1, 0), 0.2, 0);
    // A denormal normal: N.L is denormal, so the diffuse is ~1e-45 and R ~ -L gives no highlight.
    check_all_models(v3<T>(0, 0, denorm), 0.2, 1e-6);
}

TEMPLATE_TEST_CASE("non-unit normals: diffuse scales with |N|, the specular base is clamped to 1",
                   "[extremes][normal]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    // k_s is colourless on two channels and 0 on the middle one: an Inf power times k_s = 0 must
    // not turn into NaN.
    const material<C> m(C::gray_level(T(0.2)), C::gray_level(T(0.5)), C{{T(0.6), T(0), T(0.6)}}, T(1e6));
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)}, directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    const v3<T> p(0), n2(0, 0, 2);
    // Phong: R = 2 (N.L) N - L = (0, 0, 7), R.V = 7 -> clamped to 1, so the specular is k_s.
    // Blinn-Phong: H = +z, N.H = 2 -> clamped to 1.
    for (const C& c : {make_shader(m, lights, phong{})(p, n2), make_shader(m, lights, blinn_phong{})(p, n2)}) {
        require_clean(c);
        REQUIRE(c[0] == Approx(0.2 + 2 * 0.5 + 0.6).epsilon(tol<T>()));
        REQUIRE(c[1] == Approx(0.2 + 2 * 0.5).epsilon(tol<T>()));
        REQUIRE(c[2] == Approx(0.2 + 2 * 0.5 + 0.6).epsilon(tol<T>()));
    }
    // A normal 1000 long, n = 128: finite, same clamped specular.
    const auto m128 = material<C>::coefficients(T(0.2), T(0.5), T(0.6), T(128));
    const C big = make_shader(m128, lights, phong{})(p, v3<T>(0, 0, 1000));
    require_clean(big);
    REQUIRE(big[0] == Approx(0.2 + 1000 * 0.5 + 0.6).epsilon(tol<T>()));
}

TEMPLATE_TEST_CASE("grazing light: N.L exactly 0, +1e-7 and -1e-7", "[extremes][grazing]", float, double) {
    using T = TestType;
    for (const T n : {T(0), T(8)}) {
        const auto m = axis_scene<T>(n).first;
        using C = rgb<T>;
        auto shade_with = [&, &mat = m](glm::vec3 toward) {
            const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)}, directional_light<C>{toward, C::gray_level(1)}};
            return make_shader(mat, lights, phong{})(v3<T>(0), v3<T>(0, 0, 1));
        };
        const C at_zero = shade_with({1, 0, 0});
        const C above = shade_with({1, 0, 1e-7f});
        const C below = shade_with({1, 0, -1e-7f});
        require_clean(at_zero);
        require_clean(above);
        require_clean(below);
        // N.L = 0 and N.L < 0: no diffuse, no specular (f_i = 0), even with n = 0 where 0^0 = 1.
        REQUIRE(at_zero[0] == Approx(0.2).margin(0));
        REQUIRE(below[0] == Approx(0.2).margin(0));
        // N.L = 1e-7: diffuse 0.5e-7; the specular is k_s for n = 0 (0^0 = 1 rule: f_i = 1 so the
        // full k_s I_s), and for n = 8 R = (-1, 0, 1e-7), (R.V)^8 = 1e-56 ~ 0.
        const double spec = n == 0 ? 0.6 : 0.0;
        REQUIRE(above[0] == Approx(0.2 + 0.5e-7 + spec).margin(1e-8));
    }
}

TEMPLATE_TEST_CASE("R.V = 1 - 1e-7: the power stays in [0, 1] and follows exp(-n 1e-7)", "[extremes][specular]",
                   float, double) {
    using T = TestType;
    // N = L = +z, so R = +z exactly; V tilted by phi = acos(1 - 1e-7) makes R.V = V.z (exact in T).
    const double phi = std::acos(1 - 1e-7);
    const v3<T> normal(0, 0, 1), light(0, 0, 1);
    const v3<T> view(T(std::sin(phi)), 0, T(std::cos(phi)));
    for (const double n : {1.0, 128.0, 1e4, 1e6}) {
        const T s = phong{}.specular_term(normal, light, view, T(n), exact_math{});
        INFO("n = " << n << " term = " << s);
        REQUIRE(std::isfinite(s));
        REQUIRE(s >= 0);
        REQUIRE(s <= 1);
        // R.V is exactly view.z, so only pow's own rounding separates the term from the exact value.
        REQUIRE(double(s) == Approx(std::pow(double(view.z), n)).epsilon(tol<T>()));
        if (std::is_same_v<T, double>) REQUIRE(double(s) == Approx(std::exp(-n * 1e-7)).epsilon(1e-6));
    }
}

TEMPLATE_TEST_CASE("shininess 0, 1e-6, 128, 1e4, 1e6: finite, maximum k_s at the mirror direction",
                   "[extremes][specular]", float, double) {
    using T = TestType;
    for (const T n : {T(0), T(1e-6), T(128), T(1e4), T(1e6)}) {
        INFO("n = " << n);
        const auto scene = axis_scene<T>(n);
        const auto& m = scene.first;
        const auto& lights = scene.second;
        const auto phong_shader = make_shader(m, lights, phong{}, infinite_viewer{{0, 0, 1}});
        const auto mirror = phong_shader(v3<T>(0), v3<T>(0, 0, 1));
        require_clean(mirror);
        // R = V exactly: (R.V)^n = 1 for every n (0^0 does not arise).
        REQUIRE(mirror[0] == Approx(0.2 + 0.5 + 0.6).epsilon(tol<T>()));
        T previous = mirror[0];
        for (const double delta : {1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0}) {
            const glm::vec3 view(float(std::sin(delta)), 0, float(std::cos(delta)));
            for (const auto& c : {make_shader(m, lights, phong{}, infinite_viewer{view})(v3<T>(0), v3<T>(0, 0, 1)),
                                  make_shader(m, lights, blinn_phong{}, infinite_viewer{view})(v3<T>(0), v3<T>(0, 0, 1))}) {
                require_clean(c);
                REQUIRE(c[0] <= mirror[0]);
                REQUIRE(c[0] >= T(0.7) - T(tol<T>()));
            }
            // Phong's term decreases monotonically away from the mirror direction.
            const T now = make_shader(m, lights, phong{}, infinite_viewer{view})(v3<T>(0), v3<T>(0, 0, 1))[0];
            REQUIRE(now <= previous);
            previous = now;
            if (n >= T(1e4) && delta >= 0.1) REQUIRE(now == Approx(0.7).epsilon(tol<T>()));
        }
    }
}

TEMPLATE_TEST_CASE("lights at distance 0, 1e-20 and 1e20", "[extremes][distance]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.5), T(0.6), T(8));
    const C ia = C::gray_level(T(0.5)), id = C::gray_level(1), is = C::gray_level(1);
    const v3<T> p(0), normal(0, 0, 1);
    auto shade = [&](const point_light<C>& l) { return make_shader(m, std::tuple{l}, blinn_phong{})(p, normal); };

    // At the shaded point: L is undefined, so no diffuse and no specular; the ambient part
    // I_a k_a att stays (att = 1 without attenuation, 1 / floor = 1e30 with k0 = 0).
    const C at_point = shade(point_light<C>({0, 0, 0}, ia, id, is));
    require_clean(at_point);
    REQUIRE(at_point[0] == Approx(0.1).epsilon(tol<T>()));
    const C at_point_k2 = shade(point_light<C>({0, 0, 0}, ia, id, is, attenuation(0, 0, 1)));
    require_clean(at_point_k2);
    REQUIRE(at_point_k2[0] == Approx(0.1 / double(float(1e-30))).epsilon(1e-6));

    // 1e-20 above: L = +z exactly after rescaling; without attenuation I = 0.1 + 0.5 + 0.6.
    const C close = shade(point_light<C>({0, 0, 1e-20f}, ia, id, is));
    require_clean(close);
    REQUIRE(close[0] == Approx(0.1 + 0.5 + 0.6).epsilon(tol<T>()));
    // with k2 = 1 the denominator 1e-40 is floored at 1e-30: a huge but finite factor.
    const C close_k2 = shade(point_light<C>({0, 0, 1e-20f}, ia, id, is, attenuation(0, 0, 1)));
    require_clean(close_k2);
    REQUIRE(close_k2[0] == Approx(1.2 / double(float(1e-30))).epsilon(1e-5));

    // 1e20 away: L = +z; no attenuation -> 1.2; k1 = 1 -> 1.2 / (1 + 1e20); k2 = 1 -> ~1e-40.
    const C far = shade(point_light<C>({0, 0, 1e20f}, ia, id, is));
    require_clean(far);
    REQUIRE(far[0] == Approx(1.2).epsilon(tol<T>()));
    const C far_k1 = shade(point_light<C>({0, 0, 1e20f}, ia, id, is, attenuation(1, 1, 0)));
    require_clean(far_k1);
    REQUIRE(far_k1[0] == Approx(1.2 / (1 + double(1e20f))).epsilon(tol<T>()));
    const C far_k2 = shade(point_light<C>({0, 0, 1e20f}, ia, id, is, attenuation(1, 0, 1)));
    require_clean(far_k2);
    REQUIRE(far_k2[0] == Approx(0).margin(1e-38));
}

TEMPLATE_TEST_CASE("a light so far that |P_light - P| overflows: attenuation tends to its limit, not 1e30",
                   "[extremes][distance]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.5), T(0), T(0));
    const float big = 3e38f;
    const v3<T> p(0), normal = safe_normalize(v3<T>(1, 1, 1), exact_math{});
    // k0 = 2, k1 = k2 = 0: att = 1/2 at any distance. With k1 > 0: att -> 0 (~1 / 5e38).
    const point_light<C> constant_att({big, big, big}, C::gray_level(1), C::gray_level(1), C::gray_level(1),
                                      attenuation(2, 0, 0));
    const C c = make_shader(m, std::tuple{constant_att}, lambert{})(p, normal);
    require_clean(c);
    REQUIRE(c[0] == Approx(0.5 * (0.2 + 0.5)).epsilon(tol<T>()));
    const point_light<C> linear_att({big, big, big}, C::gray_level(1), C::gray_level(1), C::gray_level(1),
                                    attenuation(2, 1, 0));
    const C d = make_shader(m, std::tuple{linear_att}, lambert{})(p, normal);
    require_clean(d);
    REQUIRE(d[0] == Approx(0).margin(1e-37));
}

TEST_CASE("attenuation: tiny denominators are floored at 1e-30, huge distances give the limit", "[extremes][attenuation]") {
    const double floor_inverse = 1.0 / double(float(1e-30));
    CHECK(double(attenuation(1e-35f, 0, 0)(0.f)) == Approx(floor_inverse).epsilon(1e-6));
    CHECK(double(attenuation(0, 1, 0)(0.0)) == Approx(floor_inverse).epsilon(1e-6));
    CHECK(double(attenuation(0, 0, 1)(1e-20f)) == Approx(floor_inverse).epsilon(1e-6));
    CHECK(double(attenuation(0, 0, 1)(1e-10)) == Approx(1e20).epsilon(1e-12));
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(attenuation(2, 0, 0)(inf) == 0.5f);
    CHECK(attenuation(2, 1, 0)(inf) == 0.f);
    CHECK(attenuation(2, 0, 1)(inf) == 0.f);
    CHECK(attenuation(1, 0, 1)(1e30f) == 0.f); // d^2 overflows float: the limit 0
    CHECK(std::isfinite(attenuation(0, 0, 1e-45f)(0.f)));
}

TEMPLATE_TEST_CASE("spot limits: cutoff 0, 90, 180; exponent 0 and 128", "[extremes][spot]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0), T(1), T(0), T(0));
    const v3<T> normal(0, 0, 1);
    // The spot hangs at (0, 0, 1) pointing down; a point x away on the plane z = 0 is at
    // angle atan(x) from the axis, N.L = 1 / sqrt(1 + x^2).
    auto lit = [&](float cutoff, float exponent, T x) {
        const spot_light<C> s({0, 0, 1}, {0, 0, -1}, cutoff, exponent, C::gray_level(1));
        const C c = make_shader(m, std::tuple{s}, lambert{})(v3<T>(x, 0, 0), normal);
        require_clean(c);
        return double(c[0]);
    };
    auto n_dot_l = [](double x) { return 1 / std::sqrt(1 + x * x); };
    // cutoff 0: only the exact axis is lit.
    CHECK(lit(0, 0, 0) == Approx(1).epsilon(tol<T>()));
    CHECK(lit(0, 0, T(1e-3)) == 0);
    CHECK(lit(0, 128, 0) == Approx(1).epsilon(tol<T>()));
    // cutoff 90: the lower half space. 89 degrees lit (cos^0 = 1), points behind the light not.
    const double x89 = std::tan(89 * std::acos(-1.0) / 180);
    CHECK(lit(90, 0, T(x89)) == Approx(n_dot_l(x89)).epsilon(1e-4));
    {
        const spot_light<C> s({0, 0, 1}, {0, 0, -1}, 90, 0, C::gray_level(1));
        const C behind = make_shader(m, std::tuple{s}, lambert{})(v3<T>(0, 0, 2), v3<T>(0, 0, -1));
        require_clean(behind);
        CHECK(behind[0] == 0);
    }
    // exponent 128 at 10 degrees: cos(10)^128 = 0.1409...
    const double x10 = std::tan(10 * std::acos(-1.0) / 180);
    CHECK(lit(90, 128, T(x10)) == Approx(std::pow(std::cos(10 * std::acos(-1.0) / 180), 128) * n_dot_l(x10)).epsilon(1e-4));
    // cutoff 180: spot = 1 everywhere, the exponent is ignored (OpenGL).
    CHECK(lit(180, 128, T(x89)) == Approx(n_dot_l(x89)).epsilon(1e-4));
    CHECK(lit(180, 128, T(1e6)) == Approx(n_dot_l(1e6)).epsilon(1e-3));
}

TEMPLATE_TEST_CASE("hundreds of lights in a runtime span add up", "[extremes][many]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.5), T(0.5), T(16));
    std::vector<directional_light<C>> many(500, directional_light<C>({0, 0, 1}, C::gray_level(T(0.002))));
    std::vector<point_light<C>> points;
    for (int i = 0; i < 300; ++i) points.emplace_back(glm::vec3(float(i % 17) - 8, float(i % 5) - 2, 3), C::gray_level(T(0.001)));
    const v3<T> p(0), normal(0, 0, 1);
    // 500 x 0.002 = 1 of light along N = V: I = 0.5 + 0.5 (no ambient light).
    const C c = make_shader(m, std::span<const directional_light<C>>(many), phong{})(p, normal);
    require_clean(c);
    REQUIRE(c[0] == Approx(1.0).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-12));
    // The span of point lights equals the sum of the lights shaded one by one.
    const auto all = make_shader(m, std::tuple{std::span<const point_light<C>>(points)}, blinn_phong{});
    double sum = 0;
    for (const auto& l : points) sum += double(make_shader(m, std::tuple{l}, blinn_phong{})(p, normal)[0]);
    const C a = all(p, normal);
    require_clean(a);
    REQUIRE(double(a[0]) == Approx(sum).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-12));
}

TEMPLATE_TEST_CASE("intensities far above 1 with every overflow policy", "[extremes][overflow]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.5), T(0.8), T(0.9), T(4));
    std::vector<point_light<C>> lights;
    for (int i = 0; i < 40; ++i)
        lights.emplace_back(glm::vec3(float(i % 7) - 3, float(i % 3) - 1, 2), C::gray_level(T(0.5)), C::gray_level(T(10)),
                            C::gray_level(T(10)));
    const auto set = std::span<const point_light<C>>(lights);
    const auto shade = make_shader(m, set, blinn_phong{}, local_viewer{{0, 0, 5}});
    image<C> frame(16, 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const v3<T> normal = safe_normalize(v3<T>(T(x - 8), T(y - 8), T(10)), exact_math{});
            frame(x, y) = shade(v3<T>(T(x) / 4, T(y) / 4, 0), normal);
        }
    T hdr_peak = 0;
    frame.view().for_each([&](const C& c) { require_clean(c); hdr_peak = std::max(hdr_peak, peak(c)); });
    REQUIRE(hdr_peak > T(100)); // the case really overflows

    // clamp: every channel in [0, 1], and every overflowing channel exactly 1.
    frame.view().for_each([&](const C& c) {
        const C k = clamp_overflow{}.map(c);
        require_range(k, 0, 1);
        for (std::size_t i = 0; i < 3; ++i)
            if (c[i] >= T(1)) REQUIRE(k[i] == T(1));
    });
    // keep_hdr: unchanged.
    frame.view().for_each([&](const C& c) { REQUIRE(keep_hdr{}.map(c) == c); });
    // divide_by_peak: in [0, 1], the brightest channel exactly 1, ratios kept.
    image<C> divided = frame;
    const divide_by_peak policy{};
    divided.view().for_each([&](C& c) { c = policy.map(c); });
    policy.resolve(divided.view());
    T new_peak = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            require_range(divided(x, y), 0, 1);
            new_peak = std::max(new_peak, peak(divided(x, y)));
            REQUIRE(double(divided(x, y)[1]) == Approx(double(frame(x, y)[1]) / double(hdr_peak)).epsilon(tol<T>()));
        }
    REQUIRE(new_peak == T(1));
    // adjust_material: the bound of the adjusted material is <= 1, so the shaded frame is too.
    const material<C> adjusted = adjust_material(m, set);
    REQUIRE(peak(max_intensity(adjusted, set)) <= T(1));
    const auto shade_adjusted = make_shader(adjusted, set, blinn_phong{}, local_viewer{{0, 0, 5}});
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const v3<T> normal = safe_normalize(v3<T>(T(x - 8), T(y - 8), T(10)), exact_math{});
            require_range(shade_adjusted(v3<T>(T(x) / 4, T(y) / 4, 0), normal), 0, 1);
        }
}

TEMPLATE_TEST_CASE("divide_by_peak: the brightest channel maps to exactly the maximum, never above",
                   "[extremes][overflow]", float, double) {
    using T = TestType;
    using C = gray<T>;
    // Peaks whose reciprocal rounds so that peak * (1 / peak) > 1 in T must still end at <= max.
    for (int k = 1; k < 2000; ++k) {
        const T top = T(1) + T(k) * T(0.37);
        for (const float maximum : {1.f, 0.75f}) {
            std::vector<C> pixels{C{{top}}, C{{top / 3}}, C{{0}}};
            divide_by_peak{maximum}.resolve(image_view<C>(pixels.data(), 3, 1));
            INFO("peak " << top << " maximum " << maximum << " -> " << pixels[0][0]);
            REQUIRE(pixels[0][0] <= T(maximum));
            REQUIRE(pixels[0][0] == Approx(maximum).epsilon(tol<T>()));
            REQUIRE(pixels[1][0] <= pixels[0][0]);
        }
    }
}

TEMPLATE_TEST_CASE("products k * I that overflow T give no NaN (Inf times a zero weight)", "[extremes][overflow]",
                   float, double) {
    using T = TestType;
    using C = rgb<T>;
    const T huge = std::numeric_limits<T>::max() / 2;
    const material<C> m(C::gray_level(T(0.25)), C{{huge, 0, huge}}, C{{huge, 0, huge}}, T(4));
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)},
                                   directional_light<C>{{0, 0, 1}, C::gray_level(0), C::gray_level(huge), C::gray_level(huge)}};
    for (const auto& c : {make_shader(m, lights, phong{})(v3<T>(0), v3<T>(0, 0, -1)),
                          make_shader(m, lights, blinn_phong{})(v3<T>(0), v3<T>(1, 0, 0)),
                          make_shader(m, lights, lambert{})(v3<T>(0), v3<T>(0, 0, 0))}) {
        // Facing away or edge-on: only the ambient term 0.25 remains, on every channel.
        require_clean(c);
        for (std::size_t i = 0; i < 3; ++i) REQUIRE(c[i] == T(0.25));
    }
    // Facing the light the true value exceeds T's range: no NaN, and clamping gives 1.
    const C lit = make_shader(m, lights, blinn_phong{})(v3<T>(0), v3<T>(0, 0, 1));
    for (std::size_t i = 0; i < 3; ++i) REQUIRE_FALSE(std::isnan(lit[i]));
    REQUIRE(lit[1] == T(0.25));
    const C clamped = clamp_overflow{}.map(lit);
    REQUIRE(clamped[0] == T(1));
    REQUIRE(clamped[1] == T(0.25));
    // every term is finite, their sum is not: it saturates at T's largest value, not +Inf
    REQUIRE(lit[0] == std::numeric_limits<T>::max());
    REQUIRE(lit[2] == std::numeric_limits<T>::max());
}

TEMPLATE_TEST_CASE("a colour past T's range saturates at its largest value: no Inf for interpolation or divide_by_peak",
                   "[extremes][overflow]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const T top = std::numeric_limits<T>::max();
    // emission and ambient both at T's largest value: e + I_a k_a overflows
    material<C> m(C::gray_level(1), C::gray_level(0), C::gray_level(0), T(0));
    m.set_emission(C::gray_level(top));
    const C bright = make_shader(m, std::tuple{ambient_light<C>{C::gray_level(top)}}, lambert{})(v3<T>(0), v3<T>(0, 0, 1));
    for (std::size_t i = 0; i < 3; ++i) REQUIRE(bright[i] == top);
    // a point light 1e-20 above the point with k2 = 1: the factor is the floor's 1e30, and
    // 1e30 (I_a k_a + I_d k_d) = 1e30 * 1e9 * 0.7 = 7e38 is past float's range (not double's)
    const point_light<C> close({0, 0, 1e-20f}, C::gray_level(T(1e9)), C::gray_level(T(1e9)), C::gray_level(0),
                               attenuation(0, 0, 1));
    const auto lit_material = material<C>::coefficients(T(0.2), T(0.5), T(0), T(0));
    const C c = make_shader(lit_material, std::tuple{close}, lambert{})(v3<T>(0), v3<T>(0, 0, 1));
    const double exact = 1e9 * 0.7 / double(float(1e-30));
    for (std::size_t i = 0; i < 3; ++i) {
        if constexpr (std::is_same_v<T, float>)
            REQUIRE(c[i] == top);
        else
            REQUIRE(c[i] == Approx(exact).epsilon(1e-6));
    }
    // divide_by_peak maps the saturated channel to 1 (an infinite one counted as 0: black)
    image<C> frame(2, 1, C::gray_level(T(0.5)));
    frame(1, 0) = c;
    divide_by_peak{}.resolve(frame.view());
    REQUIRE(frame(1, 0)[0] == T(1));
}

TEST_CASE("directional_light accepts a tiny but non-zero direction", "[extremes][light]") {
    const directional_light<rgb_f> l({0, 1e-30f, 0}, rgb_f::gray_level(1));
    CHECK(l.direction().y == 1.f);
    CHECK(l.direction().x == 0.f);
    const directional_light<rgb_f> big({3e38f, 3e38f, 0}, rgb_f::gray_level(1));
    CHECK(big.direction().x == Approx(std::sqrt(0.5)).epsilon(1e-6));
}
