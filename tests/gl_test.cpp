// Unit tests of illum/gl.hpp: Table 2.10 defaults, errors (state unchanged, first error
// sticks), transforms at call time, and lit colours checked against the GL 2.1 equation on
// analytic cases (flat shading reads back exactly the provoking vertex's lit colour).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include <illum/gl.hpp>

using namespace illum::gl;
using Catch::Matchers::WithinAbs;

namespace {

constexpr float tol = 1e-5f;

/// 16 x 16 context with ortho(-8, 8, -8, 8, -10, 10): window pixel (x, y) has its centre at
/// eye (x - 7.5, y - 7.5).
struct probe_context : context<> {
    probe_context() : context<>(16, 16) {
        matrix_mode(PROJECTION);
        ortho(-8, 8, -8, 8, -10, 10);
        matrix_mode(MODELVIEW);
    }
    /// Colour of window pixel (x, y) (y up).
    illum::rgba_f pixel(int x, int y) const { return colour_buffer()(x, height() - 1 - y); }
    /// A flat-shaded triangle whose provoking (last) vertex is P with normal N; returns the
    /// colour of window pixel (8, 1) (eye (0.5, -6.5)), which it covers when |P.x| <= 4,
    /// P.y >= -4 and the modelview scales by at least 1/2.
    illum::rgba_f flat_colour(glm::vec3 p, glm::vec3 n) {
        shade_model(FLAT);
        begin(TRIANGLES);
        normal3f(n.x, n.y, n.z);
        vertex3f(-100, -100, p.z);
        vertex3f(100, -100, p.z);
        vertex3f(p.x, p.y, p.z);
        end();
        return pixel(8, 1);
    }
};

void set4(context<>& gl, enum_type light, enum_type pname, float a, float b, float c, float d) {
    const float v[4] = {a, b, c, d};
    gl.lightfv(light, pname, v);
}
void mat4(context<>& gl, enum_type face, enum_type pname, float a, float b, float c, float d) {
    const float v[4] = {a, b, c, d};
    gl.materialfv(face, pname, v);
}
std::array<float, 4> light4(context<>& gl, enum_type light, enum_type pname) {
    std::array<float, 4> v{9, 9, 9, 9};
    gl.get_lightfv(light, pname, v.data());
    return v;
}
std::array<float, 4> mat4get(context<>& gl, enum_type face, enum_type pname) {
    std::array<float, 4> v{9, 9, 9, 9};
    gl.get_materialfv(face, pname, v.data());
    return v;
}
float light1(context<>& gl, enum_type light, enum_type pname) {
    float v[4] = {9, 9, 9, 9};
    gl.get_lightfv(light, pname, v);
    CHECK(v[1] == 9); // scalar parameters write one value
    return v[0];
}
int geti(context<>& gl, enum_type pname) {
    int v[4] = {-7, -7, -7, -7};
    gl.get_integerv(pname, v);
    return v[0];
}

} // namespace

TEST_CASE("Table 2.10 defaults", "[gl]") {
    context<> gl(32, 24);
    CHECK(gl.get_error() == NO_ERROR);
    CHECK(light4(gl, LIGHT0, DIFFUSE) == std::array<float, 4>{1, 1, 1, 1});
    CHECK(light4(gl, LIGHT0, SPECULAR) == std::array<float, 4>{1, 1, 1, 1});
    CHECK(light4(gl, LIGHT0, AMBIENT) == std::array<float, 4>{0, 0, 0, 1});
    for (enum_type l = LIGHT1; l <= LIGHT7; ++l) {
        CHECK(light4(gl, l, DIFFUSE) == std::array<float, 4>{0, 0, 0, 1});
        CHECK(light4(gl, l, SPECULAR) == std::array<float, 4>{0, 0, 0, 1});
    }
    CHECK(light4(gl, LIGHT3, POSITION) == std::array<float, 4>{0, 0, 1, 0});
    std::array<float, 4> dir{9, 9, 9, 9};
    gl.get_lightfv(LIGHT2, SPOT_DIRECTION, dir.data());
    CHECK(dir == std::array<float, 4>{0, 0, -1, 9}); // three values written
    CHECK(light1(gl, LIGHT0, SPOT_EXPONENT) == 0);
    CHECK(light1(gl, LIGHT0, SPOT_CUTOFF) == 180);
    CHECK(light1(gl, LIGHT5, CONSTANT_ATTENUATION) == 1);
    CHECK(light1(gl, LIGHT5, LINEAR_ATTENUATION) == 0);
    CHECK(light1(gl, LIGHT5, QUADRATIC_ATTENUATION) == 0);
    for (enum_type face : {FRONT, BACK}) {
        CHECK(mat4get(gl, face, AMBIENT) == std::array<float, 4>{0.2f, 0.2f, 0.2f, 1});
        CHECK(mat4get(gl, face, DIFFUSE) == std::array<float, 4>{0.8f, 0.8f, 0.8f, 1});
        CHECK(mat4get(gl, face, SPECULAR) == std::array<float, 4>{0, 0, 0, 1});
        CHECK(mat4get(gl, face, EMISSION) == std::array<float, 4>{0, 0, 0, 1});
        float n[4] = {9, 9, 9, 9};
        gl.get_materialfv(face, SHININESS, n);
        CHECK((n[0] == 0 && n[1] == 9));
    }
    std::array<float, 4> ambient{};
    gl.get_floatv(LIGHT_MODEL_AMBIENT, ambient.data());
    CHECK(ambient == std::array<float, 4>{0.2f, 0.2f, 0.2f, 1});
    CHECK(geti(gl, LIGHT_MODEL_LOCAL_VIEWER) == 0);
    CHECK(geti(gl, LIGHT_MODEL_TWO_SIDE) == 0);
    CHECK(geti(gl, LIGHT_MODEL_COLOR_CONTROL) == int(SINGLE_COLOR));
    CHECK(geti(gl, SHADE_MODEL) == int(SMOOTH));
    CHECK(geti(gl, PROVOKING_VERTEX) == int(LAST_VERTEX_CONVENTION));
    CHECK(geti(gl, FRONT_FACE) == int(CCW));
    CHECK(geti(gl, CULL_FACE_MODE) == int(BACK));
    CHECK(geti(gl, DEPTH_FUNC) == int(LESS));
    CHECK(geti(gl, MATRIX_MODE) == int(MODELVIEW));
    CHECK(geti(gl, MODELVIEW_STACK_DEPTH) == 1);
    CHECK(geti(gl, PROJECTION_STACK_DEPTH) == 1);
    CHECK(geti(gl, MAX_LIGHTS) == 8);
    int vp[4] = {};
    gl.get_integerv(VIEWPORT, vp);
    CHECK((vp[0] == 0 && vp[1] == 0 && vp[2] == 32 && vp[3] == 24));
    for (enum_type cap : {LIGHTING, LIGHT0, DEPTH_TEST, CULL_FACE, NORMALIZE, RESCALE_NORMAL, COLOR_MATERIAL,
                          VERTEX_ARRAY, NORMAL_ARRAY, COLOR_ARRAY})
        CHECK_FALSE(gl.is_enabled(cap));
    CHECK(geti(gl, COLOR_MATERIAL_FACE) == int(FRONT_AND_BACK));
    CHECK(geti(gl, COLOR_MATERIAL_PARAMETER) == int(AMBIENT_AND_DIFFUSE));
    float current[4] = {};
    gl.get_floatv(CURRENT_COLOR, current);
    CHECK((current[0] == 1 && current[1] == 1 && current[2] == 1 && current[3] == 1));
    gl.get_floatv(CURRENT_NORMAL, current);
    CHECK((current[0] == 0 && current[1] == 0 && current[2] == 1));
    CHECK(gl.depth_buffer()(3, 4) == 1.f);
    CHECK(gl.get_error() == NO_ERROR);

    context<12> wide(4, 4);
    int n = 0;
    wide.get_integerv(MAX_LIGHTS, &n);
    CHECK(n == 12);
    wide.enable(LIGHT0 + 11);
    CHECK(wide.is_enabled(LIGHT0 + 11));
    wide.enable(LIGHT0 + 12);
    CHECK(wide.get_error() == INVALID_ENUM);

    CHECK_THROWS_AS(context<>(0, 5), illum::invalid_parameter);
}

