// Indexed triangle meshes: positions, normals and triangle indices, checked at the door; polygon
// fan splitting, edge topology queries (closed, oriented) and measurements (volume, area).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"

namespace illum {

namespace detail {
/// Whether every component of every vector is finite: exponent field not all ones, tested on
/// the bits without a branch per element.
inline bool all_finite(const std::vector<glm::vec3>& v) noexcept {
    std::uint32_t bad = 0;
    for (const glm::vec3& p : v)
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t bits = std::bit_cast<std::uint32_t>(p[c]);
            bad |= std::uint32_t((bits & 0x7f800000u) == 0x7f800000u);
        }
    return bad == 0;
}
} // namespace detail

/// An indexed triangle mesh: `indices` holds 3 entries per triangle, each < positions.size().
/// `normals` is empty or has one unit normal per position (vertex normals).
struct mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;

    std::size_t triangle_count() const noexcept { return indices.size() / 3; }

    /// Throws invalid_parameter naming the rule broken: indices a multiple of 3 and in range,
    /// normals absent or one per position, every coordinate finite.
    void validate() const {
        detail::require(indices.size() % 3 == 0, "mesh", "indices.size() must be a multiple of 3");
        detail::require(normals.empty() || normals.size() == positions.size(), "mesh",
                        "normals must be empty or one per position");
        // one branch-free pass per array (the compiler vectorises it); the message comes from a
        // second look only when something is wrong
        std::uint32_t largest = 0;
        for (std::uint32_t i : indices) largest = i > largest ? i : largest;
        if (!indices.empty() && largest >= positions.size())
            for (std::uint32_t i : indices)
                if (i >= positions.size())
                    detail::fail("mesh", ("index " + std::to_string(i) + " out of range (" +
                                          std::to_string(positions.size()) + " positions)").c_str());
        detail::require(detail::all_finite(positions), "mesh", "positions must be finite");
        detail::require(detail::all_finite(normals), "mesh", "normals must be finite");
    }
};

/// Splits a polygon list into indexed triangles by fans: face f with vertices v0 v1 ... v(k-1)
/// (its `face_sizes[f]` entries of `polygon_indices`, in order) becomes the k - 2 triangles
/// (v0, vi, vi+1), i = 1 .. k-2, which keep the polygon's winding (CCW stays front-facing).
/// Exact for convex (and star-shaped-from-v0) polygons; this is the seed's remedy for the
/// orientation dependence of interpolated shading ("split polygons into triangles").
/// Rules (invalid_parameter): every face size >= 3, the sizes sum to polygon_indices.size(),
/// every index < positions.size(), positions finite. The result has no normals.
/// Example: a quad {0,1,2,3} gives triangles (0,1,2) and (0,2,3).
inline mesh triangulate_polygons(std::vector<glm::vec3> positions, std::span<const std::uint32_t> face_sizes,
                                 std::span<const std::uint32_t> polygon_indices) {
    constexpr const char* where = "triangulate_polygons";
    std::size_t total = 0, triangles = 0;
    for (std::uint32_t size : face_sizes) {
        detail::require(size >= 3, where, "face_sizes: every polygon needs at least 3 vertices");
        total += size;
        triangles += size - 2;
    }
    detail::require(total == polygon_indices.size(), where,
                    "face_sizes must sum to polygon_indices.size()");
    detail::require(positions.size() <= std::numeric_limits<std::uint32_t>::max(), where,
                    "positions: at most 2^32 - 1 vertices");
    for (std::uint32_t i : polygon_indices)
        detail::require(i < positions.size(), where, "polygon_indices: every index must be < positions.size()");
    mesh result;
    result.positions = std::move(positions);
    result.indices.reserve(3 * triangles);
    std::size_t start = 0;
    for (std::uint32_t size : face_sizes) {
        for (std::uint32_t i = 1; i + 1 < size; ++i) {
            result.indices.push_back(polygon_indices[start]);
            result.indices.push_back(polygon_indices[start + i]);
            result.indices.push_back(polygon_indices[start + i + 1]);
        }
        start += size;
    }
    result.validate();
    return result;
}

