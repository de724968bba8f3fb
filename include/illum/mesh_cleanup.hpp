// Mesh clean-up: welding vertices that coincide within an epsilon, dropping triangles that
// collapsed to an edge or point, removing vertices no triangle references, and reordering a
// mesh for memory locality.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"
#include "mesh.hpp"

namespace illum {

namespace detail {
/// The 30-bit Morton (Z-order) code of cell (x, y, z), each in [0, 1024): their bits
/// interleaved, x lowest.
inline std::uint32_t morton3(std::uint32_t x, std::uint32_t y, std::uint32_t z) noexcept {
    const auto spread = [](std::uint32_t v) { // bit i of v to bit 3i
        v &= 0x3ffu;
        v = (v | (v << 16)) & 0x030000ffu;
        v = (v | (v << 8)) & 0x0300f00fu;
        v = (v | (v << 4)) & 0x030c30c3u;
        v = (v | (v << 2)) & 0x09249249u;
        return v;
    };
    return spread(x) | spread(y) << 1 | spread(z) << 2;
}
} // namespace detail

/// The same mesh in an order that keeps what is drawn together close in memory: triangles
/// sorted by the Morton (Z-order) code of their centroid's cell in a 1024^3 grid over the
/// positions' bounding box (triangles of one cell keep their order), then
/// vertices renumbered in the order the sorted triangles first use them (vertices that no
/// triangle uses are dropped, as by remove_unreferenced_vertices; normals follow their
/// positions). Each triangle keeps its corners in order, so its winding and provoking vertex
/// are unchanged. The tiled renderer's frames depend on this locality: a 200k-triangle sphere
/// whose vertices and triangles were shuffled drew 1.6x-1.95x slower than in its row order
/// (docs/speed.md, "Session 23"). Only the drawing order of the triangles changes, which a
/// depth-tested draw of them shows only where two triangles reach a pixel at equal depth.
/// Throws what mesh::validate() throws.
inline mesh reorder_for_locality(const mesh& m) {
    m.validate();
    const std::size_t triangles = m.indices.size() / 3;
    glm::vec3 lo(0.0f), hi(0.0f);
    if (!m.positions.empty()) lo = hi = m.positions[0];
    for (const glm::vec3& p : m.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    // cell of a centroid coordinate: in double, so neither the extent (up to 2 * FLT_MAX) nor
    // the scaled offset overflows; a zero extent puts every triangle in cell 0 on that axis
    const auto cell = [](double c, double low, double extent) {
        if (!(extent > 0.0)) return std::uint32_t(0);
        const double k = std::floor((c - low) / extent * 1024.0);
        return std::uint32_t(std::clamp(k, 0.0, 1023.0));
    };
    const double ex = double(hi.x) - double(lo.x), ey = double(hi.y) - double(lo.y), ez = double(hi.z) - double(lo.z);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(triangles); // (code, triangle)
    for (std::size_t t = 0; t < triangles; ++t) {
        double c[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& p = m.positions[m.indices[3 * t + std::size_t(k)]];
            for (int a = 0; a < 3; ++a) c[a] += double(p[a]) / 3.0;
        }
        keyed[t] = {detail::morton3(cell(c[0], lo.x, ex), cell(c[1], lo.y, ey), cell(c[2], lo.z, ez)),
                    std::uint32_t(t)};
    }
    std::sort(keyed.begin(), keyed.end()); // by code, then triangle: stable in the codes
    constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(m.positions.size(), unused);
    mesh result;
    result.indices.reserve(m.indices.size());
    for (const auto& [code, t] : keyed)
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * std::size_t(t) + k];
            if (remap[v] == unused) {
                remap[v] = std::uint32_t(result.positions.size());
                result.positions.push_back(m.positions[v]);
                if (!m.normals.empty()) result.normals.push_back(m.normals[v]);
            }
            result.indices.push_back(remap[v]);
        }
    return result;
}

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

