// Tests of mesh_normals.hpp: face normals, weighted vertex normals and crease splitting.
#include <illum/mesh_cleanup.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/mesh_normals.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace illum;

// the weighting policies model the concept; unrelated types do not
static_assert(NormalWeighting<uniform_weighting> && NormalWeighting<area_weighting> && NormalWeighting<angle_weighting>);
static_assert(!NormalWeighting<int> && !NormalWeighting<mesh>);

namespace {
constexpr double pi = 3.14159265358979323846;

void check_vec(const glm::vec3& got, const glm::dvec3& expected, double tolerance) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << ") expected (" << expected.x << ", " << expected.y
                 << ", " << expected.z << ")");
    CHECK(std::fabs(got.x - expected.x) <= tolerance);
    CHECK(std::fabs(got.y - expected.y) <= tolerance);
    CHECK(std::fabs(got.z - expected.z) <= tolerance);
}

// Vertex 0 at the origin shared by three triangles: two in the z = 0 plane (the unit square's
// lower-left triangle split along the diagonal to (1, 1, 0): 45 degrees and area 1/2 each) and
// one in the x = 0 plane (legs 2 and 3: 90 degrees, area 3).
mesh split_fan() {
    mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 2, 0}, {0, 0, 3}};
    m.indices = {0, 1, 2, 0, 2, 3, 0, 4, 5};
    return m;
}
} // namespace

TEMPLATE_TEST_CASE("face_normal follows the right-hand rule", "[mesh_normals]", float, double) {
    using V = glm::vec<3, TestType>;
    const V a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    CHECK(face_normal(a, b, c) == V(0, 0, 1));
    CHECK(face_normal(a, c, b) == V(0, 0, -1));
    // (b - a) x (c - a) for a tilted triangle: (1,0,0) x (0,1,1) = (0,-1,1)
    const V n = face_normal(a, b, V(0, 1, 1));
    const TestType h = TestType(1) / std::sqrt(TestType(2));
    CHECK(n.x == 0);
    CHECK(n.y == Approx(-h).epsilon(1e-6));
    CHECK(n.z == Approx(h).epsilon(1e-6));
    // degenerate: collinear and coincident points give the zero vector
    CHECK(face_normal(a, b, V(2, 0, 0)) == V(0));
    CHECK(face_normal(a, a, a) == V(0));
    // huge but valid: finite unit normal (no overflow of the cross product for float)
    const TestType big = TestType(1e30);
    CHECK(face_normal(a, V(big, 0, 0), V(0, big, 0)) == V(0, 0, 1));
    // infinite input: zero, never NaN
    const TestType inf = std::numeric_limits<TestType>::infinity();
    CHECK(face_normal(a, V(inf, 0, 0), c) == V(0));
}

