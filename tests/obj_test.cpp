// Tests of io/obj.hpp: loading OBJ files (fan splitting, file or computed normals, numbering),
// clear errors for missing or malformed files, and an exact save/load round trip.
#include <illum/io/obj.hpp>
#include <illum/mesh_generators.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace illum;

namespace {
const std::string data = ILLUM_TEST_DATA_DIR;
const std::string output = ILLUM_TEST_OUTPUT_DIR;
} // namespace

TEST_CASE("a quad cube loads as 12 fan triangles, watertight, volume 1", "[obj]") {
    const mesh m = load_obj(data + "/quad_cube.obj", angle_weighting{});
    // no vertex normals in the file: the file's numbering is kept
    REQUIRE(m.positions.size() == 8);
    CHECK(m.positions[7] == glm::vec3(1, 1, 1));
    REQUIRE(m.triangle_count() == 12);
    // first quad 1 3 4 2 -> (0, 2, 3), (0, 3, 1)
    CHECK(std::vector<std::uint32_t>(m.indices.begin(), m.indices.begin() + 6) == std::vector<std::uint32_t>{0, 2, 3, 0, 3, 1});
    CHECK(compute_edge_statistics(m).watertight());
    CHECK(signed_volume(m) == 1.0);
    // computed normals; angle weighting gives each cube face 90 degrees at a corner:
    // N = (p - centre) / |p - centre| = (+-1, +-1, +-1)/sqrt3
    REQUIRE(m.normals.size() == 8);
    for (std::size_t v = 0; v < 8; ++v) {
        const glm::dvec3 expected = glm::normalize(glm::dvec3(m.positions[v]) - glm::dvec3(0.5));
        CHECK(glm::length(glm::dvec3(m.normals[v]) - expected) <= 1e-7);
    }
}

TEST_CASE("file normals are kept and (v, vn) pairs become vertices", "[obj]") {
    const mesh m = load_obj(data + "/square_normals.obj");
    // pairs in order of first use: (1,1) (2,1) (3,2) (4,1) (2,2) (5,2)
    REQUIRE(m.positions.size() == 6);
    CHECK(m.positions == std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0}});
    // vn 0 0 2 is renormalised
    CHECK(m.normals == std::vector<glm::vec3>{{0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}});
    // the quad in the first group fans out, then the second group's triangle; the (3, vn 2)
    // corner is shared between groups
    CHECK(m.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 2});
}

TEST_CASE("relative indices resolve", "[obj]") {
    const mesh m = load_obj(data + "/relative.obj");
    CHECK(m.indices == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5});
    for (const auto& n : m.normals) CHECK(n == glm::vec3(0, 0, 1));
}

TEST_CASE("missing and malformed files throw obj_error naming the file and the problem", "[obj]") {
    CHECK_THROWS_AS(load_obj(data + "/does_not_exist.obj"), obj_error);
    CHECK_THROWS_WITH(load_obj(data + "/does_not_exist.obj"),
                      Catch::Contains("does_not_exist.obj") && Catch::Contains("cannot open"));
    CHECK_THROWS_WITH(load_obj(data + "/bad_index.obj"), Catch::Contains("bad_index.obj") && Catch::Contains("out of range"));
    CHECK_THROWS_WITH(load_obj(data + "/zero_index.obj"), Catch::Contains("zero_index.obj"));
    CHECK_THROWS_AS(load_obj(data + "/zero_index.obj"), obj_error);
    CHECK_THROWS_WITH(load_obj(data + "/short_face.obj"), Catch::Contains("fewer than 3"));
    CHECK_THROWS_WITH(load_obj(data + "/no_faces.obj"), Catch::Contains("no faces"));
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n"),
                      Catch::Contains("normal 1 is zero"));
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//4 2//4 3//4\n"), Catch::Contains("normal index"));
    CHECK_THROWS_WITH(save_obj(cube(1), data + "/no_such_dir/out.obj"), Catch::Contains("cannot open"));
}

TEST_CASE("save_obj then load_obj gives back the same mesh exactly", "[obj]") {
    for (const mesh& original : {icosphere(1.25f, 2), torus(2, 0.5f, 12, 8), cube(0.5f)}) {
        const std::string path = output + "/obj_round_trip.obj";
        save_obj(original, path);
        const mesh back = load_obj(path);
        // to_chars writes the shortest decimal that identifies the float
        CHECK(back.positions == original.positions);
        CHECK(back.normals == original.normals);
        CHECK(back.indices == original.indices);
    }
    // awkward floats: denormal, near FLT_MAX, negative zero, long mantissas
    mesh odd;
    odd.positions = {{1e-40f, -3.4e38f, -0.0f}, {0.1f, 1.0f / 3.0f, 16777215.0f}, {1e30f, -2.5e-8f, 7.0f}};
    odd.indices = {0, 1, 2};
    const mesh odd_back = parse_obj(to_obj(odd));
    CHECK(odd_back.positions == odd.positions);
    CHECK(std::signbit(odd_back.positions[0].z));
    // without normals: the loader computes them, positions and indices still exact
    mesh bare = icosphere(1.0f, 1);
    bare.normals.clear();
    const mesh back = parse_obj(to_obj(bare));
    CHECK(back.positions == bare.positions);
    CHECK(back.indices == bare.indices);
    CHECK(back.normals == vertex_normals(bare));
}

TEST_CASE("an n-gon loads as n - 2 fan triangles up to 255 vertices; larger faces are an obj_error", "[obj]") {
    // a convex n-gon on the unit circle in the z = 0 plane, counter-clockwise
    const auto polygon = [](int n) {
        std::string text;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * 3.14159265358979323846 * i / n;
            text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
        }
        text += "f";
        for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
        return text + "\n";
    };
    const mesh m = parse_obj(polygon(255));
    CHECK(m.triangle_count() == 253);
    CHECK(m.positions.size() == 255);
    CHECK_THROWS_AS(parse_obj(polygon(256)), obj_error);
    CHECK_THROWS_WITH(parse_obj(polygon(300)), Catch::Contains("256 or more vertices"));
}
