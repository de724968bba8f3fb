// Subdivision that cures polygonal silhouettes: midpoint subdivision (optionally projected onto
// a sphere), view-dependent refinement along the silhouette only, and Loop subdivision, all
// with shared, deduplicated edge vertices (no T-junctions).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"
#include "mesh.hpp"
#include "mesh_normals.hpp"

namespace illum {

/// Where midpoint subdivision puts its vertices: `project(p)` maps a new or old vertex
/// position (double) to its final position; when `sets_normals` is true, `normal(p)` gives the
/// exact unit normal at a projected position.
template <class P>
concept SubdivisionProjection = requires(const P& projection, const glm::dvec3& p) {
    { projection.project(p) } -> std::convertible_to<glm::dvec3>;
    { projection.normal(p) } -> std::convertible_to<glm::dvec3>;
    { P::sets_normals } -> std::convertible_to<bool>;
};

/// Plain midpoint subdivision: vertices stay where they are, edge points are the midpoints.
struct no_projection {
    static constexpr bool sets_normals = false;
    static constexpr glm::dvec3 project(const glm::dvec3& p) noexcept { return p; }
    static constexpr glm::dvec3 normal(const glm::dvec3&) noexcept { return {0.0, 0.0, 1.0}; }
};

/// Projection onto the sphere |p - center| = radius: p' = center + radius (p - center) / |p - center|,
/// with the radial unit normal (p' - center) / radius. A point exactly at the centre goes to
/// center + (0, 0, radius) (the direction is undefined there; never NaN).
/// Rules (invalid_parameter): center finite, radius finite and > 0.
class sphere_projection {
public:
    static constexpr bool sets_normals = true;

    /// The unit sphere at the origin.
    sphere_projection() = default;
    sphere_projection(const glm::vec3& center_, float radius_) : center(detail::to_dvec(center_)), radius(radius_) {
        detail::require(detail::is_finite(center_.x) && detail::is_finite(center_.y) && detail::is_finite(center_.z),
                        "sphere_projection", "center must be finite");
        detail::require(detail::is_finite(radius_) && radius_ > 0.0f, "sphere_projection",
                        "radius must be finite and > 0");
        // every point of the sphere within float's range (its positions are stored as float)
        const double reach = std::max({std::abs(center.x), std::abs(center.y), std::abs(center.z)}) + radius;
        detail::require(reach <= double(std::numeric_limits<float>::max()), "sphere_projection",
                        "the sphere must lie within float's range (|center| + radius <= FLT_MAX on each axis)");
    }
    glm::dvec3 normal(const glm::dvec3& p) const noexcept {
        const glm::dvec3 d = p - center;
        const double length = glm::length(d);
        return length > 0.0 && detail::is_finite(length) ? d / length : glm::dvec3(0.0, 0.0, 1.0);
    }
    glm::dvec3 project(const glm::dvec3& p) const noexcept { return center + radius * normal(p); }

private:
    glm::dvec3 center{0.0};
    double radius = 1.0;
};

namespace detail {

/// Edge structure shared by the 1-to-4 split schemes: distinct undirected edges in increasing
/// key order, the corners using each edge, and each corner's edge (corner c = 3t + k is the
/// edge from vertex k to vertex k+1 of triangle t).
struct edge_table {
    std::vector<std::uint64_t> keys;
    std::vector<std::size_t> use_offsets; // uses of edge e: use_corners[use_offsets[e] .. use_offsets[e+1])
    std::vector<std::size_t> use_corners;
    std::vector<std::uint32_t> corner_edge;

