// basic_color<T, N>: N channels of a scalar T (gray, RGB, RGBA, N-band spectra), with
// element-wise arithmetic and conversion to 8-bit unorm.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "scalar.hpp"

namespace illum {

/// Whether the last channel is OpenGL-style alpha (carried, not lit) or an ordinary band.
enum class alpha_channel : bool { none = false, last = true };

/// N channels of T. The equation acts on every channel independently; with
/// `alpha_channel::last` lighting acts on the first N-1 and the result's alpha is the
/// material's diffuse alpha (OpenGL 2.1, 2.14.1).
template <class T, std::size_t N, alpha_channel A = alpha_channel::none>
struct basic_color {
    static_assert(N >= 1, "a colour has at least one channel");
    static_assert(A == alpha_channel::none || N >= 2, "alpha needs at least one colour channel besides it");

    using value_type = T;
    static constexpr std::size_t channels = N;
    static constexpr bool has_alpha = (A == alpha_channel::last);
    /// Channels the illumination equation acts on.
    static constexpr std::size_t lit_channels = has_alpha ? N - 1 : N;

    T c[N];

    /// Every channel equal to `v` (alpha, if any, too).
    static constexpr basic_color splat(T v) noexcept {
        basic_color r{};
        for (std::size_t i = 0; i < N; ++i) r.c[i] = v;
        return r;
    }
    /// Lit channels equal to `v`; alpha (if any) 1, as OpenGL's colour constants.
    static constexpr basic_color gray_level(T v) noexcept {
        basic_color r = splat(v);
        if constexpr (has_alpha) r.c[N - 1] = T(1);
        return r;
    }
    static constexpr basic_color zero() noexcept { return splat(T(0)); }

    constexpr T& operator[](std::size_t i) noexcept { return c[i]; }
    constexpr const T& operator[](std::size_t i) const noexcept { return c[i]; }

    constexpr T alpha() const noexcept requires has_alpha { return c[N - 1]; }

    constexpr basic_color& operator+=(const basic_color& o) noexcept { for (std::size_t i = 0; i < N; ++i) c[i] = c[i] + o.c[i]; return *this; }
    constexpr basic_color& operator-=(const basic_color& o) noexcept { for (std::size_t i = 0; i < N; ++i) c[i] = c[i] - o.c[i]; return *this; }
    constexpr basic_color& operator*=(const basic_color& o) noexcept { for (std::size_t i = 0; i < N; ++i) c[i] = c[i] * o.c[i]; return *this; }
    constexpr basic_color& operator*=(const T& s) noexcept { for (std::size_t i = 0; i < N; ++i) c[i] = c[i] * s; return *this; }
    constexpr basic_color& operator/=(const T& s) noexcept { for (std::size_t i = 0; i < N; ++i) c[i] = c[i] / s; return *this; }

    friend constexpr basic_color operator+(basic_color a, const basic_color& b) noexcept { return a += b; }
    friend constexpr basic_color operator-(basic_color a, const basic_color& b) noexcept { return a -= b; }
    friend constexpr basic_color operator*(basic_color a, const basic_color& b) noexcept { return a *= b; }
    friend constexpr basic_color operator*(basic_color a, const T& s) noexcept { return a *= s; }
    friend constexpr basic_color operator*(const T& s, basic_color a) noexcept { return a *= s; }
    friend constexpr basic_color operator/(basic_color a, const T& s) noexcept { return a /= s; }

    friend constexpr bool operator==(const basic_color& a, const basic_color& b) noexcept
        requires std::equality_comparable<T>
    {
        for (std::size_t i = 0; i < N; ++i)
            if (!(a.c[i] == b.c[i])) return false;
        return true;
    }
};

template <class T> using gray = basic_color<T, 1>;
template <class T> using rgb = basic_color<T, 3>;
template <class T> using rgba = basic_color<T, 4, alpha_channel::last>;
template <class T, std::size_t N> using spectrum = basic_color<T, N>;

using gray_f = gray<float>;
using rgb_f = rgb<float>;
using rgba_f = rgba<float>;
using rgb_d = rgb<double>;

static_assert(std::is_trivially_copyable_v<rgb<float>> && std::is_standard_layout_v<rgb<float>>);
static_assert(sizeof(gray<float>) == sizeof(float));
static_assert(sizeof(rgb<float>) == 3 * sizeof(float));
static_assert(sizeof(rgba<float>) == 4 * sizeof(float));
static_assert(sizeof(rgb<double>) == 3 * sizeof(double));
static_assert(sizeof(spectrum<float, 8>) == 8 * sizeof(float));
static_assert(alignof(rgb<float>) == alignof(float));

/// The Colour concept: what the equation, images and overflow policies need of a colour.
template <class C>
concept Colour = requires(C a, C b, typename C::value_type s, std::size_t i) {
    typename C::value_type;
    { C::channels } -> std::convertible_to<std::size_t>;
    { C::lit_channels } -> std::convertible_to<std::size_t>;
    { C::has_alpha } -> std::convertible_to<bool>;
    { a + b } -> std::same_as<C>;
    { a * b } -> std::same_as<C>;
    { a * s } -> std::same_as<C>;
    { a[i] } -> std::convertible_to<typename C::value_type>;
    { C::zero() } -> std::same_as<C>;
} && std::is_trivially_copyable_v<C>;

/// The same colour layout with another scalar (e.g. float storage, double or SIMD compute).
template <class C, class S>
struct rebind_color;
template <class T, std::size_t N, alpha_channel A, class S>
struct rebind_color<basic_color<T, N, A>, S> { using type = basic_color<S, N, A>; };
template <class C, class S>
using rebind_color_t = typename rebind_color<C, S>::type;

/// Channel-wise conversion, e.g. rgb<float> -> rgb<double>, or broadcast into SIMD lanes.
template <class S, class T, std::size_t N, alpha_channel A>
constexpr basic_color<S, N, A> color_cast(const basic_color<T, N, A>& from) noexcept {
    basic_color<S, N, A> r{};
    for (std::size_t i = 0; i < N; ++i) r.c[i] = S(from.c[i]);
    return r;
}

/// One channel in [0,1] to 8 bits: saturate, then round to nearest (NaN -> 0).
template <std::floating_point T>
constexpr std::uint8_t to_unorm8(T v) noexcept {
    if (!(v > T(0))) return 0;
    if (!(v < T(1))) return 255;
    return static_cast<std::uint8_t>(v * T(255) + T(0.5));
}

/// A whole colour to 8-bit channels.
template <std::floating_point T, std::size_t N, alpha_channel A>
constexpr std::array<std::uint8_t, N> to_unorm8(const basic_color<T, N, A>& col) noexcept {
    std::array<std::uint8_t, N> r{};
    for (std::size_t i = 0; i < N; ++i) r[i] = to_unorm8(col.c[i]);
    return r;
}

/// Largest lit channel (alpha excluded): the "I" the seed's peak division looks at.
template <std::floating_point T, std::size_t N, alpha_channel A>
constexpr T peak(const basic_color<T, N, A>& col) noexcept {
    T m = col.c[0];
    for (std::size_t i = 1; i < basic_color<T, N, A>::lit_channels; ++i) m = col.c[i] > m ? col.c[i] : m;
    return m;
}

} // namespace illum
