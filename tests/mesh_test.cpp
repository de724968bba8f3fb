// Tests of mesh.hpp: validation, polygon fan splitting, edge topology and measurements.
#include <illum/mesh.hpp>

#include <catch2/catch.hpp>

#include <limits>

#include <cstdint>
#include <vector>

using namespace illum;

namespace {
// unit cube corners, bit 0 = x, bit 1 = y, bit 2 = z
std::vector<glm::vec3> cube_corners() {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 8; ++i) p.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
    return p;
}
// the six faces as quads, CCW seen from outside
const std::vector<std::uint32_t> cube_quads{0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
} // namespace

TEST_CASE("mesh::validate keeps its rules", "[mesh]") {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    CHECK_NOTHROW(m.validate());
    m.indices = {0, 1, 3};
    CHECK_THROWS_AS(m.validate(), invalid_parameter);
    m.indices = {0, 1};
    CHECK_THROWS_AS(m.validate(), invalid_parameter);
}

TEST_CASE("mesh::validate rejects every non-finite component and names a bad index", "[mesh]") {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.indices = {0, 1, 2, 2, 1, 3};
    const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
    m.positions[3] = {big, -big, tiny};
    CHECK_NOTHROW(m.validate()); // the extremes of the finite floats pass
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                      -std::numeric_limits<float>::infinity()})
        for (int vertex = 0; vertex < 4; ++vertex)
            for (int c = 0; c < 3; ++c) {
                mesh p = m, n = m;
                p.positions[std::size_t(vertex)][c] = bad;
                n.normals[std::size_t(vertex)][c] = bad;
                CHECK_THROWS_WITH(p.validate(), Catch::Contains("positions must be finite"));
                CHECK_THROWS_WITH(n.validate(), Catch::Contains("normals must be finite"));
            }
    m.indices = {0, 1, 2, 3, 7, 1};
    CHECK_THROWS_WITH(m.validate(), Catch::Contains("index 7 out of range (4 positions)"));
    m.indices = {0, 1, 4};
    CHECK_THROWS_WITH(m.validate(), Catch::Contains("index 4 out of range"));
    m.indices = {};
    m.positions.clear();
    m.normals.clear();
    CHECK_NOTHROW(m.validate());
}

TEST_CASE("triangulate_polygons splits polygons into fans keeping the winding", "[mesh]") {
    // a triangle, a quad and a pentagon
    std::vector<glm::vec3> p(8, glm::vec3(0));
    const std::vector<std::uint32_t> sizes{3, 4, 5};
    const std::vector<std::uint32_t> idx{0, 1, 2, 3, 4, 5, 6, 7, 6, 5, 4, 3};
    const mesh m = triangulate_polygons(p, sizes, idx);
    // (k - 2) triangles per face: 1 + 2 + 3
    REQUIRE(m.triangle_count() == 6);
    const std::vector<std::uint32_t> expected{0, 1, 2, 3, 4, 5, 3, 5, 6, 7, 6, 5, 7, 5, 4, 7, 4, 3};
    CHECK(m.indices == expected);
    CHECK(m.normals.empty());
}

TEST_CASE("triangulate_polygons rejects bad input naming the parameter", "[mesh]") {
    const std::vector<glm::vec3> p(4, glm::vec3(0));
    const std::vector<std::uint32_t> idx{0, 1, 2, 3};
    const std::vector<std::uint32_t> two{2, 2};
    const std::vector<std::uint32_t> three{3};
    const std::vector<std::uint32_t> four{4};
    const std::vector<std::uint32_t> bad_idx{0, 1, 4};
    CHECK_THROWS_WITH(triangulate_polygons(p, two, idx), Catch::Contains("face_sizes"));
    CHECK_THROWS_WITH(triangulate_polygons(p, three, idx), Catch::Contains("sum"));
    CHECK_THROWS_WITH(triangulate_polygons(p, three, bad_idx), Catch::Contains("polygon_indices"));
    CHECK_NOTHROW(triangulate_polygons(p, four, idx));
}

TEST_CASE("a quad cube is closed, consistently wound and encloses volume 1", "[mesh]") {
    const std::vector<std::uint32_t> sizes(6, 4);
    const mesh m = triangulate_polygons(cube_corners(), sizes, cube_quads);
    REQUIRE(m.triangle_count() == 12);
    const edge_statistics e = compute_edge_statistics(m);
    // E = V + F - 2 = 8 + 12 - 2 (12 cube edges + 6 diagonals)
    CHECK(e.edges == 18);
    CHECK(e.boundary_edges == 0);
    CHECK(e.non_manifold_edges == 0);
    CHECK(e.inconsistent_edges == 0);
    CHECK(e.watertight());
    // the corners are exact in float, so the volume and area are exact
    CHECK(signed_volume(m) == 1.0);
    CHECK(surface_area(m) == 6.0);

    // flipping one triangle breaks consistency but not closedness
    mesh flipped = m;
    std::swap(flipped.indices[1], flipped.indices[2]);
    const edge_statistics f = compute_edge_statistics(flipped);
    CHECK(f.closed());
    CHECK_FALSE(f.watertight());
    CHECK(f.inconsistent_edges == 3);

    // reversing every triangle negates the volume
    mesh inside_out = m;
    for (std::size_t t = 0; t < inside_out.triangle_count(); ++t)
        std::swap(inside_out.indices[3 * t + 1], inside_out.indices[3 * t + 2]);
    CHECK(signed_volume(inside_out) == -1.0);
    CHECK(compute_edge_statistics(inside_out).watertight());
}

TEST_CASE("edge statistics see holes and fins", "[mesh]") {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    m.indices = {0, 1, 2};
    edge_statistics e = compute_edge_statistics(m);
    CHECK(e.edges == 3);
    CHECK(e.boundary_edges == 3);
    CHECK_FALSE(e.closed());
    // three triangles on edge (0, 1): a fin
    m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    e = compute_edge_statistics(m);
    CHECK(e.non_manifold_edges == 1);
    CHECK(e.boundary_edges == 6);
    CHECK(e.edges == 7);
}

TEST_CASE("edge statistics see a T-junction as a crack", "[mesh]") {
    // The seed's shared-vertex problem: vertex 4, the midpoint of edge (0, 1), is a corner of
    // the two triangles above the edge but not of the one below it, whose edge (0, 1) then has
    // no partner: the shading (and the coverage) along it need not match. The four boundary
    // edges of the outline plus (0, 1), (1, 4), (4, 0) along the crack; one interior edge (3, 4).
    mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {1, -1, 0}, {1, 1, 0}, {1, 0, 0}};
    m.indices = {0, 2, 1, 0, 4, 3, 4, 1, 3};
    edge_statistics e = compute_edge_statistics(m);
    CHECK(e.edges == 8);
    CHECK(e.boundary_edges == 7);
    CHECK(e.non_manifold_edges == 0);
    CHECK(e.inconsistent_edges == 0);
    CHECK_FALSE(e.closed());
    // splitting the lower triangle at vertex 4 removes the T-junction: (0, 4) and (4, 1) are
    // each shared by two triangles, and only the outline is left open
    m.indices = {0, 2, 4, 4, 2, 1, 0, 4, 3, 4, 1, 3};
    e = compute_edge_statistics(m);
    CHECK(e.edges == 8);
    CHECK(e.boundary_edges == 4);
    CHECK(e.inconsistent_edges == 0);
}
