// half: IEEE 754 binary16 storage (1 sign, 5 exponent, 10 fraction bits) with correctly rounded conversions from float and double and exact conversion to float, so rgb<half> images hold HDR frames in half the bytes of rgb<float>.
#pragma once

#include <bit>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "color.hpp"

#if defined(__F16C__)
#include <immintrin.h>
#endif

namespace illum {

namespace detail {

/// The binary16 bits nearest to an IEEE binary32/binary64 value x, ties to even (IEEE 754's
/// default rounding): overflow (|x| >= 65520, i.e. at or past the tie between 65504 and 2^16)
/// gives +-Inf, values below half the smallest subnormal (2^-25) give +-0 (2^-25 itself ties
/// to 0), NaN stays a quiet NaN with the source's top fraction bits, the sign is kept (also of
/// zero). One rounding from the source: a double is not rounded to float first.
template <std::floating_point F>
    requires(std::numeric_limits<F>::is_iec559 && (sizeof(F) == 4 || sizeof(F) == 8))
constexpr std::uint16_t half_bits_from(F x) noexcept {
    using U = std::conditional_t<sizeof(F) == 4, std::uint32_t, std::uint64_t>;
    constexpr int fraction_bits = std::numeric_limits<F>::digits - 1; // 23 or 52
    constexpr int exponent_bits = int(sizeof(F) * 8) - 1 - fraction_bits;
    constexpr int bias = (1 << (exponent_bits - 1)) - 1;
    constexpr U fraction_mask = (U(1) << fraction_bits) - 1;
    constexpr int max_exponent = (1 << exponent_bits) - 1;

    const U bits = std::bit_cast<U>(x);
    const auto sign = static_cast<std::uint16_t>((bits >> (sizeof(F) * 8 - 1)) << 15);
    const int exponent = int((bits >> fraction_bits) & U(max_exponent));
    const U fraction = bits & fraction_mask;

    if (exponent == max_exponent) { // Inf or NaN
        if (fraction == 0) return std::uint16_t(sign | 0x7c00u);
        return std::uint16_t(sign | 0x7e00u | std::uint16_t((fraction >> (fraction_bits - 10)) & 0x3ffu));
    }
    if (exponent == 0) return sign; // zero or a source subnormal: far below 2^-25, rounds to 0

    // x = significand * 2^(e - fraction_bits), significand with its implicit bit.
    const U significand = fraction | (U(1) << fraction_bits);
    const int half_exponent = exponent - bias + 15; // biased binary16 exponent if x were normal there
    if (half_exponent >= 31) return std::uint16_t(sign | 0x7c00u); // >= 2^16: overflow
    // Keep 11 significant bits for a normal result; a subnormal one keeps fewer.
    const int shift = fraction_bits - 10 + (half_exponent >= 1 ? 0 : 1 - half_exponent);
    if (shift > fraction_bits + 1) return sign; // below 2^-25 (the tie point itself needs shift = fraction_bits + 1)
    U kept = significand >> shift;
    const U rest = significand & ((U(1) << shift) - 1), halfway = U(1) << (shift - 1);
    if (rest > halfway || (rest == halfway && (kept & 1u))) ++kept;
    // Normal: (e - 1) * 2^10 + kept, where kept includes the implicit 2^10: a carry out of the
    // fraction (kept = 2^11) moves to the next exponent, up to 0x7c00 = Inf. Subnormal: kept is
    // the fraction, and a carry to 2^10 is exactly the smallest normal's encoding.
    const U magnitude = half_exponent >= 1 ? (U(half_exponent - 1) << 10) + kept : kept;
    return std::uint16_t(sign | std::uint16_t(magnitude));
}

/// The float a binary16 pattern denotes (every one is exactly representable): subnormals
/// m * 2^-24, normals (1 + m/1024) * 2^(e-15), Inf, and NaN (quiet, payload kept).
constexpr float float_from_half_bits(std::uint16_t h) noexcept {
    const std::uint32_t sign = std::uint32_t(h >> 15) << 31;
    const std::uint32_t exponent = (h >> 10) & 0x1fu, fraction = h & 0x3ffu;
    if (exponent == 0) {
        const float magnitude = float(fraction) * 0x1p-24f; // exact: fraction < 2^10
        return sign ? -magnitude : magnitude;
    }
    if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | (fraction << 13) | (fraction ? 0x00400000u : 0u));
    return std::bit_cast<float>(sign | ((exponent - 15 + 127) << 23) | (fraction << 13));
}

} // namespace detail