TEST_CASE("Out-of-range parameters are INVALID_VALUE and change nothing", "[gl]") {
    context<> gl(4, 4);
    gl.materialf(FRONT, SHININESS, 40);
    gl.materialf(FRONT_AND_BACK, SHININESS, 128.5f);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.materialf(FRONT, SHININESS, -0.5f);
    CHECK(gl.get_error() == INVALID_VALUE);
    float n[4] = {};
    gl.get_materialfv(FRONT, SHININESS, n);
    CHECK(n[0] == 40);
    gl.materialf(BACK, SHININESS, 128); // the bounds themselves are valid
    CHECK(gl.get_error() == NO_ERROR);

    gl.lightf(LIGHT1, SPOT_EXPONENT, 128.01f);
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(light1(gl, LIGHT1, SPOT_EXPONENT) == 0);
    for (float bad : {-1.f, 90.5f, 179.f, 180.5f, std::numeric_limits<float>::quiet_NaN()}) {
        gl.lightf(LIGHT1, SPOT_CUTOFF, bad);
        CHECK(gl.get_error() == INVALID_VALUE);
        CHECK(light1(gl, LIGHT1, SPOT_CUTOFF) == 180);
    }
    for (float good : {0.f, 45.f, 90.f, 180.f}) {
        gl.lightf(LIGHT1, SPOT_CUTOFF, good);
        CHECK(gl.get_error() == NO_ERROR);
        CHECK(light1(gl, LIGHT1, SPOT_CUTOFF) == good);
    }
    for (enum_type att : {CONSTANT_ATTENUATION, LINEAR_ATTENUATION, QUADRATIC_ATTENUATION}) {
        const float before = light1(gl, LIGHT2, att);
        gl.lightf(LIGHT2, att, -0.001f);
        CHECK(gl.get_error() == INVALID_VALUE);
        CHECK(light1(gl, LIGHT2, att) == before);
    }
    // non-finite colours (a documented departure: no NaN may reach a pixel); negatives are valid
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (float bad : {nan, inf, -inf}) {
        set4(gl, LIGHT0, DIFFUSE, 0.5f, bad, 0, 1);
        CHECK(gl.get_error() == INVALID_VALUE);
        CHECK(light4(gl, LIGHT0, DIFFUSE) == std::array<float, 4>{1, 1, 1, 1});
        mat4(gl, FRONT_AND_BACK, EMISSION, 0, 0, 0, bad);
        CHECK(gl.get_error() == INVALID_VALUE);
        CHECK(mat4get(gl, BACK, EMISSION) == std::array<float, 4>{0, 0, 0, 1});
        const float amb[4] = {bad, 0, 0, 1};
        gl.light_modelfv(LIGHT_MODEL_AMBIENT, amb);
        CHECK(gl.get_error() == INVALID_VALUE);
        std::array<float, 4> scene{};
        gl.get_floatv(LIGHT_MODEL_AMBIENT, scene.data());
        CHECK(scene == std::array<float, 4>{0.2f, 0.2f, 0.2f, 1});
    }
    gl.viewport(0, 0, -1, 4);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.frustum(-1, 1, -1, 1, 0, 10);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.frustum(-1, 1, -1, 1, 2, 2);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.ortho(1, 1, -1, 1, 0, 1);
    CHECK(gl.get_error() == INVALID_VALUE);
    float m[16];
    gl.get_floatv(MODELVIEW_MATRIX, m);
    CHECK(m[0] == 1); // nothing multiplied in
    gl.clear(0x1);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.draw_arrays(TRIANGLES, 0, -3);
    CHECK(gl.get_error() == INVALID_VALUE);
    gl.vertex_pointer(5, FLOAT, 0, m);
    CHECK(gl.get_error() == INVALID_VALUE);
}

TEST_CASE("Bad enums are INVALID_ENUM and change nothing", "[gl]") {
    context<> gl(4, 4);
    gl.enable(0x1234);
    CHECK(gl.get_error() == INVALID_ENUM);
    gl.lightf(LIGHT0 + 8, SPOT_EXPONENT, 1); // only 8 lights
    CHECK(gl.get_error() == INVALID_ENUM);
    gl.lightf(LIGHT0, AMBIENT, 1); // vector parameter through the scalar call
    CHECK(gl.get_error() == INVALID_ENUM);
    const float v[4] = {0.1f, 0.2f, 0.3f, 1};
    gl.lightfv(LIGHT0, SHININESS, v);
    CHECK(gl.get_error() == INVALID_ENUM);
    gl.materialfv(0x0406 /* LEFT */, AMBIENT, v);
    CHECK(gl.get_error() == INVALID_ENUM);
    gl.materialfv(FRONT, POSITION, v);
    CHECK(gl.get_error() == INVALID_ENUM);
    gl.materialf(FRONT, AMBIENT, 0.5f);
    CHECK(gl.get_error() == INVALID_ENUM);
    CHECK(mat4get(gl, FRONT, AMBIENT) == std::array<float, 4>{0.2f, 0.2f, 0.2f, 1});
    gl.shade_model(SMOOTH + 1);
    CHECK(gl.get_error() == INVALID_ENUM);
    CHECK(geti(gl, SHADE_MODEL) == int(SMOOTH));
    gl.provoking_vertex(FLAT);
    gl.front_face(FRONT);
    gl.cull_face(CW);
    gl.depth_func(ALWAYS + 1);
    gl.matrix_mode(0x1702 /* TEXTURE: not modelled */);
    gl.light_modeli(LIGHT_MODEL_COLOR_CONTROL, int(SINGLE_COLOR) + 5);
    gl.light_modelf(0x9999, 1);
    gl.begin(POLYGON + 1);
    gl.draw_elements(TRIANGLES, 3, FLOAT, v);
    gl.read_pixels(0, 0, 1, 1, 0x1907 /* RGB */, UNSIGNED_BYTE, nullptr);
    CHECK(gl.get_error() == INVALID_ENUM); // one error only: the first sticks, the rest are dropped
    CHECK(gl.get_error() == NO_ERROR);
    CHECK(geti(gl, PROVOKING_VERTEX) == int(LAST_VERTEX_CONVENTION));
    CHECK(geti(gl, FRONT_FACE) == int(CCW));
    CHECK(geti(gl, CULL_FACE_MODE) == int(BACK));
    CHECK(geti(gl, DEPTH_FUNC) == int(LESS));
    CHECK(geti(gl, MATRIX_MODE) == int(MODELVIEW));
    CHECK(geti(gl, LIGHT_MODEL_COLOR_CONTROL) == int(SINGLE_COLOR));
}

TEST_CASE("The first error sticks until get_error reads it", "[gl]") {
    context<> gl(4, 4);
    gl.materialf(FRONT, SHININESS, 500); // INVALID_VALUE first
    gl.enable(0xFFFF);                   // INVALID_ENUM second: not recorded
    gl.pop_matrix();                     // STACK_UNDERFLOW third: not recorded
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(gl.get_error() == NO_ERROR);
}

TEST_CASE("begin/end misuse is INVALID_OPERATION", "[gl]") {
    context<> gl(4, 4);
    gl.end();
    CHECK(gl.get_error() == INVALID_OPERATION);
    gl.begin(TRIANGLES);
    gl.begin(TRIANGLES);
    gl.end();
    CHECK(gl.get_error() == INVALID_OPERATION);
    // state changes and queries inside begin/end are refused and change nothing (GL 2.1 2.6.3
    // allows only vertex attributes, Material and a few others inside; glGetError too is an
    // error there, recorded, and returns 0, as Mesa's)
    float light[4] = {-2, -2, -2, -2}, material_value[4] = {-2, -2, -2, -2}, value[16] = {-2};
    int integer = -2;
    CHECK_FALSE(gl.inside_begin_end());
    gl.begin(TRIANGLES);
    CHECK(gl.inside_begin_end()); // the facade's own query (no GL query is allowed here)
    CHECK(gl.get_error() == NO_ERROR);
    gl.end();
    CHECK_FALSE(gl.inside_begin_end());
    CHECK(gl.get_error() == INVALID_OPERATION);
    const std::vector<std::function<void()>> refused = {
        [&] { gl.get_lightfv(LIGHT0, DIFFUSE, light); },
        [&] { gl.get_materialfv(FRONT, DIFFUSE, material_value); },
        [&] { gl.get_integerv(SHADE_MODEL, &integer); },
        [&] { gl.get_floatv(MODELVIEW_MATRIX, value); },
        [&] { CHECK_FALSE(gl.is_enabled(LIGHT0)); }, // (LIGHT0 is off; a refused query says false)
        [&] { gl.enable(LIGHTING); },
        [&] { gl.shade_model(FLAT); },
        [&] { gl.load_identity(); },
        [&] { gl.clear(COLOR_BUFFER_BIT); },
        [&] { set4(gl, LIGHT0, DIFFUSE, 0.5f, 0.5f, 0.5f, 1); },
        [&] { gl.lightf(LIGHT0, SPOT_EXPONENT, 3); },
        [&] { gl.light_modeli(LIGHT_MODEL_TWO_SIDE, 1); },
        [&] { gl.color_material(FRONT, DIFFUSE); },
        [&] { gl.enable(COLOR_MATERIAL); },
        [&] { gl.color_pointer(3, FLOAT, 0, static_cast<const void*>(nullptr)); },
        [&] { gl.draw_arrays(TRIANGLES, 0, 3); },
    };
    for (std::size_t k = 0; k < refused.size(); ++k) {
        gl.begin(TRIANGLES);
        refused[k]();
        gl.end();
        INFO("call " << k);
        CHECK(gl.get_error() == INVALID_OPERATION);
    }
    CHECK(light[0] == -2);
    CHECK(material_value[0] == -2);
    CHECK(integer == -2);
    CHECK(value[0] == -2);
    gl.enable(LIGHT0);
    gl.begin(TRIANGLES);
    CHECK_FALSE(gl.is_enabled(LIGHT0)); // refused: false though LIGHT0 is on
    gl.end();
    CHECK(gl.get_error() == INVALID_OPERATION);
    CHECK(gl.is_enabled(LIGHT0));
    gl.disable(LIGHT0);
    CHECK(gl.get_error() == NO_ERROR);
    CHECK_FALSE(gl.is_enabled(LIGHTING));
    CHECK_FALSE(gl.is_enabled(COLOR_MATERIAL));
    CHECK(geti(gl, SHADE_MODEL) == int(SMOOTH));
    CHECK(geti(gl, LIGHT_MODEL_TWO_SIDE) == 0);
    CHECK(geti(gl, COLOR_MATERIAL_PARAMETER) == int(AMBIENT_AND_DIFFUSE));
    CHECK(light4(gl, LIGHT0, DIFFUSE) == std::array<float, 4>{1, 1, 1, 1});
    CHECK(light1(gl, LIGHT0, SPOT_EXPONENT) == 0);
    // Material is allowed between begin and end, and stays the current material after end
    gl.begin(TRIANGLES);
    gl.materialf(FRONT, SHININESS, 5);
    mat4(gl, BACK, AMBIENT, -0.5f, 0.25f, 0, 1);
    gl.end();
    CHECK(gl.get_error() == NO_ERROR);
    float n[4] = {9, 9, 9, 9};
    gl.get_materialfv(FRONT, SHININESS, n);
    CHECK(n[0] == 5);
    CHECK(mat4get(gl, BACK, AMBIENT) == std::array<float, 4>{-0.5f, 0.25f, 0, 1});
    CHECK(mat4get(gl, FRONT, AMBIENT) == std::array<float, 4>{0.2f, 0.2f, 0.2f, 1});
}

