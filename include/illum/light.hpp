// Light sources: ambient, directional (at infinity), point (attenuated) and spot (cone and
// exponent), each its own type, and the Light concept the equation is written against.
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "color.hpp"
#include "error.hpp"
#include "math.hpp"
#include "vec.hpp"

namespace illum {

/// What a directional light delivers at a surface point: the unit light vector L (from the
/// surface TO the light, seed item 1) and the product att * spot of OpenGL's equation.
template <class S>
struct incidence {
    vec3<S> light_vector;
    S factor;
};

/// Distance attenuation 1 / (k0 + k1 d + k2 d^2) (OpenGL 2.14.1). Each k >= 0 and finite,
/// not all zero. The denominator is floored at 1e-30 so a light at the shaded point with
/// k0 = 0 gives a large finite factor, not Inf. A term k d or k d^2 that is NaN (k = 0 times
/// an infinite distance, or a NaN distance) counts as 0, so an overflowing distance gives
/// the limit 1/k0 (or 0 when k1 or k2 > 0), not the floor. The coefficients are read through
/// constant(), linear() and quadratic(): once checked they cannot be changed.
class attenuation {
public:
    constexpr attenuation() = default;
    constexpr attenuation(float k0, float k1, float k2) : attenuation(k0, k1, k2, zero_allowed{}) {
        detail::require(k0 + k1 + k2 > 0, "attenuation", "k0, k1 and k2 must not all be zero");
    }
    /// OpenGL's rule (glLight): each k finite and >= 0, all three zero allowed, where GL divides
    /// by zero; here the factor is then the floor's 1e30 at every distance (the GL facade).
    static constexpr attenuation allowing_all_zero(float k0, float k1, float k2) {
        return attenuation(k0, k1, k2, zero_allowed{});
    }
    constexpr float constant() const noexcept { return constant_; }
    constexpr float linear() const noexcept { return linear_; }
    constexpr float quadratic() const noexcept { return quadratic_; }
    /// True when the factor is 1 everywhere (k0 = 1, k1 = k2 = 0).
    constexpr bool is_none() const noexcept { return constant_ == 1 && linear_ == 0 && quadratic_ == 0; }

    /// Not ILLUM_ALWAYS_INLINE: forced into point_light::incident as well, GCC 12 at -O3
    /// computed wrong lanes for fixed_size_simd<float, 8> at the default ISA (simd_test's
    /// "fixed_size_simd<float, 8> shader equals the scalar shader", Phong with point lights;
    /// right at -O2 and with either function left to the inliner).
    template <class S>
    constexpr S operator()(S distance) const noexcept {
        using E = element_t<S>;
        const S denom = S(E(constant_)) + positive_part(S(E(linear_)) * distance) +
                        positive_part(S(E(quadratic_)) * (distance * distance));
        return S(E(1)) / max(denom, S(E(1e-30)));
    }

private:
    struct zero_allowed {};
    constexpr attenuation(float k0, float k1, float k2, zero_allowed) : constant_(k0), linear_(k1), quadratic_(k2) {
        detail::require_non_negative(k0, "attenuation", "constant (k0) must be finite and >= 0");
        detail::require_non_negative(k1, "attenuation", "linear (k1) must be finite and >= 0");
        detail::require_non_negative(k2, "attenuation", "quadratic (k2) must be finite and >= 0");
    }
    float constant_ = 1, linear_ = 0, quadratic_ = 0;
};

namespace detail {
template <Colour C>
constexpr void check_intensity(const C& col, const char* where) {
    for (std::size_t i = 0; i < C::channels; ++i)
        if (!(col[i] >= 0) || !(col[i] <= std::numeric_limits<typename C::value_type>::max()))
            fail(where, "intensity channels must be finite and >= 0");
}
template <class T>
constexpr void check_point(const glm::vec<3, T>& p, const char* where, const char* what) {
    if (!is_finite(p.x) || !is_finite(p.y) || !is_finite(p.z)) fail(where, what);
}

/// The three OpenGL intensities every light carries.
template <Colour C>
struct intensities {
    C ambient = C::gray_level(0), diffuse = C::gray_level(0), specular = C::gray_level(0);
    constexpr void check(const char* where) const {
        check_intensity(ambient, where);
        check_intensity(diffuse, where);
        check_intensity(specular, where);
    }
};
} // namespace detail

/// Uniform ambient light I_a: contributes I_a k_a, nothing directional (seed item 3).
template <Colour C>
struct ambient_light {
    using colour_type = C;
    static constexpr bool directional = false;

    constexpr ambient_light() = default;
    constexpr explicit ambient_light(const C& i_a) : ambient_(i_a) { detail::check_intensity(i_a, "ambient_light"); }

