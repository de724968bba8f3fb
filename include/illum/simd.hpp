// SIMD batches (std::experimental::simd) as illum Scalars, so one shader evaluates a batch of points per call with the same light and model templates; include explicitly (not part of illum.hpp).
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <experimental/simd>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#include <span>
#include <type_traits>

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

namespace detail {
/// The x86 vector type of a native batch of T with N lanes where the target has it (__m512,
/// __m256, __m128 and their double forms), else void.
template <class T, std::size_t N>
struct x86_vector {
    static constexpr bool native = false;
    using type = void;
};
#if defined(__AVX512F__)
template <> struct x86_vector<float, 16> { static constexpr bool native = true; using type = __m512; };
template <> struct x86_vector<double, 8> { static constexpr bool native = true; using type = __m512d; };
#endif
#if defined(__AVX__)
template <> struct x86_vector<float, 8> { static constexpr bool native = true; using type = __m256; };
template <> struct x86_vector<double, 4> { static constexpr bool native = true; using type = __m256d; };
#endif
#if defined(__SSE2__)
template <> struct x86_vector<float, 4> { static constexpr bool native = true; using type = __m128; };
template <> struct x86_vector<double, 2> { static constexpr bool native = true; using type = __m128d; };
#endif
#if defined(__AVX512F__)
ILLUM_ALWAYS_INLINE __m512 x86_max(__m512 a, __m512 b) noexcept { return _mm512_max_ps(a, b); }
ILLUM_ALWAYS_INLINE __m512 x86_min(__m512 a, __m512 b) noexcept { return _mm512_min_ps(a, b); }
ILLUM_ALWAYS_INLINE __m512d x86_max(__m512d a, __m512d b) noexcept { return _mm512_max_pd(a, b); }
ILLUM_ALWAYS_INLINE __m512d x86_min(__m512d a, __m512d b) noexcept { return _mm512_min_pd(a, b); }
#endif
#if defined(__AVX__)
ILLUM_ALWAYS_INLINE __m256 x86_max(__m256 a, __m256 b) noexcept { return _mm256_max_ps(a, b); }
ILLUM_ALWAYS_INLINE __m256 x86_min(__m256 a, __m256 b) noexcept { return _mm256_min_ps(a, b); }
ILLUM_ALWAYS_INLINE __m256d x86_max(__m256d a, __m256d b) noexcept { return _mm256_max_pd(a, b); }
ILLUM_ALWAYS_INLINE __m256d x86_min(__m256d a, __m256d b) noexcept { return _mm256_min_pd(a, b); }
#endif
#if defined(__SSE2__)
ILLUM_ALWAYS_INLINE __m128 x86_max(__m128 a, __m128 b) noexcept { return _mm_max_ps(a, b); }
ILLUM_ALWAYS_INLINE __m128 x86_min(__m128 a, __m128 b) noexcept { return _mm_min_ps(a, b); }
ILLUM_ALWAYS_INLINE __m128d x86_max(__m128d a, __m128d b) noexcept { return _mm_max_pd(a, b); }
ILLUM_ALWAYS_INLINE __m128d x86_min(__m128d a, __m128d b) noexcept { return _mm_min_pd(a, b); }
#endif

/// x86's max and min instructions on a native batch (float or double, 128, 256 or 512 bits)
/// where the target has them: maxps(a, b) is a > b ? a : b per lane and minps(a, b)
/// a < b ? a : b, a NaN in either operand and equal zeros giving b, which is illum's scalar
/// rule bit for bit. One instruction instead of a compare and a blend (with AVX-512 a compare
/// into a mask register and a masked move: in-process A/B on Zen 5, Gouraud 20k into rgba8
/// 1.07x with the rgba8 encoding's and the depth clamp's max and min taken this way,
/// docs/speed.md "Session 25"). `fallback()` for other batches.
template <bool Max, class Batch, class Fallback>
ILLUM_ALWAYS_INLINE Batch native_max_min(const Batch& a, const Batch& b, Fallback fallback) noexcept {
    // (`native` rather than std::is_void_v<V>: __m512 as a template argument drops its
    // attributes, a -Wignored-attributes warning in every user's build)
    using X = x86_vector<typename Batch::value_type, Batch::size()>;
    using V = typename X::type;
    if constexpr (X::native && requires { static_cast<V>(a); }) {
        if constexpr (Max)
            return Batch(x86_max(static_cast<V>(a), static_cast<V>(b)));
        else
            return Batch(x86_min(static_cast<V>(a), static_cast<V>(b)));
    } else {
        return fallback();
    }
}
} // namespace detail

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
    /// a > b ? a : b per lane, the scalar rule (a NaN in either gives b): the max instruction
    /// on native x86 batches (detail::native_max_min), else a select (not
    /// std::experimental::min/max: on fixed_size_simd<float, 8> they gave wrong lanes at GCC 12
    /// -O3 in tests/simd_test.cpp). Unqualified calls in illum:: may still pick
    /// std::experimental::max/min by argument-dependent lookup (they are more specialised).
    ILLUM_ALWAYS_INLINE static batch max(const batch& a, const batch& b) noexcept {
        return detail::native_max_min<true>(a, b, [&] { return select(b < a, a, b); });
    }
    /// a < b ? a : b per lane (a NaN in either gives b).
    ILLUM_ALWAYS_INLINE static batch min(const batch& a, const batch& b) noexcept {
        return detail::native_max_min<false>(a, b, [&] { return select(a < b, a, b); });
    }
    ILLUM_ALWAYS_INLINE static batch abs(const batch& a) noexcept { return std::experimental::abs(a); }
    ILLUM_ALWAYS_INLINE static batch sqrt(const batch& a) noexcept { return std::experimental::sqrt(a); }
    /// a where a > 0, else 0 (NaN lanes give 0).
    ILLUM_ALWAYS_INLINE static batch positive_part(const batch& a) noexcept { return max(a, batch(T(0))); }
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

