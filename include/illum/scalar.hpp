// The Scalar concept and the few branch-free operations the shading code is written in.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <type_traits>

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
constexpr S select(bool m, S a, S b) noexcept { return m ? a : b; }

template <std::floating_point S>
constexpr S max(S a, S b) noexcept { return a > b ? a : b; }

template <std::floating_point S>
constexpr S min(S a, S b) noexcept { return a < b ? a : b; }

template <std::floating_point S>
inline S sqrt(S a) noexcept { return std::sqrt(a); }

template <std::floating_point S>
constexpr S abs(S a) noexcept { return a < S(0) ? -a : a; }

/// max(a, 0) that also maps NaN to 0 (a NaN comparison is false), so a bad dot product
/// can never leak a NaN into a colour.
template <std::floating_point S>
constexpr S positive_part(S a) noexcept { return a > S(0) ? a : S(0); }

} // namespace illum
