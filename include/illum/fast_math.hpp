// Fast math policies (polynomial pow, Schlick's rational pow, Mesa-style pow tables, bit-trick rsqrt, no renormalisation), each with a documented error bound, generic over float, double and SIMD batches.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "error.hpp"
#include "math.hpp"
#include "scalar.hpp"

namespace illum {

namespace detail {

/// Lane-wise access to the IEEE-754 representation of a scalar, the customisation point the
/// fast policies are written against. Specialised here for float and double and in simd.hpp
/// for SIMD batches. Members: `bits` (unsigned integer, or integer batch, of the same width),
/// `to_bits`/`from_bits` (bit casts), `to_index` (truncation of a value in [0, 2^31) to
/// `bits`), `index_to_value`, `gather(table, index)` and, optionally, `fma(a, b, c)` (a fused
/// multiply-add for poly_step; std::fma otherwise).
template <class S>
struct ieee_access;

template <std::floating_point T>
    requires(std::numeric_limits<T>::is_iec559 && (sizeof(T) == 4 || sizeof(T) == 8))
struct ieee_access<T> {
    using bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    ILLUM_ALWAYS_INLINE static bits to_bits(T x) noexcept { return std::bit_cast<bits>(x); }
    ILLUM_ALWAYS_INLINE static T from_bits(bits b) noexcept { return std::bit_cast<T>(b); }
    ILLUM_ALWAYS_INLINE static bits to_index(T x) noexcept { return static_cast<bits>(x); }
    ILLUM_ALWAYS_INLINE static T index_to_value(bits i) noexcept { return static_cast<T>(i); }
    ILLUM_ALWAYS_INLINE static T gather(const float* table, bits i) noexcept { return static_cast<T>(table[i]); }
};

/// IEEE-754 binary32 / binary64 layout constants of element type E.
template <class E>
struct ieee_layout {
    using bits = std::conditional_t<sizeof(E) == 4, std::uint32_t, std::uint64_t>;
    static constexpr int mantissa_bits = std::numeric_limits<E>::digits - 1;        // 23 / 52
    static constexpr int bias = std::numeric_limits<E>::max_exponent - 1;           // 127 / 1023
    static constexpr bits mantissa_mask = (bits(1) << mantissa_bits) - 1;
    static constexpr bits one_bits = bits(bias) << mantissa_bits;                   // bits of 1.0
    /// 2^mantissa_bits: OR-ing an integer k < 2^mantissa_bits into its mantissa gives 2^m + k.
    static constexpr bits two_pow_m_bits = bits(bias + mantissa_bits) << mantissa_bits;
    static constexpr E two_pow_m = E(bits(1) << mantissa_bits);
    /// 1.5 * 2^m: adding it to |y| < 2^(m-1) rounds y to an integer held in the low mantissa bits.
    static constexpr E round_magic = E(3) * E(bits(1) << (mantissa_bits - 1));
    static constexpr E min_exponent = E(std::numeric_limits<E>::min_exponent - 1); // -126 / -1022
    static constexpr E max_exponent = E(std::numeric_limits<E>::max_exponent - 1); // 127 / 1023
};

/// a * b + c for the polynomial steps of fast_pow_math: one fused multiply-add (a single
/// rounding) where the target has FMA instructions (__FMA__ defined, e.g. -march=native on
/// this project's machine), else a multiply and an add. Scalars and SIMD batches make the
/// same choice in one translation unit, so their results stay bit-identical; the error bound
/// of fast_pow_math holds either way (tests/fast_math_test.cpp runs in both builds).
template <class S>
ILLUM_ALWAYS_INLINE S poly_step(const S& a, const S& b, const S& c) noexcept {
#if defined(__FMA__)
    if constexpr (requires { ieee_access<S>::fma(a, b, c); }) {
        return ieee_access<S>::fma(a, b, c); // batches (simd.hpp)
    } else {
        using std::fma;
        return fma(a, b, c);
    }
#else
    return a * b + c;
#endif
}

/// c0 + x (c1 + x (c2 + ...)) by Horner's rule, one poly_step per coefficient after the last,
/// unrolled at compile time (coefficients in ascending order of degree). Not always_inline: a
/// recursion cannot be promised inline, and a loop over an array of the coefficients instead
/// stopped GCC from vectorising the scalar one-light kernel across points (kernel_bench scalar
/// Blinn-Phong 1 light fast_pow 356 -> 129 M points/s).
template <class S, class E, class... Rest>
S horner(const S& x, E c0, Rest... rest) noexcept {
    if constexpr (sizeof...(Rest) == 0)
        return S(c0);
    else
        return poly_step(x, horner(x, rest...), S(c0));
}

} // namespace detail

/// pow via exp2(n log2 x) with polynomials, rsqrt exact (1 / sqrt).
///
/// log2 x: x = 2^e m read from the IEEE exponent and mantissa bits, m folded into
/// [1/sqrt 2, sqrt 2) (e adjusted), log2 m = t Q(t) with t = m - 1 and Q of degree 6 fitted
/// by the Remez algorithm for minimal relative error (|rel err| <= 1.12e-6 with the float
/// coefficients). Denormal x are first multiplied by 2^64 so their exponent is read right.
/// exp2 y: y clamped to [min_exponent, max_exponent], split y = k + f with k = round(y)
/// (magic-number rounding, k read from the low mantissa bits) and |f| <= 1/2,
/// 2^f = 1 + f R(f), R of degree 4 (Remez, |rel err| <= 1.7e-7), 2^k built in the exponent
/// field. Then 2^y has relative error rho_exp and n log2 x relative error rho_log, so
/// |2^y' - 2^y| <= 2^y (ln 2 |y| rho_log + rho_exp) <= rho_log / e + rho_exp whatever n is.
///
/// Error bound (float and double, checked by tests/fast_math_test.cpp over a dense sweep):
/// |fast_pow_math::pow(x, n) - x^n| <= 1e-6 for x in [0, 1], n in [0, 1e4] (the analysis:
/// 1.6e-6 / e + 1.7e-7 + float rounding ~ 9.6e-7; measured maximum 4.9e-7). Exact cases:
/// x^0 = 1 (including 0^0 = 1), 1^n = 1, 0^n = 0 for n > 0. Results below 2^-126 (float)
/// may be returned as 2^-126 instead of the true tiny value (absolute error < 1.2e-38).
/// Never NaN or Inf for x in [0, 2] and finite n >= 0.
struct fast_pow_math {
    static constexpr bool renormalize = true;