    /// I_a (validated at construction: finite, >= 0).
    constexpr const C& ambient() const noexcept { return ambient_; }

private:
    C ambient_ = C::gray_level(0);
};

/// Light at infinity: L is the same unit vector everywhere, att = spot = 1.
/// `toward_light` points from the scene TO the light (GL's position (x, y, z, 0)).
template <Colour C>
struct directional_light {
    using colour_type = C;
    static constexpr bool directional = true;
    static constexpr bool at_infinity = true;
    static constexpr bool constant_direction = true;

    /// I_a, I_d, I_s (validated at construction: finite, >= 0).
    constexpr const C& ambient() const noexcept { return ambient_; }
    constexpr const C& diffuse() const noexcept { return diffuse_; }
    constexpr const C& specular() const noexcept { return specular_; }

    constexpr directional_light(const glm::vec3& toward_light, const C& i_a, const C& i_d, const C& i_s)
        : ambient_(i_a), diffuse_(i_d), specular_(i_s) {
        detail::check_point(toward_light, "directional_light", "direction must be finite");
        detail::require(glm::dot(glm::dvec3(toward_light), glm::dvec3(toward_light)) > 0, "directional_light",
                        "direction must have non-zero length");
        direction_ = glm::normalize(glm::dvec3(toward_light));
        detail::intensities<C>{i_a, i_d, i_s}.check("directional_light");
    }
    /// The seed's single-intensity form: I_p for both diffuse and specular, no ambient part.
    constexpr directional_light(const glm::vec3& toward_light, const C& i_p)
        : directional_light(toward_light, C::gray_level(0), i_p, i_p) {}

    constexpr glm::vec3 direction() const noexcept { return direction_; }

    template <class V, class Math = exact_math>
    ILLUM_ALWAYS_INLINE constexpr incidence<scalar_of<V>> incident(const V&, const Math& = {}) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        return {vec3<S>(S(E(direction_.x)), S(E(direction_.y)), S(E(direction_.z))), S(E(1))};
    }

private:
    C ambient_ = C::gray_level(0), diffuse_ = C::gray_level(0), specular_ = C::gray_level(0);
    glm::vec3 direction_{0, 0, 1};
};

/// Point light at `position`, attenuated by 1 / (k0 + k1 d + k2 d^2).
template <Colour C>
struct point_light {
    using colour_type = C;
    static constexpr bool directional = true;

    /// I_a, I_d, I_s (validated at construction: finite, >= 0).
    constexpr const C& ambient() const noexcept { return ambient_; }
    constexpr const C& diffuse() const noexcept { return diffuse_; }
    constexpr const C& specular() const noexcept { return specular_; }

    constexpr point_light(const glm::vec3& position, const C& i_a, const C& i_d, const C& i_s,
                          attenuation att = {})
        : ambient_(i_a), diffuse_(i_d), specular_(i_s), position_(position), att_(att) {
        detail::check_point(position, "point_light", "position must be finite");
        detail::intensities<C>{i_a, i_d, i_s}.check("point_light");
    }
    /// Single-intensity form (seed): I_p for diffuse and specular, no ambient part.
    constexpr point_light(const glm::vec3& position, const C& i_p, attenuation att = {})
        : point_light(position, C::gray_level(0), i_p, i_p, att) {}

    constexpr glm::vec3 position() const noexcept { return position_; }
    constexpr const attenuation& falloff() const noexcept { return att_; }

    template <class V, class Math = exact_math>
    ILLUM_ALWAYS_INLINE incidence<scalar_of<V>> incident(const V& p, const Math& math = {}) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        const vec3<S> to_light = vec3<S>(S(E(position_.x)), S(E(position_.y)), S(E(position_.z))) - p;
        const vec3<S> l = safe_normalize(to_light, math);
        if (att_.is_none()) return {l, S(E(1))};
        const S d = dot3(l, to_light); // |to_light|, computed without overflow
        return {l, att_(d)};
    }

private:
    C ambient_ = C::gray_level(0), diffuse_ = C::gray_level(0), specular_ = C::gray_level(0);
    glm::vec3 position_;
    attenuation att_;
};

/// Spot light: a point light emitting within a cone about `direction` (from the light
/// outward). spot = (-L . s)^exponent inside the cone (-L . s >= cos cutoff, the base clamped
/// to [0, 1]), 0 outside;
/// cutoff 180 disables the cone (spot = 1, OpenGL). cutoff in [0, 90] or exactly 180
/// degrees; exponent finite and >= 0 (OpenGL limits it to 128; this API does not).
template <Colour C>
struct spot_light {
    using colour_type = C;
    static constexpr bool directional = true;

    /// I_a, I_d, I_s (validated at construction: finite, >= 0).
    constexpr const C& ambient() const noexcept { return ambient_; }
    constexpr const C& diffuse() const noexcept { return diffuse_; }
    constexpr const C& specular() const noexcept { return specular_; }