TEST_CASE("Matrix stacks overflow at 32 and underflow at 1", "[gl]") {
    context<> gl(4, 4);
    for (enum_type mode : {MODELVIEW, PROJECTION}) {
        gl.matrix_mode(mode);
        gl.pop_matrix();
        CHECK(gl.get_error() == STACK_UNDERFLOW);
        gl.translatef(1, 2, 3);
        for (int i = 1; i < matrix_stack_depth; ++i) gl.push_matrix();
        CHECK(gl.get_error() == NO_ERROR);
        CHECK(geti(gl, mode == MODELVIEW ? MODELVIEW_STACK_DEPTH : PROJECTION_STACK_DEPTH) == 32);
        gl.load_identity();
        gl.push_matrix();
        CHECK(gl.get_error() == STACK_OVERFLOW);
        for (int i = 1; i < matrix_stack_depth; ++i) gl.pop_matrix();
        CHECK(gl.get_error() == NO_ERROR);
        float m[16];
        gl.get_floatv(mode == MODELVIEW ? MODELVIEW_MATRIX : PROJECTION_MATRIX, m);
        CHECK((m[12] == 1 && m[13] == 2 && m[14] == 3)); // the translation pushed first
    }
}

TEST_CASE("Matrices follow the GL 2.1 formulas (column-major)", "[gl]") {
    context<> gl(4, 4);
    float m[16];
    gl.matrix_mode(PROJECTION);
    gl.frustum(-1, 3, -2, 2, 1, 3);
    gl.get_floatv(PROJECTION_MATRIX, m);
    // 2n/(r-l) = 0.5, (r+l)/(r-l) = 0.5, 2n/(t-b) = 0.5, -(f+n)/(f-n) = -2, -2fn/(f-n) = -3
    const float frustum[16] = {0.5f, 0, 0, 0, 0, 0.5f, 0, 0, 0.5f, 0, -2, -1, 0, 0, -3, 0};
    for (int i = 0; i < 16; ++i) CHECK_THAT(m[i], WithinAbs(frustum[i], 1e-7));
    gl.load_identity();
    gl.ortho(0, 4, 0, 2, -1, 3);
    gl.get_floatv(PROJECTION_MATRIX, m);
    const float ortho[16] = {0.5f, 0, 0, 0, 0, 1, 0, 0, 0, 0, -0.5f, 0, -1, -1, -0.5f, 1};
    for (int i = 0; i < 16; ++i) CHECK_THAT(m[i], WithinAbs(ortho[i], 1e-7));
    gl.matrix_mode(MODELVIEW);
    gl.rotatef(90, 0, 0, 2); // (1,0,0) -> (0,1,0): column 0 = (0,1,0)
    gl.get_floatv(MODELVIEW_MATRIX, m);
    CHECK_THAT(m[0], WithinAbs(0, 1e-7));
    CHECK_THAT(m[1], WithinAbs(1, 1e-7));
    CHECK_THAT(m[4], WithinAbs(-1, 1e-7));
    CHECK_THAT(m[10], WithinAbs(1, 1e-7));
    gl.rotatef(30, 0, 0, 0); // zero axis: unchanged
    float again[16];
    gl.get_floatv(MODELVIEW_MATRIX, again);
    for (int i = 0; i < 16; ++i) CHECK(again[i] == m[i]);
    const float t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
    gl.load_matrixf(t);
    gl.scalef(2, 3, 4);
    gl.get_floatv(MODELVIEW_MATRIX, m);
    CHECK((m[0] == 2 && m[5] == 3 && m[10] == 4 && m[12] == 5 && m[13] == 6 && m[14] == 7));
}

TEST_CASE("Light positions and spot directions use the modelview at the call", "[gl]") {
    context<> gl(4, 4);
    gl.translatef(1, 2, 3);
    set4(gl, LIGHT0, POSITION, 0, 0, 0, 1);
    set4(gl, LIGHT1, POSITION, 0, 0, 1, 0); // directional: translation ignored (w = 0)
    gl.rotatef(90, 0, 0, 1);
    const float dir[3] = {1, 0, 0};
    gl.lightfv(LIGHT0, SPOT_DIRECTION, dir); // upper 3x3 only: (0, 1, 0)
    gl.load_identity();                      // later changes do not move them
    const auto p0 = light4(gl, LIGHT0, POSITION), p1 = light4(gl, LIGHT1, POSITION);
    CHECK(p0 == std::array<float, 4>{1, 2, 3, 1});
    CHECK(p1 == std::array<float, 4>{0, 0, 1, 0});
    std::array<float, 4> d{};
    gl.get_lightfv(LIGHT0, SPOT_DIRECTION, d.data());
    CHECK_THAT(d[0], WithinAbs(0, 1e-7));
    CHECK_THAT(d[1], WithinAbs(1, 1e-7));
    CHECK_THAT(d[2], WithinAbs(0, 1e-7));
}

TEST_CASE("float -> 8 bit conversion as Mesa: round half to even on 255 x", "[gl]") {
    CHECK(unorm8_like_mesa(0.f) == 0);
    CHECK(unorm8_like_mesa(1.f) == 255);
    CHECK(unorm8_like_mesa(2.f) == 255);
    CHECK(unorm8_like_mesa(-1.f) == 0);
    CHECK(unorm8_like_mesa(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(unorm8_like_mesa(0.5f) == 128);          // 127.5 -> 128 (even)
    CHECK(unorm8_like_mesa(0.5f / 255.f) == 0);    // 0.5 -> 0 (even), round-half-up gives 1
    CHECK(unorm8_like_mesa(1.5f / 255.f) == 2);    // 1.5 -> 2
    CHECK(unorm8_like_mesa(0.49f / 255.f) == 0);
    CHECK(unorm8_like_mesa(100.51f / 255.f) == 101);
    CHECK(unorm8_like_mesa(0.84f) == 214);         // 214.2
}

TEST_CASE("Lit colour of a vertex: the GL 2.1 equation on analytic cases", "[gl]") {
    probe_context gl;
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);

    SECTION("default light and material, normal towards the light: 0.2*0.2 + 0.8") {
        const auto c = gl.flat_colour({0, 0, 0}, {0, 0, 1});
        CHECK_THAT(c[0], WithinAbs(0.84, tol));
        CHECK_THAT(c[3], WithinAbs(1.0, tol)); // alpha = diffuse alpha
        std::uint8_t px[4] = {};
        gl.read_pixels(8, 1, 1, 1, RGBA, UNSIGNED_BYTE, px);
        CHECK((px[0] == 214 && px[1] == 214 && px[2] == 214 && px[3] == 255));
    }
    SECTION("normal facing away: ambient only, no specular (f_i = 0)") {
        mat4(gl, FRONT, SPECULAR, 1, 1, 1, 1);
        const auto c = gl.flat_colour({0, 0, 0}, {0, 0, -1});
        CHECK_THAT(c[0], WithinAbs(0.04, tol));
    }
    SECTION("point light, attenuation on every term including the light's ambient") {
        // light at eye (0, 0, 1); vertex at the origin: d = 1, att = 1 / (1 + 2 + 0.5) = 1/3.5
        set4(gl, LIGHT0, POSITION, 0, 0, 1, 1);
        set4(gl, LIGHT0, AMBIENT, 1, 1, 1, 1);
        gl.lightf(LIGHT0, LINEAR_ATTENUATION, 2);
        gl.lightf(LIGHT0, QUADRATIC_ATTENUATION, 0.5f);
        const auto c = gl.flat_colour({0, 0, 0}, {0, 0, 1});
        CHECK_THAT(c[0], WithinAbs(0.04 + (0.2 + 0.8) / 3.5, tol));
    }
    SECTION("a positional light whose P / w overflows acts as its directional limit") {
        set4(gl, LIGHT0, POSITION, 0, 0, 1, 1e-40f); // (0, 0, 1e40): beyond float
        CHECK(gl.get_error() == NO_ERROR);
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.84, tol));
        gl.lightf(LIGHT0, CONSTANT_ATTENUATION, 2); // limit 1/k0
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.04 + 0.8 / 2, tol));
        gl.lightf(LIGHT0, LINEAR_ATTENUATION, 0.5f); // limit 0: ambient of the scene only
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.04, tol));
        set4(gl, LIGHT0, POSITION, 0, 0, -1, -1e-40f); // negative w: the same point (0, 0, 1e40)
        gl.lightf(LIGHT0, LINEAR_ATTENUATION, 0);
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.04 + 0.8 / 2, tol));
    }
    SECTION("spot: (VP'.s)^e inside the cone, 0 (ambient too) outside") {
        // light at (0, 0, 2) pointing down -z; vertex at (x, 0, 0): angle atan(x / 2)
        set4(gl, LIGHT0, POSITION, 0, 0, 2, 1);
        set4(gl, LIGHT0, AMBIENT, 0.5f, 0.5f, 0.5f, 1);
        gl.lightf(LIGHT0, SPOT_CUTOFF, 45);
        gl.lightf(LIGHT0, SPOT_EXPONENT, 2);
        const float x = 2 * std::tan(30.f * 3.14159265f / 180.f);
        const double cos30 = std::cos(30.0 * 3.14159265358979 / 180.0), spot = cos30 * cos30; // 0.75
        const auto inside = gl.flat_colour({x, 0, 0}, {0, 0, 1});
        CHECK_THAT(inside[0], WithinAbs(0.04 + spot * (0.5 * 0.2 + 0.8 * cos30), 1e-5));
        gl.clear(COLOR_BUFFER_BIT);
        const float outside_x = 2 * std::tan(50.f * 3.14159265f / 180.f); // 2.38 < 4: still covers the probe pixel
        const auto outside = gl.flat_colour({outside_x, 0, 0}, {0, 0, 1});
        CHECK_THAT(outside[0], WithinAbs(0.04, tol));
    }
    SECTION("shininess 0: 0^0 = 1, specular s_cm * s_cli wherever n.VP > 0") {
        // n = (1, 0, -1)/sqrt2, L = (1, 0, 0): n.L = 1/sqrt2 > 0 and n.h = 0 exactly
        set4(gl, LIGHT0, POSITION, 1, 0, 0, 0);
        mat4(gl, FRONT, DIFFUSE, 0.1f, 0.1f, 0.1f, 1);
        mat4(gl, FRONT, SPECULAR, 0.5f, 0, 0, 1);
        const auto c = gl.flat_colour({0, 0, 0}, {0.70710678f, 0, -0.70710678f});
        CHECK_THAT(c[0], WithinAbs(0.04 + 0.1 * 0.70710678 + 0.5, tol));
        CHECK_THAT(c[1], WithinAbs(0.04 + 0.1 * 0.70710678, tol));
    }
    SECTION("local viewer: h from V = normalize(-P)") {
        // vertex (1, 0, -1), n = (0, 0, 1), L = (0, 0, 1): infinite viewer n.h = 1;
        // local: V = (-1, 0, 1)/sqrt2, n.h = cos(22.5 deg), spec = cos(22.5)^10
        mat4(gl, FRONT, AMBIENT, 0, 0, 0, 1);
        mat4(gl, FRONT, DIFFUSE, 0, 0, 0, 1);
        mat4(gl, FRONT, SPECULAR, 1, 1, 1, 1);
        gl.materialf(FRONT, SHININESS, 10);
        const auto infinite = gl.flat_colour({1, 0, -1}, {0, 0, 1});
        CHECK_THAT(infinite[0], WithinAbs(1.0, tol));
        gl.clear(COLOR_BUFFER_BIT);
        gl.light_modeli(LIGHT_MODEL_LOCAL_VIEWER, 1);
        const auto local = gl.flat_colour({1, 0, -1}, {0, 0, 1});
        CHECK_THAT(local[0], WithinAbs(std::pow(std::cos(22.5 * 3.14159265358979 / 180.0), 10.0), tol));
    }
    SECTION("emission and scene ambient add; the sum is clamped to 1") {
        mat4(gl, FRONT, EMISSION, 0.1f, 0.3f, 0, 1);
        const float ambient[4] = {0.5f, 0, 0, 1};
        gl.light_modelfv(LIGHT_MODEL_AMBIENT, ambient);
        const auto c = gl.flat_colour({0, 0, 0}, {0, 0, 1});
        CHECK_THAT(c[0], WithinAbs(0.1 + 0.5 * 0.2 + 0.8, tol));
        CHECK_THAT(c[1], WithinAbs(1.0, tol)); // 0.3 + 0.8 clamped
        CHECK_THAT(c[2], WithinAbs(0.8, tol));
    }
    SECTION("eight lights add up") {
        for (int i = 1; i < 8; ++i) {
            gl.enable(LIGHT0 + enum_type(i));
            set4(gl, LIGHT0 + enum_type(i), DIFFUSE, 0.01f * float(i), 0, 0, 1);
        }
        set4(gl, LIGHT0, DIFFUSE, 0, 0, 0, 1);
        const auto c = gl.flat_colour({0, 0, 0}, {0, 0, 1});
        CHECK_THAT(c[0], WithinAbs(0.04 + 0.8 * 0.28, tol)); // 0.01 * (1 + ... + 7)
    }
}