    template <class S>
    ILLUM_ALWAYS_INLINE static S pow(S x, S n) noexcept {
        using E = element_t<S>;
        using A = detail::ieee_access<S>;
        using layout = detail::ieee_layout<E>;
        using U = typename A::bits;
        const S log_x = log2(x);
        // clamped to [min_exponent, max_exponent], NaN kept: max(lo, min(hi, u)) is
        // u < lo ? lo : (hi < u ? hi : u) (illum's max and min, qualified: see unit_clamp)
        const S unclamped = n * log_x;
        const S y = illum::max(S(layout::min_exponent), illum::min(S(layout::max_exponent), unclamped));
        // exp2(y)
        const S shifted = y + S(layout::round_magic);
        const S k = shifted - S(layout::round_magic);
        const U k_bits = A::to_bits(shifted) - A::to_bits(S(layout::round_magic)); // k modulo 2^width
        const S f = y - k;
        // 1 + f R(f)
        const S two_pow_f = detail::horner(f, E(1), E(0.6931471228599548), E(0.24022351205348969),
                                           E(0.05550500378012657), E(0.009666245430707932), E(0.0013333539245650172));
        const S two_pow_k = A::from_bits((k_bits + U(typename layout::bits(layout::bias))) << layout::mantissa_bits);
        const S value = two_pow_f * two_pow_k;
        // x = 0: 0^n = 0 for n > 0, 0^0 = 1
        return select(S(E(0)) < x, value, select(S(E(0)) < n, S(E(0)), S(E(1))));
    }

    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        return exact_math::rsqrt(x);
    }

    /// log2 x for x in (0, 2] (the first half of pow, public for tests): relative error
    /// <= 1.6e-6 (1.12e-6 from Q, the rest float rounding); log2 1 = 0 and log2 2^k = k
    /// exactly; x = 0 gives a finite large negative value (pow handles 0 itself).
    template <class S>
    ILLUM_ALWAYS_INLINE static S log2(S x) noexcept {
        using E = element_t<S>;
        using A = detail::ieee_access<S>;
        using layout = detail::ieee_layout<E>;
        using U = typename A::bits;
        const auto tiny = x < S(E(0x1p-100));
        const S scaled = select(tiny, x * S(E(0x1p64)), x);
        const U b = A::to_bits(scaled);
        // exponent field as a value: (2^m + field) - 2^m, exact
        const S field = A::from_bits((b >> layout::mantissa_bits) | U(layout::two_pow_m_bits)) - S(layout::two_pow_m);
        const S mantissa = A::from_bits((b & U(layout::mantissa_mask)) | U(layout::one_bits)); // [1, 2)
        const auto fold = S(E(1.4142135623730951)) < mantissa;
        const S m = select(fold, mantissa * S(E(0.5)), mantissa); // [1/sqrt 2, sqrt 2]
        const S e = field - S(E(layout::bias)) + select(fold, S(E(1)), S(E(0))) - select(tiny, S(E(64)), S(E(0)));
        const S t = m - S(E(1)); // exact (Sterbenz)
        const S q = detail::horner(t, E(1.442696452140808), E(-0.7213636040687561), E(0.48062676191329956),
                                   E(-0.3593716323375702), E(0.29569950699806213), E(-0.26932021975517273),
                                   E(0.1716245859861374));
        return detail::poly_step(t, q, e); // e + t Q(t)
    }
};

