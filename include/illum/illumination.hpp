// The illumination equation over any set of lights, per colour channel:
//   I = e + sum_i att_i spot_i [I_ai k_a + I_di k_d (N.L_i) + f_i I_si k_s (spec_i)^n]
// (seed items 3-6, OpenGL 2.1 section 2.14.1), with viewers and light sets as policies.
#pragma once

#include <concepts>
#include <cstddef>
#include <limits>
#include <ranges>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "color.hpp"
#include "detail/inline.hpp"
#include "light.hpp"
#include "material.hpp"
#include "math.hpp"
#include "reflection.hpp"
#include "vec.hpp"

namespace illum {

// ---------------------------------------------------------------- viewers

/// Viewer at infinity (OpenGL's default, LOCAL_VIEWER false): V is constant, (0,0,1) in eye
/// space unless given (any finite non-zero direction, normalised here).
class infinite_viewer {
public:
    static constexpr bool local = false;

    constexpr infinite_viewer() = default;
    infinite_viewer(const glm::vec3& direction) {
        detail::check_point(direction, "infinite_viewer", "direction must be finite");
        detail::require(glm::dvec3(direction) != glm::dvec3(0), "infinite_viewer", "direction must have non-zero length");
        direction_ = glm::vec3(glm::normalize(glm::dvec3(direction)));
    }
    /// The unit view vector V.
    constexpr const glm::vec3& direction() const noexcept { return direction_; }

    template <class V, class Math>
    constexpr V view_vector(const V&, const Math&) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        return V(S(E(direction_.x)), S(E(direction_.y)), S(E(direction_.z)));
    }

private:
    glm::vec3 direction_{0, 0, 1};
};

/// Local viewer at `eye` (OpenGL's LOCAL_VIEWER true: the eye at the eye-space origin):
/// V = normalize(eye - P) per shaded point; `eye` must be finite.
class local_viewer {
public:
    static constexpr bool local = true;

    constexpr local_viewer() = default;
    local_viewer(const glm::vec3& eye) : eye_(eye) { detail::check_point(eye, "local_viewer", "eye must be finite"); }
    constexpr const glm::vec3& eye() const noexcept { return eye_; }

    template <class V, class Math>
    constexpr V view_vector(const V& p, const Math& math) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        return safe_normalize(V(S(E(eye_.x)), S(E(eye_.y)), S(E(eye_.z))) - p, math);
    }

private:
    glm::vec3 eye_{0, 0, 0};
};

/// A viewer provides the unit view vector V (surface to eye) at a point.
template <class V, class S = float>
concept Viewer = requires(const V& v, const vec3<S>& p) {
    { V::local } -> std::convertible_to<bool>;
    { v.view_vector(p, exact_math{}) } -> std::same_as<vec3<S>>;
};

// ---------------------------------------------------------------- light sets

namespace detail {
template <class T>
struct is_tuple : std::false_type {};
template <class... Ts>
struct is_tuple<std::tuple<Ts...>> : std::true_type {};

template <class R>
concept light_range = std::ranges::forward_range<R> && Light<std::ranges::range_value_t<R>>;
} // namespace detail

/// One element of a light set: a single light, or a runtime range (span, vector) of one
/// light type.
template <class E>
concept LightSetElement = Light<std::remove_cvref_t<E>> || detail::light_range<std::remove_cvref_t<E>>;

namespace detail {
template <class Tuple>
struct all_light_set_elements : std::false_type {};
template <class... Ts>
struct all_light_set_elements<std::tuple<Ts...>> : std::bool_constant<(LightSetElement<Ts> && ...)> {};
} // namespace detail

/// A light set: a std::tuple of light set elements (a compile-time list of heterogeneous
/// lights, expanded with fold expressions), or a runtime range of one light type.
template <class T>
concept LightSet = detail::all_light_set_elements<std::remove_cvref_t<T>>::value ||
                   detail::light_range<std::remove_cvref_t<T>>;

/// A light bound to a material: the colour products k * I computed once per draw, and for a
/// light of constant direction seen from a viewer at infinity under a model that splits its
/// half vector (SplitsHalfVector), that half vector H (else unused, 0).
template <class L, class C>
struct bound_light {
    L light;
    C ambient, diffuse, specular; // a_cm * a_cli, d_cm * d_cli, s_cm * s_cli
    glm::vec<3, typename C::value_type> half{0, 0, 0};
};

