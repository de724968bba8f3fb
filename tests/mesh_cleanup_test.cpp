// Tests of mesh_cleanup.hpp: welding within an epsilon, collapsed triangles, unreferenced
// vertices, the locality order.
#include <illum/mesh_cleanup.hpp>
#include <illum/mesh_generators.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <tuple>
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

namespace {
/// The mesh with its vertices renumbered and its triangles reordered at random.
mesh shuffled(const mesh& m, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint32_t> to(m.positions.size());
    for (std::size_t i = 0; i < to.size(); ++i) to[i] = std::uint32_t(i);
    std::shuffle(to.begin(), to.end(), rng);
    mesh r;
    r.positions.resize(m.positions.size());
    r.normals.resize(m.normals.size());
    for (std::size_t i = 0; i < to.size(); ++i) {
        r.positions[to[i]] = m.positions[i];
        if (!m.normals.empty()) r.normals[to[i]] = m.normals[i];
    }
    std::vector<std::size_t> order(m.indices.size() / 3);
    for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t t : order)
        for (std::size_t k = 0; k < 3; ++k) r.indices.push_back(to[m.indices[3 * t + k]]);
    return r;
}

/// Every triangle as its corners' (position, normal) in corner order, sorted: the triangles a
/// mesh draws, whatever the numbering and order.
std::vector<std::array<std::tuple<float, float, float, float, float, float>, 3>> corner_lists(const mesh& m) {
    std::vector<std::array<std::tuple<float, float, float, float, float, float>, 3>> out;
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        std::array<std::tuple<float, float, float, float, float, float>, 3> tri;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * t + k];
            const glm::vec3 p = m.positions[v], n = m.normals.empty() ? glm::vec3(0) : m.normals[v];
            tri[k] = {p.x, p.y, p.z, n.x, n.y, n.z};
        }
        out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
}
} // namespace

TEST_CASE("morton3 interleaves the cell bits, x lowest", "[mesh_cleanup]") {
    CHECK(detail::morton3(0, 0, 0) == 0u);
    CHECK(detail::morton3(1, 0, 0) == 1u);
    CHECK(detail::morton3(0, 1, 0) == 2u);
    CHECK(detail::morton3(0, 0, 1) == 4u);
    CHECK(detail::morton3(2, 0, 0) == 8u);
    // x = 011, y = 101, z = 110: bit triples (z y x) from the lowest: 011, 101, 110
    CHECK(detail::morton3(3, 5, 6) == 0b110'101'011u);
    CHECK(detail::morton3(1023, 1023, 1023) == (1u << 30) - 1);
    CHECK(detail::morton3(1024, 0, 0) == 0u); // bits above 10 are ignored
}

TEST_CASE("reorder_for_locality sorts triangles along the Z curve and numbers vertices by first use",
          "[mesh_cleanup]") {
    // four unit triangles along x, given right to left, and a vertex no triangle uses
    mesh m;
    for (int i = 0; i < 4; ++i) {
        m.positions.push_back({float(i), 0, 0});
        m.positions.push_back({float(i) + 1, 0, 0});
        m.positions.push_back({float(i), 1, 0});
    }
    m.positions.push_back({9, 9, 9});
    for (int i = 3; i >= 0; --i)
        m.indices.insert(m.indices.end(), {std::uint32_t(3 * i + 1), std::uint32_t(3 * i + 2), std::uint32_t(3 * i)});
    const mesh r = reorder_for_locality(m);
    // left to right; corners in their own order (1, 2, 0 of each triangle), numbered by first use
    const std::vector<std::uint32_t> expected_indices{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    CHECK(r.indices == expected_indices);
    REQUIRE(r.positions.size() == 12); // the unused vertex dropped
    for (int i = 0; i < 4; ++i) {
        CHECK(r.positions[std::size_t(3 * i)] == glm::vec3(float(i) + 1, 0, 0));
        CHECK(r.positions[std::size_t(3 * i + 1)] == glm::vec3(float(i), 1, 0));
        CHECK(r.positions[std::size_t(3 * i + 2)] == glm::vec3(float(i), 0, 0));
    }
    CHECK(r.normals.empty());
    // all triangles in one cell (every position equal): the order is kept (stable sort)
    mesh flat_point;
    flat_point.positions.assign(3, glm::vec3(2, 2, 2));
    flat_point.indices = {2, 1, 0, 0, 1, 2, 1, 2, 0};
    const mesh q = reorder_for_locality(flat_point);
    const std::vector<std::uint32_t> first_use{0, 1, 2, 2, 1, 0, 1, 0, 2};
    CHECK(q.indices == first_use);
    CHECK(reorder_for_locality(mesh{}).indices.empty());
}

TEST_CASE("reorder_for_locality of a shuffled sphere: the same triangles, in Morton order, vertices by first use",
          "[mesh_cleanup]") {
    const mesh sphere = uv_sphere(2.0f, 40, 60);
    const mesh mixed = shuffled(sphere, 3);
    const mesh r = reorder_for_locality(mixed);
    REQUIRE(r.indices.size() == sphere.indices.size());
    REQUIRE(r.normals.size() == r.positions.size());
    CHECK(corner_lists(r) == corner_lists(sphere)); // corners (position and normal) in their order
    // first uses number the vertices 0, 1, 2, ... and every vertex is used
    std::uint32_t next = 0;
    std::vector<bool> seen(r.positions.size(), false);
    for (std::uint32_t v : r.indices) {
        REQUIRE(v < r.positions.size());
        if (!seen[v]) {
            REQUIRE(v == next);
            seen[v] = true;
            ++next;
        }
    }
    CHECK(next == r.positions.size());
    // the centroid codes never decrease (the grid over the sphere's box [-2, 2]^3)
    std::uint32_t previous = 0;
    int decreases = 0;
    for (std::size_t t = 0; t < r.indices.size() / 3; ++t) {
        glm::dvec3 c(0);
        for (std::size_t k = 0; k < 3; ++k) c += glm::dvec3(r.positions[r.indices[3 * t + k]]) / 3.0;
        std::uint32_t cell[3];
        glm::vec3 lo = r.positions[0], hi = r.positions[0];
        for (const glm::vec3& p : r.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        for (int a = 0; a < 3; ++a)
            cell[a] = std::uint32_t(std::clamp(std::floor((c[a] - lo[a]) / (double(hi[a]) - lo[a]) * 1024.0), 0.0, 1023.0));
        const std::uint32_t code = detail::morton3(cell[0], cell[1], cell[2]);
        decreases += code < previous;
        previous = code;
    }
    CHECK(decreases == 0);
    // a triangle and the next share a vertex far more often than in the shuffled order
    const auto shared_neighbours = [](const mesh& x) {
        int shared = 0;
        for (std::size_t t = 0; t + 1 < x.indices.size() / 3; ++t)
            for (std::size_t a = 0; a < 3; ++a)
                for (std::size_t b = 0; b < 3; ++b) shared += x.indices[3 * t + a] == x.indices[3 * t + 3 + b];
        return shared;
    };
    CHECK(shared_neighbours(r) > 10 * shared_neighbours(mixed));
}

TEST_CASE("reorder_for_locality checks the mesh", "[mesh_cleanup]") {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 3};
    CHECK_THROWS_AS(reorder_for_locality(m), invalid_parameter);
    m.indices = {0, 1, 2};
    m.positions[1].x = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_AS(reorder_for_locality(m), invalid_parameter);
}