/// Schlick's rational approximation of the power (Schlick 1994, "An inexpensive BRDF model
/// for physically-based rendering"): x^n ~ x / (n - n x + x); rsqrt exact.
///
/// Error bound (checked by tests): exact for n = 0 (x > 0) and n = 1; for n >= 1,
/// |schlick(x, n) - x^n| <= 0.2037, the limit for n -> infinity of the supremum, which is
/// sup_u (1/(1+u) - e^-u) = 0.20363 at u = 2.5129 (x = 1 - u/n); the supremum grows with
/// n (0.090 at n = 2, 0.143 at n = 4, 0.188 at n = 16, 0.2016 at n = 128). For 0 < n < 1
/// there is no useful bound: with x << n the approximation gives ~x/n while x^n ~ 1, so only
/// |error| < 1 holds (both values lie in [0, 1]). One division, no transcendental: its point
/// is the shape of the highlight, not the value. 0^0 = 1 (the only 0/0 case); a denominator
/// <= 0 (possible only for x > 1) gives 1. Never NaN or Inf.
struct schlick_math {
    static constexpr bool renormalize = true;

    template <class S>
    ILLUM_ALWAYS_INLINE static S pow(S x, S n) noexcept {
        using E = element_t<S>;
        const S denominator = n - n * x + x;
        const auto positive = S(E(0)) < denominator;
        return select(positive, x / select(positive, denominator, S(E(1))), S(E(1)));
    }

    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        return exact_math::rsqrt(x);
    }
};

/// x^n from a table of x^shininess sampled at Size evenly spaced x in [0, 1] with linear
/// interpolation, as Mesa's software T&L did (its shine table: 256 entries); rsqrt exact.
/// The table is built for ONE exponent (the material's shininess) at construction; pow(x, n)
/// with any other n (a spot exponent) falls back to the exact std::pow, so results are always
/// right and only the tabulated exponent is fast. x is clamped to [0, 1] (NaN -> 0) before
/// the lookup, so the index is always in bounds.
///
/// Error bound for the tabulated n, with h = 1/(Size - 1) (linear interpolation error
/// h^2/8 max|f''|, f'' = n(n-1) x^(n-2); checked by tests):
///   n = 0 or n = 1: exact up to float rounding of the table (<= 6e-8);
///   1 < n < 2:      <= h^n / 4 + 1.2e-7;
///   n >= 2:         <= n (n - 1) h^2 / 8 + 1.2e-7;
///   0 < n < 1:      <= h^n + 1.2e-7 (the first interval; ~1 for n -> 0).
/// With Size = 256 the bound is 2.3e-5 at n = 4, 4.6e-4 at n = 16, 7.8e-3 at n = 64 and
/// 3.1e-2 at n = 128 (measured: 2.3e-5, 4.5e-4, 6.9e-3, 2.5e-2).
/// pow(1, n) = 1 exactly (the table is padded so x = 1 interpolates with weight 0).
template <std::size_t Size = 256>
class table_pow_math {
    static_assert(Size >= 2 && Size <= (std::size_t(1) << 20), "table size must be in [2, 2^20]");

public:
    static constexpr bool renormalize = true;
    static constexpr std::size_t size = Size;

    /// Tabulates x^shininess; shininess must be finite and >= 0 (throws invalid_parameter).
    explicit table_pow_math(double shininess) : shininess_(shininess) {
        detail::require_non_negative(shininess, "table_pow_math", "shininess must be finite and >= 0");
        for (std::size_t i = 0; i < Size; ++i)
            table_[i] = static_cast<float>(std::pow(double(i) / double(Size - 1), shininess)); // 0^0 = 1
        table_[Size] = table_[Size - 1];
    }

