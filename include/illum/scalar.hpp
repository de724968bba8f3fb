// The Scalar concept and the few branch-free operations the shading code is written in.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <type_traits>

#include "detail/inline.hpp"

namespace illum {

/// Customisation point: the mask type produced by comparing two scalars. `bool` for plain
/// floating-point types; a SIMD batch specialises this (see `illum/simd.hpp`).
template <class S>
struct scalar_traits {
    using mask = bool;
    using element = S;
    static constexpr std::size_t lanes = 1;
};

template <class S>
using mask_t = typename scalar_traits<S>::mask;

template <class S>
using element_t = typename scalar_traits<S>::element;

/// A number the shading kernels compute in: float, double, or a SIMD batch of them.
/// Rationale: the equation needs field arithmetic, ordering (as masks) and a blend.
template <class S>
concept Scalar = requires(S a, S b, mask_t<S> m) {
    { a + b } -> std::convertible_to<S>;
    { a - b } -> std::convertible_to<S>;
    { a * b } -> std::convertible_to<S>;
    { a / b } -> std::convertible_to<S>;
    { -a } -> std::convertible_to<S>;
    { a < b } -> std::convertible_to<mask_t<S>>;
    S(element_t<S>(1));
} && std::floating_point<element_t<S>>;

/// Branch-free helpers. Found by ordinary lookup for float/double; batch types provide
/// overloads with the same names in `illum::` (see simd.hpp).
template <std::floating_point S>
ILLUM_ALWAYS_INLINE constexpr S select(bool m, S a, S b) noexcept { return m ? a : b; }

template <std::floating_point S>
ILLUM_ALWAYS_INLINE constexpr S max(S a, S b) noexcept { return a > b ? a : b; }

template <std::floating_point S>
ILLUM_ALWAYS_INLINE constexpr S min(S a, S b) noexcept { return a < b ? a : b; }

template <std::floating_point S>
ILLUM_ALWAYS_INLINE S sqrt(S a) noexcept { return std::sqrt(a); }

template <std::floating_point S>
ILLUM_ALWAYS_INLINE constexpr S abs(S a) noexcept { return a < S(0) ? -a : a; }

/// max(a, 0) that also maps NaN to 0 (a NaN comparison is false), so a bad dot product
/// can never leak a NaN into a colour.
template <std::floating_point S>
ILLUM_ALWAYS_INLINE constexpr S positive_part(S a) noexcept { return a > S(0) ? a : S(0); }

/// A SIMD batch scalar: its scalar_traits specialisation supplies the lane-wise operations
/// as static members (see simd.hpp). The forwarding overloads below are declared here, before
/// any shading template, so ordinary lookup in illum:: finds them for every batch type whether
/// or not the batch header was included first (argument-dependent lookup would only search
/// the batch's own namespace).
template <class S>
concept BatchScalar = requires(const S& a, const mask_t<S>& m) {
    { scalar_traits<S>::select(m, a, a) } -> std::convertible_to<S>;
    { scalar_traits<S>::max(a, a) } -> std::convertible_to<S>;
    { scalar_traits<S>::min(a, a) } -> std::convertible_to<S>;
    { scalar_traits<S>::abs(a) } -> std::convertible_to<S>;
    { scalar_traits<S>::sqrt(a) } -> std::convertible_to<S>;
    { scalar_traits<S>::positive_part(a) } -> std::convertible_to<S>;
};

/// Lane-wise m ? a : b.
template <BatchScalar S>
ILLUM_ALWAYS_INLINE constexpr S select(const mask_t<S>& m, const S& a, const S& b) noexcept { return scalar_traits<S>::select(m, a, b); }
/// Lane-wise max(a, b).
template <BatchScalar S>
ILLUM_ALWAYS_INLINE constexpr S max(const S& a, const S& b) noexcept { return scalar_traits<S>::max(a, b); }
/// Lane-wise min(a, b).
template <BatchScalar S>
ILLUM_ALWAYS_INLINE constexpr S min(const S& a, const S& b) noexcept { return scalar_traits<S>::min(a, b); }
/// Lane-wise |a|.
template <BatchScalar S>
ILLUM_ALWAYS_INLINE constexpr S abs(const S& a) noexcept { return scalar_traits<S>::abs(a); }
/// Lane-wise square root.
template <BatchScalar S>
ILLUM_ALWAYS_INLINE S sqrt(const S& a) noexcept { return scalar_traits<S>::sqrt(a); }
/// Lane-wise max(a, 0) with NaN lanes mapped to 0.
template <BatchScalar S>
ILLUM_ALWAYS_INLINE constexpr S positive_part(const S& a) noexcept { return scalar_traits<S>::positive_part(a); }

/// Whether any lane of mask m is set: m itself for float and double; for a batch type,
/// scalar_traits<S>::any(m) where its traits supply it, else true (every mask counts as set,
/// so code that skips work when no lane needs it simply never skips).
template <class S>
ILLUM_ALWAYS_INLINE constexpr bool any_lane(const mask_t<S>& m) noexcept {
    if constexpr (std::is_same_v<mask_t<S>, bool>)
        return m;
    else if constexpr (requires {
                           { scalar_traits<S>::any(m) } -> std::convertible_to<bool>;
                       })
        return scalar_traits<S>::any(m);
    else
        return true;
}

/// Whether every lane of mask m is set: m itself for float and double; for a batch type,
/// scalar_traits<S>::all(m) where its traits supply it, else false (so code that takes a fast
/// path only when every lane allows it always takes the general path on such a type).
template <class S>
ILLUM_ALWAYS_INLINE constexpr bool all_lanes(const mask_t<S>& m) noexcept {
    if constexpr (std::is_same_v<mask_t<S>, bool>)
        return m;
    else if constexpr (requires {
                           { scalar_traits<S>::all(m) } -> std::convertible_to<bool>;
                       })
        return scalar_traits<S>::all(m);
    else
        return false;
}

} // namespace illum