TEST_CASE("Normals: inverse transpose, NORMALIZE and RESCALE_NORMAL", "[gl]") {
    probe_context gl;
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.scalef(2, 2, 2); // normal (0, 0, 1) becomes (0, 0, 0.5)
    SECTION("neither: |n| = 0.5 scales the diffuse term") {
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.04 + 0.8 * 0.5, tol));
    }
    SECTION("NORMALIZE") {
        gl.enable(NORMALIZE);
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.84, tol));
    }
    SECTION("RESCALE_NORMAL (uniform scale)") {
        gl.enable(RESCALE_NORMAL);
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.84, tol));
    }
    SECTION("long normals (scale 1/2, no NORMALIZE) may raise n.h above 1, as GL") {
        gl.load_identity();
        gl.scalef(0.5f, 0.5f, 0.5f); // n = (0, 0, 2)
        mat4(gl, FRONT, AMBIENT, 0, 0, 0, 1);
        mat4(gl, FRONT, DIFFUSE, 0.1f, 0.1f, 0.1f, 1);
        mat4(gl, FRONT, SPECULAR, 0.1f, 0.1f, 0.1f, 1);
        gl.materialf(FRONT, SHININESS, 2);
        // diffuse 0.1 * 2, specular 0.1 * 2^2 (h = (0, 0, 1))
        CHECK_THAT(gl.flat_colour({0, 0, 0}, {0, 0, 1})[0], WithinAbs(0.2 + 0.4, tol));
    }
}

TEST_CASE("SEPARATE_SPECULAR_COLOR interpolates primary and secondary apart", "[gl]") {
    // ortho 16 x 16 window: A = (0, 0) lit with primary 1.5 and secondary 0.5, B = (16, 0)
    // and C = (0, 16) unlit; window pixel (7, 0) has weight 1/2 on A.
    auto run = [](enum_type control) {
        context<> gl(16, 16);
        gl.matrix_mode(PROJECTION);
        gl.ortho(0, 16, 0, 16, -1, 1);
        gl.matrix_mode(MODELVIEW);
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        const float zero[4] = {0, 0, 0, 1};
        gl.light_modelfv(LIGHT_MODEL_AMBIENT, zero);
        gl.light_modeli(LIGHT_MODEL_COLOR_CONTROL, int(control));
        set4(gl, LIGHT0, DIFFUSE, 1.5f, 1.5f, 1.5f, 1);
        mat4(gl, FRONT, DIFFUSE, 1, 1, 1, 1);
        mat4(gl, FRONT, SPECULAR, 0.5f, 0.5f, 0.5f, 1); // shininess 0: 0.5 wherever lit
        gl.begin(TRIANGLES);
        gl.normal3f(0, 0, 1);
        gl.vertex3f(0, 0, 0);
        gl.normal3f(0, 0, -1);
        gl.vertex3f(16, 0, 0);
        gl.vertex3f(0, 16, 0);
        gl.end();
        return gl.colour_buffer()(7, 15);
    };
    CHECK_THAT(run(SINGLE_COLOR)[0], WithinAbs(0.5 * 1.0, tol));               // clamp(1.5 + 0.5) / 2
    CHECK_THAT(run(SEPARATE_SPECULAR_COLOR)[0], WithinAbs(0.5 * 1.5, tol));    // (clamp(1.5) + 0.5) / 2
    CHECK_THAT(run(SEPARATE_SPECULAR_COLOR)[3], WithinAbs(1.0, tol));
}

TEST_CASE("Two-sided lighting: back faces use the back material and -n", "[gl]") {
    for (bool two_side : {false, true}) {
        probe_context gl;
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        gl.light_modeli(LIGHT_MODEL_TWO_SIDE, two_side);
        mat4(gl, BACK, AMBIENT, 0, 0, 1, 1);
        mat4(gl, BACK, EMISSION, 0, 0.25f, 0, 1);
        // clockwise in the window: a back face
        gl.begin(TRIANGLES);
        gl.normal3f(0, 0, 1);
        gl.vertex3f(-8, -8, 0);
        gl.vertex3f(0, 4, 0);
        gl.vertex3f(8, -8, 0);
        gl.end();
        const auto c = gl.pixel(8, 1);
        if (two_side) { // back: -n faces away from the light: emission + 0.2 * back ambient
            CHECK_THAT(c[0], WithinAbs(0.0, tol));
            CHECK_THAT(c[1], WithinAbs(0.25, tol));
            CHECK_THAT(c[2], WithinAbs(0.2, tol));
        } else { // front material and n on both faces
            CHECK_THAT(c[0], WithinAbs(0.84, tol));
            CHECK_THAT(c[2], WithinAbs(0.84, tol));
        }
    }
}

TEST_CASE("Flat shading takes the provoking vertex of Table 2.12 / ARB_provoking_vertex", "[gl]") {
    // lighting off: vertex k (1-based) has red k / 10
    struct expect {
        enum_type mode;
        int vertices;
        int last, first; // provoking vertex (1-based) of the primitive covering the probe pixel
    };
    // the probe covers the first primitive (triangle 1, quad 1) except for the fan case below
    for (const expect& e : {expect{TRIANGLES, 3, 3, 1}, expect{TRIANGLE_STRIP, 3, 3, 1}, expect{TRIANGLE_FAN, 3, 3, 2},
                            expect{QUADS, 4, 4, 1}, expect{POLYGON, 5, 1, 1}}) {
        for (enum_type convention : {LAST_VERTEX_CONVENTION, FIRST_VERTEX_CONVENTION}) {
            probe_context gl;
            gl.shade_model(FLAT);
            gl.provoking_vertex(convention);
            const float corner[5][2] = {{-8, -8}, {8, -8}, {8, 8}, {-8, 8}, {-8, 0}};
            const float tri[3][2] = {{-8, -8}, {8, -8}, {0, 8}};
            gl.begin(e.mode);
            for (int k = 0; k < e.vertices; ++k) {
                gl.color3f(float(k + 1) / 10.f, 0, 0);
                const float* xy = e.vertices == 3 ? tri[k] : corner[k];
                gl.vertex3f(xy[0], xy[1], 0);
            }
            gl.end();
            const int expected = convention == LAST_VERTEX_CONVENTION ? e.last : e.first;
            INFO("mode " << e.mode << " convention " << convention);
            CHECK_THAT(gl.pixel(8, 1)[0], WithinAbs(expected / 10.0, tol));
            if (e.mode == QUADS) // the quad's other triangle carries the same colour
                CHECK_THAT(gl.pixel(2, 13)[0], WithinAbs(expected / 10.0, tol));
        }
    }
    // strips and fans beyond the first triangle: triangle i (1-based) of 5 vertices
    for (enum_type convention : {LAST_VERTEX_CONVENTION, FIRST_VERTEX_CONVENTION}) {
        const bool last = convention == LAST_VERTEX_CONVENTION;
        probe_context strip;
        strip.shade_model(FLAT);
        strip.provoking_vertex(convention);
        strip.begin(TRIANGLE_STRIP); // a horizontal band: triangle 2 covers window (8, 1)?
        const float sv[5][2] = {{-8, -8}, {-8, 8}, {0, -8}, {0, 8}, {8, -8}};
        for (int k = 0; k < 5; ++k) {
            strip.color3f(float(k + 1) / 10.f, 0, 0);
            strip.vertex3f(sv[k][0], sv[k][1], 0);
        }
        strip.end();
        // window pixel (12, 1) = eye (4.5, -6.5) lies in triangle 3 (vertices 3, 4, 5): i + 2 = 5 / i = 3
        CHECK_THAT(strip.pixel(12, 1)[0], WithinAbs(last ? 0.5 : 0.3, tol));
        // window pixel (6, 14) = eye (-1.5, 6.5) lies in triangle 2 (vertices 2, 3, 4): 4 / 2
        CHECK_THAT(strip.pixel(6, 14)[0], WithinAbs(last ? 0.4 : 0.2, tol));

        probe_context fan;
        fan.shade_model(FLAT);
        fan.provoking_vertex(convention);
        fan.begin(TRIANGLE_FAN);
        const float fv[5][2] = {{0, 0}, {8, -8}, {8, 8}, {-8, 8}, {-8, -8}};
        for (int k = 0; k < 5; ++k) {
            fan.color3f(float(k + 1) / 10.f, 0, 0);
            fan.vertex3f(fv[k][0], fv[k][1], 0);
        }
        fan.end();
        // window (8, 14) = eye (0.5, 6.5): triangle 2 (vertices 1, 3, 4): i + 2 = 4 / i + 1 = 3
        CHECK_THAT(fan.pixel(8, 14)[0], WithinAbs(last ? 0.4 : 0.3, tol));
        // window (1, 8) = eye (-6.5, 0.5): triangle 3 (vertices 1, 4, 5): 5 / 4
        CHECK_THAT(fan.pixel(1, 8)[0], WithinAbs(last ? 0.5 : 0.4, tol));
    }
}