    std::uint32_t first(std::size_t e) const noexcept { return std::uint32_t(keys[e] >> 32); }
    std::uint32_t second(std::size_t e) const noexcept { return std::uint32_t(keys[e] & 0xffffffffu); }
    std::size_t uses(std::size_t e) const noexcept { return use_offsets[e + 1] - use_offsets[e]; }
};

inline edge_table build_edge_table(const mesh& m) {
    std::vector<std::pair<std::uint64_t, std::size_t>> uses;
    uses.reserve(m.indices.size());
    for (std::size_t corner = 0; corner < m.indices.size(); ++corner) {
        const std::size_t t = corner / 3, k = corner % 3;
        uses.emplace_back(edge_key(m.indices[corner], m.indices[3 * t + (k + 1) % 3]), corner);
    }
    std::sort(uses.begin(), uses.end());
    edge_table table;
    table.corner_edge.resize(m.indices.size());
    table.use_corners.reserve(uses.size());
    for (std::size_t i = 0; i < uses.size(); ++i) {
        if (i == 0 || uses[i].first != uses[i - 1].first) {
            table.keys.push_back(uses[i].first);
            table.use_offsets.push_back(i);
        }
        table.use_corners.push_back(uses[i].second);
        table.corner_edge[uses[i].second] = std::uint32_t(table.keys.size() - 1);
    }
    table.use_offsets.push_back(uses.size());
    return table;
}

/// Checks what a projection gave: every position and normal finite in float (a user's
/// projection, or points near float's limits).
inline void require_projected_finite(const mesh& m, const char* where) {
    const auto finite = [](const glm::vec3& v) { return is_finite(v.x) && is_finite(v.y) && is_finite(v.z); };
    for (const glm::vec3& p : m.positions)
        require(finite(p), where, "the projection gave a position that is not finite in float");
    for (const glm::vec3& n : m.normals) require(finite(n), where, "the projection gave a normal that is not finite");
}

/// Checks that `levels` 1-to-4 splits keep every index and count within 32 bits.
inline void require_subdivision_fits(const mesh& m, std::uint32_t levels, const char* where) {
    detail::require(levels <= 12, where, "levels must be <= 12");
    double indices = double(m.indices.size()), vertices = double(m.positions.size());
    for (std::uint32_t l = 0; l < levels; ++l) {
        vertices += indices; // V + E <= V + 3F
        indices *= 4.0;
    }
    detail::require(indices < 4294967295.0 && vertices < 4294967295.0, where,
                    "levels: the subdivided mesh would exceed 2^32 - 1 indices or vertices");
}

/// The 1-to-4 split of triangle (a, b, c) with edge vertices ab, bc, ca:
/// (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca); keeps the winding.
inline void split_indices(const mesh& m, const edge_table& edges, std::uint32_t first_edge_vertex,
                          std::vector<std::uint32_t>& out) {
    out.clear();
    out.reserve(4 * m.indices.size());
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        const std::uint32_t ab = first_edge_vertex + edges.corner_edge[3 * t];
        const std::uint32_t bc = first_edge_vertex + edges.corner_edge[3 * t + 1];
        const std::uint32_t ca = first_edge_vertex + edges.corner_edge[3 * t + 2];
        for (std::uint32_t i : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) out.push_back(i);
    }
}

inline glm::dvec3 third_vertex(const mesh& m, std::size_t corner) noexcept {
    const std::size_t t = corner / 3, k = corner % 3;
    return to_dvec(m.positions[m.indices[3 * t + (k + 2) % 3]]);
}

} // namespace detail

/// Midpoint subdivision, `levels` times: every triangle becomes 4 through its edge midpoints
/// (see the split below), and each edge's midpoint is created once and shared by both
/// triangles on the edge, so a closed mesh stays closed with no T-junctions (the seed's
/// shared-vertex problem): V' = V + E, F' = 4 F per level. The original vertices keep their
/// indices; midpoints follow in increasing order of (smaller, larger) endpoint index.
/// Every vertex then goes through `projection` (sphere_projection gives an icosphere from an
/// icosahedron and radial normals). Normals: set by the projection when it sets them, else
/// midpoint normals are normalize(n_a + n_b) (n_a if they cancel) when the input has normals,
/// else none. Rules (invalid_parameter): mesh valid; levels <= 12 and the result within 32-bit
/// indices.
template <SubdivisionProjection P = no_projection>
mesh midpoint_subdivide(const mesh& input, std::uint32_t levels = 1, const P& projection = {}) {
    input.validate();
    detail::require_subdivision_fits(input, levels, "midpoint_subdivide");
    mesh m = input;
    std::vector<std::uint32_t> indices;
    for (std::uint32_t level = 0; level < levels; ++level) {
        const detail::edge_table edges = detail::build_edge_table(m);
        const auto first_edge_vertex = std::uint32_t(m.positions.size());
        for (std::size_t e = 0; e < edges.keys.size(); ++e) {
            const std::uint32_t a = edges.first(e), b = edges.second(e);
            m.positions.push_back(glm::vec3(0.5 * (detail::to_dvec(m.positions[a]) + detail::to_dvec(m.positions[b]))));
            if (!m.normals.empty()) {
                const glm::dvec3 sum = detail::to_dvec(m.normals[a]) + detail::to_dvec(m.normals[b]);
                const double length = glm::length(sum);
                m.normals.push_back(length > 1e-12 ? glm::vec3(sum / length) : m.normals[a]);
            }
        }
        detail::split_indices(m, edges, first_edge_vertex, indices);
        m.indices.swap(indices);
    }
    if constexpr (!std::is_same_v<P, no_projection>) {
        for (auto& p : m.positions) p = glm::vec3(projection.project(detail::to_dvec(p)));
        if constexpr (P::sets_normals) {
            m.normals.resize(m.positions.size());
            for (std::size_t v = 0; v < m.positions.size(); ++v)
                m.normals[v] = glm::vec3(projection.normal(detail::to_dvec(m.positions[v])));
        }
    }
    if constexpr (!std::is_same_v<P, no_projection>) detail::require_projected_finite(m, "midpoint_subdivide");
    return m;
}

