// Wavefront OBJ input and output for illum::mesh: loading through tinyobjloader (polygons
// fan-split into triangles, file normals kept or vertex normals computed) and plain saving.
// Not part of illum.hpp: include it explicitly and link tinyobjloader::tinyobjloader.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <tiny_obj_loader.h>

#include "../mesh.hpp"
#include "../mesh_normals.hpp"

namespace illum {

/// Thrown when an OBJ file cannot be read or written, or its contents are malformed; the
/// message names the function, the file (or "<string>") and the problem.
class obj_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {

[[noreturn]] inline void obj_fail(const std::string& source, const std::string& what) {
    throw obj_error("load_obj: " + source + ": " + what);
}

inline glm::vec3 obj_triple(const std::vector<tinyobj::real_t>& values, std::size_t i) {
    return {float(values[3 * i]), float(values[3 * i + 1]), float(values[3 * i + 2])};
}

/// Turns a parsed OBJ into a mesh (see load_obj for the rules).
template <NormalWeighting W>
mesh obj_to_mesh(const tinyobj::ObjReader& reader, const std::string& source) {
    if (reader.Warning().find("Degenerated face") != std::string::npos)
        obj_fail(source, "a face has fewer than 3 vertices");
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::size_t position_count = attrib.vertices.size() / 3, normal_count = attrib.normals.size() / 3;
    if (position_count > std::numeric_limits<std::uint32_t>::max()) obj_fail(source, "too many vertices");

    std::vector<std::uint32_t> face_sizes;
    std::vector<tinyobj::index_t> corners;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        // tinyobjloader counts a face's vertices in an unsigned char: a face of 256 or more
        // wraps, and the counts no longer add up to the shape's corners
        std::size_t counted = 0;
        for (const auto size : shape.mesh.num_face_vertices) {
            face_sizes.push_back(std::uint32_t(size));
            counted += std::size_t(size);
        }
        if (counted != shape.mesh.indices.size())
            obj_fail(source, "a face has 256 or more vertices (tinyobjloader counts at most 255)");
        corners.insert(corners.end(), shape.mesh.indices.begin(), shape.mesh.indices.end());
    }
    if (face_sizes.empty()) obj_fail(source, "no faces");
    bool all_normals = true, same_numbering = true;
    for (const tinyobj::index_t& c : corners) {
        if (c.vertex_index < 0 || std::size_t(c.vertex_index) >= position_count)
            obj_fail(source, "face vertex index " + std::to_string(c.vertex_index + 1) + " out of range (" +
                                 std::to_string(position_count) + " vertices)");
        if (c.normal_index >= 0 && std::size_t(c.normal_index) >= normal_count)
            obj_fail(source, "face normal index " + std::to_string(c.normal_index + 1) + " out of range (" +
                                 std::to_string(normal_count) + " normals)");
        all_normals = all_normals && c.normal_index >= 0;
        same_numbering = same_numbering && (c.normal_index < 0 || c.normal_index == c.vertex_index);
    }
    const auto checked_normal = [&](int index) {
        const glm::vec3 n = obj_triple(attrib.normals, std::size_t(index));
        const double length = glm::length(to_dvec(n));
        if (!(length > 0.0) || !is_finite(length))
            obj_fail(source, "normal " + std::to_string(index + 1) + " is zero or not finite");
        return glm::vec3(to_dvec(n) / length);
    };

    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> polygon_indices;
    polygon_indices.reserve(corners.size());
    if (same_numbering) {
        // keep the file's vertex numbering (and unreferenced vertices)
        positions.reserve(position_count);
        for (std::size_t v = 0; v < position_count; ++v) positions.push_back(obj_triple(attrib.vertices, v));
        if (all_normals) normals.assign(position_count, fallback_normal);
        for (const tinyobj::index_t& c : corners) {
            polygon_indices.push_back(std::uint32_t(c.vertex_index));
            if (all_normals) normals[std::size_t(c.vertex_index)] = checked_normal(c.normal_index);
        }
    } else {
        // a vertex per distinct (position, normal) pair, in order of first use
        std::map<std::pair<int, int>, std::uint32_t> vertex_of;
        for (const tinyobj::index_t& c : corners) {
            const std::pair<int, int> key{c.vertex_index, all_normals ? c.normal_index : -1};
            auto [it, inserted] = vertex_of.try_emplace(key, std::uint32_t(positions.size()));
            if (inserted) {
                positions.push_back(obj_triple(attrib.vertices, std::size_t(c.vertex_index)));
                if (all_normals) normals.push_back(checked_normal(c.normal_index));
            }
            polygon_indices.push_back(it->second);
        }
    }
    for (const glm::vec3& p : positions)
        if (!is_finite(p.x) || !is_finite(p.y) || !is_finite(p.z)) obj_fail(source, "a vertex position is not finite");
    mesh result = triangulate_polygons(std::move(positions), face_sizes, polygon_indices);
    if (all_normals) result.normals = std::move(normals);
    else result.normals = vertex_normals(result, W{});
    return result;
}

inline tinyobj::ObjReaderConfig obj_config() {
    tinyobj::ObjReaderConfig config;
    config.triangulate = false; // fan splitting is ours (triangulate_polygons)
    config.vertex_color = false;
    return config;
}

} // namespace detail

