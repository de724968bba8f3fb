// Tests of subdivide.hpp: midpoint subdivision counts, shared midpoints and watertightness,
// sphere projection, and Loop subdivision against Loop's weights and its limit positions.
#include <illum/mesh_cleanup.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/mesh_normals.hpp>
#include <illum/subdivide.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace illum;

static_assert(SubdivisionProjection<no_projection> && SubdivisionProjection<sphere_projection>);
static_assert(!SubdivisionProjection<uniform_weighting> && !SubdivisionProjection<int>);
static_assert(!no_projection::sets_normals && sphere_projection::sets_normals);

namespace {
// regular tetrahedron on alternate cube corners, faces wound outward
mesh tetrahedron() {
    mesh m;
    m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    m.indices = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
    return m;
}

void check_vec(const glm::vec3& got, const glm::dvec3& expected, double tolerance) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << ") expected (" << expected.x << ", " << expected.y
                 << ", " << expected.z << ")");
    CHECK(std::fabs(got.x - expected.x) <= tolerance);
    CHECK(std::fabs(got.y - expected.y) <= tolerance);
    CHECK(std::fabs(got.z - expected.z) <= tolerance);
}

// largest angle between the normals of two triangles sharing an edge
double max_dihedral(const mesh& m) {
    const auto normals = face_normals(m);
    const auto edges = detail::build_edge_table(m);
    double lowest = 1;
    for (std::size_t e = 0; e < edges.keys.size(); ++e) {
        if (edges.uses(e) != 2) continue;
        const std::size_t f = edges.use_corners[edges.use_offsets[e]] / 3, g = edges.use_corners[edges.use_offsets[e] + 1] / 3;
        lowest = std::min(lowest, double(glm::dot(normals[f], normals[g])));
    }
    return std::acos(std::min(1.0, lowest));
}
} // namespace

TEST_CASE("tetrahedron fixture is watertight and outward", "[subdivide]") {
    const mesh t = tetrahedron();
    CHECK(compute_edge_statistics(t).watertight());
    CHECK(signed_volume(t) == Approx(8.0 / 3.0).epsilon(1e-12)); // cube 8 minus 4 corners of 4/3
}

TEST_CASE("midpoint subdivision of one triangle: numbering and exact midpoints", "[subdivide]") {
    mesh m;
    m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
    m.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
    m.indices = {0, 1, 2};
    const mesh s = midpoint_subdivide(m);
    // edges in key order (0,1), (0,2), (1,2) -> vertices 3, 4, 5
    REQUIRE(s.positions.size() == 6);
    CHECK(s.positions[3] == glm::vec3(2, 0, 0));
    CHECK(s.positions[4] == glm::vec3(0, 2, 0));
    CHECK(s.positions[5] == glm::vec3(2, 2, 0));
    const std::vector<std::uint32_t> expected{0, 3, 4, 3, 1, 5, 4, 5, 2, 3, 5, 4};
    CHECK(s.indices == expected);
    // every child keeps the parent's winding: all face normals +Z
    for (const auto& n : face_normals(s)) CHECK(n == glm::vec3(0, 0, 1));
    // midpoint normals: normalize(n_a + n_b)
    check_vec(s.normals[3], glm::dvec3(1, 0, 1) / std::sqrt(2.0), 1e-7);
    CHECK(s.normals[4] == glm::vec3(0, 0, 1));
    CHECK(surface_area(s) == 8.0);
}

