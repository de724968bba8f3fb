// The seed's shading models as Interpolator policies: flat (one evaluation per triangle), Gouraud (lighting at the vertices, colour interpolated) and Phong (normal interpolated, lighting per pixel).
#pragma once

#include <concepts>
#include <type_traits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "color.hpp"
#include "math.hpp"
#include "raster.hpp"
#include "vec.hpp"

namespace illum {

/// A vertex in eye space (the space the lights are given in): position and unit normal.
struct eye_vertex {
    glm::vec3 position;
    glm::vec3 normal;
};

/// What an interpolator needs of a shader (as made by make_shader): its colour and scalar
/// types, its math policy, and evaluation `shader(P, N) -> colour` at eye-space P with unit N
/// in that scalar.
template <class S>
concept SurfaceShader = requires(const S& s, const glm::vec<3, typename S::value_type>& v) {
    typename S::colour_type;
    typename S::value_type;
    { s(v, v) } -> std::convertible_to<typename S::colour_type>;
    { s.math() };
} && Colour<typename S::colour_type>;

/// Eye-space position and normal carried across a triangle (Phong shading's varying), in the
/// shader's scalar T. Interpolated component-wise (affine combinations).
template <class T>
struct surface_point {
    glm::vec<3, T> position;
    glm::vec<3, T> normal;
    friend constexpr surface_point operator+(const surface_point& a, const surface_point& b) noexcept {
        return {a.position + b.position, a.normal + b.normal};
    }
    friend constexpr surface_point operator*(const surface_point& a, float s) noexcept {
        return {a.position * T(s), a.normal * T(s)};
    }
};

/// The per-triangle state of interpolators that need none.
struct no_triangle_state {};

/// An interpolator (shading model) turns a bound shader and eye-space vertices into pixels:
/// - `varying<Shader>`: what is interpolated across the triangle (a Varying);
/// - `vertex(shader, eye_vertex) -> varying`: once per vertex;
/// - `triangle(shader, primitive<varying>, face_normal) -> state`: once per triangle, with
///   the unit geometric normal of the triangle in eye space;
/// - `fragment(shader, state, varying) -> colour`: once per pixel, from the interpolated varying.
/// Optional: `static constexpr int provoking_slot` (which vertex is the provoking one, default
/// 2 = last, as OpenGL), `static constexpr bool uses_vertex_normals` (default true),
/// `uses_face_normal` (default true; false: triangle() ignores its face_normal, which is then
/// not computed) and `lights_vertices` (default false, see lights_vertices_v).
template <class I, class Shader>
concept Interpolator =
    SurfaceShader<Shader> && requires { typename I::template varying<Shader>; } &&
    Varying<typename I::template varying<Shader>> &&
    requires(const I& i, const Shader& s, const eye_vertex& v,
             const primitive<typename I::template varying<Shader>>& prim, const glm::vec3& face_normal,
             const typename I::template varying<Shader>& interpolated) {
        { i.vertex(s, v) } -> std::same_as<typename I::template varying<Shader>>;
        i.triangle(s, prim, face_normal);
        { i.fragment(s, i.triangle(s, prim, face_normal), interpolated) }
            -> std::convertible_to<typename Shader::colour_type>;
    };

/// The varying type of interpolator I with shader S.
template <class I, class Shader>
using interpolator_varying_t = typename I::template varying<Shader>;

/// The per-triangle state type of interpolator I with shader S.
template <class I, class Shader>
using interpolator_state_t = std::remove_cvref_t<decltype(std::declval<const I&>().triangle(
    std::declval<const Shader&>(), std::declval<const primitive<interpolator_varying_t<I, Shader>>&>(),
    std::declval<const glm::vec3&>()))>;

/// The provoking vertex slot interpolator I asks for (2, the last vertex, unless it declares one).
template <class I>
inline constexpr int provoking_slot_v = [] {
    if constexpr (requires { I::provoking_slot; }) return int(I::provoking_slot);
    else return 2;
}();

/// Whether interpolator I reads vertex normals (true unless it declares otherwise).
template <class I>
inline constexpr bool uses_vertex_normals_v = [] {
    if constexpr (requires { I::uses_vertex_normals; }) return bool(I::uses_vertex_normals);
    else return true;
}();

/// Whether interpolator I reads the face normal triangle() is given (true unless it declares
/// `uses_face_normal = false`): the renderer computes it per triangle only when it is read.
template <class I>
inline constexpr bool uses_face_normal_v = [] {
    if constexpr (requires { I::uses_face_normal; }) return bool(I::uses_face_normal);
    else return true;
}();

/// Whether interpolator I declares `lights_vertices = true`: its varying is the shader's colour
/// and vertex(shader, v) is exactly shader(v.position, v.normal) (Gouraud, flat at a provoking
/// vertex). The renderer may then light a SIMD batch of vertices per shader call (with
/// simd_fragments), bit-identical to one call per vertex.
template <class I>
inline constexpr bool lights_vertices_v = [] {
    if constexpr (requires { I::lights_vertices; }) return bool(I::lights_vertices);
    else return false;
}();

namespace detail {
template <class T>
constexpr glm::vec<3, T> to_vec(const glm::vec3& v) noexcept {
    return glm::vec<3, T>(T(v.x), T(v.y), T(v.z));
}
} // namespace detail

/// Which normal flat shading evaluates the equation with.
enum class flat_normal {
    last_vertex,  ///< the last vertex's position and normal (OpenGL's provoking vertex)
    first_vertex, ///< the first vertex's
    face_normal   ///< the geometric face normal, at the centroid (P0 + P1 + P2) / 3
};

/// Flat (constant) shading, seed item 7: ONE colour per triangle, used for every pixel. With
/// `last_vertex` / `first_vertex` it is the colour of vertex 2 / vertex 0 of the submitted
/// triangle: as in OpenGL, the equation is evaluated at every vertex (vertex() lights it, so
/// a vertex shared by several triangles is lit once, and the vertex stage can be batched, see
/// lights_vertices_v) and the provoking vertex's colour is chosen. With `face_normal` it is
/// evaluated once per triangle with the geometric normal N_f = normalize((P1 - P0) x (P2 - P0))
/// at the centroid (P0 + P1 + P2) / 3.
template <flat_normal Which = flat_normal::last_vertex>
struct flat_shading {
    static constexpr int provoking_slot = Which == flat_normal::first_vertex ? 0 : 2;
    static constexpr bool uses_vertex_normals = Which != flat_normal::face_normal;
    static constexpr bool lights_vertices = Which != flat_normal::face_normal;
    static constexpr bool uses_face_normal = Which == flat_normal::face_normal;