TEST_CASE("Depth test: LESS keeps the nearer fragment; disabled tests and writes nothing", "[gl]") {
    probe_context gl;
    auto square = [&](float z, float red) {
        gl.color3f(red, 0, 0);
        gl.begin(QUADS);
        gl.vertex3f(-8, -8, z);
        gl.vertex3f(8, -8, z);
        gl.vertex3f(8, 8, z);
        gl.vertex3f(-8, 8, z);
        gl.end();
    };
    gl.enable(DEPTH_TEST);
    square(5, 0.2f);  // eye z 5: nearer (depth 0.25)
    square(-5, 0.6f); // farther: rejected
    CHECK_THAT(gl.pixel(3, 3)[0], WithinAbs(0.2, tol));
    CHECK_THAT(gl.depth_buffer()(3, 3), WithinAbs(0.25, 1e-6));
    gl.depth_func(GREATER);
    square(-5, 0.6f); // GREATER: 0.75 > 0.25 passes
    CHECK_THAT(gl.pixel(3, 3)[0], WithinAbs(0.6, tol));
    gl.disable(DEPTH_TEST);
    square(0, 0.9f);
    CHECK_THAT(gl.pixel(3, 3)[0], WithinAbs(0.9, tol));
    CHECK_THAT(gl.depth_buffer()(3, 3), WithinAbs(0.75, 1e-6)); // not written
    gl.clear_depth(0.5);
    gl.clear(DEPTH_BUFFER_BIT);
    CHECK(gl.depth_buffer()(0, 0) == 0.5f);
}

TEST_CASE("Culling by window-space winding and FrontFace", "[gl]") {
    auto covered = [](enum_type mode, enum_type front, bool clockwise) {
        probe_context gl;
        gl.enable(CULL_FACE);
        gl.cull_face(mode);
        gl.front_face(front);
        gl.begin(TRIANGLES);
        gl.vertex3f(-8, -8, 0);
        if (clockwise) {
            gl.vertex3f(0, 8, 0);
            gl.vertex3f(8, -8, 0);
        } else {
            gl.vertex3f(8, -8, 0);
            gl.vertex3f(0, 8, 0);
        }
        gl.end();
        return gl.pixel(8, 1)[3] > 0;
    };
    CHECK(covered(BACK, CCW, false));
    CHECK_FALSE(covered(BACK, CCW, true));
    CHECK(covered(BACK, CW, true));
    CHECK_FALSE(covered(FRONT, CCW, false));
    CHECK(covered(FRONT, CCW, true));
    CHECK_FALSE(covered(FRONT_AND_BACK, CCW, false));
    CHECK_FALSE(covered(FRONT_AND_BACK, CCW, true));
}

TEST_CASE("Vertex arrays draw what begin/end draws", "[gl]") {
    const std::vector<float> positions = {-8, -8, 0, 8, -8, 0, 8, 8, 0, -8, 8, 0};
    const std::vector<float> normals = {0, 0, 1, 0.6f, 0, 0.8f, 0, 0.6f, 0.8f, -0.6f, 0, 0.8f};
    auto setup = [](probe_context& gl) {
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
    };
    probe_context immediate;
    setup(immediate);
    immediate.begin(TRIANGLE_FAN);
    for (int k = 0; k < 4; ++k) {
        immediate.normal3f(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]);
        immediate.vertex3f(positions[3 * k], positions[3 * k + 1], positions[3 * k + 2]);
    }
    immediate.end();
    const auto reference = immediate.read_pixels();

    probe_context arrays;
    setup(arrays);
    arrays.vertex_pointer(3, FLOAT, 0, positions.data());
    arrays.normal_pointer(FLOAT, 3 * sizeof(float), normals.data());
    arrays.draw_arrays(TRIANGLE_FAN, 0, 4); // not enabled yet: nothing
    CHECK(arrays.read_pixels() != reference);
    arrays.enable_client_state(VERTEX_ARRAY);
    arrays.enable_client_state(NORMAL_ARRAY);
    arrays.draw_arrays(TRIANGLE_FAN, 0, 4);
    CHECK(arrays.read_pixels() == reference);

    for (enum_type type : {UNSIGNED_INT, UNSIGNED_SHORT}) {
        probe_context elements;
        setup(elements);
        elements.vertex_pointer(3, FLOAT, 0, positions.data());
        elements.normal_pointer(FLOAT, 0, normals.data());
        elements.enable_client_state(VERTEX_ARRAY);
        elements.enable_client_state(NORMAL_ARRAY);
        const std::uint32_t i32[6] = {0, 1, 2, 0, 2, 3};
        const std::uint16_t i16[6] = {0, 1, 2, 0, 2, 3};
        elements.draw_elements(TRIANGLES, 6, type, type == UNSIGNED_INT ? static_cast<const void*>(i32) : i16);
        CHECK(elements.get_error() == NO_ERROR);
        CHECK(elements.read_pixels() == reference);
    }
}

TEST_CASE("read_pixels: bottom-up rows, RGBA8, nothing written outside the buffer", "[gl]") {
    context<> gl(4, 3);
    gl.clear_color(1, 0, 0, 1);
    gl.clear(COLOR_BUFFER_BIT);
    gl.matrix_mode(PROJECTION);
    gl.ortho(0, 4, 0, 3, -1, 1);
    gl.color3f(0, 0, 1);
    gl.begin(QUADS); // window row 0 only
    gl.vertex3f(0, 0, 0);
    gl.vertex3f(4, 0, 0);
    gl.vertex3f(4, 1, 0);
    gl.vertex3f(0, 1, 0);
    gl.end();
    const auto all = gl.read_pixels();
    CHECK((all[0] == 0 && all[2] == 255)); // first row returned = window row 0 = blue
    CHECK((all[4 * 4 * 2] == 255 && all[4 * 4 * 2 + 2] == 0)); // top row red
    std::vector<std::uint8_t> out(4 * 2 * 2, 7);
    gl.read_pixels(-1, 2, 2, 2, RGBA, UNSIGNED_BYTE, out.data()); // window (-1..0, 2..3)
    CHECK(out[0] == 7);                                              // (-1, 2): outside, untouched
    CHECK((out[4] == 255 && out[5] == 0 && out[6] == 0 && out[7] == 255)); // (0, 2): red
    CHECK(out[8] == 7);                                               // (-1, 3): outside
    CHECK(out[12] == 7);                                              // (0, 3): outside
    gl.read_pixels(0, 0, -1, 1, RGBA, UNSIGNED_BYTE, out.data());
    CHECK(gl.get_error() == INVALID_VALUE);
}

TEST_CASE("Non-finite input never produces a NaN pixel", "[gl]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    probe_context gl;
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.enable(NORMALIZE);
    gl.begin(TRIANGLES);
    gl.normal3f(nan, 0, 1); // NaN normal: lit as a zero normal
    gl.vertex3f(-8, -8, 0);
    gl.vertex3f(8, -8, 0);
    gl.vertex3f(0, 8, 0);
    gl.normal3f(0, 0, 1);
    gl.vertex3f(inf, 0, 0); // a triangle with an infinite vertex is dropped
    gl.vertex3f(1, 1, 0);
    gl.vertex3f(nan, 1, 0);
    gl.end();
    const float m[16] = {nan, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    gl.load_matrixf(m);
    gl.begin(TRIANGLES);
    gl.vertex3f(-8, -8, 0);
    gl.vertex3f(8, -8, 0);
    gl.vertex3f(0, 8, 0);
    gl.end();
    CHECK(gl.get_error() == NO_ERROR);
    const float bad[4] = {0, 0, nan, 1};
    gl.lightfv(LIGHT0, POSITION, bad);
    CHECK(gl.get_error() == INVALID_VALUE);
    bool all_finite = true;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int k = 0; k < 4; ++k) all_finite = all_finite && std::isfinite(gl.colour_buffer()(x, y)[std::size_t(k)]);
    CHECK(all_finite);
    CHECK_THAT(gl.pixel(8, 1)[0], WithinAbs(0.04, tol)); // zero normal: ambient only
}