/// One axis of a grid cell of size 2 epsilon: the cell index and which neighbours an
/// epsilon-ball around the point can reach (the lower one when the point lies in the lower
/// half of its cell, the upper one in the upper half, both within a 1e-3 rounding margin or
/// when the index was clamped to +-2^60 so that the conversion is defined).
struct weld_axis {
    std::int64_t cell;
    bool lower, upper;
};
inline weld_axis weld_axis_of(double x, double cell_size) noexcept {
    constexpr double limit = 0x1p60;
    const double scaled = x / cell_size;
    const double q = std::floor(scaled);
    if (!(q > -limit && q < limit)) return {std::int64_t(q < 0 ? -limit : limit), true, true};
    const double frac = scaled - q;
    return {std::int64_t(q), frac < 0.501, frac > 0.499};
}
/// Cell of an exact-equality weld: the coordinate's bit pattern (+0 and -0 identified).
inline weld_axis exact_axis_of(float x) noexcept {
    if (x == 0.0f) x = 0.0f;
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return {std::int64_t(bits), false, false};
}
} // namespace detail

/// Merges vertices that lie within `epsilon` of each other (Euclidean distance <= epsilon;
/// epsilon = 0 merges exactly equal coordinates, +0 == -0). Greedy in index order: each vertex
/// joins the lowest-numbered surviving vertex within reach, else survives itself, so merging
/// does not chain (a survivor keeps its own position and nothing farther than epsilon from it
/// joins it). Triangles that collapse (repeated index) are removed; vertices left unreferenced
/// stay (see remove_unreferenced_vertices). Expected O(V): a hash grid of cell size
/// 2 epsilon, at most 8 cells searched per vertex.
/// Rules (invalid_parameter): epsilon finite and >= 0; the mesh valid.
inline mesh weld_vertices(const mesh& m, float epsilon, weld_mode mode = weld_mode::position_only) {
    m.validate();
    detail::require_non_negative(epsilon, "weld_vertices", "epsilon must be finite and >= 0");
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    const bool compare_normals = mode == weld_mode::position_and_normal && !m.normals.empty();
    const double eps = double(epsilon);
    const double eps2 = eps * eps;
    const auto axis = [&](float x) {
        return epsilon == 0.0f ? detail::exact_axis_of(x) : detail::weld_axis_of(double(x), 2.0 * eps);
    };
    const auto close = [&](std::uint32_t a, std::uint32_t b) {
        const glm::dvec3 dp = detail::to_dvec(m.positions[a]) - detail::to_dvec(m.positions[b]);
        if (glm::dot(dp, dp) > eps2) return false;
        if (!compare_normals) return true;
        const glm::dvec3 dn = detail::to_dvec(m.normals[a]) - detail::to_dvec(m.normals[b]);
        return glm::dot(dn, dn) <= eps2;
    };
    // survivors per cell as singly linked lists in increasing index order:
    // cells[cell] = {first, last}, next[survivor] -> ... -> none
    std::unordered_map<detail::weld_cell, std::pair<std::uint32_t, std::uint32_t>, detail::weld_cell_hash> cells;
    cells.reserve(m.positions.size());
    std::vector<std::uint32_t> next(m.positions.size(), none);
    std::vector<std::uint32_t> remap(m.positions.size());
    mesh result;
    for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
        const detail::weld_axis ax = axis(m.positions[v].x), ay = axis(m.positions[v].y), az = axis(m.positions[v].z);
        std::uint32_t found = none;
        // the cell indices stay within +-2^60 (or 32-bit patterns), so +-1 cannot overflow
        for (int dx = ax.lower ? -1 : 0; dx <= (ax.upper ? 1 : 0); ++dx)
            for (int dy = ay.lower ? -1 : 0; dy <= (ay.upper ? 1 : 0); ++dy)
                for (int dz = az.lower ? -1 : 0; dz <= (az.upper ? 1 : 0); ++dz) {
                    const auto it = cells.find({ax.cell + dx, ay.cell + dy, az.cell + dz});
                    if (it == cells.end()) continue;
                    // increasing order: the first match is this cell's lowest; stop at the best so far
                    for (std::uint32_t c = it->second.first; c != none && c < found; c = next[c])
                        if (close(v, c)) {
                            found = c;
                            break;
                        }
                }
        if (found != none) {
            remap[v] = remap[found];
            continue;
        }
        remap[v] = std::uint32_t(result.positions.size());
        auto [it, inserted] = cells.try_emplace({ax.cell, ay.cell, az.cell}, v, v);
        if (!inserted) {
            next[it->second.second] = v;
            it->second.second = v;
        }
        result.positions.push_back(m.positions[v]);
        if (compare_normals) result.normals.push_back(m.normals[v]);
    }
    result.indices.reserve(m.indices.size());
    for (std::uint32_t i : m.indices) result.indices.push_back(remap[i]);
    return remove_collapsed_triangles(std::move(result));
}

} // namespace illum