    constexpr spot_light(const glm::vec3& position, const glm::vec3& direction, float cutoff_degrees,
                         float exponent, const C& i_a, const C& i_d, const C& i_s, attenuation att = {})
        : ambient_(i_a), diffuse_(i_d), specular_(i_s), position_(position), att_(att) {
        detail::check_point(position, "spot_light", "position must be finite");
        detail::check_point(direction, "spot_light", "direction must be finite");
        detail::require(glm::dot(glm::dvec3(direction), glm::dvec3(direction)) > 0, "spot_light",
                        "direction must have non-zero length");
        detail::require((cutoff_degrees >= 0 && cutoff_degrees <= 90) || cutoff_degrees == 180, "spot_light",
                        "cutoff must be in [0, 90] degrees or exactly 180");
        detail::require_non_negative(exponent, "spot_light", "exponent must be finite and >= 0");
        direction_ = glm::normalize(glm::dvec3(direction));
        cutoff_ = cutoff_degrees;
        exponent_ = exponent;
        if (cutoff_degrees == 180) {
            cos_cutoff_ = -2; // every direction is inside; exponent ignored
            effective_exponent_ = 0;
        } else {
            cos_cutoff_ = static_cast<float>(std::cos(double(cutoff_degrees) * std::numbers::pi / 180.0));
            effective_exponent_ = exponent;
        }
        detail::intensities<C>{i_a, i_d, i_s}.check("spot_light");
    }
    /// Single-intensity form (seed): I_p for diffuse and specular.
    constexpr spot_light(const glm::vec3& position, const glm::vec3& direction, float cutoff_degrees,
                         float exponent, const C& i_p, attenuation att = {})
        : spot_light(position, direction, cutoff_degrees, exponent, C::gray_level(0), i_p, i_p, att) {}

    constexpr glm::vec3 position() const noexcept { return position_; }
    constexpr glm::vec3 direction() const noexcept { return direction_; }
    constexpr float cutoff() const noexcept { return cutoff_; }
    constexpr float exponent() const noexcept { return exponent_; }
    constexpr float cos_cutoff() const noexcept { return cos_cutoff_; }
    constexpr const attenuation& falloff() const noexcept { return att_; }

    template <class V, class Math = exact_math>
    ILLUM_ALWAYS_INLINE incidence<scalar_of<V>> incident(const V& p, const Math& math = {}) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        const vec3<S> to_light = vec3<S>(S(E(position_.x)), S(E(position_.y)), S(E(position_.z))) - p;
        const vec3<S> l = safe_normalize(to_light, math);
        const vec3<S> s(S(E(direction_.x)), S(E(direction_.y)), S(E(direction_.z)));
        const S cos_angle = -dot3(l, s);
        const auto inside = S(E(cos_cutoff_)) <= cos_angle;
        const S base = detail::unit_clamp(cos_angle);
        const S spot = select(inside, S(math.pow(base, S(E(effective_exponent_)))), S(E(0)));
        if (att_.is_none()) return {l, spot};
        return {l, spot * att_(dot3(l, to_light))};
    }

private:
    C ambient_ = C::gray_level(0), diffuse_ = C::gray_level(0), specular_ = C::gray_level(0);
    glm::vec3 position_;
    glm::vec3 direction_{0, 0, -1};
    float cutoff_ = 180, exponent_ = 0, cos_cutoff_ = -2, effective_exponent_ = 0;
    attenuation att_;
};

/// True for lights whose att * spot is 1 everywhere (declare `static constexpr bool
/// at_infinity = true`): their ambient term is then folded into the constant part.
template <class L>
inline constexpr bool at_infinity_v = [] {
    if constexpr (requires { L::at_infinity; }) return bool(L::at_infinity);
    else return false;
}();

/// True for lights whose L is the same unit vector at every point (declare `static constexpr
/// bool constant_direction = true`, as directional_light does): with a viewer at infinity the
/// equation then computes a half vector once per draw.
template <class L>
inline constexpr bool constant_direction_v = [] {
    if constexpr (requires { L::constant_direction; }) return bool(L::constant_direction);
    else return false;
}();

/// What the equation needs of any light: its colour type and ambient intensity.
template <class L>
concept LightBase = requires(const L& l) {
    typename L::colour_type;
    { L::directional } -> std::convertible_to<bool>;
    { l.ambient() } -> std::convertible_to<typename L::colour_type>;
};

/// A directional contribution additionally needs diffuse and specular intensities and the
/// incidence (L, att * spot) at a point.
template <class L, class S>
concept DirectionalLightFor = LightBase<L> && requires(const L& l, const vec3<S>& p) {
    { l.diffuse() } -> std::convertible_to<typename L::colour_type>;
    { l.specular() } -> std::convertible_to<typename L::colour_type>;
    { l.incident(p, exact_math{}) } -> std::same_as<incidence<S>>;
};

/// A light source usable by the illumination equation at scalar type S.
template <class L, class S = float>
concept Light = LightBase<L> && (!L::directional || DirectionalLightFor<L, S>);

} // namespace illum
