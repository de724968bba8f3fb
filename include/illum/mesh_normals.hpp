// Face and vertex normals of triangle meshes: geometric face normals, vertex normals averaged
// over the faces sharing a vertex (uniform, area or angle weighting policies), faceted meshes
// for flat shading, and splitting vertices along creases so sharp edges stay sharp.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"
#include "mesh.hpp"

namespace illum {

/// Unit geometric normal of the triangle (a, b, c) by the right-hand rule, so a triangle wound
/// counter-clockwise seen from the viewer faces the viewer: n = (b - a) x (c - a) / |...|.
/// Computed in double for float inputs. A degenerate triangle (the sine of its angle at a below
/// 16 machine epsilons of T, i.e. collinear or coincident points) or a non-finite cross product
/// gives the zero vector, never NaN.
template <class T, glm::qualifier Q>
glm::vec<3, T, Q> face_normal(const glm::vec<3, T, Q>& a, const glm::vec<3, T, Q>& b, const glm::vec<3, T, Q>& c) noexcept {
    using W = std::conditional_t<(sizeof(T) < sizeof(double)), double, T>;
    const glm::vec<3, W, Q> e1 = glm::vec<3, W, Q>(b) - glm::vec<3, W, Q>(a);
    const glm::vec<3, W, Q> e2 = glm::vec<3, W, Q>(c) - glm::vec<3, W, Q>(a);
    const glm::vec<3, W, Q> n = glm::cross(e1, e2);
    const W length = glm::length(n);
    const W limit = W(16) * W(std::numeric_limits<T>::epsilon()) * glm::length(e1) * glm::length(e2);
    if (!(length > limit) || !detail::is_finite(length)) return glm::vec<3, T, Q>(T(0));
    return glm::vec<3, T, Q>(n / length);
}

/// A vertex-normal weighting policy: the weight w >= 0 of one face's unit normal in the sum
/// N_v = normalize(sum_f w_f n_f) at one of its corners. `weight(corner, next, previous, cross)`
/// gets the corner's position, the other two vertices in winding order, and the face's
/// (next - corner) x (previous - corner) = 2 * area * n_f (all in double).
template <class W>
concept NormalWeighting = requires(const glm::dvec3& p) {
    { W::weight(p, p, p, p) } -> std::convertible_to<double>;
};

/// The seed's rule (Gouraud): the plain average of the unit normals of the faces sharing the
/// vertex, w_f = 1.
struct uniform_weighting {
    static constexpr double weight(const glm::dvec3&, const glm::dvec3&, const glm::dvec3&, const glm::dvec3&) noexcept {
        return 1.0;
    }
};

/// Area weighting: w_f = area of face f = |cross| / 2, so large faces dominate (equivalent to
/// summing unnormalised cross products).
struct area_weighting {
    static double weight(const glm::dvec3&, const glm::dvec3&, const glm::dvec3&, const glm::dvec3& cross) noexcept {
        return 0.5 * glm::length(cross);
    }
};

/// Angle weighting (Thurmer and Wuthrich): w_f = the interior angle of face f at the vertex,
/// in radians, atan2(|e1 x e2|, e1 . e2); independent of how the surrounding faces are split.
struct angle_weighting {
    static double weight(const glm::dvec3& corner, const glm::dvec3& next, const glm::dvec3& previous,
                         const glm::dvec3&) noexcept {
        const glm::dvec3 e1 = next - corner, e2 = previous - corner;
        return std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
    }
};

/// The normal given to a vertex that no non-degenerate triangle references: +Z.
inline constexpr glm::vec3 fallback_normal{0.0f, 0.0f, 1.0f};

namespace detail {

/// Per-face geometry in double: unit normal (zero when degenerate) and the cross product.
struct face_geometry {
    glm::dvec3 normal;
    glm::dvec3 cross;
    bool degenerate;
};

inline std::vector<face_geometry> compute_face_geometry(const mesh& m) {
    std::vector<face_geometry> faces(m.triangle_count());
    for (std::size_t t = 0; t < faces.size(); ++t) {
        const glm::dvec3 a = to_dvec(m.positions[m.indices[3 * t]]);
        const glm::dvec3 b = to_dvec(m.positions[m.indices[3 * t + 1]]);
        const glm::dvec3 c = to_dvec(m.positions[m.indices[3 * t + 2]]);
        const glm::dvec3 n = face_normal(a, b, c);
        faces[t] = {n, glm::cross(b - a, c - a), n == glm::dvec3(0.0)};
    }
    return faces;
}

/// Weighted sum of unit face normals over a set of corners (corner id = 3 * triangle + k),
/// normalised; when it cancels (|sum| <= 1e-9 * sum of weights) or no corner has a
/// non-degenerate face, the normal of the heaviest face, else `fallback_normal`.
template <NormalWeighting W, class Corners>
glm::vec3 blend_normals(const mesh& m, const std::vector<face_geometry>& faces, const Corners& corners) {
    glm::dvec3 sum(0.0);
    double total = 0, heaviest = -1;
    glm::dvec3 heaviest_normal(fallback_normal);
    for (std::size_t corner : corners) {
        const std::size_t t = corner / 3, k = corner % 3;
        const face_geometry& f = faces[t];
        if (f.degenerate) continue;
        const glm::dvec3 p = to_dvec(m.positions[m.indices[3 * t + k]]);
        const glm::dvec3 next = to_dvec(m.positions[m.indices[3 * t + (k + 1) % 3]]);
        const glm::dvec3 previous = to_dvec(m.positions[m.indices[3 * t + (k + 2) % 3]]);
        const double w = double(W::weight(p, next, previous, f.cross));
        if (!(w >= 0.0) || !is_finite(w)) continue;
        sum += w * f.normal;
        total += w;
        if (w > heaviest) {
            heaviest = w;
            heaviest_normal = f.normal;
        }
    }
    const double length = glm::length(sum);
    if (total > 0.0 && length > 1e-9 * total) return glm::vec3(sum / length);
    return glm::vec3(heaviest_normal);
}

/// Corners of every vertex in CSR form: corners of vertex v are ids[offsets[v] .. offsets[v+1]).
struct vertex_corners {
    std::vector<std::size_t> offsets;
    std::vector<std::size_t> ids;
    struct range {
        const std::size_t* first;
        const std::size_t* last;
        const std::size_t* begin() const noexcept { return first; }
        const std::size_t* end() const noexcept { return last; }
    };
    range of(std::size_t v) const noexcept { return {ids.data() + offsets[v], ids.data() + offsets[v + 1]}; }
};

inline vertex_corners build_vertex_corners(const mesh& m) {
    vertex_corners vc;
    vc.offsets.assign(m.positions.size() + 1, 0);
    for (std::uint32_t i : m.indices) ++vc.offsets[i + 1];
    std::partial_sum(vc.offsets.begin(), vc.offsets.end(), vc.offsets.begin());
    vc.ids.resize(m.indices.size());
    std::vector<std::size_t> fill(vc.offsets.begin(), vc.offsets.end() - 1);
    for (std::size_t corner = 0; corner < m.indices.size(); ++corner) vc.ids[fill[m.indices[corner]]++] = corner;
    return vc;
}

} // namespace detail

/// Unit geometric normal of every triangle (face_normal of its three positions); the zero
/// vector for a degenerate triangle.
inline std::vector<glm::vec3> face_normals(const mesh& m) {
    m.validate();
    std::vector<glm::vec3> normals(m.triangle_count());
    for (std::size_t t = 0; t < normals.size(); ++t)
        normals[t] = face_normal(m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                 m.positions[m.indices[3 * t + 2]]);
    return normals;
}

/// Vertex normals by averaging the normals of the faces that share each vertex (the seed's
/// Gouraud step): N_v = normalize(sum_f w_f n_f) with the weights of the policy W
/// (uniform_weighting = the seed's plain average, area_weighting, angle_weighting).
/// Degenerate faces contribute nothing. A vertex whose face normals cancel keeps the normal of
/// its heaviest face; a vertex without a non-degenerate face gets fallback_normal (+Z). Every
/// result is unit length and finite.
template <NormalWeighting W = uniform_weighting>
std::vector<glm::vec3> vertex_normals(const mesh& m, W = {}) {
    m.validate();
    const auto faces = detail::compute_face_geometry(m);
    const auto corners = detail::build_vertex_corners(m);
    std::vector<glm::vec3> normals(m.positions.size());
    for (std::size_t v = 0; v < normals.size(); ++v) normals[v] = detail::blend_normals<W>(m, faces, corners.of(v));
    return normals;
}

/// The mesh with its normals replaced by vertex_normals<W>(m).
template <NormalWeighting W = uniform_weighting>
mesh with_vertex_normals(mesh m, W weighting = {}) {
    m.normals = vertex_normals(m, weighting);
    return m;
}

/// Flat (faceted) shading data, the seed's constant shading: every triangle gets three vertices
/// of its own carrying its face normal, so any interpolation reproduces one normal per polygon
/// (GL's flat shade model without relying on the provoking vertex). 3F vertices, triangle t
/// uses 3t, 3t+1, 3t+2 in its original winding; a degenerate triangle gets fallback_normal.
inline mesh facet_mesh(const mesh& m) {
    m.validate();
    const auto normals = face_normals(m);
    mesh result;
    result.positions.reserve(m.indices.size());
    result.normals.reserve(m.indices.size());
    result.indices.reserve(m.indices.size());
    for (std::size_t corner = 0; corner < m.indices.size(); ++corner) {
        const glm::vec3 n = normals[corner / 3];
        result.positions.push_back(m.positions[m.indices[corner]]);
        result.normals.push_back(n == glm::vec3(0.0f) ? fallback_normal : n);
        result.indices.push_back(std::uint32_t(corner));
    }
    return result;
}

/// Splits vertices along creases (the seed's "unrepresentative vertex normals" remedy).
/// Around each vertex, two triangles sharing an edge through it belong to the same smoothing
/// group when the angle between their face normals is <= crease_angle (n_f . n_g >=
/// cos(crease_angle)); groups are the connected sets under that relation. Each group becomes
/// its own vertex (same position) whose normal is the W-weighted average over the group, so a
/// cube keeps its 90-degree edges (crease 30 degrees: 24 vertices) while a tessellated sphere
/// stays smooth. Degenerate triangles join no group and use the vertex's first group; vertices
/// no triangle references are kept with fallback_normal. Vertices are emitted in the input
/// order, a vertex's groups in the order of their first corner.
/// Rules (invalid_parameter): crease_angle in [0, pi] radians; the mesh valid.
template <NormalWeighting W = uniform_weighting>
mesh split_creases(const mesh& m, double crease_angle, W = {}) {
    m.validate();
    detail::require(crease_angle >= 0.0 && crease_angle <= 3.14159265358979323846, "split_creases",
                    "crease_angle must be in [0, pi] radians");
    const double min_cos = std::cos(crease_angle);
    const auto faces = detail::compute_face_geometry(m);
    const auto corners = detail::build_vertex_corners(m);
    mesh result;
    result.positions.reserve(m.positions.size());
    result.normals.reserve(m.positions.size());
    result.indices.resize(m.indices.size());
    // per vertex: union-find over its k incident corners (k is small: O(k^2) pair tests)
    std::vector<std::size_t> local, parent, members;
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        local.assign(corners.of(v).begin(), corners.of(v).end());
        const std::size_t k = local.size();
        parent.resize(k);
        for (std::size_t i = 0; i < k; ++i) parent[i] = i;
        for (std::size_t i = 0; i < k; ++i) {
            const std::size_t f = local[i] / 3, fi = local[i] % 3;
            if (faces[f].degenerate) continue;
            const std::uint32_t f_next = m.indices[3 * f + (fi + 1) % 3], f_prev = m.indices[3 * f + (fi + 2) % 3];
            for (std::size_t j = i + 1; j < k; ++j) {
                const std::size_t g = local[j] / 3, gj = local[j] % 3;
                if (faces[g].degenerate || g == f) continue;
                const std::uint32_t g_next = m.indices[3 * g + (gj + 1) % 3], g_prev = m.indices[3 * g + (gj + 2) % 3];
                // an edge (v, w) in common: w among both triangles' other two vertices
                const bool share = f_next == g_next || f_next == g_prev || f_prev == g_next || f_prev == g_prev;
                if (!share || glm::dot(faces[f].normal, faces[g].normal) < min_cos) continue;
                const std::size_t a = find(i), b = find(j);
                if (a != b) parent[a < b ? b : a] = a < b ? a : b;
            }
        }
        // groups in order of their first corner; roots are the smallest member, so a root
        // is met before any other member
        const auto first_index = std::uint32_t(result.positions.size());
        bool any = false;
        for (std::size_t i = 0; i < k; ++i) {
            if (faces[local[i] / 3].degenerate || find(i) != i) continue;
            any = true;
            members.clear();
            for (std::size_t j = i; j < k; ++j)
                if (!faces[local[j] / 3].degenerate && find(j) == i) members.push_back(local[j]);
            const auto index = std::uint32_t(result.positions.size());
            result.positions.push_back(m.positions[v]);
            result.normals.push_back(detail::blend_normals<W>(m, faces, members));
            for (std::size_t corner : members) result.indices[corner] = index;
        }
        if (!any) { // no usable face: one vertex, fallback normal
            result.positions.push_back(m.positions[v]);
            result.normals.push_back(detail::blend_normals<W>(m, faces, local));
        }
        for (std::size_t corner : local)
            if (faces[corner / 3].degenerate) result.indices[corner] = first_index;
    }
    return result;
}

} // namespace illum