TEST_CASE("vertex normals average the faces around an apex (symmetric fan)", "[mesh_normals]") {
    // square pyramid apex (0,0,2) over (+-1, +-1, 0): by symmetry the apex normal is +Z for
    // every weighting, and each side face has normal (0, -2, 1)/sqrt(5) etc.
    mesh m;
    m.positions = {{0, 0, 2}, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.indices = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
    for (const auto& n : {vertex_normals(m)[0], vertex_normals(m, area_weighting{})[0],
                          vertex_normals(m, angle_weighting{})[0]})
        check_vec(n, {0, 0, 1}, 1e-7);
    // base corner (1,-1,0) is shared by faces with normals (0,-2,1)/sqrt5 and (2,0,1)/sqrt5:
    // uniform average (2, -2, 2)/sqrt5 -> (1, -1, 1)/sqrt3
    const double s = 1 / std::sqrt(3.0);
    check_vec(vertex_normals(m)[2], {s, -s, s}, 1e-7);
}

TEST_CASE("uniform, area and angle weighting differ where they must", "[mesh_normals]") {
    const mesh m = split_fan();
    // uniform (the seed's rule): z + z + x -> (1, 0, 2)/sqrt5
    check_vec(vertex_normals(m)[0], glm::dvec3(1, 0, 2) / std::sqrt(5.0), 1e-7);
    // area: 1/2 z + 1/2 z + 3 x -> (3, 0, 1)/sqrt10
    check_vec(vertex_normals(m, area_weighting{})[0], glm::dvec3(3, 0, 1) / std::sqrt(10.0), 1e-7);
    // angle: pi/4 z + pi/4 z + pi/2 x -> (1, 0, 1)/sqrt2, as if the square half were not split
    check_vec(vertex_normals(m, angle_weighting{})[0], glm::dvec3(1, 0, 1) / std::sqrt(2.0), 1e-7);
    // vertices in one face only take that face's normal
    check_vec(vertex_normals(m)[1], {0, 0, 1}, 0);
    check_vec(vertex_normals(m)[5], {1, 0, 0}, 0);
    // the weights themselves
    const glm::dvec3 o(0), x(1, 0, 0), y(0, 1, 0);
    CHECK(angle_weighting::weight(o, x, y, glm::cross(x, y)) == Approx(pi / 2).epsilon(1e-15));
    CHECK(area_weighting::weight(o, 2.0 * x, 3.0 * y, glm::cross(2.0 * x, 3.0 * y)) == 3.0);
}

TEST_CASE("degenerate faces contribute nothing and cancelling faces keep a finite normal", "[mesh_normals]") {
    mesh m = split_fan();
    const auto before = vertex_normals(m, area_weighting{});
    // a sliver (collinear points through vertex 0) and a collapsed triangle
    m.positions.push_back({2, 0, 0});
    m.indices.insert(m.indices.end(), {0, 1, 6, 0, 0, 3});
    const auto after = vertex_normals(m, area_weighting{});
    CHECK(after[0] == before[0]);
    CHECK(after[3] == before[3]);
    // vertex 6 has only the sliver: fallback +Z, unit and finite
    CHECK(after[6] == fallback_normal);

    // two copies of one triangle with opposite windings: normals +Y and -Y cancel exactly
    mesh c;
    c.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {5, 5, 5}};
    c.indices = {0, 1, 2, 0, 2, 1};
    for (const auto& normals : {vertex_normals(c), vertex_normals(c, area_weighting{}), vertex_normals(c, angle_weighting{})}) {
        // the heaviest (first on a tie) face's normal
        CHECK(normals[0] == glm::vec3(0, 1, 0));
        CHECK(normals[1] == glm::vec3(0, 1, 0));
        // unreferenced vertex
        CHECK(normals[3] == fallback_normal);
    }
}

TEST_CASE("split_creases keeps a cube sharp and a sphere smooth", "[mesh_normals]") {
    const mesh welded = weld_vertices(cube(1.0f), 0.0f);
    REQUIRE(welded.positions.size() == 8);
    REQUIRE(welded.triangle_count() == 12);

    const mesh sharp = split_creases(welded, 30.0 * pi / 180.0);
    CHECK(sharp.positions.size() == 24);
    REQUIRE(sharp.normals.size() == 24);
    // every corner of every triangle carries exactly that triangle's (axis) face normal
    const auto faces = face_normals(sharp);
    for (std::size_t t = 0; t < sharp.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) CHECK(sharp.normals[sharp.indices[3 * t + k]] == faces[t]);

    // at 100 degrees the 90-degree edges are smooth: 8 vertices; angle weighting gives each
    // cube face 90 degrees at a corner, so the corner normal is exactly (+-1, +-1, +-1)/sqrt3
    const mesh smooth = split_creases(welded, 100.0 * pi / 180.0, angle_weighting{});
    CHECK(smooth.positions.size() == 8);
    CHECK(compute_edge_statistics(smooth).watertight());
    for (std::size_t v = 0; v < 8; ++v) {
        const glm::vec3 p = smooth.positions[v];
        check_vec(smooth.normals[v], glm::dvec3(p) / std::sqrt(3.0), 1e-7);
    }

    // a sphere (adjacent faces differ by about 360/24 = 15 degrees) stays one vertex per position
    const mesh sphere = uv_sphere(1.0f, 12, 24);
    const mesh split = split_creases(sphere, 30.0 * pi / 180.0);
    CHECK(split.positions.size() == sphere.positions.size());
    CHECK(split.indices == sphere.indices);
    // groups are edge-connected: at a pole, opposite cap triangles differ by about
    // 2 x (90 - 82.5) = 15 degrees > 10, yet neighbours differ by about 2 degrees, so the pole
    // stays one vertex at a 10-degree crease (while the 15-degree latitude edges split)
    const mesh ten = split_creases(sphere, 10.0 * pi / 180.0);
    CHECK(ten.positions.size() > sphere.positions.size());
    CHECK(std::count(ten.positions.begin(), ten.positions.end(), sphere.positions[0]) == 1);
    CHECK(std::count(ten.positions.begin(), ten.positions.end(), sphere.positions.back()) == 1);
    // ... but below the smallest dihedral angle (about 15 deg x sin 7.5 deg ~ 1.96 deg, between
    // neighbouring cap triangles) every planar facet stands alone: the 2 x 24 cap triangles
    // with 3 corners each and the 24 x 10 planar quads (two coplanar triangles) with 4 each
    CHECK(split_creases(sphere, 1.0 * pi / 180.0).positions.size() == 2 * 24 * 3 + 24 * 10 * 4);
    // and at crease 0 rounding may split a quad's coplanar halves, never join distinct facets
    CHECK(split_creases(sphere, 0.0).positions.size() >= 2 * 24 * 3 + 24 * 10 * 4);
}

