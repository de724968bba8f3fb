// Tests of mesh_generators.hpp: closed-form counts, closedness, outward winding, volumes
// against closed forms and the inscribed-polytope bounds, and unit (radial) normals.
#include <illum/mesh_cleanup.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/mesh_normals.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace illum;

namespace {
constexpr double pi = 3.14159265358979323846;

// every vertex normal unit within 1e-6, and every face's geometric normal on the same side as
// its vertices' normals (outward winding, seen from the normals)
void check_unit_and_outward(const mesh& m) {
    REQUIRE(m.normals.size() == m.positions.size());
    double worst = 0;
    for (const auto& n : m.normals) worst = std::max(worst, std::fabs(glm::length(glm::dvec3(n)) - 1.0));
    CHECK(worst <= 1e-6);
    const auto faces = face_normals(m);
    std::size_t inward = 0, degenerate = 0;
    for (std::size_t t = 0; t < faces.size(); ++t) {
        if (faces[t] == glm::vec3(0)) ++degenerate;
        for (int k = 0; k < 3; ++k)
            if (glm::dot(faces[t], m.normals[m.indices[3 * t + k]]) <= 0) ++inward;
    }
    CHECK(inward == 0);
    CHECK(degenerate == 0);
}

// largest |normal - (position - centre)/radius|
double radial_normal_error(const mesh& m, double radius) {
    double worst = 0;
    for (std::size_t v = 0; v < m.positions.size(); ++v)
        worst = std::max(worst, glm::length(glm::dvec3(m.normals[v]) - glm::dvec3(m.positions[v]) / radius));
    return worst;
}

// smallest distance from the origin to a face plane (the inscribed ball of a convex polytope)
double inradius(const mesh& m) {
    const auto faces = face_normals(m);
    double d = 1e300;
    for (std::size_t t = 0; t < faces.size(); ++t)
        d = std::min(d, glm::dot(glm::dvec3(faces[t]), glm::dvec3(m.positions[m.indices[3 * t]])));
    return d;
}

double ball(double r) { return 4.0 / 3.0 * pi * r * r * r; }

// Volume of the UV-sphere polyhedron: each wedge between meridian half-planes 2 pi / n apart
// is the meridian polygon Q swept with Jacobian rho sin(2 pi / n), so
// V = n sin(2 pi / n) * sum_k h_k (rho_k^2 + rho_k rho_k+1 + rho_k+1^2) / 6.
double uv_sphere_volume(double r, int stacks, int slices) {
    double sum = 0;
    for (int k = 0; k < stacks; ++k) {
        const double t0 = pi * k / stacks, t1 = pi * (k + 1) / stacks;
        const double r0 = r * std::sin(t0), r1 = r * std::sin(t1);
        sum += (r * std::cos(t0) - r * std::cos(t1)) * (r0 * r0 + r0 * r1 + r1 * r1) / 6;
    }
    return slices * std::sin(2 * pi / slices) * sum;
}
} // namespace

TEST_CASE("uv_sphere: counts, closed, outward, volume, radial normals", "[mesh_generators]") {
    const float r = 2.0f;
    for (auto [stacks, slices] : {std::pair{2u, 3u}, {3u, 4u}, {8u, 16u}, {32u, 64u}}) {
        INFO("stacks " << stacks << " slices " << slices);
        const mesh m = uv_sphere(r, stacks, slices);
        const std::size_t V = 2 + (stacks - 1) * slices, F = 2 * slices * (stacks - 1);
        CHECK(m.positions.size() == V);
        CHECK(m.triangle_count() == F);
        const edge_statistics e = compute_edge_statistics(m);
        CHECK(e.watertight());
        CHECK(e.edges == V + F - 2); // Euler, genus 0
        check_unit_and_outward(m);
        CHECK(radial_normal_error(m, r) <= 1e-6);
        const double volume = signed_volume(m);
        // float positions: relative error ~1e-7 per coordinate
        CHECK(volume == Approx(uv_sphere_volume(r, int(stacks), int(slices))).epsilon(1e-5));
        // inscribed convex polytope: between its inball and the sphere
        CHECK(volume < ball(r));
        CHECK(volume >= ball(inradius(m)) * (1 - 1e-6));
    }
    // second-order convergence: doubling stacks and slices divides the volume error by ~4
    const double e1 = ball(r) - signed_volume(uv_sphere(r, 16, 32));
    const double e2 = ball(r) - signed_volume(uv_sphere(r, 32, 64));
    CHECK(e1 / e2 == Approx(4.0).epsilon(0.05));
}