/// Edge topology of a triangle mesh, counted over undirected edges {a, b} (by index).
/// - `edges`: distinct edges (for a closed genus-0 mesh, E = V + F - 2);
/// - `boundary_edges`: edges used by exactly one triangle;
/// - `non_manifold_edges`: edges used by three or more triangles;
/// - `inconsistent_edges`: edges used by exactly two triangles that traverse it in the same
///   direction (their windings disagree, so one of them faces the wrong way).
struct edge_statistics {
    std::size_t edges = 0;
    std::size_t boundary_edges = 0;
    std::size_t non_manifold_edges = 0;
    std::size_t inconsistent_edges = 0;

    /// Every edge is shared by exactly two triangles: no holes, no fins (a closed 2-manifold
    /// by edges, i.e. no cracks or T-junctions along index-shared edges).
    constexpr bool closed() const noexcept { return edges > 0 && boundary_edges == 0 && non_manifold_edges == 0; }
    /// Closed and every shared edge traversed once in each direction (consistent winding).
    constexpr bool watertight() const noexcept { return closed() && inconsistent_edges == 0; }
};

namespace detail {
/// Undirected edge key: (min << 32) | max.
constexpr std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) noexcept {
    const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    return (std::uint64_t(lo) << 32) | hi;
}
inline glm::dvec3 to_dvec(const glm::vec3& v) noexcept { return {double(v.x), double(v.y), double(v.z)}; }
} // namespace detail

/// Counts edges by use (see edge_statistics). Triangles with a repeated index (a, a, b) still
/// count their edges as they appear. O(F log F). Validates the mesh first.
inline edge_statistics compute_edge_statistics(const mesh& m) {
    m.validate();
    // each use: key in the high bits of a pair, direction flag (a < b) in the second
    std::vector<std::pair<std::uint64_t, bool>> uses;
    uses.reserve(m.indices.size());
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
            uses.emplace_back(detail::edge_key(a, b), a < b);
        }
    std::sort(uses.begin(), uses.end());
    edge_statistics stats;
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        std::size_t forward = 0;
        while (j < uses.size() && uses[j].first == uses[i].first) forward += uses[j++].second ? 1 : 0;
        const std::size_t count = j - i;
        ++stats.edges;
        if (count == 1) ++stats.boundary_edges;
        else if (count > 2) ++stats.non_manifold_edges;
        else if (forward != 1) ++stats.inconsistent_edges;
        i = j;
    }
    return stats;
}

/// Signed volume enclosed by the triangles (divergence theorem): V = sum over triangles
/// (a, b, c) of a . (b x c) / 6, accumulated in double. Positive when a closed mesh winds CCW
/// seen from outside (outward normals); independent of the origin only for closed meshes.
inline double signed_volume(const mesh& m) {
    m.validate();
    double volume = 0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::dvec3 a = detail::to_dvec(m.positions[m.indices[t]]);
        const glm::dvec3 b = detail::to_dvec(m.positions[m.indices[t + 1]]);
        const glm::dvec3 c = detail::to_dvec(m.positions[m.indices[t + 2]]);
        volume += glm::dot(a, glm::cross(b, c));
    }
    return volume / 6.0;
}

/// Total area of the triangles: sum of |(b - a) x (c - a)| / 2, accumulated in double.
inline double surface_area(const mesh& m) {
    m.validate();
    double area = 0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::dvec3 a = detail::to_dvec(m.positions[m.indices[t]]);
        const glm::dvec3 b = detail::to_dvec(m.positions[m.indices[t + 1]]);
        const glm::dvec3 c = detail::to_dvec(m.positions[m.indices[t + 2]]);
        area += glm::length(glm::cross(b - a, c - a));
    }
    return area / 2.0;
}

} // namespace illum
