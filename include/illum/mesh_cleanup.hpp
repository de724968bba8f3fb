// Mesh clean-up: welding vertices that coincide within an epsilon, dropping triangles that
// collapsed to an edge or point, and removing vertices no triangle references.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"
#include "mesh.hpp"

namespace illum {

/// What welding compares.
/// - `position_only`: vertices merge when their positions are within epsilon; the result has
///   no normals (merged vertices may have had different ones: recompute them).
/// - `position_and_normal`: vertices merge only when positions AND normals are each within
///   epsilon (Euclidean distance); the result keeps the normals of the surviving vertices, so
///   sharp edges stay sharp. Behaves like position_only on a mesh without normals.
enum class weld_mode { position_only, position_and_normal };

/// Removes triangles with a repeated index (zero area by topology, e.g. after welding);
/// triangles that are merely flat (three distinct collinear vertices) are kept.
inline mesh remove_collapsed_triangles(mesh m) {
    m.validate();
    std::size_t kept = 0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        if (a == b || b == c || c == a) continue;
        m.indices[kept++] = a;
        m.indices[kept++] = b;
        m.indices[kept++] = c;
    }
    m.indices.resize(kept);
    return m;
}

/// Drops vertices (and their normals) that no triangle references and renumbers the indices;
/// the surviving vertices keep their relative order.
inline mesh remove_unreferenced_vertices(const mesh& m) {
    m.validate();
    constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(m.positions.size(), unused);
    for (std::uint32_t i : m.indices) remap[i] = 0;
    mesh result;
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        if (remap[v] == unused) continue;
        remap[v] = next++;
        result.positions.push_back(m.positions[v]);
        if (!m.normals.empty()) result.normals.push_back(m.normals[v]);
    }
    result.indices.reserve(m.indices.size());
    for (std::uint32_t i : m.indices) result.indices.push_back(remap[i]);
    return result;
}

namespace detail {
struct weld_cell {
    std::int64_t x, y, z;
    bool operator==(const weld_cell&) const = default;
};
struct weld_cell_hash {
    std::size_t operator()(const weld_cell& c) const noexcept {
        std::uint64_t h = std::uint64_t(c.x) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(c.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= std::uint64_t(c.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return std::size_t(h);
    }
};
/// Grid cell of coordinate x for cell size `cell` (> 0), clamped to +-2^60 so the conversion
/// is defined; clamping only merges far cells, the exact distance test still decides.
inline std::int64_t weld_cell_coordinate(double x, double cell) noexcept {
    constexpr double limit = 0x1p60;
    double q = std::floor(x / cell);
    q = q < -limit ? -limit : (q > limit ? limit : q);
    return std::int64_t(q);
}
/// Cell of an exact-equality weld: the coordinate's bit pattern (+0 and -0 identified).
inline std::int64_t exact_cell_coordinate(float x) noexcept {
    if (x == 0.0f) x = 0.0f;
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return std::int64_t(bits);
}
} // namespace detail

/// Merges vertices that lie within `epsilon` of each other (Euclidean distance <= epsilon;
/// epsilon = 0 merges exactly equal coordinates, +0 == -0). Greedy in index order: each vertex
/// joins the first earlier surviving vertex within reach, else survives itself, so merging is
/// not transitive chaining and the surviving vertex keeps its own position. Triangles that
/// collapse (repeated index) are removed; vertices left unreferenced stay (see
/// remove_unreferenced_vertices). Expected O(V) with a uniform grid of cell size epsilon.
/// Rules (invalid_parameter): epsilon finite and >= 0; the mesh valid.
inline mesh weld_vertices(const mesh& m, float epsilon, weld_mode mode = weld_mode::position_only) {
    m.validate();
    detail::require_non_negative(epsilon, "weld_vertices", "epsilon must be finite and >= 0");
    const bool compare_normals = mode == weld_mode::position_and_normal && !m.normals.empty();
    const double eps = double(epsilon);
    const double eps2 = eps * eps;
    const auto cell_of = [&](const glm::vec3& p) {
        if (epsilon == 0.0f)
            return detail::weld_cell{detail::exact_cell_coordinate(p.x), detail::exact_cell_coordinate(p.y),
                                     detail::exact_cell_coordinate(p.z)};
        return detail::weld_cell{detail::weld_cell_coordinate(p.x, eps), detail::weld_cell_coordinate(p.y, eps),
                                 detail::weld_cell_coordinate(p.z, eps)};
    };
    const auto close = [&](std::uint32_t a, std::uint32_t b) {
        const glm::dvec3 dp = detail::to_dvec(m.positions[a]) - detail::to_dvec(m.positions[b]);
        if (glm::dot(dp, dp) > eps2) return false;
        if (!compare_normals) return true;
        const glm::dvec3 dn = detail::to_dvec(m.normals[a]) - detail::to_dvec(m.normals[b]);
        return glm::dot(dn, dn) <= eps2;
    };
    std::unordered_map<detail::weld_cell, std::vector<std::uint32_t>, detail::weld_cell_hash> grid;
    grid.reserve(m.positions.size());
    std::vector<std::uint32_t> remap(m.positions.size());
    mesh result;
    const int reach = epsilon == 0.0f ? 0 : 1;
    for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
        const detail::weld_cell cell = cell_of(m.positions[v]);
        std::uint32_t found = std::numeric_limits<std::uint32_t>::max();
        for (int dx = -reach; dx <= reach && found == std::numeric_limits<std::uint32_t>::max(); ++dx)
            for (int dy = -reach; dy <= reach && found == std::numeric_limits<std::uint32_t>::max(); ++dy)
                for (int dz = -reach; dz <= reach; ++dz) {
                    // the clamp keeps cells within +-2^60, so +-1 cannot overflow
                    const auto it = grid.find({cell.x + dx, cell.y + dy, cell.z + dz});
                    if (it == grid.end()) continue;
                    for (std::uint32_t candidate : it->second)
                        if (close(v, candidate)) {
                            found = candidate;
                            break;
                        }
                    if (found != std::numeric_limits<std::uint32_t>::max()) break;
                }
        if (found != std::numeric_limits<std::uint32_t>::max()) {
            remap[v] = remap[found];
            continue;
        }
        remap[v] = std::uint32_t(result.positions.size());
        grid[cell].push_back(v);
        result.positions.push_back(m.positions[v]);
        if (compare_normals) result.normals.push_back(m.normals[v]);
    }
    result.indices.reserve(m.indices.size());
    for (std::uint32_t i : m.indices) result.indices.push_back(remap[i]);
    return remove_collapsed_triangles(std::move(result));
}

} // namespace illum