TEST_CASE("icosahedron and icosphere: counts, closed, outward, volume", "[mesh_generators]") {
    const float r = 1.5f;
    const mesh ico = icosahedron(r);
    CHECK(ico.positions.size() == 12);
    CHECK(ico.triangle_count() == 20);
    CHECK(compute_edge_statistics(ico).edges == 30);
    // regular icosahedron of circumradius r: edge a = 4 r / sqrt(10 + 2 sqrt5), V = 5/12 (3 + sqrt5) a^3
    const double a = 4 * r / std::sqrt(10 + 2 * std::sqrt(5.0));
    CHECK(signed_volume(ico) == Approx(5.0 / 12.0 * (3 + std::sqrt(5.0)) * a * a * a).epsilon(1e-6));
    double previous = 0, deficit[5] = {};
    for (std::uint32_t level = 0; level <= 4; ++level) {
        INFO("level " << level);
        const mesh m = icosphere(r, level);
        const std::size_t p = std::size_t(1) << (2 * level);
        CHECK(m.positions.size() == 10 * p + 2);
        CHECK(m.triangle_count() == 20 * p);
        const edge_statistics e = compute_edge_statistics(m);
        CHECK(e.edges == 30 * p);
        CHECK(e.watertight());
        check_unit_and_outward(m);
        CHECK(radial_normal_error(m, r) <= 1e-6);
        for (const auto& q : m.positions) CHECK(glm::length(glm::dvec3(q)) == Approx(r).epsilon(1e-6));
        const double volume = signed_volume(m);
        CHECK(volume < ball(r));
        CHECK(volume >= ball(inradius(m)) * (1 - 1e-6));
        CHECK(volume > previous); // refinement only adds volume to an inscribed polytope
        previous = volume;
        deficit[level] = ball(r) - volume;
    }
    // second order in the edge length: each level halves the edges and quarters the deficit
    CHECK(deficit[3] / deficit[4] == Approx(4.0).epsilon(0.02));
}

TEST_CASE("torus: counts, closed genus 1, outward, volume", "[mesh_generators]") {
    const float R = 2.0f, r = 0.5f;
    for (auto [M, m] : {std::pair{3u, 3u}, {8u, 5u}, {64u, 32u}, {256u, 128u}}) {
        INFO("segments " << M << " x " << m);
        const mesh t = torus(R, r, M, m);
        CHECK(t.positions.size() == M * m);
        CHECK(t.triangle_count() == 2 * M * m);
        const edge_statistics e = compute_edge_statistics(t);
        CHECK(e.edges == 3 * M * m); // V - E + F = 0
        CHECK(e.watertight());
        check_unit_and_outward(t);
        // normal = (position - tube centre) / r, tube centre R (cos u, 0, sin u)
        double worst = 0;
        for (std::size_t v = 0; v < t.positions.size(); ++v) {
            const glm::dvec3 p(t.positions[v]);
            const glm::dvec3 centre = double(R) * glm::normalize(glm::dvec3(p.x, 0, p.z));
            worst = std::max(worst, glm::length(glm::dvec3(t.normals[v]) - (p - centre) / double(r)));
        }
        CHECK(worst <= 1e-5);
        // the wedge between meridians 2 pi / M apart is the meridian m-gon swept with Jacobian
        // rho sin(2 pi / M); the m-gon has area (m/2) r^2 sin(2 pi / m) and centroid rho = R
        const double exact = M * std::sin(2 * pi / M) * R * (m / 2.0) * r * r * std::sin(2 * pi / m);
        const double volume = signed_volume(t);
        CHECK(volume == Approx(exact).epsilon(1e-5));
        // and tends to 2 pi^2 R r^2 from below with relative deficit <= ((2pi/M)^2 + (2pi/m)^2) / 6
        const double smooth = 2 * pi * pi * R * r * r;
        const double bound = (std::pow(2 * pi / M, 2) + std::pow(2 * pi / m, 2)) / 6;
        CHECK(volume < smooth);
        CHECK(1 - volume / smooth <= bound * (1 + 1e-4));
    }
}