TEST_CASE("midpoint subdivision: V' = V + E, F' = 4F, closed meshes stay watertight", "[subdivide]") {
    for (const mesh& base : {tetrahedron(), icosahedron(1.0f), weld_vertices(cube(1.0f), 0.0f), torus(2, 0.5f, 6, 4)}) {
        mesh m = base;
        for (std::uint32_t level = 1; level <= 3; ++level) {
            const edge_statistics before = compute_edge_statistics(m);
            const mesh s = midpoint_subdivide(m);
            const edge_statistics after = compute_edge_statistics(s);
            CHECK(s.positions.size() == m.positions.size() + before.edges);
            CHECK(s.triangle_count() == 4 * m.triangle_count());
            CHECK(after.edges == 2 * before.edges + 3 * m.triangle_count());
            CHECK(after.watertight()); // shared midpoints: no cracks, no T-junctions
            // flat faces stay flat: the enclosed volume is unchanged
            CHECK(signed_volume(s) == Approx(signed_volume(base)).epsilon(1e-6));
            m = s;
        }
        CHECK(midpoint_subdivide(base, 3).indices == m.indices);
    }
    // an open grid: boundary edges double
    const mesh grid = plane_grid(1, 1, 3, 2);
    const mesh s = midpoint_subdivide(grid, 2);
    CHECK(compute_edge_statistics(s).boundary_edges == 4 * compute_edge_statistics(grid).boundary_edges);
    CHECK(surface_area(s) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("midpoint subdivision onto a sphere builds the icosphere", "[subdivide]") {
    const float r = 2.0f;
    const sphere_projection onto(glm::vec3(0), r);
    const mesh s = midpoint_subdivide(icosahedron(r), 2, onto);
    CHECK(s.positions.size() == 162);
    CHECK(s.triangle_count() == 320);
    CHECK(compute_edge_statistics(s).watertight());
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
        CHECK(glm::length(glm::dvec3(s.positions[v])) == Approx(r).epsilon(1e-6));
        check_vec(s.normals[v], glm::dvec3(s.positions[v]) / double(r), 1e-6);
    }
    CHECK(s.indices == icosphere(r, 2).indices);
    // the silhouette polygon approaches the circle: the volume deficit falls
    CHECK(signed_volume(s) > signed_volume(midpoint_subdivide(icosahedron(r), 1, onto)));
    // an off-centre sphere; a point at the centre goes to centre + (0, 0, radius)
    const sphere_projection shifted(glm::vec3(1, 2, 3), 0.5f);
    CHECK(shifted.project({1, 2, 3}) == glm::dvec3(1, 2, 3.5));
    CHECK(shifted.project({1, 2, 13}) == glm::dvec3(1, 2, 3.5));
    CHECK(shifted.project({1, -8, 3}) == glm::dvec3(1, 1.5, 3));
    CHECK_THROWS_WITH(sphere_projection(glm::vec3(0), 0.0f), Catch::Contains("radius"));
    CHECK_THROWS_WITH(sphere_projection(glm::vec3(NAN), 1.0f), Catch::Contains("center"));
    // a sphere reaching past float's range would put positions at +-Inf
    CHECK_THROWS_WITH(sphere_projection(glm::vec3(2e38f, 0, 0), 3e38f), Catch::Contains("float's range"));
    CHECK_NOTHROW(sphere_projection(glm::vec3(1e38f, 0, 0), 1e38f));
}

namespace {
/// A user projection that sends every point past float's range.
struct far_away {
    static constexpr bool sets_normals = false;
    glm::dvec3 project(const glm::dvec3& p) const noexcept { return p * 1e300; }
    glm::dvec3 normal(const glm::dvec3&) const noexcept { return {0, 0, 1}; }
};
} // namespace

TEST_CASE("a projection giving positions that are not finite in float is rejected", "[subdivide][errors]") {
    static_assert(SubdivisionProjection<far_away>);
    CHECK_THROWS_WITH(midpoint_subdivide(tetrahedron(), 1, far_away{}),
                      Catch::Contains("midpoint_subdivide") && Catch::Contains("not finite"));
    CHECK_THROWS_WITH(subdivide_silhouette(tetrahedron(), glm::vec3(0, 0, 5), 1, far_away{}),
                      Catch::Contains("subdivide_silhouette") && Catch::Contains("not finite"));
}

TEST_CASE("subdivision checks its level count", "[subdivide]") {
    const mesh t = tetrahedron();
    CHECK_THROWS_WITH(midpoint_subdivide(t, 13), Catch::Contains("levels"));
    CHECK_THROWS_WITH(loop_subdivide(icosphere(1, 6), 8), Catch::Contains("2^32"));
    CHECK(midpoint_subdivide(t, 0).positions == t.positions);
    mesh bad = t;
    bad.indices.push_back(9);
    CHECK_THROWS_AS(loop_subdivide(bad), invalid_parameter);
}

TEST_CASE("loop_beta is Loop's weight", "[subdivide]") {
    CHECK(loop_beta(3) == Approx(3.0 / 16).epsilon(1e-15));
    CHECK(loop_beta(6) == Approx(1.0 / 16).epsilon(1e-15));
    const double c = 0.375 + 0.25 * (std::sqrt(5.0) - 1) / 4; // cos 72 deg = (sqrt5 - 1)/4
    CHECK(loop_beta(5) == Approx((0.625 - c * c) / 5).epsilon(1e-14));
}

TEST_CASE("Loop on a tetrahedron: one step by hand, then the limit position", "[subdivide]") {
    const mesh t = tetrahedron();
    const mesh s = loop_subdivide(t);
    REQUIRE(s.positions.size() == 10);
    CHECK(s.triangle_count() == 16);
    CHECK(compute_edge_statistics(s).watertight());
    // valence 3, beta = 3/16: v' = 7/16 v + 3/16 (sum of the other three = -v) = v / 4
    for (std::size_t v = 0; v < 4; ++v) CHECK(s.positions[v] == t.positions[v] / 4.0f);
    // edge (a, b), opposite c, d = -(a + b) - ...: 3/8 (a + b) + 1/8 (c + d) = (a + b) / 4
    // edges in key order (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) -> vertices 4..9
    const std::pair<int, int> edge_order[6] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int e = 0; e < 6; ++e)
        CHECK(s.positions[4 + e] == (t.positions[edge_order[e].first] + t.positions[edge_order[e].second]) / 4.0f);
    // the 1-ring of a vertex is closed under the scheme: (v, ring mean m) evolves by
    // [[7/16, 9/16], [3/8, 5/8]] with eigenvalues 1 and 1/16; the limit is 2/5 v + 3/5 m = v/5,
    // so vertex 0 sits at (1/5 + 4/5 * 16^-L) (1, 1, 1) after L levels
    for (std::uint32_t level = 1; level <= 5; ++level) {
        const mesh l = loop_subdivide(t, level);
        const double expected = 0.2 + 0.8 * std::pow(1.0 / 16, level);
        check_vec(l.positions[0], glm::dvec3(expected), 1e-6);
    }
    // shrinks toward its smooth limit: positive volume, decreasing
    CHECK(signed_volume(loop_subdivide(t, 2)) < signed_volume(s));
    CHECK(signed_volume(loop_subdivide(t, 2)) > 0);
}

