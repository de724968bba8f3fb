// Indexed triangle meshes: positions, normals and triangle indices, checked at the door.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "error.hpp"

namespace illum {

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
        for (std::uint32_t i : indices)
            if (i >= positions.size())
                detail::fail("mesh", ("index " + std::to_string(i) + " out of range (" +
                                      std::to_string(positions.size()) + " positions)").c_str());
        for (const auto& p : positions)
            detail::require(detail::is_finite(p.x) && detail::is_finite(p.y) && detail::is_finite(p.z), "mesh",
                            "positions must be finite");
        for (const auto& n : normals)
            detail::require(detail::is_finite(n.x) && detail::is_finite(n.y) && detail::is_finite(n.z), "mesh",
                            "normals must be finite");
    }
};

} // namespace illum