TEST_CASE("split_creases checks its crease angle", "[mesh_normals]") {
    const mesh m = cube(1.0f);
    CHECK_THROWS_WITH(split_creases(m, -0.1), Catch::Contains("crease_angle"));
    CHECK_THROWS_WITH(split_creases(m, 4.0), Catch::Contains("crease_angle"));
    CHECK_THROWS_AS(split_creases(m, std::nan("")), invalid_parameter);
    CHECK_NOTHROW(split_creases(m, pi));
}

TEST_CASE("facet_mesh gives every triangle its own vertices and face normal", "[mesh_normals]") {
    mesh m = split_fan();
    m.indices.insert(m.indices.end(), {0, 1, 1}); // collapsed: fallback normal
    const mesh f = facet_mesh(m);
    REQUIRE(f.positions.size() == 12);
    for (std::uint32_t i = 0; i < 12; ++i) {
        CHECK(f.indices[i] == i);
        CHECK(f.positions[i] == m.positions[m.indices[i]]);
    }
    const glm::vec3 expected[4] = {{0, 0, 1}, {0, 0, 1}, {1, 0, 0}, fallback_normal};
    for (std::size_t t = 0; t < 4; ++t)
        for (int k = 0; k < 3; ++k) CHECK(f.normals[3 * t + k] == expected[t]);
    // the enclosed volume of a closed mesh is unchanged by unsharing
    const mesh s = icosphere(1.0f, 1);
    CHECK(signed_volume(facet_mesh(s)) == Approx(signed_volume(s)).epsilon(1e-12));
}

TEST_CASE("vertex normals stay unit and finite at extreme scales", "[mesh_normals]") {
    // the same fan scaled to denormal size and to near FLT_MAX: the double-precision
    // evaluation neither underflows nor overflows, so the directions are the unit-scale ones
    const mesh unit = split_fan();
    const auto reference = vertex_normals(unit, area_weighting{});
    for (float scale : {1e-40f, 1e-30f, 1e30f, 1e37f}) {
        INFO("scale " << scale);
        mesh m = unit;
        for (auto& p : m.positions) p *= scale;
        for (const auto& normals : {vertex_normals(m), vertex_normals(m, area_weighting{}), vertex_normals(m, angle_weighting{})})
            for (const auto& n : normals) {
                CHECK(std::isfinite(n.x));
                CHECK(std::isfinite(n.y));
                CHECK(std::isfinite(n.z));
                CHECK(glm::length(n) == Approx(1.0f).epsilon(1e-6));
            }
        const auto scaled = vertex_normals(m, area_weighting{});
        // denormal coordinates carry fewer significant bits: 1e-40 keeps about 10 of them
        const double tolerance = scale < 1e-38f ? 2e-3 : 1e-6;
        for (std::size_t v = 0; v < scaled.size(); ++v) check_vec(scaled[v], glm::dvec3(reference[v]), tolerance);
    }
}