/// Loads the faces of every object/group of an OBJ file into one mesh.
/// - Polygons are split into triangle fans (triangulate_polygons), keeping their winding.
/// - Normals: when every face corner names a normal (`f v//vn` or `v/vt/vn`), the file's
///   normals are used (renormalised); otherwise vertex normals are computed with weighting W
///   (the seed's average by default). Texture coordinates, materials, lines and points are ignored.
/// - Numbering: when no corner pairs a position with a differently numbered normal, vertex i of
///   the mesh is the file's i-th `v` (unreferenced ones included); otherwise each distinct
///   (position, normal) pair becomes a vertex, in order of first use.
/// Errors (obj_error): the file cannot be opened or parsed (tinyobjloader's message), a face
/// has fewer than 3 vertices, an index is out of range, a coordinate is not finite, a used
/// normal is zero, or the file has no faces.
template <NormalWeighting W = uniform_weighting>
mesh load_obj(const std::filesystem::path& path, W = {}) {
    std::string source = path.string();
    source.insert(source.begin(), '\'');
    source.push_back('\'');
    std::ifstream probe(path);
    if (!probe) detail::obj_fail(source, "cannot open the file");
    probe.close();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path.string(), detail::obj_config()))
        detail::obj_fail(source, reader.Error().empty() ? "parse error" : reader.Error());
    return detail::obj_to_mesh<W>(reader, source);
}

/// load_obj on OBJ text held in memory (no material library).
template <NormalWeighting W = uniform_weighting>
mesh parse_obj(const std::string& text, W = {}) {
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, "", detail::obj_config()))
        detail::obj_fail("<string>", reader.Error().empty() ? "parse error" : reader.Error());
    return detail::obj_to_mesh<W>(reader, "<string>");
}

/// OBJ text of a mesh: `v x y z` per position in the shortest decimal form that reads back as
/// the same float (std::to_chars), `vn` per normal when present, and `f a//a b//b c//c`
/// (1-based) or `f a b c` per triangle. Locale independent. Rules (invalid_parameter): the
/// mesh valid.
inline std::string to_obj(const mesh& m) {
    m.validate();
    std::string out;
    out.reserve(40 * (m.positions.size() + m.normals.size()) + 40 * m.triangle_count() + 64);
    char buffer[32];
    const auto put_float = [&](float value) {
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
        out.append(buffer, r.ptr);
    };
    const auto put_index = [&](std::uint64_t value) {
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
        out.append(buffer, r.ptr);
    };
    const auto put_vector = [&](const char* tag, const glm::vec3& v) {
        out += tag;
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            put_float(v[k]);
        }
        out += '\n';
    };
    out += "# illum mesh: ";
    put_index(m.positions.size());
    out += " vertices, ";
    put_index(m.triangle_count());
    out += " triangles\n";
    for (const glm::vec3& p : m.positions) put_vector("v", p);
    for (const glm::vec3& n : m.normals) put_vector("vn", n);
    const bool normals = !m.normals.empty();
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        out += 'f';
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t i = std::uint64_t(m.indices[3 * t + k]) + 1;
            out += ' ';
            put_index(i);
            if (normals) {
                out += "//";
                put_index(i);
            }
        }
        out += '\n';
    }
    return out;
}

/// Writes to_obj(m) to `path`. Errors: obj_error when the file cannot be written.
inline void save_obj(const mesh& m, const std::filesystem::path& path) {
    const std::string text = to_obj(m);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) throw obj_error("save_obj: '" + path.string() + "': cannot open the file for writing");
    file << text;
    file.flush();
    if (!file) throw obj_error("save_obj: '" + path.string() + "': write failed");
}

} // namespace illum