/// The lane mask of a batch_pair: one mask of B per half.
template <class M>
struct batch_pair_mask {
    M lo, hi;
    ILLUM_ALWAYS_INLINE friend batch_pair_mask operator&&(const batch_pair_mask& a, const batch_pair_mask& b) noexcept {
        return {a.lo && b.lo, a.hi && b.hi};
    }
    ILLUM_ALWAYS_INLINE friend batch_pair_mask operator||(const batch_pair_mask& a, const batch_pair_mask& b) noexcept {
        return {a.lo || b.lo, a.hi || b.hi};
    }
    ILLUM_ALWAYS_INLINE friend batch_pair_mask operator!(const batch_pair_mask& a) noexcept { return {!a.lo, !a.hi}; }
};

/// Two batches of B as one Scalar of 2 B::size() lanes: lanes [0, B::size()) in `lo`, the rest
/// in `hi`, every operation applied to both halves in straight-line code. The shading chain of
/// one batch (a point light's ~250 dependent instructions, the fast pow's two polynomials) is
/// longer than what a core's scheduler holds, so one batch at a time leaves the FMA pipes
/// idle; the two halves are independent chains interleaved instruction by instruction (Zen 3,
/// AVX2, Blinn-Phong fast_pow kernel: 1.2-2.0x the points/s of one batch, docs/kernels.md).
/// Each half runs exactly B's operations, so a pair gives the bits of two separate batches.
/// Also the bit batches of the fast math policies (ieee_access), where B is an integer batch.
template <class B>
struct batch_pair {
    using half_type = B;
    using value_type = typename B::value_type;
    using mask_type = batch_pair_mask<typename B::mask_type>;
    B lo, hi;

    batch_pair() = default;
    ILLUM_ALWAYS_INLINE constexpr batch_pair(const B& l, const B& h) noexcept : lo(l), hi(h) {}
    /// Every lane v.
    template <class T>
        requires std::is_arithmetic_v<T>
    ILLUM_ALWAYS_INLINE constexpr batch_pair(T v) noexcept : lo(value_type(v)), hi(value_type(v)) {}
    /// Lane i = gen(std::integral_constant<std::size_t, i>), as simd's generator constructor.
    template <class G>
        requires std::invocable<const G&, std::integral_constant<std::size_t, 0>>
    ILLUM_ALWAYS_INLINE explicit batch_pair(const G& gen) noexcept
        : lo([&](auto i) { return gen(i); }),
          hi([&](auto i) { return gen(std::integral_constant<std::size_t, decltype(i)::value + B::size()>{}); }) {}
    static constexpr std::size_t size() noexcept { return 2 * B::size(); }

#define ILLUM_PAIR_OP(op)                                                                              \
    ILLUM_ALWAYS_INLINE friend batch_pair operator op(const batch_pair& a, const batch_pair& b) noexcept { \
        return {a.lo op b.lo, a.hi op b.hi};                                                           \
    }
    ILLUM_PAIR_OP(+)
    ILLUM_PAIR_OP(-)
    ILLUM_PAIR_OP(*)
    ILLUM_PAIR_OP(/)
    ILLUM_PAIR_OP(&)
    ILLUM_PAIR_OP(|)
#undef ILLUM_PAIR_OP
#define ILLUM_PAIR_COMPARE(op)                                                                        \
    ILLUM_ALWAYS_INLINE friend mask_type operator op(const batch_pair& a, const batch_pair& b) noexcept { \
        return {a.lo op b.lo, a.hi op b.hi};                                                          \
    }
    ILLUM_PAIR_COMPARE(<)
    ILLUM_PAIR_COMPARE(>)
    ILLUM_PAIR_COMPARE(<=)
    ILLUM_PAIR_COMPARE(>=)
    ILLUM_PAIR_COMPARE(==)
    ILLUM_PAIR_COMPARE(!=)
#undef ILLUM_PAIR_COMPARE
    ILLUM_ALWAYS_INLINE friend batch_pair operator-(const batch_pair& a) noexcept { return {-a.lo, -a.hi}; }
    ILLUM_ALWAYS_INLINE friend batch_pair operator<<(const batch_pair& a, int n) noexcept { return {a.lo << n, a.hi << n}; }
    ILLUM_ALWAYS_INLINE friend batch_pair operator>>(const batch_pair& a, int n) noexcept { return {a.lo >> n, a.hi >> n}; }
    /// For exact_math, whose calls are unqualified after `using std::sqrt` / `using std::pow`.
    ILLUM_ALWAYS_INLINE friend batch_pair sqrt(const batch_pair& a) noexcept {
        return {std::experimental::sqrt(a.lo), std::experimental::sqrt(a.hi)};
    }
    ILLUM_ALWAYS_INLINE friend batch_pair pow(const batch_pair& a, const batch_pair& b) noexcept {
        return {std::experimental::pow(a.lo, b.lo), std::experimental::pow(a.hi, b.hi)};
    }
    /// Lane i.
    value_type operator[](std::size_t i) const noexcept { return i < B::size() ? lo[i] : hi[i - B::size()]; }
};

