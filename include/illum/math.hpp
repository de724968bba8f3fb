// Math policies: how the kernels raise to the specular power and normalise vectors.
// exact_math is the reference; fast policies trade accuracy for speed (see fast_math.hpp).
#pragma once

#include <cmath>
#include <concepts>
#include <limits>

#include "scalar.hpp"
#include "vec.hpp"

namespace illum {

/// A math policy supplies the two transcendental operations of the equation.
/// - `pow(x, n)`: x^n for x in [0, 1], n >= 0, with 0^0 = 1 (ARB_vertex_program LIT).
/// - `rsqrt(x)`: 1/sqrt(x) for x > 0.
/// - `renormalize`: whether interpolated normals are brought back to unit length.
template <class M, class S = float>
concept MathPolicy = requires(const M& m, S x) {
    { m.pow(x, x) } -> std::convertible_to<S>;
    { m.rsqrt(x) } -> std::convertible_to<S>;
    { M::renormalize } -> std::convertible_to<bool>;
};

/// The reference: std::pow and 1/std::sqrt, correctly rounded to within libm's 1 ulp.
struct exact_math {
    static constexpr bool renormalize = true;
    template <class S>
    ILLUM_ALWAYS_INLINE static S pow(S x, S n) noexcept {
        using std::pow;
        return pow(x, n);
    }
    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        using std::sqrt;
        return S(element_t<S>(1)) / sqrt(x);
    }
};

namespace detail {
/// x clamped to [0, 1], NaN to 0: the base of a power (MathPolicy::pow's domain).
/// illum::min qualified: unqualified, argument-dependent lookup could pick
/// std::experimental::min, which gave wrong lanes for fixed_size_simd<float, 8> at GCC 12 -O3
/// in simd_test (correct at -O2). For native x86 batches it is the min instruction
/// (simd.hpp), for other batches a select.
template <class S>
ILLUM_ALWAYS_INLINE constexpr S unit_clamp(const S& x) noexcept {
    using E = element_t<S>;
    return illum::min(positive_part(x), S(E(1)));
}
} // namespace detail

namespace detail {
/// safe_normalize's general path: v scaled by an exact power of two when its largest component
/// m is below 2^-60 or above 2^60 (2^-400, 2^400 for double), then divided by its length, the
/// zero vector where |v|^2 is 0, NaN or infinite.
template <class V, class Math>
ILLUM_ALWAYS_INLINE constexpr V scaled_normalize(const V& v, const Math& math) noexcept {
    using S = std::remove_cvref_t<decltype(v.x)>;
    using E = element_t<S>;
    constexpr bool is_float = sizeof(E) <= 4;
    const E small_limit = is_float ? 0x1p-60f : 0x1p-400;
    const E large_limit = is_float ? 0x1p60f : 0x1p400;
    const E up = is_float ? 0x1p100f : 0x1p600;
    const E down = is_float ? 0x1p-100f : 0x1p-600;
    const S m = max(abs(v.x), max(abs(v.y), abs(v.z)));
    const S scale = select(m < S(small_limit), S(up), select(S(large_limit) < m, S(down), S(E(1))));
    const V w = scale * v;
    const S len2 = dot3(w, w);
    const auto ok = S(E(0)) < len2 && len2 < S(std::numeric_limits<E>::infinity());
    const S inv = math.rsqrt(select(ok, len2, S(E(1))));
    // Select per component: 0 * NaN (or 0 * Inf) would be NaN, not the promised zero vector.
    return V(select(ok, inv * w.x, S(E(0))), select(ok, inv * w.y, S(E(0))), select(ok, inv * w.z, S(E(0))));
}
} // namespace detail

/// v / |v|, or the zero vector when v is zero, NaN or infinite, so a degenerate normal or
/// a light at the shaded point yields no directional light instead of NaN. Scale-safe: v is
/// first scaled by an exact power of two when its largest component is tiny (denormal
/// normals) or huge (a light 1e20 units away), so |v|^2 neither underflows nor overflows.
///
/// The common case skips that scaling: when the unscaled |v|^2 lies in [2^-100, 2^100] for
/// float ([2^-700, 2^700] for double) in every lane, the largest component m has
/// 2^-51 < sqrt(|v|^2 / 3) <= m <= |v| <= 2^50 (2^-351 and 2^350), inside the limits where
/// detail::scaled_normalize scales by exactly 1, so both paths give the same bits
/// (tests/extremes_test.cpp compares them at and around the bounds, scalars and batches). For
/// a batch the test is one branch on all lanes (all_lanes); a batch type whose traits have no
/// all() always takes the general path. SIMD Phong 8 lights on Zen 3, A/B: 20k 1.11-1.14x, 200k
/// 1.00-1.07x (docs/speed.md, run M).
template <class V, class Math>
ILLUM_ALWAYS_INLINE constexpr V safe_normalize(const V& v, const Math& math) noexcept {
    using S = std::remove_cvref_t<decltype(v.x)>;
    using E = element_t<S>;
    constexpr bool is_float = sizeof(E) <= 4;
    const S len2 = dot3(v, v);
    const E low = is_float ? 0x1p-100f : 0x1p-700, high = is_float ? 0x1p100f : 0x1p700;
    if (all_lanes<S>(S(low) <= len2 && len2 <= S(high))) {
        const S inv = math.rsqrt(len2);
        return V(inv * v.x, inv * v.y, inv * v.z);
    }
    return detail::scaled_normalize(v, math);
}

} // namespace illum
