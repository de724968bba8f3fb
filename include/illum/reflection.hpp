// Reflection models: Lambert, Phong (R.V)^n, Blinn-Phong (N.H)^n and emission-only, and the
// ReflectionModel concept a user-written model satisfies to plug into the equation.
#pragma once

#include <concepts>

#include "math.hpp"
#include "vec.hpp"

namespace illum {

/// A reflection model says which terms of the equation it has and, when it has a specular
/// term, computes the bare power term from unit vectors N (normal), L (to the light) and V
/// (to the viewer). The equation applies k_s, the light's I_s, att * spot and the facing
/// rule f_i (no specular when N.L <= 0); a model only computes the angular factor.
/// Declares which of the equation's terms the model has.
template <class M>
concept DeclaresReflectionTerms = requires {
    { M::reflects_ambient } -> std::convertible_to<bool>;  // I_a k_a terms
    { M::reflects_diffuse } -> std::convertible_to<bool>;  // k_d (N.L) terms
    { M::reflects_specular } -> std::convertible_to<bool>; // k_s (...)^n terms
};

/// Computes the angular specular factor from N, L, V (unit), the shininess and a math policy.
template <class M, class S>
concept ProvidesSpecularTerm = requires(const M& m, const vec3<S>& v, S s, exact_math math) {
    { m.specular_term(v, v, v, s, math) } -> std::convertible_to<S>;
};

/// A model that declares a specular term must provide specular_term().
template <class M, class S>
concept SpecularTermIfDeclared = !M::reflects_specular || ProvidesSpecularTerm<M, S>;

template <class M, class S = float>
concept ReflectionModel = DeclaresReflectionTerms<M> && SpecularTermIfDeclared<M, S>;

/// Optional: a model whose specular factor depends on L and V only through a half vector
/// H = half_vector(L, V) says so by providing both halves of specular_term, so that
/// specular_term(N, L, V) == specular_from_half(N, half_vector(L, V)). The equation then
/// computes H once per draw for lights at infinity seen by a viewer at infinity (L and V are
/// constant there) instead of once per point; the result is the same bits.
template <class M, class S>
concept SplitsHalfVector = ProvidesSpecularTerm<M, S> && requires(const M& m, const vec3<S>& v, S s, exact_math math) {
    { m.half_vector(v, v, math) } -> std::same_as<vec3<S>>;
    { m.specular_from_half(v, v, s, math) } -> std::convertible_to<S>;
};

/// Lambert (seed items 2-3): I = I_a k_a + I_p k_d (N.L), no specular, so no power is ever
/// computed in a Lambert renderer.
struct lambert {
    static constexpr bool reflects_ambient = true;
    static constexpr bool reflects_diffuse = true;
    static constexpr bool reflects_specular = false;
};

/// Phong (1975, seed item 4): specular (R.V)^n with R = 2 (N.L) N - L, R.V clamped to [0, 1]
/// (the domain of MathPolicy::pow: a non-unit normal cannot raise a base above 1 to a huge n).
struct phong {
    static constexpr bool reflects_ambient = true;
    static constexpr bool reflects_diffuse = true;
    static constexpr bool reflects_specular = true;

    template <class V, class Math>
    ILLUM_ALWAYS_INLINE constexpr scalar_of<V> specular_term(const V& normal, const V& light_vector, const V& view_vector,
                                         scalar_of<V> shininess, const Math& math) const noexcept {
        const V reflected = reflect_about(light_vector, normal);
        return math.pow(detail::unit_clamp(dot3(reflected, view_vector)), shininess);
    }
};

/// Blinn-Phong, what OpenGL's fixed function uses: (N.H)^n with H = normalize(L + V), N.H
/// clamped to [0, 1]. Splits into half_vector and specular_from_half (SplitsHalfVector).
struct blinn_phong {
    static constexpr bool reflects_ambient = true;
    static constexpr bool reflects_diffuse = true;
    static constexpr bool reflects_specular = true;

    /// H = normalize(L + V) (0 when L = -V).
    template <class V, class Math>
    ILLUM_ALWAYS_INLINE constexpr V half_vector(const V& light_vector, const V& view_vector, const Math& math) const noexcept {
        return safe_normalize(light_vector + view_vector, math);
    }
    /// (N.H)^n with N.H clamped to [0, 1].
    template <class V, class Math>
    ILLUM_ALWAYS_INLINE constexpr scalar_of<V> specular_from_half(const V& normal, const V& half, scalar_of<V> shininess,
                                              const Math& math) const noexcept {
        return math.pow(detail::unit_clamp(dot3(normal, half)), shininess);
    }
    template <class V, class Math>
    ILLUM_ALWAYS_INLINE constexpr scalar_of<V> specular_term(const V& normal, const V& light_vector, const V& view_vector,
                                         scalar_of<V> shininess, const Math& math) const noexcept {
        return specular_from_half(normal, half_vector(light_vector, view_vector, math), shininess, math);
    }
};

/// Emission only: I = e. No light is evaluated at all.
struct emissive {
    static constexpr bool reflects_ambient = false;
    static constexpr bool reflects_diffuse = false;
    static constexpr bool reflects_specular = false;
};

static_assert(ReflectionModel<lambert> && ReflectionModel<phong> && ReflectionModel<blinn_phong> &&
              ReflectionModel<emissive> && ReflectionModel<blinn_phong, double>);
static_assert(SplitsHalfVector<blinn_phong, float> && SplitsHalfVector<blinn_phong, double> &&
              !SplitsHalfVector<phong, float>);

} // namespace illum
