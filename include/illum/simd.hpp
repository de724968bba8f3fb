// SIMD batches (std::experimental::simd) as illum Scalars, so one shader evaluates a batch of points per call with the same light and model templates; include explicitly (not part of illum.hpp).
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <experimental/simd>
#if defined(__AVX512F__) || defined(__FMA__)
#include <immintrin.h>
#endif
#include <span>

#include <glm/vec3.hpp>

#include "color.hpp"
#include "fast_math.hpp"
#include "scalar.hpp"
#include "vec.hpp"

namespace illum {

/// The native batch of floats: 16 lanes with AVX-512 (-march=native here), 8 with AVX2,
/// 4 with SSE2. Tested: GCC 12 at every ISA; clang 14 at the default ISA only (with
/// libstdc++ 12's <experimental/simd> and AVX-512 enabled, clang 14 was observed to produce
/// wrong where()/select lanes, so do not use clang with -march=native here). Any `std::experimental::simd<float or double, Abi>` works the same way,
/// e.g. `std::experimental::fixed_size_simd<float, 8>`.
using batch_f = std::experimental::native_simd<float>;
/// The native batch of doubles.
using batch_d = std::experimental::native_simd<double>;

/// std::experimental::simd<T, Abi> is a Scalar: comparisons give simd_mask<T, Abi>, and the
/// lane-wise select / max / min / abs / sqrt / positive_part the kernels use are provided
/// here (illum::select etc. forward to them, see scalar.hpp). positive_part maps NaN lanes
/// to 0 exactly as the scalar version does, so a batch and a loop over its lanes agree.
template <std::floating_point T, class Abi>
struct scalar_traits<std::experimental::simd<T, Abi>> {
    using batch = std::experimental::simd<T, Abi>;
    using mask = std::experimental::simd_mask<T, Abi>;
    using element = T;
    static constexpr std::size_t lanes = batch::size();