TEST_CASE("Signed colours: negative lights and materials are accepted, stored and lit by the GL equation", "[gl]") {
    probe_context gl;
    gl.enable(LIGHTING);
    gl.enable(LIGHT0); // diffuse = specular = 1, towards +z
    const glm::vec3 up{0, 0, 1};

    SECTION("stored as given") {
        set4(gl, LIGHT1, SPECULAR, -0.5f, 0.25f, -2, -1);
        mat4(gl, FRONT_AND_BACK, AMBIENT_AND_DIFFUSE, -1e30f, 0, -0.f, 0.5f);
        const float amb[4] = {-0.1f, -0.2f, 0.3f, 1};
        gl.light_modelfv(LIGHT_MODEL_AMBIENT, amb);
        CHECK(gl.get_error() == NO_ERROR);
        CHECK(light4(gl, LIGHT1, SPECULAR) == std::array<float, 4>{-0.5f, 0.25f, -2, -1});
        CHECK(mat4get(gl, BACK, DIFFUSE) == std::array<float, 4>{-1e30f, 0, 0, 0.5f});
        CHECK(mat4get(gl, FRONT, AMBIENT) == std::array<float, 4>{-1e30f, 0, 0, 0.5f});
        std::array<float, 4> scene{};
        gl.get_floatv(LIGHT_MODEL_AMBIENT, scene.data());
        CHECK(scene == std::array<float, 4>{-0.1f, -0.2f, 0.3f, 1});
        // a huge negative material under a positive light: clamped to 0, never NaN
        const auto c = gl.flat_colour({0, 0, 0}, up);
        CHECK(c[0] == 0.f);
        CHECK_THAT(c[3], WithinAbs(0.5, tol));
    }
    SECTION("a negative light subtracts from a positive one (flat-lit quad)") {
        gl.enable(LIGHT1);
        set4(gl, LIGHT1, DIFFUSE, -0.3f, -0.6f, -1.2f, 1); // same direction (0, 0, 1) as LIGHT0
        // c = 0.2 * 0.2 + 0.8 * (1 + d1): r 0.04 + 0.56, g 0.04 + 0.32, b 0.04 - 0.16 -> 0
        gl.shade_model(FLAT);
        gl.normal3f(0, 0, 1);
        gl.begin(QUADS);
        gl.vertex3f(-8, -8, 0);
        gl.vertex3f(8, -8, 0);
        gl.vertex3f(8, 8, 0);
        gl.vertex3f(-8, 8, 0);
        gl.end();
        for (const auto& [x, y] : {std::pair{8, 1}, std::pair{2, 13}}) { // both triangles of the quad
            const auto c = gl.pixel(x, y);
            CHECK_THAT(c[0], WithinAbs(0.60, tol));
            CHECK_THAT(c[1], WithinAbs(0.36, tol));
            CHECK(c[2] == 0.f);
            CHECK_THAT(c[3], WithinAbs(1.0, tol));
        }
        std::uint8_t px[4] = {};
        gl.read_pixels(8, 1, 1, 1, RGBA, UNSIGNED_BYTE, px);
        CHECK((px[0] == 153 && px[1] == 92 && px[2] == 0 && px[3] == 255)); // round(255 * 0.6), round(255 * 0.36)
    }
    SECTION("negative specular light: SINGLE_COLOR clamps the signed sum, SEPARATE each part") {
        set4(gl, LIGHT0, SPECULAR, -1, -1, -1, 1);
        mat4(gl, FRONT, SPECULAR, 0.5f, 0.5f, 0.5f, 1); // n.h = 1, shininess 0: spec = -0.5
        CHECK_THAT(gl.flat_colour({0, 0, 0}, up)[0], WithinAbs(0.84 - 0.5, tol));
        gl.light_modeli(LIGHT_MODEL_COLOR_CONTROL, int(SEPARATE_SPECULAR_COLOR));
        CHECK_THAT(gl.flat_colour({0, 0, 0}, up)[0], WithinAbs(0.84, tol)); // secondary clamp(-0.5) = 0
    }
    SECTION("negative material ambient and emission under positive lights") {
        set4(gl, LIGHT0, AMBIENT, 0.4f, 0.4f, 0.4f, 1);
        mat4(gl, FRONT, AMBIENT, -0.5f, 0, 0.5f, 1);
        mat4(gl, FRONT, EMISSION, -0.25f, 0.1f, 0, 1);
        // r: -0.25 + (0.2 + 0.4)(-0.5) + 0.8 = 0.25; g: 0.1 + 0.8 = 0.9; b: 0.6 * 0.5 + 0.8 -> 1
        const auto c = gl.flat_colour({0, 0, 0}, up);
        CHECK_THAT(c[0], WithinAbs(0.25, tol));
        CHECK_THAT(c[1], WithinAbs(0.9, tol));
        CHECK_THAT(c[2], WithinAbs(1.0, tol));
    }
    SECTION("negative material times negative light adds; alpha is the diffuse alpha") {
        set4(gl, LIGHT0, DIFFUSE, -1, -1, 0.5f, 1);
        mat4(gl, FRONT, DIFFUSE, -0.5f, 0.5f, -0.5f, 0.75f);
        // r 0.04 + 0.5, g 0.04 - 0.5 -> 0, b 0.04 - 0.25 -> 0
        const auto c = gl.flat_colour({0, 0, 0}, up);
        CHECK_THAT(c[0], WithinAbs(0.54, tol));
        CHECK(c[1] == 0.f);
        CHECK(c[2] == 0.f);
        CHECK_THAT(c[3], WithinAbs(0.75, tol));
    }
    SECTION("negative scene ambient, and a negative directional spot light (spot folded in)") {
        const float amb[4] = {-0.5f, 0, 0, 1};
        gl.light_modelfv(LIGHT_MODEL_AMBIENT, amb); // r: -0.5 * 0.2 + 0.8 = 0.7
        gl.enable(LIGHT1);
        set4(gl, LIGHT1, DIFFUSE, -0.5f, -0.5f, -0.5f, 1);
        set4(gl, LIGHT1, POSITION, 0, 0, 1, 0);
        const float dir[3] = {0.5f, 0, -0.86602540f}; // 30 degrees off -VP: spot = cos^2 30 = 0.75
        gl.lightfv(LIGHT1, SPOT_DIRECTION, dir);
        gl.lightf(LIGHT1, SPOT_CUTOFF, 45);
        gl.lightf(LIGHT1, SPOT_EXPONENT, 2);
        const auto c = gl.flat_colour({0, 0, 0}, up);
        CHECK_THAT(c[0], WithinAbs(0.7 - 0.8 * 0.5 * 0.75, 1e-5));
        CHECK_THAT(c[1], WithinAbs(0.8 - 0.8 * 0.5 * 0.75, 1e-5));
    }
    SECTION("negative positional light with attenuation, two-sided") {
        gl.disable(LIGHT0);
        gl.enable(LIGHT2);
        set4(gl, LIGHT2, POSITION, 0, 0, -1, 1); // behind the vertex (the back side faces it)
        set4(gl, LIGHT2, DIFFUSE, -0.5f, 1, 0, 1);
        gl.lightf(LIGHT2, CONSTANT_ATTENUATION, 2); // att 1/2
        gl.light_modeli(LIGHT_MODEL_TWO_SIDE, 1);
        mat4(gl, BACK, DIFFUSE, 1, 1, 1, 1);
        // the probe triangle is front facing: normal (0, 0, 1), n.L = -1: front = ambient 0.04;
        // drawn clockwise it is back facing: -n, n.L = 1: r 0.04 - 0.25 -> 0, g 0.04 + 0.5
        CHECK_THAT(gl.flat_colour({0, 0, 0}, up)[1], WithinAbs(0.04, tol));
        gl.clear(COLOR_BUFFER_BIT);
        gl.begin(TRIANGLES);
        gl.vertex3f(100, -100, 0);
        gl.vertex3f(-100, -100, 0);
        gl.vertex3f(0, 0, 0);
        gl.end();
        const auto c = gl.pixel(8, 1);
        CHECK(c[0] == 0.f);
        CHECK_THAT(c[1], WithinAbs(0.54, tol));
    }
}

TEST_CASE("Material changes between begin and end apply to the vertices after them (SMOOTH and FLAT)", "[gl]") {
    // triangle A(-8,-8) B(8,-8) C(-8,8); window pixel (4, 4) = eye (-3.5, -3.5): weights
    // A 7/16, B 4.5/16, C 4.5/16. A and B lit with diffuse 0.8 (0.84), C with 0.2 (0.24).
    for (enum_type shading : {SMOOTH, FLAT})
        for (enum_type convention : {LAST_VERTEX_CONVENTION, FIRST_VERTEX_CONVENTION}) {
            probe_context gl;
            gl.enable(LIGHTING);
            gl.enable(LIGHT0);
            gl.shade_model(shading);
            gl.provoking_vertex(convention);
            gl.normal3f(0, 0, 1);
            gl.begin(TRIANGLES);
            gl.vertex3f(-8, -8, 0);
            gl.vertex3f(8, -8, 0);
            mat4(gl, FRONT, DIFFUSE, 0.5f, 0.5f, 0.5f, 1); // overwritten before any vertex uses it
            mat4(gl, FRONT, DIFFUSE, 0.2f, 0.3f, 0.4f, 1);
            gl.vertex3f(-8, 8, 0);
            gl.end();
            CHECK(gl.get_error() == NO_ERROR);
            INFO("shading " << shading << " convention " << convention);
            const auto c = gl.pixel(4, 4);
            if (shading == FLAT) {
                CHECK_THAT(c[0], WithinAbs(convention == LAST_VERTEX_CONVENTION ? 0.24 : 0.84, tol));
                CHECK_THAT(c[1], WithinAbs(convention == LAST_VERTEX_CONVENTION ? 0.34 : 0.84, tol));
            } else {
                CHECK_THAT(c[0], WithinAbs(0.84 - 4.5 / 16 * 0.6, 1e-4));
                CHECK_THAT(c[1], WithinAbs(0.84 - 4.5 / 16 * 0.5, 1e-4));
            }
            // after end the material set inside stays current
            CHECK(mat4get(gl, FRONT, DIFFUSE) == std::array<float, 4>{0.2f, 0.3f, 0.4f, 1});
        }
    // several materials in one batch: each triangle keeps its own
    probe_context gl;
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.shade_model(FLAT);
    gl.normal3f(0, 0, 1);
    gl.begin(TRIANGLES);
    for (int k = 0; k < 2; ++k) {
        const float x0 = k == 0 ? -8.f : 0.f;
        mat4(gl, FRONT, EMISSION, 0.1f * float(k + 1), 0, 0, 1);
        gl.vertex3f(x0, -8, 0);
        gl.vertex3f(x0 + 8, -8, 0);
        gl.vertex3f(x0, 0, 0);
    }
    gl.end();
    CHECK_THAT(gl.pixel(1, 1)[0], WithinAbs(0.94, tol));  // first triangle: emission 0.1
    CHECK_THAT(gl.pixel(9, 1)[0], WithinAbs(1.0, tol));   // 0.2 + 0.84 clamped
    CHECK_THAT(gl.pixel(9, 1)[1], WithinAbs(0.84, tol));
}

