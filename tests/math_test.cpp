// Tests of math.hpp: exact_math is std::pow and 1 / std::sqrt, unit_clamp's [0, 1] with NaN to
// 0, and safe_normalize: unit length, the zero vector for zero / NaN / infinite input, and the
// same direction at scales from denormal to near overflow (its fast and scaled paths agree at
// the bounds: extremes_test).
#include <illum/math.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

using namespace illum;

static_assert(MathPolicy<exact_math> && MathPolicy<exact_math, double> && exact_math::renormalize);

TEMPLATE_TEST_CASE("exact_math: pow and rsqrt as the standard library's", "[math]", float, double) {
    using T = TestType;
    CHECK(exact_math::pow(T(0.5), T(3)) == T(0.125));
    CHECK(exact_math::pow(T(0), T(0)) == T(1)); // 0^0 = 1 (OpenGL's shininess 0)
    CHECK(exact_math::rsqrt(T(4)) == T(0.5));
    CHECK(exact_math::rsqrt(T(2)) == T(1) / std::sqrt(T(2)));
}

TEMPLATE_TEST_CASE("unit_clamp: [0, 1], NaN to 0", "[math]", float, double) {
    using T = TestType;
    CHECK(detail::unit_clamp(T(0.25)) == T(0.25));
    CHECK(detail::unit_clamp(T(1.5)) == T(1));
    CHECK(detail::unit_clamp(T(-0.5)) == T(0));
    CHECK(detail::unit_clamp(std::numeric_limits<T>::infinity()) == T(1));
    CHECK(detail::unit_clamp(std::numeric_limits<T>::quiet_NaN()) == T(0));
}

TEMPLATE_TEST_CASE("safe_normalize: unit length at any scale, the zero vector for degenerate input", "[math]", float,
                   double) {
    using T = TestType;
    using V = glm::vec<3, T>;
    using L = std::numeric_limits<T>;
    // (3, 4, 12) / 13 at scales from the smallest denormal to near the largest value
    const V unit = V(3, 4, 12) / T(13);
    for (const T scale : {L::denorm_min(), T(1e-30), T(1), T(1e30), L::max() / T(16)}) {
        INFO("scale " << scale);
        const V v = safe_normalize(V(3, 4, 12) * scale, exact_math{});
        if (scale == L::denorm_min()) {
            // 3, 4 and 12 denormal units are exact: the same direction
            CHECK(double(v.x) == Approx(double(unit.x)).epsilon(1e-6));
        } else {
            for (int k = 0; k < 3; ++k) CHECK(double(v[k]) == Approx(double(unit[k])).epsilon(4 * double(L::epsilon())));
        }
        CHECK(double(glm::length(v)) == Approx(1).epsilon(4 * double(L::epsilon())));
    }
    for (const V bad : {V(0), V(L::quiet_NaN(), 0, 1), V(L::infinity(), 0, 0), V(L::max(), L::max(), L::max())}) {
        const V v = safe_normalize(bad, exact_math{});
        const bool zero = v.x == T(0) && v.y == T(0) && v.z == T(0);
        // (max, max, max) is finite: scaled down, it normalises to (1, 1, 1) / sqrt 3
        if (bad.x == L::max())
            CHECK(double(v.x) == Approx(1 / std::sqrt(3.0)).epsilon(4 * double(L::epsilon())));
        else
            CHECK(zero);
    }
}