    /// Lane-wise m ? a : b.
    ILLUM_ALWAYS_INLINE static batch select(const mask& m, const batch& a, const batch& b) noexcept {
        batch r = b;
        std::experimental::where(m, r) = a;
        return r;
    }
    /// a > b ? a : b per lane, the scalar rule (NaN in a gives b). Written with a select:
    /// std::experimental::min/max on fixed_size_simd<float, 8> gave wrong lanes at GCC 12
    /// -O3 in tests/simd_test.cpp. Unqualified calls in illum:: may still pick
    /// std::experimental::max/min by argument-dependent lookup (they are more specialised).
    ILLUM_ALWAYS_INLINE static batch max(const batch& a, const batch& b) noexcept { return select(b < a, a, b); }
    /// a < b ? a : b per lane (NaN in a gives b).
    ILLUM_ALWAYS_INLINE static batch min(const batch& a, const batch& b) noexcept { return select(a < b, a, b); }
    ILLUM_ALWAYS_INLINE static batch abs(const batch& a) noexcept { return std::experimental::abs(a); }
    ILLUM_ALWAYS_INLINE static batch sqrt(const batch& a) noexcept { return std::experimental::sqrt(a); }
    /// a where a > 0, else 0 (NaN lanes give 0).
    ILLUM_ALWAYS_INLINE static batch positive_part(const batch& a) noexcept { return select(batch(T(0)) < a, a, batch(T(0))); }
    /// Whether any lane of m is set (any_lane).
    ILLUM_ALWAYS_INLINE static bool any(const mask& m) noexcept { return std::experimental::any_of(m); }
    /// Whether every lane of m is set (all_lanes).
    ILLUM_ALWAYS_INLINE static bool all(const mask& m) noexcept { return std::experimental::all_of(m); }
};

static_assert(Scalar<batch_f> && Scalar<batch_d> && Scalar<std::experimental::fixed_size_simd<float, 8>>);
static_assert(BatchScalar<batch_f> && !BatchScalar<float>);

namespace detail {
/// Bit access to batches for the fast math policies: integer batches of the same width and
/// lane count, bit casts, conversions and a per-lane table gather.
template <std::floating_point T, class Abi>
struct ieee_access<std::experimental::simd<T, Abi>> {
    using batch = std::experimental::simd<T, Abi>;
    using bits = std::experimental::rebind_simd_t<typename ieee_access<T>::bits, batch>;
    ILLUM_ALWAYS_INLINE static bits to_bits(const batch& x) noexcept { return std::experimental::__proposed::simd_bit_cast<bits>(x); }
    ILLUM_ALWAYS_INLINE static batch from_bits(const bits& b) noexcept { return std::experimental::__proposed::simd_bit_cast<batch>(b); }
    ILLUM_ALWAYS_INLINE static bits to_index(const batch& x) noexcept { return std::experimental::static_simd_cast<bits>(x); }
    ILLUM_ALWAYS_INLINE static batch index_to_value(const bits& i) noexcept { return std::experimental::static_simd_cast<batch>(i); }
    ILLUM_ALWAYS_INLINE static batch gather(const float* table, const bits& i) noexcept {
        return batch([&](auto k) { return static_cast<T>(table[i[k]]); });
    }
    /// a * b + c rounded once (fast_pow_math's poly_step). Native batches of 512, 256 and 128
    /// bits use the instruction directly where the target has it (AVX-512F; FMA): at GCC 12's
    /// default inlining limits std::experimental::fma is an out-of-line call, which halved the
    /// 16-lane kernel's throughput with AVX-512, and with AVX2 left 8 directional lights at
    /// 15 M points/s, 62 % of the time in that call (docs/kernels.md).
    ILLUM_ALWAYS_INLINE static batch fma(const batch& a, const batch& b, const batch& c) noexcept {
#if defined(__AVX512F__)
        if constexpr (std::is_same_v<T, float> && batch::size() == 16 && requires { static_cast<__m512>(a); })
            return batch(_mm512_fmadd_ps(static_cast<__m512>(a), static_cast<__m512>(b), static_cast<__m512>(c)));
        else if constexpr (std::is_same_v<T, double> && batch::size() == 8 && requires { static_cast<__m512d>(a); })
            return batch(_mm512_fmadd_pd(static_cast<__m512d>(a), static_cast<__m512d>(b), static_cast<__m512d>(c)));
        else
#endif
#if defined(__FMA__)
        if constexpr (std::is_same_v<T, float> && batch::size() == 8 && requires { static_cast<__m256>(a); })
            return batch(_mm256_fmadd_ps(static_cast<__m256>(a), static_cast<__m256>(b), static_cast<__m256>(c)));
        else if constexpr (std::is_same_v<T, double> && batch::size() == 4 && requires { static_cast<__m256d>(a); })
            return batch(_mm256_fmadd_pd(static_cast<__m256d>(a), static_cast<__m256d>(b), static_cast<__m256d>(c)));
        else if constexpr (std::is_same_v<T, float> && batch::size() == 4 && requires { static_cast<__m128>(a); })
            return batch(_mm_fmadd_ps(static_cast<__m128>(a), static_cast<__m128>(b), static_cast<__m128>(c)));
        else if constexpr (std::is_same_v<T, double> && batch::size() == 2 && requires { static_cast<__m128d>(a); })
            return batch(_mm_fmadd_pd(static_cast<__m128d>(a), static_cast<__m128d>(b), static_cast<__m128d>(c)));
        else
#endif
            return std::experimental::fma(a, b, c);
    }
};
} // namespace detail

/// Number of lanes of a scalar type (1 for float and double).
template <class S>
inline constexpr std::size_t lanes_v = scalar_traits<S>::lanes;

/// Loads points[first], points[first + 1], ... into the lanes of a batch 3-vector. Lanes past
/// the end of `points` repeat its last element (so a tail batch is safe to shade and its extra
/// lanes can be ignored); an empty span gives the zero vector.
template <class S, class T>
vec3<S> load_lanes(std::span<const glm::vec<3, T>> points, std::size_t first) noexcept {
    using E = element_t<S>;
    if (points.empty()) return vec3<S>(S(E(0)), S(E(0)), S(E(0)));
    const std::size_t last = points.size() - 1;
    auto at = [&](std::size_t lane) -> const glm::vec<3, T>& { return points[std::min(first + lane, last)]; };
    return vec3<S>(S([&](auto k) { return E(at(k).x); }), S([&](auto k) { return E(at(k).y); }),
                   S([&](auto k) { return E(at(k).z); }));
}

/// Lane `i` (< lanes_v<S>) of a batch colour, as a colour of the batch's element type.
template <class S, std::size_t N, alpha_channel A>
basic_color<element_t<S>, N, A> lane(const basic_color<S, N, A>& batch_colour, std::size_t i) noexcept {
    basic_color<element_t<S>, N, A> out{};
    for (std::size_t c = 0; c < N; ++c) out.c[c] = batch_colour.c[c][i];
    return out;
}

/// Lane `i` of a batch 3-vector.
template <class S>
glm::vec<3, element_t<S>> lane(const detail::batch_vec3<S>& v, std::size_t i) noexcept {
    return {v.x[i], v.y[i], v.z[i]};
}

} // namespace illum