TEST_CASE("Loop on an icosahedron: vertex rule by hand, limit, smoothness", "[subdivide]") {
    const mesh ico = icosahedron(1.0f);
    const mesh s = loop_subdivide(ico);
    CHECK(s.positions.size() == 42);
    CHECK(compute_edge_statistics(s).watertight());
    // valence 5; the five neighbours of v sum to sqrt5 v (each has v.n = |v|^2 / sqrt5)
    const double beta = loop_beta(5);
    const double n = 5;
    const double scale1 = 1 - n * beta + std::sqrt(5.0) * beta;
    check_vec(s.positions[0], scale1 * glm::dvec3(ico.positions[0]), 1e-6);
    // one edge point by hand: edge (0, b) with its two opposite vertices c, d
    const auto edges = detail::build_edge_table(ico);
    const std::size_t e = 0; // smallest key: an edge of vertex 0
    REQUIRE(edges.first(e) == 0);
    const glm::dvec3 a(ico.positions[edges.first(e)]), b(ico.positions[edges.second(e)]);
    const glm::dvec3 c = detail::third_vertex(ico, edges.use_corners[edges.use_offsets[e]]);
    const glm::dvec3 d = detail::third_vertex(ico, edges.use_corners[edges.use_offsets[e] + 1]);
    check_vec(s.positions[12], 0.375 * (a + b) + 0.125 * (c + d), 1e-6);
    // limit: x v + (1 - x) m with x = 3 / (3 + 8 n beta), m = v / sqrt5; error falls by
    // lambda = 5/8 - n beta per level
    const double x = 3 / (3 + 8 * n * beta);
    const double limit = x + (1 - x) / std::sqrt(5.0);
    const double lambda = 0.625 - n * beta;
    for (std::uint32_t level = 1; level <= 5; ++level) {
        const double expected = limit + (1 - limit) * std::pow(lambda, level);
        check_vec(loop_subdivide(ico, level).positions[0], expected * glm::dvec3(ico.positions[0]), 2e-6);
    }
    // tangent-plane continuity of the limit: the largest dihedral angle halves per level
    const double d3 = max_dihedral(loop_subdivide(ico, 3)), d4 = max_dihedral(loop_subdivide(ico, 4));
    CHECK(d3 / d4 == Approx(2.0).epsilon(0.05));
    CHECK(max_dihedral(ico) > 0.7); // 180 - 138.19 degrees
    // normals recomputed because the input had them
    const mesh l = loop_subdivide(ico, 2);
    REQUIRE(l.normals.size() == l.positions.size());
    for (const auto& nn : l.normals) CHECK(glm::length(nn) == Approx(1.0f).epsilon(1e-6));
}