namespace detail {
/// k * I per channel, saturated at the largest finite value: an overflowing product would be
/// Inf, and Inf times a zero weight (N.L <= 0) is NaN.
template <class C>
constexpr C finite_product(const C& k, const C& intensity) noexcept {
    using T = typename C::value_type;
    C r = k * intensity;
    for (std::size_t i = 0; i < C::channels; ++i)
        r[i] = r[i] < std::numeric_limits<T>::max() ? r[i] : std::numeric_limits<T>::max();
    return r;
}

template <class C, class L>
bound_light<L, C> bind_light(const L& l, const material<C>& m) {
    static_assert(std::is_same_v<typename L::colour_type, C>,
                  "a light's colour type must match the material's colour type");
    if constexpr (L::directional)
        return {l, finite_product(l.ambient(), m.ambient()), finite_product(l.diffuse(), m.diffuse()),
                finite_product(l.specular(), m.specular())};
    else
        return {l, finite_product(l.ambient(), m.ambient()), C::zero(), C::zero()};
}

template <class C, class E>
auto bind_element(const E& e, const material<C>& m) {
    if constexpr (Light<E>) {
        return bind_light(e, m);
    } else {
        using L = std::ranges::range_value_t<E>;
        std::vector<bound_light<L, C>> out;
        for (const auto& l : e) out.push_back(bind_light(l, m));
        return out;
    }
}

/// Whether shading with model M, viewer W at compute element type E uses bound_light::half of
/// light type L: L constant, V constant, M splits H, and E the colour's own precision (so the
/// per-draw H is the bits the per-point computation would give).
template <class L, class C, class M, class W, class E>
inline constexpr bool uses_bound_half = M::reflects_specular && constant_direction_v<L> && !W::local &&
                                        std::is_same_v<E, typename C::value_type> &&
                                        SplitsHalfVector<M, typename C::value_type>;

template <class M, class W, class Math, class L, class C>
void bind_half(bound_light<L, C>& b, const M& model, const W& viewer, const Math& math) {
    using T = typename C::value_type;
    if constexpr (uses_bound_half<L, C, M, W, T>) {
        const vec3<T> origin{};
        b.half = model.half_vector(b.light.incident(origin, math).light_vector, viewer.view_vector(origin, math), math);
    }
}
template <class M, class W, class Math, class L, class C>
void bind_half(std::vector<bound_light<L, C>>& v, const M& model, const W& viewer, const Math& math) {
    for (auto& b : v) bind_half(b, model, viewer, math);
}

template <class C, class Set>
auto bind_set(const Set& set, const material<C>& m) {
    if constexpr (is_tuple<Set>::value)
        return std::apply([&](const auto&... e) { return std::make_tuple(bind_element(e, m)...); }, set);
    else
        return std::make_tuple(bind_element(set, m));
}
} // namespace detail

// ---------------------------------------------------------------- the equation

/// The two sums OpenGL keeps apart with SEPARATE_SPECULAR_COLOR: primary (emission, ambient,
/// diffuse) and secondary (specular). With the default SINGLE_COLOR they are added.
template <class C>
struct lit_color {
    C primary, secondary;
    constexpr C sum() const noexcept { return primary + secondary; }
};

/// A material bound to a light set under a reflection model, viewer and math policy: a
/// callable `shader(P, N)` that evaluates the illumination equation at point P with unit
/// normal N (both in the lights' space) and returns HDR colour in compute scalar S.
/// Made by `make_shader`; lights are copied, so the shader owns what it evaluates.
template <Colour C, class Model, class BoundSet, class ViewerT, class Math>
class shader {
public:
    using colour_type = C;
    using value_type = typename C::value_type;
    using model_type = Model;
    using viewer_type = ViewerT;
    using math_type = Math;

    shader(BoundSet bound, const material<C>& m, C constant, Model model, ViewerT viewer, Math math)
        // + zero turns a -0 channel into +0: the sums start at +0 or above (see accumulate)
        : bound_(std::move(bound)), constant_(constant + C::zero()), shininess_(m.shininess()),
          alpha_(m.diffuse()[C::channels - 1]), model_(model), viewer_(viewer), math_(math) {}