/// An edge of a mesh by its two vertex indices, `first < second`.
struct mesh_edge {
    std::uint32_t first, second;
    bool operator==(const mesh_edge&) const = default;
};

namespace detail {
/// Whether triangle t faces a viewer at `eye`: (eye - a) . ((b - a) x (c - a)) > 0.
inline bool faces_eye(const mesh& m, std::size_t t, const glm::dvec3& eye) noexcept {
    const glm::dvec3 a = to_dvec(m.positions[m.indices[3 * t]]);
    const glm::dvec3 b = to_dvec(m.positions[m.indices[3 * t + 1]]);
    const glm::dvec3 c = to_dvec(m.positions[m.indices[3 * t + 2]]);
    return glm::dot(eye - a, glm::cross(b - a, c - a)) > 0.0;
}
inline glm::dvec3 checked_eye(const glm::vec3& eye, const char* where) {
    detail::require(detail::is_finite(eye.x) && detail::is_finite(eye.y) && detail::is_finite(eye.z), where,
                    "eye must be finite");
    return to_dvec(eye);
}
} // namespace detail

/// The silhouette (contour) edges of a mesh seen from the point `eye`: edges shared by exactly
/// two triangles of which one faces the eye and the other does not (a triangle (a, b, c)
/// faces the eye when (eye - a) . ((b - a) x (c - a)) > 0). These are the edges that draw the
/// polygonal outline the seed complains about. On a closed mesh they form closed loops. In
/// increasing (first, second) order. Rules (invalid_parameter): eye finite; the mesh valid.
inline std::vector<mesh_edge> silhouette_edges(const mesh& m, const glm::vec3& eye) {
    m.validate();
    const glm::dvec3 viewer = detail::checked_eye(eye, "silhouette_edges");
    const detail::edge_table edges = detail::build_edge_table(m);
    std::vector<mesh_edge> result;
    for (std::size_t e = 0; e < edges.keys.size(); ++e) {
        if (edges.uses(e) != 2) continue;
        const std::size_t f = edges.use_corners[edges.use_offsets[e]] / 3;
        const std::size_t g = edges.use_corners[edges.use_offsets[e] + 1] / 3;
        if (detail::faces_eye(m, f, viewer) != detail::faces_eye(m, g, viewer))
            result.push_back({edges.first(e), edges.second(e)});
    }
    return result;
}