TEST_CASE("Loop boundary, corner and crease rules", "[subdivide]") {
    // one triangle: every vertex has two boundary edges -> 3/4 v + 1/8 (b1 + b2); edges -> midpoints
    mesh tri;
    tri.positions = {{0, 0, 0}, {8, 0, 0}, {0, 8, 0}};
    tri.indices = {0, 1, 2};
    const mesh s = loop_subdivide(tri);
    CHECK(s.normals.empty());
    CHECK(s.positions[0] == glm::vec3(1, 1, 0));
    CHECK(s.positions[1] == glm::vec3(6, 1, 0));
    CHECK(s.positions[2] == glm::vec3(1, 6, 0));
    CHECK(s.positions[3] == glm::vec3(4, 0, 0));
    CHECK(s.positions[5] == glm::vec3(4, 4, 0));
    // bow-tie: vertex 0 has four boundary edges -> a corner, it stays put
    mesh bow;
    bow.positions = {{0, 0, 0}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {7, 7, 7}};
    bow.indices = {0, 1, 2, 0, 3, 4};
    const mesh b = loop_subdivide(bow);
    CHECK(b.positions[0] == glm::vec3(0, 0, 0));
    CHECK(b.positions[5] == glm::vec3(7, 7, 7)); // unreferenced: untouched
    // a fin: edge (0, 1) used by three triangles is a crease, its point the midpoint
    mesh fin;
    fin.positions = {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, -1, 0}, {1, 0, 1}};
    fin.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    const mesh f = loop_subdivide(fin);
    CHECK(f.positions[5] == glm::vec3(1, 0, 0)); // edge (0,1) has the smallest key
    // a flat grid stays flat (interior rule is affine), interior vertices of valence 6
    const mesh g = loop_subdivide(plane_grid(2, 2, 4, 4), 2);
    for (const auto& p : g.positions) CHECK(p.y == 0.0f);
}

TEST_CASE("silhouette_edges: outlines of a cube and loops on a sphere", "[subdivide]") {
    const mesh c = weld_vertices(cube(1.0f), 0.0f);
    // from the +Z axis only the +Z face's two triangles face the eye: its 4 sides are the outline
    auto front = silhouette_edges(c, {0, 0, 10});
    CHECK(front.size() == 4);
    for (const mesh_edge& e : front) {
        CHECK(c.positions[e.first].z == 1.0f);
        CHECK(c.positions[e.second].z == 1.0f);
    }
    // from a corner direction three faces face the eye: a hexagonal outline
    CHECK(silhouette_edges(c, {10, 10, 10}).size() == 6);
    // on a closed mesh the outline is a union of loops: every vertex has even degree
    const mesh s = icosphere(1.0f, 2);
    const auto outline = silhouette_edges(s, {0.3f, 0.2f, 6.0f});
    REQUIRE_FALSE(outline.empty());
    std::vector<int> degree(s.positions.size(), 0);
    for (const mesh_edge& e : outline) {
        CHECK(e.first < e.second);
        ++degree[e.first];
        ++degree[e.second];
    }
    for (int d : degree) CHECK(d % 2 == 0);
    CHECK_THROWS_WITH(silhouette_edges(s, {NAN, 0, 0}), Catch::Contains("eye"));
}

TEST_CASE("subdivide_silhouette: red-green closure by hand", "[subdivide]") {
    // A = (0,1,2) faces the eye at (0,0,10), B = (1,0,3) is folded under it and faces away, so
    // edge (0,1) is on the silhouette: A and B split 1-to-4. C = (2,1,4) faces the eye and
    // shares edge (1,2) with A: one split edge, so it is bisected.
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5f, 1, -0.1f}, {1, 1, 0}};
    m.indices = {0, 1, 2, 1, 0, 3, 2, 1, 4};
    const mesh s = subdivide_silhouette(m, {0, 0, 10});
    // split edges in key order (0,1) (0,2) (0,3) (1,2) (1,3) -> vertices 5..9; (1,4), (2,4) stay
    REQUIRE(s.positions.size() == 10);
    CHECK(s.positions[5] == glm::vec3(0.5f, 0, 0));
    CHECK(s.positions[8] == glm::vec3(0.5f, 0.5f, 0));
    const std::vector<std::uint32_t> expected{0, 5, 6, 5, 1, 8, 6, 8, 2, 5, 8, 6,  // A
                                              1, 5, 9, 5, 0, 7, 9, 7, 3, 5, 7, 9,  // B
                                              2, 8, 4, 8, 1, 4};                  // C bisected
    CHECK(s.indices == expected);
    const edge_statistics e = compute_edge_statistics(s);
    CHECK(e.inconsistent_edges == 0);
    CHECK(e.non_manifold_edges == 0);
    // a viewer from whom nothing is on the outline changes nothing
    mesh flat = plane_grid(1, 1, 2, 2);
    CHECK(subdivide_silhouette(flat, {0, 5, 0}, 3).indices == flat.indices);
}