    template <class Shader>
    using varying = std::conditional_t<Which == flat_normal::face_normal, surface_point<typename Shader::value_type>,
                                       typename Shader::colour_type>;

    template <class Shader>
    varying<Shader> vertex(const Shader& shader, const eye_vertex& v) const noexcept {
        using T = typename Shader::value_type;
        if constexpr (Which == flat_normal::face_normal)
            return {detail::to_vec<T>(v.position), detail::to_vec<T>(v.normal)};
        else
            return shader(detail::to_vec<T>(v.position), detail::to_vec<T>(v.normal));
    }
    template <class Shader>
    typename Shader::colour_type triangle(const Shader& shader, const primitive<varying<Shader>>& prim,
                                          const glm::vec3& geometric_normal) const noexcept {
        using T = typename Shader::value_type;
        if constexpr (Which == flat_normal::face_normal) {
            const glm::vec<3, T> centroid =
                (prim.vertices[0]->position + prim.vertices[1]->position + prim.vertices[2]->position) / T(3);
            return shader(centroid, detail::to_vec<T>(geometric_normal));
        } else {
            return *prim.vertices[provoking_slot];
        }
    }
    template <class Shader>
    typename Shader::colour_type fragment(const Shader&, const typename Shader::colour_type& colour,
                                          const varying<Shader>&) const noexcept {
        return colour;
    }
};

/// Gouraud (intensity interpolation) shading, seed item 8: the equation at each vertex
/// (vertex normals), the colours interpolated across the triangle,
/// I_p = I_a + (I_b - I_a)(x_p - x_a)/(x_b - x_a) with I_a, I_b interpolated along the edges
/// (screen_linear), or perspective-correct as OpenGL. A highlight inside a triangle that
/// reaches no vertex is missed.
struct gouraud_shading {
    static constexpr bool lights_vertices = true;
    static constexpr bool uses_face_normal = false;

    template <class Shader>
    using varying = typename Shader::colour_type;

    template <class Shader>
    varying<Shader> vertex(const Shader& shader, const eye_vertex& v) const noexcept {
        using T = typename Shader::value_type;
        return shader(detail::to_vec<T>(v.position), detail::to_vec<T>(v.normal));
    }
    template <class Shader>
    no_triangle_state triangle(const Shader&, const primitive<varying<Shader>>&, const glm::vec3&) const noexcept {
        return {};
    }
    template <class Shader>
    varying<Shader> fragment(const Shader&, no_triangle_state, const varying<Shader>& colour) const noexcept {
        return colour;
    }
};

/// Phong (normal-vector interpolation) shading, seed item 9: position and normal are
/// interpolated, the normal brought back to unit length, N = N_p / |N_p| (unless the math
/// policy has renormalize == false; a zero interpolated normal gives N = 0: only the
/// ambient and emission terms), and the equation evaluated per pixel.
struct phong_shading {
    static constexpr bool uses_face_normal = false;

    template <class Shader>
    using varying = surface_point<typename Shader::value_type>;

    template <class Shader>
    varying<Shader> vertex(const Shader&, const eye_vertex& v) const noexcept {
        using T = typename Shader::value_type;
        return {detail::to_vec<T>(v.position), detail::to_vec<T>(v.normal)};
    }
    template <class Shader>
    no_triangle_state triangle(const Shader&, const primitive<varying<Shader>>&, const glm::vec3&) const noexcept {
        return {};
    }
    template <class Shader>
    typename Shader::colour_type fragment(const Shader& shader, no_triangle_state,
                                          const varying<Shader>& point) const noexcept {
        using M = std::remove_cvref_t<decltype(shader.math())>;
        if constexpr (M::renormalize)
            return shader(point.position, safe_normalize(point.normal, shader.math()));
        else
            return shader(point.position, point.normal);
    }
};

/// A raster program (see raster.hpp) running interpolator I with a bound shader for one
/// triangle whose unit eye-space face normal is `face_normal`.
template <class I, class Shader>
    requires Interpolator<I, Shader>
struct interpolator_program {
    using varying = interpolator_varying_t<I, Shader>;
    using triangle_state = interpolator_state_t<I, Shader>;
    using colour_type = typename Shader::colour_type;

    const I* interpolator;
    const Shader* shader;
    glm::vec3 face_normal;

    triangle_state setup(const primitive<varying>& prim) const noexcept {
        return interpolator->triangle(*shader, prim, face_normal);
    }
    colour_type fragment(const triangle_state& state, const varying& v) const noexcept {
        return interpolator->fragment(*shader, state, v);
    }
};

} // namespace illum