TEST_CASE("cube: 24 vertices with sharp normals, closed once welded", "[mesh_generators]") {
    const mesh c = cube(0.5f);
    CHECK(c.positions.size() == 24);
    CHECK(c.triangle_count() == 12);
    check_unit_and_outward(c);
    const auto faces = face_normals(c);
    for (std::size_t t = 0; t < 12; ++t)
        for (int k = 0; k < 3; ++k) CHECK(c.normals[c.indices[3 * t + k]] == faces[t]);
    for (const auto& p : c.positions) CHECK(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) == 0.5f);
    // unwelded, every edge is a boundary edge by index; welded, the cube is watertight
    const edge_statistics split = compute_edge_statistics(c);
    CHECK(split.edges == 30);         // 6 faces x (4 sides + 1 diagonal)
    CHECK(split.boundary_edges == 24); // the sides
    const mesh w = weld_vertices(c, 0.0f);
    CHECK(w.positions.size() == 8);
    CHECK(compute_edge_statistics(w).watertight());
    CHECK(signed_volume(c) == 1.0);
    CHECK(surface_area(c) == 6.0);
}

TEST_CASE("plane_grid: counts, boundary, facing, extent", "[mesh_generators]") {
    for (grid_plane plane : {grid_plane::xz, grid_plane::xy}) {
        const std::uint32_t nx = 4, ny = 3;
        const mesh g = plane_grid(2.0f, 1.5f, nx, ny, plane);
        CHECK(g.positions.size() == (nx + 1) * (ny + 1));
        CHECK(g.triangle_count() == 2 * nx * ny);
        const edge_statistics e = compute_edge_statistics(g);
        CHECK(e.boundary_edges == 2 * (nx + ny));
        CHECK(e.edges == nx * (ny + 1) + ny * (nx + 1) + nx * ny);
        CHECK(e.non_manifold_edges == 0);
        CHECK(e.inconsistent_edges == 0);
        check_unit_and_outward(g);
        const glm::vec3 up = plane == grid_plane::xz ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
        for (const auto& n : face_normals(g)) CHECK(n == up);
        CHECK(surface_area(g) == Approx(3.0).epsilon(1e-6));
        // corners: vertex 0 at (-1, -0.75), the last at (1, 0.75) in the plane's axes
        const glm::vec3 first = g.positions.front(), last = g.positions.back();
        CHECK(first.x == -1.0f);
        CHECK(last.x == 1.0f);
        CHECK((plane == grid_plane::xz ? first.z : first.y) == -0.75f);
        CHECK((plane == grid_plane::xz ? last.z : last.y) == 0.75f);
        CHECK((plane == grid_plane::xz ? first.y : first.z) == 0.0f);
    }
}

TEST_CASE("generators check their parameters at the door", "[mesh_generators]") {
    CHECK_THROWS_WITH(uv_sphere(1, 1, 8), Catch::Contains("stacks"));
    CHECK_THROWS_WITH(uv_sphere(1, 4, 2), Catch::Contains("slices"));
    CHECK_THROWS_WITH(uv_sphere(0, 4, 8), Catch::Contains("radius"));
    CHECK_THROWS_WITH(uv_sphere(std::nanf(""), 4, 8), Catch::Contains("radius"));
    CHECK_THROWS_WITH(uv_sphere(1, 1u << 20, 1u << 20), Catch::Contains("2^26"));
    CHECK_THROWS_WITH(icosphere(1, 11), Catch::Contains("levels"));
    CHECK_THROWS_WITH(icosahedron(-1), Catch::Contains("radius"));
    CHECK_THROWS_WITH(torus(1, 1, 8, 8), Catch::Contains("minor_radius"));
    CHECK_THROWS_WITH(torus(1, 0.5f, 2, 8), Catch::Contains("major_segments"));
    CHECK_THROWS_WITH(torus(1, 0.5f, 8, 2), Catch::Contains("minor_segments"));
    CHECK_THROWS_WITH(cube(0), Catch::Contains("half_extent"));
    CHECK_THROWS_WITH(plane_grid(1, 1, 0, 1), Catch::Contains("nx"));
    CHECK_THROWS_WITH(plane_grid(1, 1, 1, 0), Catch::Contains("ny"));
    CHECK_THROWS_WITH(plane_grid(1, -1, 1, 1), Catch::Contains("depth"));
    CHECK_THROWS_AS(uv_sphere(1, 1, 8), invalid_parameter);
}