TEST_CASE("subdivide_silhouette smooths the outline like uniform subdivision, at a fraction of the cost",
          "[subdivide]") {
    const glm::vec3 eye(0.3f, 0.2f, 6.0f);
    const sphere_projection onto(glm::vec3(0), 1.0f);
    const auto sag = [&](const mesh& m) { // how far the outline's edges dip inside the sphere
        double worst = 0;
        for (const mesh_edge& e : silhouette_edges(m, eye))
            worst = std::max(worst, 1 - glm::length(0.5 * (glm::dvec3(m.positions[e.first]) + glm::dvec3(m.positions[e.second]))));
        return worst;
    };
    const mesh base = icosphere(1.0f, 1);
    double previous = sag(base);
    for (std::uint32_t level = 1; level <= 4; ++level) {
        INFO("level " << level);
        const mesh s = subdivide_silhouette(base, eye, level, onto);
        const mesh uniform = icosphere(1.0f, 1 + level);
        CHECK(compute_edge_statistics(s).watertight());
        for (std::size_t v = 0; v < s.positions.size(); ++v) {
            CHECK(glm::length(glm::dvec3(s.positions[v])) == Approx(1.0).epsilon(1e-6));
            CHECK(glm::length(glm::dvec3(s.normals[v]) - glm::dvec3(s.positions[v])) <= 1e-6);
        }
        // outline edges halve per level: the sag 1 - cos(theta/2) quarters
        const double now = sag(s);
        CHECK(previous / now >= 3.5);
        CHECK(now <= 1.05 * sag(uniform));
        CHECK(s.triangle_count() < uniform.triangle_count());
        // the refined band is O(outline length), uniform refinement O(area): by level 4 the
        // silhouette version needs under a tenth of the triangles
        if (level == 4) CHECK(10 * s.triangle_count() < uniform.triangle_count());
        previous = now;
    }
}

TEST_CASE("subdividing before averaging cures unrepresentative vertex normals", "[subdivide]") {
    // the seed's corrugated surface: strips alternately rising and falling at 45 degrees.
    // Angle weighting gives each planar strip 90 degrees at a ridge or valley vertex, so every
    // interior vertex normal is exactly +Y: shading would see a flat sheet.
    mesh zigzag = plane_grid(4, 1, 4, 1);
    for (std::size_t v = 0; v < zigzag.positions.size(); ++v) zigzag.positions[v].y = float((v % 5) % 2);
    zigzag.normals.clear();
    const auto before = vertex_normals(zigzag, angle_weighting{});
    for (std::size_t v = 0; v < zigzag.positions.size(); ++v)
        if (v % 5 != 0 && v % 5 != 4) check_vec(before[v], {0, 1, 0}, 1e-7);
    // after one midpoint subdivision the new vertices inside each strip see only that strip:
    // rising strips (y = x + 2 for x in [-2, -1]) have normal (-1, 1, 0)/sqrt2, falling ones (1, 1, 0)/sqrt2
    const mesh fine = midpoint_subdivide(zigzag);
    const auto after = vertex_normals(fine, angle_weighting{});
    const double h = 1 / std::sqrt(2.0);
    std::size_t inside = 0;
    for (std::size_t v = zigzag.positions.size(); v < fine.positions.size(); ++v) {
        const double x = fine.positions[v].x;
        const double strip = std::floor(x + 2);
        if (x + 2 == strip) continue; // on a ridge or valley line: still the average
        ++inside;
        const bool rising = int(strip) % 2 == 0;
        check_vec(after[v], {rising ? -h : h, h, 0}, 1e-6);
    }
    CHECK(inside == 4 * 3); // per strip: two long edges' midpoints and the diagonal's
}