TEST_CASE("COLOR_MATERIAL: errors, state, tracking of the current colour", "[gl]") {
    context<> gl(4, 4);
    gl.color_material(0x0406 /* LEFT */, DIFFUSE);
    CHECK(gl.get_error() == INVALID_ENUM);
    for (enum_type bad : {SHININESS, POSITION, enum_type(0x1603)}) {
        gl.color_material(FRONT, bad);
        CHECK(gl.get_error() == INVALID_ENUM);
    }
    CHECK(geti(gl, COLOR_MATERIAL_FACE) == int(FRONT_AND_BACK));
    CHECK(geti(gl, COLOR_MATERIAL_PARAMETER) == int(AMBIENT_AND_DIFFUSE));

    // disabled: colours do not touch the material
    gl.color4f(0.1f, 0.2f, 0.3f, 0.4f);
    CHECK(mat4get(gl, FRONT, DIFFUSE) == std::array<float, 4>{0.8f, 0.8f, 0.8f, 1});
    // enabling copies the current colour into ambient and diffuse of both faces
    gl.enable(COLOR_MATERIAL);
    CHECK(gl.is_enabled(COLOR_MATERIAL));
    for (enum_type face : {FRONT, BACK})
        for (enum_type p : {AMBIENT, DIFFUSE}) CHECK(mat4get(gl, face, p) == std::array<float, 4>{0.1f, 0.2f, 0.3f, 0.4f});
    CHECK(mat4get(gl, FRONT, SPECULAR) == std::array<float, 4>{0, 0, 0, 1});
    gl.color3f(-0.5f, 2, 0); // signed, unclamped
    CHECK(mat4get(gl, BACK, AMBIENT) == std::array<float, 4>{-0.5f, 2, 0, 1});
    // a tracked parameter ignores materialfv while enabled; an untracked one does not
    mat4(gl, FRONT, DIFFUSE, 0.7f, 0.7f, 0.7f, 1);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    CHECK(gl.get_error() == NO_ERROR);
    CHECK(mat4get(gl, FRONT, DIFFUSE) == std::array<float, 4>{-0.5f, 2, 0, 1});
    CHECK(mat4get(gl, FRONT, SPECULAR) == std::array<float, 4>{0.6f, 0.6f, 0.6f, 1});
    // each mode and face: the selection takes the current colour at once and follows it
    struct mode_case {
        enum_type mode;
        std::array<enum_type, 2> params;
    };
    context<> defaults(1, 1);
    for (const mode_case& m : {mode_case{EMISSION, {EMISSION, EMISSION}}, mode_case{AMBIENT, {AMBIENT, AMBIENT}},
                               mode_case{DIFFUSE, {DIFFUSE, DIFFUSE}}, mode_case{SPECULAR, {SPECULAR, SPECULAR}},
                               mode_case{AMBIENT_AND_DIFFUSE, {AMBIENT, DIFFUSE}}})
        for (enum_type face : {FRONT, BACK, FRONT_AND_BACK}) {
            context<> c(4, 4);
            c.color4f(0.25f, 0.5f, 0.75f, 1);
            c.color_material(face, m.mode); // disabled: nothing tracked yet
            CHECK(mat4get(c, FRONT, m.params[0]) == mat4get(defaults, FRONT, m.params[0]));
            c.enable(COLOR_MATERIAL);
            CHECK(mat4get(c, face == BACK ? BACK : FRONT, m.params[1]) == std::array<float, 4>{0.25f, 0.5f, 0.75f, 1});
            CHECK(c.get_error() == NO_ERROR);
            CHECK(geti(c, COLOR_MATERIAL_FACE) == int(face));
            CHECK(geti(c, COLOR_MATERIAL_PARAMETER) == int(m.mode));
            c.color4f(0.125f, -1, 3, 0.5f);
            INFO("mode " << m.mode << " face " << face);
            for (enum_type f : {FRONT, BACK}) {
                const bool selected = face == FRONT_AND_BACK || face == f;
                for (enum_type p : m.params)
                    CHECK(mat4get(c, f, p) == (selected ? std::array<float, 4>{0.125f, -1, 3, 0.5f} : mat4get(defaults, f, p)));
            }
            c.disable(COLOR_MATERIAL);
            c.color3f(0, 0, 0); // no longer tracked
            const enum_type f = face == BACK ? BACK : FRONT;
            CHECK(mat4get(c, f, m.params[0]) == std::array<float, 4>{0.125f, -1, 3, 0.5f});
        }
}

TEST_CASE("COLOR_MATERIAL in immediate mode lights each vertex with its colour", "[gl]") {
    for (enum_type convention : {LAST_VERTEX_CONVENTION, FIRST_VERTEX_CONVENTION}) {
        probe_context gl;
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        gl.color_material(FRONT, DIFFUSE);
        gl.enable(COLOR_MATERIAL);
        gl.shade_model(FLAT);
        gl.provoking_vertex(convention);
        gl.normal3f(0, 0, 1);
        gl.begin(TRIANGLES);
        gl.color3f(0.5f, 0.25f, 1);
        gl.vertex3f(-100, -100, 0);
        gl.color3f(0.1f, 0.2f, 0.3f);
        gl.vertex3f(100, -100, 0);
        gl.color4f(0.3f, -0.5f, 0.6f, 0.5f);
        gl.vertex3f(0, 0, 0);
        gl.end();
        const auto c = gl.pixel(8, 1);
        // lit = 0.2 * 0.2 + d (light diffuse 1, n.L = 1); alpha = d.alpha
        if (convention == LAST_VERTEX_CONVENTION) {
            CHECK_THAT(c[0], WithinAbs(0.34, tol));
            CHECK(c[1] == 0.f);
            CHECK_THAT(c[2], WithinAbs(0.64, tol));
            CHECK_THAT(c[3], WithinAbs(0.5, tol));
        } else {
            CHECK_THAT(c[0], WithinAbs(0.54, tol));
            CHECK_THAT(c[1], WithinAbs(0.29, tol));
            CHECK_THAT(c[2], WithinAbs(1.0, tol));
        }
        CHECK(mat4get(gl, FRONT, DIFFUSE) == std::array<float, 4>{0.3f, -0.5f, 0.6f, 0.5f});
        CHECK(mat4get(gl, BACK, DIFFUSE) == std::array<float, 4>{0.8f, 0.8f, 0.8f, 1});
    }
}

TEST_CASE("Colour arrays: unlit vertex colours, COLOR_MATERIAL per array vertex", "[gl]") {
    const std::vector<float> positions = {-8, -8, 0, 8, -8, 0, 8, 8, 0, -8, 8, 0};
    const std::vector<float> colours3 = {0.5f, 0.25f, 0.1f, 0.2f, 0.4f, 0.6f, 0.9f, 0.1f, 0.3f, 0.7f, 0.7f, 0.0f};
    const std::uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    SECTION("unlit, flat: the provoking vertex's array colour (size 3: alpha 1)") {
        probe_context gl;
        gl.shade_model(FLAT);
        gl.vertex_pointer(3, FLOAT, 0, positions.data());
        gl.color_pointer(3, FLOAT, 0, colours3.data());
        gl.enable_client_state(VERTEX_ARRAY);
        gl.enable_client_state(COLOR_ARRAY);
        CHECK(gl.is_enabled(COLOR_ARRAY));
        gl.draw_elements(TRIANGLES, 6, UNSIGNED_INT, idx);
        CHECK(gl.get_error() == NO_ERROR);
        const auto a = gl.pixel(8, 1), b = gl.pixel(2, 13); // triangle (0,1,2): vertex 2; (0,2,3): vertex 3
        CHECK_THAT(a[0], WithinAbs(0.9, tol));
        CHECK_THAT(a[2], WithinAbs(0.3, tol));
        CHECK_THAT(a[3], WithinAbs(1.0, tol));
        CHECK_THAT(b[0], WithinAbs(0.7, tol));
        CHECK_THAT(b[1], WithinAbs(0.7, tol));
        float current[4] = {};
        gl.get_floatv(CURRENT_COLOR, current);
        CHECK(current[0] == 1); // the current colour is not changed by the array
    }
    SECTION("lit with COLOR_MATERIAL (AMBIENT_AND_DIFFUSE): 0.2 c + c per vertex, size 4 with stride") {
        // interleaved rgba + one padding float: stride 20 bytes
        std::vector<float> rgba;
        for (int k = 0; k < 4; ++k) {
            for (int j = 0; j < 3; ++j) rgba.push_back(colours3[std::size_t(3 * k + j)]);
            rgba.push_back(0.5f + 0.1f * float(k));
            rgba.push_back(-99.f);
        }
        probe_context gl;
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        gl.enable(COLOR_MATERIAL);
        gl.shade_model(FLAT);
        gl.vertex_pointer(3, FLOAT, 0, positions.data());
        gl.color_pointer(4, FLOAT, 5 * sizeof(float), rgba.data());
        gl.enable_client_state(VERTEX_ARRAY);
        gl.enable_client_state(COLOR_ARRAY);
        gl.draw_elements(TRIANGLES, std::span<const std::uint32_t>(idx));
        CHECK(gl.get_error() == NO_ERROR);
        const auto a = gl.pixel(8, 1), b = gl.pixel(2, 13);
        CHECK_THAT(a[0], WithinAbs(1.0, tol)); // 1.2 * 0.9 clamped
        CHECK_THAT(a[1], WithinAbs(0.12, tol));
        CHECK_THAT(a[2], WithinAbs(0.36, tol));
        CHECK_THAT(a[3], WithinAbs(0.7, tol));
        CHECK_THAT(b[0], WithinAbs(0.84, tol));
        CHECK_THAT(b[2], WithinAbs(0.0, tol));
        CHECK_THAT(b[3], WithinAbs(0.8, tol));
        // the material is not changed by array colours (the current colour stays (1,1,1,1))
        CHECK(mat4get(gl, FRONT, DIFFUSE) == std::array<float, 4>{1, 1, 1, 1});
    }
    SECTION("errors") {
        context<> gl(4, 4);
        for (int size : {2, 5}) {
            gl.color_pointer(size, FLOAT, 0, colours3.data());
            CHECK(gl.get_error() == INVALID_VALUE);
        }
        gl.color_pointer(3, FLOAT, -4, colours3.data());
        CHECK(gl.get_error() == INVALID_VALUE);
        gl.color_pointer(3, UNSIGNED_BYTE, 0, colours3.data());
        CHECK(gl.get_error() == INVALID_ENUM);
        gl.color_pointer(3, FLOAT, 0, std::span<const float>(colours3));
        CHECK(gl.get_error() == NO_ERROR);
    }
}