    /// Primary and secondary colour at P with unit normal N.
    template <class V>
    lit_color<rebind_color_t<C, scalar_of<V>>> shade_parts(const V& position, const V& normal) const noexcept {
        using S = scalar_of<V>;
        using CS = rebind_color_t<C, S>;
        using E = element_t<S>;
        lit_color<CS> out{color_cast<S>(constant_), CS::zero()};
        if constexpr (Model::reflects_diffuse || Model::reflects_specular || Model::reflects_ambient) {
            V view{};
            if constexpr (Model::reflects_specular) view = viewer_.view_vector(position, math_);
            const S shininess = S(E(shininess_));
            std::apply([&](const auto&... element) { (accumulate(out, element, position, normal, view, shininess), ...); },
                       bound_);
        }
        if constexpr (C::has_alpha) {
            out.primary[C::channels - 1] = S(E(alpha_));
            out.secondary[C::channels - 1] = S(E(0));
        }
        return out;
    }

    /// I at P with unit normal N (primary + secondary), each lit channel at most the largest
    /// finite value: every term is finite (finite_product, the capped attenuation) but their sum
    /// can pass it (intensities near FLT_MAX, a point light 1e-20 from the surface), and an
    /// infinite colour would turn into NaN where interpolation weights it by 0, into black under
    /// divide_by_peak. A NaN stays NaN (min(largest, x) keeps x when the comparison fails).
    template <class V>
    rebind_color_t<C, scalar_of<V>> operator()(const V& position, const V& normal) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        auto parts = shade_parts(position, normal);
        auto sum = parts.primary + parts.secondary;
        const S largest(std::numeric_limits<E>::max());
        for (std::size_t i = 0; i < C::lit_channels; ++i) sum[i] = illum::min(largest, sum[i]);
        if constexpr (C::has_alpha) sum[C::channels - 1] = parts.primary[C::channels - 1];
        return sum;
    }

    /// Sum of the terms that do not depend on the shaded point: e + I_a k_a of ambient lights
    /// and of lights at infinity.
    constexpr const C& constant_term() const noexcept { return constant_; }
    const BoundSet& bound_lights() const noexcept { return bound_; }
    constexpr const Model& model() const noexcept { return model_; }
    constexpr const ViewerT& viewer() const noexcept { return viewer_; }
    constexpr const Math& math() const noexcept { return math_; }

private:
    /// One light's terms. For batches the whole call tree is inlined into this function
    /// (flatten): GCC 12 left the specular term's lambda, and with it the fast pow's chain,
    /// out of line, so one light's chain could not overlap the next one's (kernel_bench's
    /// 16-lane Blinn-Phong fast pow kernel with 8 lights 1.4x faster, docs/kernels.md). Not by
    /// forcing accumulate itself inline into shade_parts: one function holding every light's
    /// pow took 4x longer to compile, and forced for scalars too it was 2.7x slower there.
    template <class V, class CS, class L>
        requires BatchScalar<scalar_of<V>>
    ILLUM_FLATTEN void accumulate(lit_color<CS>& out, const bound_light<L, C>& b, const V& p, const V& n,
                                  const V& view, scalar_of<V> shininess) const noexcept {
        accumulate_light(out, b, p, n, view, shininess);
    }
    template <class V, class CS, class L>
    void accumulate(lit_color<CS>& out, const bound_light<L, C>& b, const V& p, const V& n, const V& view,
                    scalar_of<V> shininess) const noexcept {
        accumulate_light(out, b, p, n, view, shininess);
    }

    template <class V, class CS, class L>
    ILLUM_ALWAYS_INLINE void accumulate_light(lit_color<CS>& out, const bound_light<L, C>& b, const V& p, const V& n,
                                              const V& view, scalar_of<V> shininess) const noexcept {
        using S = scalar_of<V>;
        using E = element_t<S>;
        if constexpr (!L::directional) {
            return; // folded into constant_
        } else {
            const incidence<S> inc = b.light.incident(p, math_);
            const S n_dot_l = dot3(n, inc.light_vector);
            if constexpr (Model::reflects_ambient && !at_infinity_v<L>) add(out.primary, b.ambient, inc.factor);
            // N.L <= 0 (or NaN) at every point (every lane of a batch): the diffuse and specular
            // terms below would add exactly +0 to each sum (their weights are 0 there, factor and
            // k * I are finite and >= 0, and the sums are never -0), so skipping them gives the
            // same bits and saves the specular term (its pow, a point light's half vector).
            if constexpr (Model::reflects_diffuse || Model::reflects_specular)
                if (!any_lane<S>(S(E(0)) < n_dot_l)) return;
            if constexpr (Model::reflects_diffuse) add(out.primary, b.diffuse, inc.factor * positive_part(n_dot_l));
            if constexpr (Model::reflects_specular) {
                const S term = [&]() ILLUM_LAMBDA_INLINE {
                    if constexpr (detail::uses_bound_half<L, C, Model, ViewerT, E>)
                        return S(model_.specular_from_half(n, V(S(E(b.half.x)), S(E(b.half.y)), S(E(b.half.z))),
                                                           shininess, math_));
                    else
                        return S(model_.specular_term(n, inc.light_vector, view, shininess, math_));
                }();
                // f_i: no specular from a light behind the surface (N.L <= 0)
                add(out.secondary, b.specular, select(S(E(0)) < n_dot_l, inc.factor * term, S(E(0))));
            }
        }
    }

    /// A runtime list of one light type: for batches the loop and each light's terms in one
    /// function, so one light's pow chain overlaps the next one's.
    template <class V, class CS, class L>
        requires BatchScalar<scalar_of<V>>
    ILLUM_FLATTEN void accumulate(lit_color<CS>& out, const std::vector<bound_light<L, C>>& lights, const V& p,
                                  const V& n, const V& view, scalar_of<V> shininess) const noexcept {
        for (const auto& b : lights) accumulate_light(out, b, p, n, view, shininess);
    }
    template <class V, class CS, class L>
    void accumulate(lit_color<CS>& out, const std::vector<bound_light<L, C>>& lights, const V& p, const V& n,
                    const V& view, scalar_of<V> shininess) const noexcept {
        for (const auto& b : lights) accumulate(out, b, p, n, view, shininess);
    }

    template <class CS, class S>
    ILLUM_ALWAYS_INLINE static void add(CS& acc, const C& k, const S& weight) noexcept {
        using E = element_t<S>;
        for (std::size_t i = 0; i < C::lit_channels; ++i) acc[i] = acc[i] + weight * S(E(k[i]));
    }

    BoundSet bound_;
    C constant_;
    value_type shininess_;
    value_type alpha_;
    [[no_unique_address]] Model model_;
    [[no_unique_address]] ViewerT viewer_;
    [[no_unique_address]] Math math_;
};

