// Mesh generators: UV sphere, icosahedron and icosphere, torus, cube and plane grid, all wound
// counter-clockwise seen from outside, with unit vertex normals.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "error.hpp"
#include "mesh.hpp"
#include "subdivide.hpp"

namespace illum {

namespace detail {
inline constexpr double pi = 3.14159265358979323846;
inline constexpr std::uint64_t max_generated_vertices = std::uint64_t(1) << 26;

inline void require_positive_length(float value, const char* where, const char* what) {
    require(is_finite(value) && value > 0.0f, where, what);
}
inline void require_vertex_budget(std::uint64_t vertices, const char* where) {
    require(vertices <= max_generated_vertices, where, "the mesh would have more than 2^26 vertices");
}
} // namespace detail

/// Latitude-longitude sphere of the given radius centred at the origin, poles on the Y axis.
/// Vertex (theta, phi) = radius (sin theta cos phi, cos theta, sin theta sin phi) with
/// theta = pi k / stacks, phi = 2 pi j / slices; one vertex per pole and no seam duplicate, so
/// the mesh is closed: V = 2 + (stacks - 1) slices, F = 2 slices (stacks - 1). Normals are the
/// unit radial directions (position / radius). The north pole is vertex 0, the south pole
/// the last vertex; ring k (1 .. stacks-1) starts at 1 + (k - 1) slices.
/// Rules (invalid_parameter): radius finite > 0, stacks >= 2, slices >= 3, V <= 2^26.
inline mesh uv_sphere(float radius, std::uint32_t stacks, std::uint32_t slices) {
    constexpr const char* where = "uv_sphere";
    detail::require_positive_length(radius, where, "radius must be finite and > 0");
    detail::require(stacks >= 2, where, "stacks must be >= 2");
    detail::require(slices >= 3, where, "slices must be >= 3");
    detail::require_vertex_budget(2 + std::uint64_t(stacks - 1) * slices, where);
    mesh m;
    const auto add = [&](const glm::dvec3& direction) {
        m.positions.push_back(glm::vec3(double(radius) * direction));
        m.normals.push_back(glm::vec3(direction));
    };
    add({0.0, 1.0, 0.0});
    for (std::uint32_t k = 1; k < stacks; ++k) {
        const double theta = detail::pi * double(k) / double(stacks);
        for (std::uint32_t j = 0; j < slices; ++j) {
            const double phi = 2.0 * detail::pi * double(j) / double(slices);
            add({std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
        }
    }
    add({0.0, -1.0, 0.0});
    const std::uint32_t south = std::uint32_t(m.positions.size() - 1);
    const auto ring = [&](std::uint32_t k, std::uint32_t j) { return 1 + (k - 1) * slices + j % slices; };
    m.indices.reserve(6 * std::size_t(slices) * (stacks - 1));
    for (std::uint32_t j = 0; j < slices; ++j) {
        for (std::uint32_t i : {0u, ring(1, j + 1), ring(1, j)}) m.indices.push_back(i);
        for (std::uint32_t k = 1; k + 1 < stacks; ++k) {
            const std::uint32_t a = ring(k, j), b = ring(k, j + 1), c = ring(k + 1, j), d = ring(k + 1, j + 1);
            for (std::uint32_t i : {a, b, c, b, d, c}) m.indices.push_back(i);
        }
        for (std::uint32_t i : {ring(stacks - 1, j), ring(stacks - 1, j + 1), south}) m.indices.push_back(i);
    }
    return m;
}

/// Regular icosahedron inscribed in the sphere of the given radius (12 vertices, 20 faces,
/// 30 edges): the vertices are the normalised cyclic permutations of (0, +-1, +-golden ratio);
/// faces are the vertex triples at mutual edge distance, each wound so that its normal points
/// away from the centre. Normals are the radial directions.
/// Rules (invalid_parameter): radius finite > 0.
inline mesh icosahedron(float radius) {
    detail::require_positive_length(radius, "icosahedron", "radius must be finite and > 0");
    const double golden = (1.0 + std::sqrt(5.0)) / 2.0;
    std::array<glm::dvec3, 12> corners;
    std::size_t n = 0;
    for (double a : {-1.0, 1.0})
        for (double b : {-golden, golden}) {
            corners[n++] = {0.0, a, b};
            corners[n++] = {a, b, 0.0};
            corners[n++] = {b, 0.0, a};
        }
    mesh m;
    for (const glm::dvec3& c : corners) {
        const glm::dvec3 direction = c / glm::length(c);
        m.positions.push_back(glm::vec3(double(radius) * direction));
        m.normals.push_back(glm::vec3(direction));
    }
    // edge length of the unnormalised icosahedron is 2
    const auto adjacent = [&](std::size_t i, std::size_t j) {
        const glm::dvec3 d = corners[i] - corners[j];
        return std::fabs(glm::dot(d, d) - 4.0) < 1e-9;
    };
    for (std::uint32_t i = 0; i < 12; ++i)
        for (std::uint32_t j = i + 1; j < 12; ++j)
            for (std::uint32_t k = j + 1; k < 12; ++k) {
                if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
                const glm::dvec3 normal = glm::cross(corners[j] - corners[i], corners[k] - corners[i]);
                const bool outward = glm::dot(normal, corners[i] + corners[j] + corners[k]) > 0.0;
                for (std::uint32_t v : {i, outward ? j : k, outward ? k : j}) m.indices.push_back(v);
            }
    return m;
}

/// Icosphere: the icosahedron subdivided `levels` times by midpoint subdivision with every
/// vertex projected onto the sphere (radial normals). V = 10 * 4^levels + 2,
/// F = 20 * 4^levels, E = 30 * 4^levels; closed and outward-facing.
/// Rules (invalid_parameter): radius finite > 0, levels <= 10.
inline mesh icosphere(float radius, std::uint32_t levels) {
    detail::require_positive_length(radius, "icosphere", "radius must be finite and > 0");
    detail::require(levels <= 10, "icosphere", "levels must be <= 10");
    return midpoint_subdivide(icosahedron(radius), levels, sphere_projection(glm::vec3(0.0f), radius));
}

/// Torus around the Y axis: vertex (u, v) = ((R + r cos v) cos u, r sin v, (R + r cos v) sin u)
/// with u = 2 pi i / major_segments, v = 2 pi j / minor_segments, index i * minor_segments + j;
/// outward unit normal (cos v cos u, sin v, cos v sin u). V = M m, F = 2 M m, E = 3 M m; closed.
/// Rules (invalid_parameter): 0 < minor_radius < major_radius (no self-intersection), both
/// finite; both segment counts >= 3; V <= 2^26.
inline mesh torus(float major_radius, float minor_radius, std::uint32_t major_segments, std::uint32_t minor_segments) {
    constexpr const char* where = "torus";
    detail::require_positive_length(major_radius, where, "major_radius must be finite and > 0");
    detail::require_positive_length(minor_radius, where, "minor_radius must be finite and > 0");
    detail::require(minor_radius < major_radius, where, "minor_radius must be < major_radius");
    detail::require(major_segments >= 3, where, "major_segments must be >= 3");
    detail::require(minor_segments >= 3, where, "minor_segments must be >= 3");
    detail::require_vertex_budget(std::uint64_t(major_segments) * minor_segments, where);
    mesh m;
    for (std::uint32_t i = 0; i < major_segments; ++i) {
        const double u = 2.0 * detail::pi * double(i) / double(major_segments);
        for (std::uint32_t j = 0; j < minor_segments; ++j) {
            const double v = 2.0 * detail::pi * double(j) / double(minor_segments);
            const double ring = double(major_radius) + double(minor_radius) * std::cos(v);
            m.positions.push_back(glm::vec3(glm::dvec3(ring * std::cos(u), double(minor_radius) * std::sin(v),
                                                       ring * std::sin(u))));
            m.normals.push_back(glm::vec3(glm::dvec3(std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u))));
        }
    }
    const auto at = [&](std::uint32_t i, std::uint32_t j) {
        return (i % major_segments) * minor_segments + j % minor_segments;
    };
    m.indices.reserve(6 * std::size_t(major_segments) * minor_segments);
    for (std::uint32_t i = 0; i < major_segments; ++i)
        for (std::uint32_t j = 0; j < minor_segments; ++j) {
            const std::uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j), d = at(i + 1, j + 1);
            for (std::uint32_t k : {a, b, c, b, d, c}) m.indices.push_back(k);
        }
    return m;
}

/// Axis-aligned cube [-half_extent, half_extent]^3 with sharp edges: 6 faces x 4 vertices = 24
/// vertices, each carrying its face's normal, and 12 triangles. Faces in the order +X, -X, +Y,
/// -Y, +Z, -Z; face f uses vertices 4f .. 4f+3 (CCW seen from outside) and triangles
/// (4f, 4f+1, 4f+2), (4f, 4f+2, 4f+3). Closed once coincident corners are welded.
/// Rules (invalid_parameter): half_extent finite > 0.
inline mesh cube(float half_extent) {
    detail::require_positive_length(half_extent, "cube", "half_extent must be finite and > 0");
    // (normal, s, t) with s x t = normal, so corners n + a s + b t taken CCW face outwards
    const std::array<std::array<glm::vec3, 3>, 6> frames{{
        {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)},
        {glm::vec3(-1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)},
        {glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
        {glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1)},
        {glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
        {glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)},
    }};
    constexpr std::array<std::array<float, 2>, 4> square{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
    mesh m;
    for (std::uint32_t f = 0; f < 6; ++f) {
        const auto& [normal, s, t] = frames[f];
        for (const auto& [a, b] : square) {
            m.positions.push_back(half_extent * (normal + a * s + b * t));
            m.normals.push_back(normal);
        }
        for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(4 * f + k);
    }
    return m;
}

/// The plane a plane_grid lies in: `xz` (y = 0, normal +Y, a floor) or `xy` (z = 0, normal +Z,
/// facing a default GL camera).
enum class grid_plane { xz, xy };

/// A width x depth rectangle centred at the origin, split into nx x ny cells of two triangles:
/// (nx + 1)(ny + 1) vertices, 2 nx ny triangles, CCW seen from the normal side; vertex (i, j)
/// (i along X, j along the second axis, Z or Y) has index j (nx + 1) + i and sits at
/// (-width/2 + width i / nx, -depth/2 + depth j / ny). Boundary edges: 2 (nx + ny).
/// Rules (invalid_parameter): width, depth finite > 0; nx, ny >= 1; V <= 2^26.
inline mesh plane_grid(float width, float depth, std::uint32_t nx, std::uint32_t ny, grid_plane plane = grid_plane::xz) {
    constexpr const char* where = "plane_grid";
    detail::require_positive_length(width, where, "width must be finite and > 0");
    detail::require_positive_length(depth, where, "depth must be finite and > 0");
    detail::require(nx >= 1, where, "nx must be >= 1");
    detail::require(ny >= 1, where, "ny must be >= 1");
    detail::require_vertex_budget((std::uint64_t(nx) + 1) * (std::uint64_t(ny) + 1), where);
    const bool floor = plane == grid_plane::xz;
    const glm::vec3 normal = floor ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    mesh m;
    for (std::uint32_t j = 0; j <= ny; ++j)
        for (std::uint32_t i = 0; i <= nx; ++i) {
            const double x = -0.5 * double(width) + double(width) * double(i) / double(nx);
            const double w = -0.5 * double(depth) + double(depth) * double(j) / double(ny);
            m.positions.push_back(floor ? glm::vec3(glm::dvec3(x, 0.0, w)) : glm::vec3(glm::dvec3(x, w, 0.0)));
            m.normals.push_back(normal);
        }
    const auto at = [&](std::uint32_t i, std::uint32_t j) { return j * (nx + 1) + i; };
    m.indices.reserve(6 * std::size_t(nx) * ny);
    for (std::uint32_t j = 0; j < ny; ++j)
        for (std::uint32_t i = 0; i < nx; ++i) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
            // X x Z = -Y, so the floor walks (a, c, d); X x Y = +Z, so the wall walks (a, b, d)
            if (floor) for (std::uint32_t k : {a, c, d, a, d, b}) m.indices.push_back(k);
            else for (std::uint32_t k : {a, b, d, a, d, c}) m.indices.push_back(k);
        }
    return m;
}

} // namespace illum