    constexpr double shininess() const noexcept { return shininess_; }
    /// The tabulated values x_i^n, x_i = i / (Size - 1), plus one padding entry.
    constexpr const std::array<float, Size + 1>& table() const noexcept { return table_; }

    template <class S>
    ILLUM_ALWAYS_INLINE S pow(S x, S n) const noexcept {
        using E = element_t<S>;
        using A = detail::ieee_access<S>;
        const S clamped = detail::unit_clamp(x); // [0, 1], NaN -> 0
        const S position = clamped * S(E(Size - 1));
        const auto index = A::to_index(position); // in [0, Size - 1]
        const S weight = position - A::index_to_value(index);
        const S below = A::gather(table_.data(), index);
        const S above = A::gather(table_.data() + 1, index);
        S result = below + weight * (above - below);
        const auto tabulated = n == S(E(shininess_));
        if (any_lane<S>(!tabulated)) result = select(tabulated, result, exact_math::pow(x, n));
        return result;
    }

    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        return exact_math::rsqrt(x);
    }

private:
    double shininess_;
    std::array<float, Size + 1> table_{};
};

namespace detail {
/// The bit-trick reciprocal square root estimate: reading the bits of x as an integer gives
/// ~ (log2 x + bias) 2^m, so magic - (bits >> 1) approximates the bits of x^(-1/2).
template <class S>
S rsqrt_bit_estimate(S x, typename ieee_access<S>::bits magic) noexcept {
    using A = ieee_access<S>;
    return A::from_bits(magic - (A::to_bits(x) >> 1));
}
template <class E>
constexpr auto rsqrt_magic(bool for_newton) noexcept {
    if constexpr (sizeof(E) == 4)
        return for_newton ? std::uint32_t(0x5f375a86u) : std::uint32_t(0x5f37642fu);
    else
        return for_newton ? std::uint64_t(0x5fe6eb50c7b537a9ull) : std::uint64_t(0x5fe6ec85e7de30daull);
}
} // namespace detail

/// rsqrt from the bit-trick estimate refined by one Newton step y' = y (3/2 - x y^2 / 2)
/// (magic 0x5f375a86 for float, 0x5fe6eb50c7b537a9 for double, Lomont 2003); pow exact.
/// Error bound (checked over every float in [1, 4) and a log sweep of the normal range):
/// |rsqrt(x) sqrt(x) - 1| <= 1.76e-3 for normal finite x > 0 (float and double). Domain:
/// normal positive finite x (safe_normalize only passes |v|^2 in [2^-120, 2^122]).
struct rsqrt_newton_math {
    static constexpr bool renormalize = true;

    template <class S>
    ILLUM_ALWAYS_INLINE static S pow(S x, S n) noexcept {
        return exact_math::pow(x, n);
    }

    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        using E = element_t<S>;
        const S y = detail::rsqrt_bit_estimate(x, detail::rsqrt_magic<E>(true));
        return y * (S(E(1.5)) - S(E(0.5)) * x * y * y);
    }
};

/// rsqrt from the bit-trick estimate alone (magic 0x5f37642f for float, Lomont's optimum
/// without refinement); pow exact. Error bound (checked): |rsqrt(x) sqrt(x) - 1| <= 3.43e-2
/// for normal finite x > 0. Normals and light vectors come out up to 3.4% too long or short.
struct rsqrt_estimate_math {
    static constexpr bool renormalize = true;

    template <class S>
    ILLUM_ALWAYS_INLINE static S pow(S x, S n) noexcept {
        return exact_math::pow(x, n);
    }

    template <class S>
    ILLUM_ALWAYS_INLINE static S rsqrt(S x) noexcept {
        using E = element_t<S>;
        return detail::rsqrt_bit_estimate(x, detail::rsqrt_magic<E>(false));
    }
};

/// exact_math with `renormalize = false`: interpolators leave interpolated normals at the
/// length linear interpolation gives them (shorter than 1 inside a curved triangle, which
/// darkens the diffuse term by that length and the specular term by a power of it), the
/// classic cheap Phong shading. pow and rsqrt are exact (std::pow, 1 / sqrt).
struct no_renormalize_math : exact_math {
    static constexpr bool renormalize = false;
};

static_assert(MathPolicy<fast_pow_math> && MathPolicy<schlick_math> && MathPolicy<table_pow_math<>> &&
              MathPolicy<rsqrt_newton_math> && MathPolicy<rsqrt_estimate_math> && MathPolicy<no_renormalize_math>);
static_assert(MathPolicy<fast_pow_math, double> && MathPolicy<table_pow_math<>, double> &&
              MathPolicy<rsqrt_newton_math, double>);

} // namespace illum