/// An IEEE 754 binary16 value, for storage: 2 bytes, range +-65504, 11 significant bits
/// (relative spacing 2^-10 ~ 9.8e-4, relative rounding error <= 2^-11 ~ 4.9e-4 for normal
/// values >= 2^-14 ~ 6.1e-5; absolute error <= 2^-25 below that). Converts implicitly from
/// float and double (rounded to nearest, ties to even, once) and to float (exactly), so
/// `basic_color<half, N>` is a Colour whose arithmetic is carried out in float and rounded back
/// on every store. It is a storage format, not a compute scalar (the Scalar concept rejects
/// it): shade in float, store in half (`color_cast<half>`), read back with `color_cast<float>`.
/// Arithmetic in binary16 itself is not offered: GCC 12 has `_Float16` on x86-64 but clang 14
/// does not, and libstdc++ 12 has no numeric_limits for it.
struct half {
    std::uint16_t bits = 0;

    constexpr half() noexcept = default;
    /// With F16C (x86 -mf16c, part of -march=native on CPUs since 2012) run-time conversions
    /// use its instructions, which round the same way (tests/half_test.cpp checks all values).
    constexpr half(float x) noexcept : bits(from_float(x)) {}
    constexpr half(double x) noexcept : bits(detail::half_bits_from(x)) {}
    /// Integers through double: exact up to 2^53, so rounded once (|i| >= 65520 gives +-Inf).
    template <std::integral I>
    constexpr half(I i) noexcept : bits(detail::half_bits_from(double(i))) {}
    /// The value with this exact bit pattern.
    static constexpr half from_bits(std::uint16_t b) noexcept {
        half h;
        h.bits = b;
        return h;
    }
    constexpr operator float() const noexcept {
#if defined(__F16C__)
        if (!std::is_constant_evaluated()) return _cvtsh_ss(bits);
#endif
        return detail::float_from_half_bits(bits);
    }

    /// Largest finite value, 65504 = (2 - 2^-10) * 2^15.
    static constexpr half max() noexcept { return from_bits(0x7bffu); }
    /// Smallest positive normal value, 2^-14.
    static constexpr half min_normal() noexcept { return from_bits(0x0400u); }
    /// Smallest positive subnormal value, 2^-24.
    static constexpr half denorm_min() noexcept { return from_bits(0x0001u); }
    static constexpr half infinity() noexcept { return from_bits(0x7c00u); }

private:
    static constexpr std::uint16_t from_float(float x) noexcept {
#if defined(__F16C__)
        // _mm_cvtps_ph rather than _cvtss_sh, whose clang 14 macro is a compound literal
        // (-Wc99-extensions under -Wpedantic in the user's build)
        if (!std::is_constant_evaluated())
            return static_cast<std::uint16_t>(
                _mm_extract_epi16(_mm_cvtps_ph(_mm_set_ss(x), _MM_FROUND_TO_NEAREST_INT), 0));
#endif
        return detail::half_bits_from(x);
    }
};

static_assert(sizeof(half) == 2 && std::is_trivially_copyable_v<half> && std::is_standard_layout_v<half>);

using rgb_h = rgb<half>;
using rgba_h = rgba<half>;
static_assert(Colour<rgb_h> && sizeof(rgb_h) == 6);

} // namespace illum

/// IEEE binary16's limits, so generic code (the library's finiteness checks of materials and
/// lights among it) sees half's range rather than an unspecialised numeric_limits' zeros.
template <>
class std::numeric_limits<illum::half> {
public:
    static constexpr bool is_specialized = true;
    static constexpr bool is_signed = true;
    static constexpr bool is_integer = false;
    static constexpr bool is_exact = false;
    static constexpr bool has_infinity = true;
    static constexpr bool has_quiet_NaN = true;
    static constexpr bool has_signaling_NaN = true;
    static constexpr std::float_denorm_style has_denorm = std::denorm_present;
    static constexpr bool has_denorm_loss = false;
    static constexpr std::float_round_style round_style = std::round_to_nearest;
    static constexpr bool is_iec559 = true;
    static constexpr bool is_bounded = true;
    static constexpr bool is_modulo = false;
    static constexpr int digits = 11;
    static constexpr int digits10 = 3;
    static constexpr int max_digits10 = 5;
    static constexpr int radix = 2;
    static constexpr int min_exponent = -13;
    static constexpr int min_exponent10 = -4;
    static constexpr int max_exponent = 16;
    static constexpr int max_exponent10 = 4;
    static constexpr bool traps = false;
    static constexpr bool tinyness_before = false;

    static constexpr illum::half min() noexcept { return illum::half::min_normal(); }
    static constexpr illum::half lowest() noexcept { return illum::half::from_bits(0xfbffu); }
    static constexpr illum::half max() noexcept { return illum::half::max(); }
    static constexpr illum::half epsilon() noexcept { return illum::half::from_bits(0x1400u); }     // 2^-10
    static constexpr illum::half round_error() noexcept { return illum::half::from_bits(0x3800u); } // 0.5
    static constexpr illum::half infinity() noexcept { return illum::half::infinity(); }
    static constexpr illum::half quiet_NaN() noexcept { return illum::half::from_bits(0x7e00u); }
    static constexpr illum::half signaling_NaN() noexcept { return illum::half::from_bits(0x7d00u); }
    static constexpr illum::half denorm_min() noexcept { return illum::half::denorm_min(); }
};
