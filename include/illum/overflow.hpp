// Overflow remedies of the seed (item 5) for intensities above the displayable maximum:
// clamp, divide every pixel by the frame's peak, keep HDR, and adjust the material.
#pragma once

#include <concepts>
#include <limits>
#include <tuple>

#include "color.hpp"
#include "error.hpp"
#include "image.hpp"
#include "illumination.hpp"
#include "light.hpp"
#include "material.hpp"

namespace illum {

/// An overflow policy maps each shaded colour as it is written (`map`) and may finish a
/// frame with a pass over the whole image (`resolve`). Per-pixel policies have an empty
/// resolve; frame policies an identity map. Optionally `map_lit(s)`: map's rule for one lit
/// channel, written with select() so that `s` may be a scalar or a SIMD batch of channel
/// values (one per pixel); the SIMD rasterizer then maps Gouraud and flat pixels in lanes
/// (the built-in policies have it; map() applies it to each lit channel).
template <class P, class C>
concept OverflowPolicy = Colour<C> && requires(const P& p, const C& c, image_view<C> view) {
    { p.map(c) } -> std::same_as<C>;
    p.resolve(view);
};

/// An overflow policy that needs no pass over the finished frame: it says so with
/// `static constexpr bool per_pixel = true` (its resolve does nothing). Only such a policy can
/// draw into a target that keeps no colours of its own type (render_target<rgba8>), where a
/// frame pass (divide_by_peak's) would come after the pixels are quantised.
template <class P, class C>
concept PerPixelOverflow = OverflowPolicy<P, C> && requires {
    requires P::per_pixel;
};

/// Clamp each lit channel to [0, maximum] and alpha (if any) to [0, 1] (OpenGL's clamp to
/// [0,1]; NaN becomes 0). `maximum` (default 1) must be finite and > 0: the constructor throws
/// invalid_parameter otherwise (a NaN or negative maximum would make every lit pixel NaN or
/// negative).
class clamp_overflow {
public:
    static constexpr bool per_pixel = true;
    constexpr clamp_overflow() noexcept = default;
    constexpr explicit clamp_overflow(float maximum) : maximum_(maximum) {
        detail::require(maximum > 0 && detail::is_finite(maximum), "clamp_overflow",
                        "maximum must be finite and > 0");
    }
    constexpr float maximum() const noexcept { return maximum_; }
    template <Colour C>
    constexpr C map(C c) const noexcept {
        using T = typename C::value_type;
        for (std::size_t i = 0; i < C::channels; ++i) c[i] = clamp(c[i], i < C::lit_channels ? T(maximum_) : T(1));
        return c;
    }
    /// A lit channel (or a batch of them): c > 0 ? (c < maximum ? c : maximum) : 0.
    template <class S>
    ILLUM_ALWAYS_INLINE constexpr S map_lit(const S& c) const noexcept {
        return clamp(c, S(element_t<S>(maximum_)));
    }
    template <Colour C>
    constexpr void resolve(image_view<C>) const noexcept {}

private:
    /// [0, top] for top > 0, NaN -> 0, with the same rule for scalars and lanes:
    /// min(max(c, 0), top) is c > 0 ? (c < top ? c : top) : 0 (max(c, 0) maps NaN and -0 to
    /// +0, and min(+0, top) is +0), one max and one min instruction on native batches.
    template <class S>
    ILLUM_ALWAYS_INLINE static constexpr S clamp(const S& c, const S& top) noexcept {
        return illum::min(illum::max(c, S(element_t<S>(0))), top);
    }
    float maximum_ = 1;
};

/// Keep HDR values as computed (for tone mapping or analysis downstream).
struct keep_hdr {
    static constexpr bool per_pixel = true;
    template <Colour C>
    constexpr C map(const C& c) const noexcept { return c; }
    template <class S>
    ILLUM_ALWAYS_INLINE constexpr S map_lit(const S& c) const noexcept { return c; }
    template <Colour C>
    constexpr void resolve(image_view<C>) const noexcept {}
};

/// Divide every pixel's lit channels by the frame's peak I (the largest lit channel of any
/// pixel), so the brightest pixel becomes `maximum`. By default only when the peak exceeds
/// `maximum` (a frame that does not overflow is left alone); `always` normalises any frame
/// with a positive peak. Non-finite or negative values are first mapped to 0. `maximum`
/// (default 1) must be finite and > 0: the constructor throws invalid_parameter otherwise.
class divide_by_peak {
public:
    constexpr divide_by_peak() noexcept = default;
    constexpr explicit divide_by_peak(float maximum, bool always = false) : maximum_(maximum), always_(always) {
        detail::require(maximum > 0 && detail::is_finite(maximum), "divide_by_peak",
                        "maximum must be finite and > 0");
    }
    constexpr float maximum() const noexcept { return maximum_; }
    constexpr bool always() const noexcept { return always_; }
    template <Colour C>
    constexpr C map(C c) const noexcept {
        for (std::size_t i = 0; i < C::channels; ++i) c[i] = map_lit(c[i]);
        return c;
    }
    /// A channel (or a batch of them) kept if finite and >= 0, else 0.
    template <class S>
    ILLUM_ALWAYS_INLINE constexpr S map_lit(const S& c) const noexcept {
        using E = element_t<S>;
        const S zero = S(E(0)), largest = S(std::numeric_limits<E>::max());
        return select(zero <= c && c <= largest, c, zero);
    }
    template <Colour C>
    void resolve(image_view<C> view) const noexcept {
        using T = typename C::value_type;
        T top = 0;
        view.for_each([&](const C& c) {
            const T p = peak(c);
            top = p > top ? p : top;
        });
        if (!(top > T(0)) || (!always_ && !(top > T(maximum_)))) return;
        // (c / top) * maximum, not c * (maximum / top): c / top <= 1 exactly, so the brightest
        // channel ends at exactly `maximum` and none above it (and a denormal peak cannot make
        // the scale Inf).
        view.for_each([&](C& c) {
            for (std::size_t i = 0; i < C::lit_channels; ++i) c[i] = c[i] / top * T(maximum_);
        });
    }

private:
    float maximum_ = 1;
    bool always_ = false;
};

static_assert(OverflowPolicy<clamp_overflow, rgb_f> && OverflowPolicy<keep_hdr, rgba_f> &&
              OverflowPolicy<divide_by_peak, spectrum<double, 8>>);
static_assert(PerPixelOverflow<clamp_overflow, rgb_f> && PerPixelOverflow<keep_hdr, rgba_f> &&
              !PerPixelOverflow<divide_by_peak, rgb_f>);

namespace detail {
template <class C>
constexpr typename C::value_type max_attenuation(const attenuation& a) {
    using T = typename C::value_type;
    return a.constant() > 0 ? T(1) / T(a.constant()) : std::numeric_limits<T>::infinity();
}

template <class C, class L>
void add_light_bound(C& bound, const L& l, const material<C>& m) {
    using T = typename C::value_type;
    if constexpr (!L::directional) {
        bound += l.ambient() * m.ambient();
    } else {
        T att = 1;
        if constexpr (requires { l.falloff(); }) att = max_attenuation<C>(l.falloff());
        const C reach = l.ambient() * m.ambient() + l.diffuse() * m.diffuse() + l.specular() * m.specular();
        // a channel the light cannot reach adds 0, also when att is unbounded (no Inf * 0 = NaN)
        for (std::size_t i = 0; i < C::channels; ++i) bound[i] = bound[i] + (reach[i] > T(0) ? att * reach[i] : T(0));
    }
}
template <class C, class E>
void add_element_bound(C& bound, const E& e, const material<C>& m) {
    if constexpr (Light<E>)
        add_light_bound(bound, e, m);
    else
        for (const auto& l : e) add_light_bound(bound, l, m);
}
} // namespace detail

/// The largest I any point can receive from `lights` with material `m` (per lit channel):
/// e + sum of ambient terms + sum_i max(att_i) (I_ai k_a + I_di k_d + I_si k_s), taking
/// N.L, the specular power and spot factor at their maximum 1 and att at d = 0 (1/k0).
template <Colour C, LightSet Lights>
C max_intensity(const material<C>& m, const Lights& lights) {
    C bound = m.emission();
    if constexpr (detail::is_tuple<Lights>::value)
        std::apply([&](const auto&... e) { (detail::add_element_bound(bound, e, m), ...); }, lights);
    else
        detail::add_element_bound(bound, lights, m);
    return bound;
}

/// The seed's first remedy, "adjust the material": scales e, k_a, k_d and k_s by one factor
/// so that max_intensity(result, lights) <= maximum on every lit channel. Returns `m`
/// unchanged when it cannot overflow. Throws invalid_parameter when the bound is infinite
/// (a positional light with k0 = 0 has no finite maximum) or `maximum` is not finite and > 0.
/// The factor is shrunk by a few ulps when rounding would leave the bound just above `maximum`.
template <Colour C, LightSet Lights>
material<C> adjust_material(const material<C>& m, const Lights& lights, typename C::value_type maximum = 1) {
    using T = typename C::value_type;
    detail::require(maximum > 0 && maximum <= std::numeric_limits<T>::max(), "adjust_material",
                    "maximum must be finite and > 0");
    const C bound = max_intensity(m, lights);
    const T top = peak(bound);
    detail::require(top <= std::numeric_limits<T>::max(), "adjust_material",
                    "the light set has no finite maximum intensity (a positional light with k0 = 0)");
    if (!(top > maximum)) return m;
    T s = maximum / top;
    auto scaled = [&](C c) {
        for (std::size_t i = 0; i < C::lit_channels; ++i) c[i] = c[i] * s;
        return c;
    };
    auto make = [&] {
        return material<C>(scaled(m.ambient()), scaled(m.diffuse()), scaled(m.specular()), m.shininess(),
                           scaled(m.emission()));
    };
    material<C> result = make();
    // Rounding in the products and sums can leave the bound an ulp or so above `maximum`.
    const T first = s;
    for (T shrink = std::numeric_limits<T>::epsilon(); peak(max_intensity(result, lights)) > maximum; shrink *= 2) {
        s = shrink < T(1) ? first * (T(1) - shrink) : T(0);
        result = make();
    }
    return result;
}

} // namespace illum