/// View-dependent subdivision, the seed's cheaper remedy for polygonal silhouettes: only the
/// triangles on a silhouette edge seen from `eye` are split 1-to-4 (as midpoint_subdivide), and
/// the refinement is closed so the mesh stays conforming (red-green refinement): a triangle with
/// two or three split edges is split 1-to-4 too, one with a single split edge (a, b) at
/// midpoint m is bisected into (a, m, c), (m, b, c). No T-junctions, winding kept. Repeated
/// `levels` times, the silhouette recomputed each time. Every vertex goes through `projection`
/// (sphere_projection puts them on the sphere, so the outline converges while the interior stays
/// coarse); normals as in midpoint_subdivide (set by the projection, else interpolated when
/// present).
/// Bisected triangles get thinner with repeated levels (the usual price of green closure).
/// Rules (invalid_parameter): eye finite; the mesh valid; levels <= 12 and the result within
/// 32-bit indices.
template <SubdivisionProjection P = no_projection>
mesh subdivide_silhouette(const mesh& input, const glm::vec3& eye, std::uint32_t levels = 1, const P& projection = {}) {
    input.validate();
    const glm::dvec3 viewer = detail::checked_eye(eye, "subdivide_silhouette");
    detail::require_subdivision_fits(input, levels, "subdivide_silhouette");
    mesh m = input;
    if constexpr (!std::is_same_v<P, no_projection>) {
        for (auto& p : m.positions) p = glm::vec3(projection.project(detail::to_dvec(p)));
        if constexpr (P::sets_normals) {
            m.normals.resize(m.positions.size());
            for (std::size_t v = 0; v < m.positions.size(); ++v)
                m.normals[v] = glm::vec3(projection.normal(detail::to_dvec(m.positions[v])));
        }
    }
    for (std::uint32_t level = 0; level < levels; ++level) {
        const detail::edge_table edges = detail::build_edge_table(m);
        const std::size_t triangles = m.triangle_count();
        std::vector<char> split(edges.keys.size(), 0), red(triangles, 0);
        for (std::size_t e = 0; e < edges.keys.size(); ++e) {
            if (edges.uses(e) != 2) continue;
            const std::size_t f = edges.use_corners[edges.use_offsets[e]] / 3;
            const std::size_t g = edges.use_corners[edges.use_offsets[e] + 1] / 3;
            if (detail::faces_eye(m, f, viewer) != detail::faces_eye(m, g, viewer)) red[f] = red[g] = 1;
        }
        // closure: red triangles split all their edges; two split edges make a triangle red
        for (bool changed = true; changed;) {
            changed = false;
            for (std::size_t t = 0; t < triangles; ++t)
                if (red[t])
                    for (int k = 0; k < 3; ++k) split[edges.corner_edge[3 * t + k]] = 1;
            for (std::size_t t = 0; t < triangles; ++t) {
                if (red[t]) continue;
                int count = 0;
                for (int k = 0; k < 3; ++k) count += split[edges.corner_edge[3 * t + k]];
                if (count >= 2) {
                    red[t] = 1;
                    changed = true;
                }
            }
        }
        std::vector<std::uint32_t> midpoint(edges.keys.size(), 0);
        for (std::size_t e = 0; e < edges.keys.size(); ++e) {
            if (!split[e]) continue;
            const std::uint32_t a = edges.first(e), b = edges.second(e);
            midpoint[e] = std::uint32_t(m.positions.size());
            const glm::dvec3 mid = projection.project(0.5 * (detail::to_dvec(m.positions[a]) + detail::to_dvec(m.positions[b])));
            m.positions.push_back(glm::vec3(mid));
            if constexpr (P::sets_normals) {
                m.normals.push_back(glm::vec3(projection.normal(mid)));
            } else if (!m.normals.empty()) {
                const glm::dvec3 sum = detail::to_dvec(m.normals[a]) + detail::to_dvec(m.normals[b]);
                const double length = glm::length(sum);
                m.normals.push_back(length > 1e-12 ? glm::vec3(sum / length) : m.normals[a]);
            }
        }
        std::vector<std::uint32_t> indices;
        indices.reserve(4 * m.indices.size());
        for (std::size_t t = 0; t < triangles; ++t) {
            const std::uint32_t v[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
            if (red[t]) {
                const std::uint32_t ab = midpoint[edges.corner_edge[3 * t]], bc = midpoint[edges.corner_edge[3 * t + 1]],
                                    ca = midpoint[edges.corner_edge[3 * t + 2]];
                for (std::uint32_t i : {v[0], ab, ca, ab, v[1], bc, ca, bc, v[2], ab, bc, ca}) indices.push_back(i);
                continue;
            }
            int k = 0;
            while (k < 3 && !split[edges.corner_edge[3 * t + k]]) ++k;
            if (k == 3) {
                for (std::uint32_t i : v) indices.push_back(i);
                continue;
            }
            // split edge from v[k] to v[k+1]; c is the opposite vertex
            const std::uint32_t a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
            const std::uint32_t mid = midpoint[edges.corner_edge[3 * t + k]];
            for (std::uint32_t i : {a, mid, c, mid, b, c}) indices.push_back(i);
        }
        m.indices.swap(indices);
    }
    if constexpr (!std::is_same_v<P, no_projection>) detail::require_projected_finite(m, "subdivide_silhouette");
    return m;
}

/// Loop's subdivision weight of an interior vertex of valence n:
/// beta(n) = (1/n) (5/8 - (3/8 + 1/4 cos(2 pi / n))^2); beta(3) = 3/16, beta(6) = 1/16.
inline double loop_beta(std::size_t valence) noexcept {
    const double n = double(valence);
    const double c = 0.375 + 0.25 * std::cos(2.0 * 3.14159265358979323846 / n);
    return (0.625 - c * c) / n;
}

/// Loop subdivision (Loop 1987), `levels` times, with the 1-to-4 split of midpoint_subdivide:
/// - interior edge (a, b) with opposite vertices c, d: e = 3/8 (a + b) + 1/8 (c + d);
/// - boundary edge (used by one triangle, or by three or more: treated as a crease): (a + b) / 2;
/// - interior vertex v of valence n with neighbours p_i: v' = (1 - n beta(n)) v + beta(n) sum p_i;
/// - boundary vertex (exactly two boundary edges, to b1 and b2): v' = 3/4 v + 1/8 (b1 + b2);
/// - a vertex with one or more than two boundary edges is a corner and stays put, as does a
///   vertex no triangle references.
/// Repeated, it converges to Loop's C2 (C1 at extraordinary vertices) limit surface.
/// Normals: recomputed (uniform_weighting) when the input has normals, else none.
/// Rules (invalid_parameter): as midpoint_subdivide.
inline mesh loop_subdivide(const mesh& input, std::uint32_t levels = 1) {
    input.validate();
    detail::require_subdivision_fits(input, levels, "loop_subdivide");
    mesh m = input;
    std::vector<std::uint32_t> indices;
    std::vector<glm::dvec3> neighbour_sum, boundary_sum;
    std::vector<std::uint32_t> valence, boundary_valence;
    for (std::uint32_t level = 0; level < levels; ++level) {
        const detail::edge_table edges = detail::build_edge_table(m);
        const std::size_t vertex_count = m.positions.size();
        neighbour_sum.assign(vertex_count, glm::dvec3(0.0));
        boundary_sum.assign(vertex_count, glm::dvec3(0.0));
        valence.assign(vertex_count, 0);
        boundary_valence.assign(vertex_count, 0);
        std::vector<glm::vec3> positions;
        positions.reserve(vertex_count + edges.keys.size());
        positions.resize(vertex_count);
        std::vector<glm::vec3> edge_points(edges.keys.size());
        for (std::size_t e = 0; e < edges.keys.size(); ++e) {
            const std::uint32_t a = edges.first(e), b = edges.second(e);
            const glm::dvec3 pa = detail::to_dvec(m.positions[a]), pb = detail::to_dvec(m.positions[b]);
            const bool interior = edges.uses(e) == 2;
            if (a != b) {
                neighbour_sum[a] += pb;
                neighbour_sum[b] += pa;
                ++valence[a];
                ++valence[b];
                if (!interior) {
                    boundary_sum[a] += pb;
                    boundary_sum[b] += pa;
                    ++boundary_valence[a];
                    ++boundary_valence[b];
                }
            }
            if (interior) {
                const glm::dvec3 c = detail::third_vertex(m, edges.use_corners[edges.use_offsets[e]]);
                const glm::dvec3 d = detail::third_vertex(m, edges.use_corners[edges.use_offsets[e] + 1]);
                edge_points[e] = glm::vec3(0.375 * (pa + pb) + 0.125 * (c + d));
            } else {
                edge_points[e] = glm::vec3(0.5 * (pa + pb));
            }
        }
        for (std::size_t v = 0; v < vertex_count; ++v) {
            const glm::dvec3 p = detail::to_dvec(m.positions[v]);
            glm::dvec3 moved = p;
            if (boundary_valence[v] == 0 && valence[v] > 0) {
                const double beta = loop_beta(valence[v]);
                moved = (1.0 - double(valence[v]) * beta) * p + beta * neighbour_sum[v];
            } else if (boundary_valence[v] == 2) {
                moved = 0.75 * p + 0.125 * boundary_sum[v];
            }
            positions[v] = glm::vec3(moved);
        }
        positions.insert(positions.end(), edge_points.begin(), edge_points.end());
        detail::split_indices(m, edges, std::uint32_t(vertex_count), indices);
        m.positions.swap(positions);
        m.indices.swap(indices);
        m.normals.clear();
    }
    if (!input.normals.empty()) m.normals = vertex_normals(m, uniform_weighting{});
    return m;
}

} // namespace illum
