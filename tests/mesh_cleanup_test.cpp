// Tests of mesh_cleanup.hpp: welding within an epsilon, collapsed triangles, unreferenced vertices.
#include <illum/mesh_cleanup.hpp>
#include <illum/mesh_generators.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace illum;

TEST_CASE("remove_collapsed_triangles drops repeated-index triangles only", "[mesh_cleanup]") {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    m.indices = {0, 0, 1, 0, 1, 2, 1, 2, 2, 0, 1, 3, 3, 1, 3};
    const mesh r = remove_collapsed_triangles(m);
    // (0,1,2) is flat but has three distinct vertices: kept
    const std::vector<std::uint32_t> expected{0, 1, 2, 0, 1, 3};
    CHECK(r.indices == expected);
    CHECK(r.positions == m.positions);
}

TEST_CASE("remove_unreferenced_vertices compacts and keeps order", "[mesh_cleanup]") {
    mesh m;
    m.positions = {{0, 0, 0}, {9, 9, 9}, {1, 0, 0}, {8, 8, 8}, {0, 1, 0}};
    m.normals = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
    m.indices = {4, 0, 2};
    const mesh r = remove_unreferenced_vertices(m);
    CHECK(r.positions == std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    CHECK(r.normals == std::vector<glm::vec3>{{0, 0, 1}, {0, 1, 0}, {0, 0, -1}});
    CHECK(r.indices == std::vector<std::uint32_t>{2, 0, 1});
    CHECK_NOTHROW(r.validate());
}

TEST_CASE("weld_vertices merges within epsilon, greedily and without chaining", "[mesh_cleanup]") {
    mesh m;
    // 0 and 1 are 0.6 apart, 1 and 2 are 0.6 apart, 0 and 2 are 1.2 apart; epsilon 1
    m.positions = {{0, 0, 0}, {0.6f, 0, 0}, {1.2f, 0, 0}, {0, 5, 0}, {0, 5, 1.0f}, {0, 5, 1.0001f}};
    m.indices = {0, 3, 2, 1, 2, 4, 0, 3, 5};
    const mesh w = weld_vertices(m, 1.0f);
    // 1 joins 0; 2 is out of 0's reach and survives; 4 joins 3 (distance exactly 1 <= 1);
    // 5 is 1.0001 from 3 and survives
    CHECK(w.positions == std::vector<glm::vec3>{{0, 0, 0}, {1.2f, 0, 0}, {0, 5, 0}, {0, 5, 1.0001f}});
    CHECK(w.indices == std::vector<std::uint32_t>{0, 2, 1, 0, 1, 2, 0, 2, 3});
    CHECK(w.normals.empty());
}

TEST_CASE("weld_vertices joins the lowest-numbered survivor in reach, whatever cell it is in", "[mesh_cleanup]") {
    // epsilon 1 (grid cells 2 wide): A = 0 and Q = 2 lie in x-cell 1, P = 1 in x-cell 0; C = 3
    // is within 0.9 of both A and P (which are 1.8 apart), and 1.5+ away from Q
    mesh m;
    m.positions = {{2.8f, 0, 0}, {1.0f, 0, 0}, {2.0f, 0, 1.5f}, {1.9f, 0, 0}};
    m.indices = {0, 1, 2, 3, 1, 2};
    const mesh w = weld_vertices(m, 1.0f);
    REQUIRE(w.positions.size() == 3);
    CHECK(w.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 1, 2}); // C -> A, not P
}

TEST_CASE("weld_vertices: exact mode, signed zero, collapsed triangles, cell boundaries", "[mesh_cleanup]") {
    mesh m;
    m.positions = {{0, 0, 0}, {-0.0f, 0, 0}, {1, 0, 0}, {1, 1e-7f, 0}, {0, 1, 0}};
    m.indices = {0, 2, 4, 1, 2, 4, 0, 1, 2, 2, 3, 4};
    const mesh exact = weld_vertices(m, 0.0f);
    CHECK(exact.positions.size() == 4); // +0 == -0, 1e-7 != 0
    // the two copies of (0, 2, 4) stay (distinct indices); (0, 1, 2) collapsed and is gone
    CHECK(exact.indices == std::vector<std::uint32_t>{0, 1, 3, 0, 1, 3, 1, 2, 3});
    const mesh loose = weld_vertices(m, 1e-6f);
    CHECK(loose.positions.size() == 3);
    CHECK(loose.triangle_count() == 2);
    // points on either side of a grid-cell boundary still merge
    mesh straddle;
    straddle.positions = {{0.999f, 0, 0}, {1.001f, 0, 0}, {0, 0, 0}};
    straddle.indices = {0, 1, 2};
    CHECK(weld_vertices(straddle, 1.0f).positions.size() == 1);
    CHECK(weld_vertices(straddle, 0.01f).positions.size() == 2);
    // tiny epsilon with huge coordinates: the cell index is clamped, never overflows
    mesh huge;
    huge.positions = {{1e30f, -1e30f, 3e38f}, {1e30f, -1e30f, 3e38f}, {0, 0, 0}};
    huge.indices = {0, 1, 2};
    const mesh h = weld_vertices(huge, std::numeric_limits<float>::denorm_min());
    CHECK(h.positions.size() == 2);
    CHECK(h.triangle_count() == 0);
}

TEST_CASE("weld_vertices by position and normal keeps a cube's sharp edges", "[mesh_cleanup]") {
    const mesh c = cube(1.0f);
    CHECK(weld_vertices(c, 1e-5f).positions.size() == 8);
    const mesh sharp = weld_vertices(c, 1e-5f, weld_mode::position_and_normal);
    CHECK(sharp.positions.size() == 24);
    CHECK(sharp.normals == c.normals);
    CHECK(sharp.indices == c.indices);
    // duplicates with equal normals do merge
    mesh twice = c;
    const auto n = std::uint32_t(c.positions.size());
    twice.positions.insert(twice.positions.end(), c.positions.begin(), c.positions.end());
    twice.normals.insert(twice.normals.end(), c.normals.begin(), c.normals.end());
    for (std::uint32_t i : c.indices) twice.indices.push_back(i + n);
    const mesh merged = weld_vertices(twice, 0.0f, weld_mode::position_and_normal);
    CHECK(merged.positions.size() == 24);
    CHECK(merged.triangle_count() == 24);
}

TEST_CASE("weld_vertices checks epsilon", "[mesh_cleanup]") {
    const mesh c = cube(1.0f);
    CHECK_THROWS_WITH(weld_vertices(c, -1.0f), Catch::Contains("epsilon"));
    CHECK_THROWS_WITH(weld_vertices(c, std::nanf("")), Catch::Contains("epsilon"));
    CHECK_THROWS_WITH(weld_vertices(c, std::numeric_limits<float>::infinity()), Catch::Contains("epsilon"));
}