TEST_CASE("Span arrays are bounds-checked: out-of-range elements are INVALID_VALUE, nothing drawn", "[gl]") {
    const std::vector<float> positions = {-8, -8, 0, 8, -8, 0, 8, 8, 0, -8, 8, 0};
    const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};    // 3 normals only
    const std::vector<float> colours = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1}; // 3 rgb + 1 float
    auto make = [&](probe_context& gl) {
        gl.clear_color(0.25f, 0.25f, 0.25f, 0.25f);
        gl.clear(COLOR_BUFFER_BIT);
        gl.vertex_pointer(3, FLOAT, 0, std::span<const float>(positions));
        gl.enable_client_state(VERTEX_ARRAY);
    };
    const auto untouched = [](const probe_context& gl) {
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x)
                if (gl.colour_buffer()(x, y) != illum::rgba_f{{0.25f, 0.25f, 0.25f, 0.25f}}) return false;
        return true;
    };
    probe_context gl;
    make(gl);
    gl.draw_arrays(TRIANGLE_FAN, 1, 4); // elements 1..4: 4 is outside
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(untouched(gl));
    const std::uint32_t i32[3] = {0, 1, 4};
    gl.draw_elements(TRIANGLES, 3, UNSIGNED_INT, i32);
    CHECK(gl.get_error() == INVALID_VALUE);
    const std::uint16_t i16[3] = {0, 65535, 1};
    gl.draw_elements(TRIANGLES, std::span<const std::uint16_t>(i16));
    CHECK(gl.get_error() == INVALID_VALUE);
    const std::uint8_t i8[3] = {0, 1, 200};
    gl.draw_elements(TRIANGLES, std::span<const std::uint8_t>(i8));
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(untouched(gl));
    // a short normal array matters only while NORMAL_ARRAY is enabled
    gl.normal_pointer(FLOAT, 0, std::span<const float>(normals));
    gl.enable_client_state(NORMAL_ARRAY);
    gl.draw_arrays(TRIANGLE_FAN, 0, 4);
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(untouched(gl));
    // the colour array holds 3 rgb elements (the 10th float is not a whole 4th)
    gl.disable_client_state(NORMAL_ARRAY);
    gl.color_pointer(3, FLOAT, 0, std::span<const float>(colours));
    gl.enable_client_state(COLOR_ARRAY);
    gl.draw_arrays(TRIANGLE_FAN, 0, 4);
    CHECK(gl.get_error() == INVALID_VALUE);
    CHECK(untouched(gl));
    // in range: drawn; the last element needs only `size` floats, not a whole stride
    gl.color_pointer(3, FLOAT, 0, std::span<const float>(colours));
    gl.draw_arrays(TRIANGLES, 0, 3);
    CHECK(gl.get_error() == NO_ERROR);
    CHECK_FALSE(untouched(gl));
    probe_context strided;
    make(strided);
    strided.vertex_pointer(2, FLOAT, 3 * sizeof(float), std::span<const float>(positions.data(), 11)); // 4th: floats 9, 10
    strided.draw_arrays(TRIANGLE_FAN, 0, 4);
    CHECK(strided.get_error() == NO_ERROR);
    strided.vertex_pointer(3, FLOAT, 3 * sizeof(float), std::span<const float>(positions.data(), 11)); // 4th needs 12
    strided.clear(COLOR_BUFFER_BIT);
    strided.draw_arrays(TRIANGLE_FAN, 0, 4);
    CHECK(strided.get_error() == INVALID_VALUE);
    CHECK(untouched(strided));
    // span and pointer forms draw the same pixels
    probe_context a, b;
    for (probe_context* g : {&a, &b}) {
        g->enable(LIGHTING);
        g->enable(LIGHT0);
        g->enable_client_state(VERTEX_ARRAY);
    }
    a.vertex_pointer(3, FLOAT, 0, positions.data());
    b.vertex_pointer(3, FLOAT, 0, std::span<const float>(positions));
    const std::uint32_t quad[6] = {0, 1, 2, 0, 2, 3};
    a.draw_elements(TRIANGLES, 6, UNSIGNED_INT, quad);
    b.draw_elements(TRIANGLES, std::span<const std::uint32_t>(quad));
    CHECK(a.read_pixels() == b.read_pixels());
    CHECK(b.get_error() == NO_ERROR);
}

TEST_CASE("COLOR_MATERIAL with a non-finite current colour: no throw, no NaN pixel", "[gl]") {
    // glColor accepts any value and COLOR_MATERIAL copies it into the material; lighting then
    // saturates it (+-Inf -> +-FLT_MAX, NaN -> 0) and the result is clamped to [0, 1]
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (enum_type mode : {EMISSION, AMBIENT, DIFFUSE, SPECULAR, AMBIENT_AND_DIFFUSE}) {
        probe_context gl;
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        gl.color_material(FRONT, mode);
        gl.enable(COLOR_MATERIAL);
        gl.color4f(nan, inf, -inf, nan);
        CHECK(std::isinf(mat4get(gl, FRONT, mode == EMISSION ? EMISSION : mode == SPECULAR ? SPECULAR : DIFFUSE == mode ? DIFFUSE : AMBIENT)[1]));
        CHECK_NOTHROW(gl.flat_colour({0, 0, 0}, {0, 0, 1}));
        const auto c = gl.pixel(8, 1);
        INFO("mode " << mode);
        for (int k = 0; k < 4; ++k) CHECK((c[std::size_t(k)] >= 0.f && c[std::size_t(k)] <= 1.f));
        // the tracked term becomes (0, FLT_MAX, -FLT_MAX, 0). N = L = H = +z (LIGHT0 at
        // infinity, white diffuse and specular, black ambient; the scene ambient 0.2; the default
        // material a = 0.2, d = 0.8, s = 0, e = 0, n = 0). Red is
        // e + 0.2 a + 0.8 (N.L = 1) d + s (N.H^0 = 1) with the tracked term's 0 in its place:
        // emission 0.04 + 0.8, ambient 0 + 0.8, diffuse 0.04 + 0, specular 0.84 + 0, ambient and
        // diffuse 0; green saturates to 1 and blue to 0; alpha is the diffuse alpha (NaN -> 0 when tracked)
        const float red = mode == EMISSION ? 0.84f : mode == AMBIENT ? 0.8f : mode == DIFFUSE ? 0.04f : mode == SPECULAR ? 0.84f : 0.0f;
        const bool tracks_diffuse = mode == DIFFUSE || mode == AMBIENT_AND_DIFFUSE;
        CHECK(c[0] == Approx(red).margin(1e-6));
        CHECK(c[1] == 1.f);
        CHECK(c[2] == 0.f); // -Inf in any tracked term drives blue to 0
        CHECK(c[3] == (tracks_diffuse ? 0.f : 1.f));
        CHECK(gl.get_error() == NO_ERROR);
    }
}

TEST_CASE("smooth shading of one colour draws that colour exactly, as Mesa", "[gl][interpolation]") {
    // the interpolated colour is kept within its corners' range (raster.hpp, varying_range):
    // before, 68 of this triangle's 1458 pixels came out below 0.5 (0.49999997: 127 where Mesa
    // has 128) and 29 above
    context<> gl(64, 64);
    gl.matrix_mode(PROJECTION);
    gl.ortho(-1.2, 1.2, -1.2, 1.2, -10, 10);
    gl.matrix_mode(MODELVIEW);
    gl.color3f(0.5f, 0.9f, 0.5f);
    gl.begin(TRIANGLES);
    for (const auto& [x, y] : {std::pair{-1.f, -1.f}, std::pair{1.f, -1.f}, std::pair{0.f, 1.f}}) gl.vertex3f(x, y, 0);
    gl.end();
    int covered = 0, wrong = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const illum::rgba_f c = gl.colour_buffer()(x, y);
            if (c[3] == 0) continue;
            ++covered;
            wrong += !(c == illum::rgba_f{{0.5f, 0.9f, 0.5f, 1.0f}});
        }
    CHECK(covered == 1458);
    CHECK(wrong == 0);
}