namespace detail {
template <class C, class L>
void add_constant(C& constant, const bound_light<L, C>& b) {
    if constexpr (!L::directional || at_infinity_v<L>) constant += b.ambient;
}
template <class C, class L>
void add_constant(C& constant, const std::vector<bound_light<L, C>>& v) {
    for (const auto& b : v) add_constant(constant, b);
}
} // namespace detail

/// Binds `m` to `lights` (a LightSet) under reflection model `model`, viewer and math policy.
/// Example:
///   auto lights = std::tuple{ambient_light<rgb_f>{rgb_f::gray_level(1)},
///                            directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}};
///   auto shade = make_shader(material<rgb_f>::coefficients(0.2f, 0.4f, 0.f, 0.f), lights, lambert{});
///   rgb_f i = shade(glm::vec3(0), glm::vec3(0, 0, 1)); // 0.2 + 0.4
template <Colour C, class Lights, class Model = blinn_phong, class ViewerT = infinite_viewer, class Math = exact_math>
    requires LightSet<Lights> && ReflectionModel<Model> && Viewer<ViewerT> && MathPolicy<Math>
auto make_shader(const material<C>& m, const Lights& lights, Model model = {}, ViewerT viewer = {}, Math math = {}) {
    auto bound = detail::bind_set(lights, m);
    if constexpr (Model::reflects_specular && !ViewerT::local)
        std::apply([&](auto&... b) { (detail::bind_half(b, model, viewer, math), ...); }, bound);
    C constant = m.emission();
    if constexpr (Model::reflects_ambient)
        std::apply([&](const auto&... b) { (detail::add_constant(constant, b), ...); }, bound);
    using Bound = decltype(bound);
    return shader<C, Model, Bound, ViewerT, Math>(std::move(bound), m, constant, model, viewer, math);
}

/// One-shot evaluation of the equation at a point (binds and shades; for tests and tools).
template <Colour C, class Lights, class Model = blinn_phong, class ViewerT = infinite_viewer, class Math = exact_math>
    requires LightSet<Lights> && ReflectionModel<Model> && Viewer<ViewerT> && MathPolicy<Math>
C illuminate(const material<C>& m, const Lights& lights, const glm::vec<3, typename C::value_type>& position,
             const glm::vec<3, typename C::value_type>& unit_normal, Model model = {}, ViewerT viewer = {},
             Math math = {}) {
    return make_shader(m, lights, model, viewer, math)(position, unit_normal);
}

} // namespace illum