/// A pair of std::experimental::simd batches is a Scalar, with its halves' lane operations.
template <std::floating_point T, class Abi>
struct scalar_traits<batch_pair<std::experimental::simd<T, Abi>>> {
    using B = std::experimental::simd<T, Abi>;
    using batch = batch_pair<B>;
    using mask = typename batch::mask_type;
    using element = T;
    static constexpr std::size_t lanes = batch::size();
    using half = scalar_traits<B>;
    ILLUM_ALWAYS_INLINE static batch select(const mask& m, const batch& a, const batch& b) noexcept {
        return {half::select(m.lo, a.lo, b.lo), half::select(m.hi, a.hi, b.hi)};
    }
    ILLUM_ALWAYS_INLINE static batch max(const batch& a, const batch& b) noexcept { return {half::max(a.lo, b.lo), half::max(a.hi, b.hi)}; }
    ILLUM_ALWAYS_INLINE static batch min(const batch& a, const batch& b) noexcept { return {half::min(a.lo, b.lo), half::min(a.hi, b.hi)}; }
    ILLUM_ALWAYS_INLINE static batch abs(const batch& a) noexcept { return {half::abs(a.lo), half::abs(a.hi)}; }
    ILLUM_ALWAYS_INLINE static batch sqrt(const batch& a) noexcept { return {half::sqrt(a.lo), half::sqrt(a.hi)}; }
    ILLUM_ALWAYS_INLINE static batch positive_part(const batch& a) noexcept {
        return {half::positive_part(a.lo), half::positive_part(a.hi)};
    }
    ILLUM_ALWAYS_INLINE static bool any(const mask& m) noexcept { return half::any(m.lo) || half::any(m.hi); }
    ILLUM_ALWAYS_INLINE static bool all(const mask& m) noexcept { return half::all(m.lo) && half::all(m.hi); }
};
static_assert(Scalar<batch_pair<batch_f>> && BatchScalar<batch_pair<batch_f>>);

namespace detail {
/// Bit access to a pair: the halves' bit access, as a pair of integer batches.
template <class B>
struct ieee_access<batch_pair<B>> {
    using A = ieee_access<B>;
    using batch = batch_pair<B>;
    using bits = batch_pair<typename A::bits>;
    ILLUM_ALWAYS_INLINE static bits to_bits(const batch& x) noexcept { return {A::to_bits(x.lo), A::to_bits(x.hi)}; }
    ILLUM_ALWAYS_INLINE static batch from_bits(const bits& b) noexcept { return {A::from_bits(b.lo), A::from_bits(b.hi)}; }
    ILLUM_ALWAYS_INLINE static bits to_index(const batch& x) noexcept { return {A::to_index(x.lo), A::to_index(x.hi)}; }
    ILLUM_ALWAYS_INLINE static batch index_to_value(const bits& i) noexcept {
        return {A::index_to_value(i.lo), A::index_to_value(i.hi)};
    }
    ILLUM_ALWAYS_INLINE static batch gather(const float* table, const bits& i) noexcept {
        return {A::gather(table, i.lo), A::gather(table, i.hi)};
    }
    ILLUM_ALWAYS_INLINE static batch fma(const batch& a, const batch& b, const batch& c) noexcept {
        return {A::fma(a.lo, b.lo, c.lo), A::fma(a.hi, b.hi, c.hi)};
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
