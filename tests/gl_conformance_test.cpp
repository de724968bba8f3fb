// The GL facade against Mesa llvmpipe (OSMesa): each scene is one function template run
// through real GL calls and through illum::gl::context, and the RGBA8 read-backs are
// compared pixel by pixel.
//
// Pass criteria (per scene): identical coverage unless the scene clips at the near plane,
// every pixel covered by both within 2 per channel of Mesa, and >= 99% within 1.
// Coverage is read from alpha: the clear colour has alpha 0, every drawn colour alpha 1.
//
// Named departures of Mesa from the specification / the brief (pixels excluded by name):
// - "quads_first_convention": ARB_provoking_vertex lets QUADS use vertex 4i-3 under
//   FIRST_VERTEX_CONVENTION; Mesa reports QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION = FALSE
//   and keeps 4i. The facade follows the extension's 4i-3 (and reports TRUE), so in the scene
//   flat_quads_first Mesa draws each quad as a POLYGON, whose provoking vertex is its first
//   (Table 2.12): the same colour the facade must produce. No pixel is excluded; the test
//   asserts Mesa's own QUADS_FOLLOW value so the premise is checked.
//
// - "colour_material_back_only": with two-sided lighting, a per-vertex BACK-only material
//   (glColorMaterial(BACK, mode) for mode AMBIENT, DIFFUSE or AMBIENT_AND_DIFFUSE, and
//   likewise glMaterial(BACK, ...) between begin and end) lights back faces with wrong values
//   in Mesa llvmpipe (green and blue saturate), while glColorMaterial(FRONT_AND_BACK, ...) is
//   right. The facade follows the spec (2.14.3: the back material's parameter is the current
//   colour). In the scene two_sided_colour_material Mesa draws the same image the spec
//   defines in two culled passes: back faces only with COLOR_MATERIAL on FRONT_AND_BACK (a
//   back face uses only the back material), then front faces only without it (the front
//   material restored). No pixel is excluded; a test case measures the premise (Mesa's
//   BACK-only and glMaterial results differ from the spec's value, its FRONT_AND_BACK result
//   and the facade's three results equal it).
//
// Set ILLUM_GL_DUMP_DIR to a directory to get <scene>_illum.png, <scene>_mesa.png and
// <scene>_diff.png (|difference| x 64, coverage mismatches magenta).
#include <catch2/catch.hpp>

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <illum/gl.hpp>

// OSMesa keeps a few per-context allocations alive at exit (OSMesaMakeCurrent, its object
// labels); under -fsanitize=address those are Mesa's, not ours. Only they are suppressed.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace {

using namespace illum::gl;

// the facade's enumerants are GL's
static_assert(COLOR_MATERIAL == GL_COLOR_MATERIAL && COLOR_MATERIAL_FACE == GL_COLOR_MATERIAL_FACE &&
              COLOR_MATERIAL_PARAMETER == GL_COLOR_MATERIAL_PARAMETER && COLOR_ARRAY == GL_COLOR_ARRAY &&
              AMBIENT_AND_DIFFUSE == GL_AMBIENT_AND_DIFFUSE && EMISSION == GL_EMISSION);

constexpr int W = 128, H = 128;

// ---------------------------------------------------------------- the two back ends

/// Real GL through OSMesa, with the facade's member names (the enums have GL's values).
struct mesa_gl {
    static constexpr bool is_mesa = true;
    void enable(enum_type c) { glEnable(c); }
    void disable(enum_type c) { glDisable(c); }
    void lightfv(enum_type l, enum_type p, const float* v) { glLightfv(l, p, v); }
    void lightf(enum_type l, enum_type p, float v) { glLightf(l, p, v); }
    void light_modelfv(enum_type p, const float* v) { glLightModelfv(p, v); }
    void light_modeli(enum_type p, int v) { glLightModeli(p, v); }
    void materialfv(enum_type f, enum_type p, const float* v) { glMaterialfv(f, p, v); }
    void materialf(enum_type f, enum_type p, float v) { glMaterialf(f, p, v); }
    void shade_model(enum_type m) { glShadeModel(m); }
    void provoking_vertex(enum_type m) {
        static auto fn = reinterpret_cast<PFNGLPROVOKINGVERTEXPROC>(OSMesaGetProcAddress("glProvokingVertex"));
        REQUIRE(fn != nullptr);
        fn(m);
    }
    void front_face(enum_type m) { glFrontFace(m); }
    void cull_face(enum_type m) { glCullFace(m); }
    void depth_func(enum_type f) { glDepthFunc(f); }
    void matrix_mode(enum_type m) { glMatrixMode(m); }
    void load_identity() { glLoadIdentity(); }
    void push_matrix() { glPushMatrix(); }
    void pop_matrix() { glPopMatrix(); }
    void translatef(float x, float y, float z) { glTranslatef(x, y, z); }
    void rotatef(float a, float x, float y, float z) { glRotatef(a, x, y, z); }
    void scalef(float x, float y, float z) { glScalef(x, y, z); }
    void frustum(double l, double r, double b, double t, double n, double f) { glFrustum(l, r, b, t, n, f); }
    void ortho(double l, double r, double b, double t, double n, double f) { glOrtho(l, r, b, t, n, f); }
    void viewport(int x, int y, int w, int h) { glViewport(x, y, w, h); }
    void clear_color(float r, float g, float b, float a) { glClearColor(r, g, b, a); }
    void clear(bitfield_type m) { glClear(m); }
    void color4f(float r, float g, float b, float a) { glColor4f(r, g, b, a); }
    void color3f(float r, float g, float b) { glColor3f(r, g, b); }
    void begin(enum_type m) { glBegin(m); }
    void end() { glEnd(); }
    void normal3f(float x, float y, float z) { glNormal3f(x, y, z); }
    void vertex3f(float x, float y, float z) { glVertex3f(x, y, z); }
    void vertex_pointer(int s, enum_type t, int st, const void* p) { glVertexPointer(s, t, st, p); }
    void normal_pointer(enum_type t, int st, const void* p) { glNormalPointer(t, st, p); }
    void color_pointer(int s, enum_type t, int st, const void* p) { glColorPointer(s, t, st, p); }
    // the facade's checked (span) arrays are an extension: real GL gets the raw pointer
    void vertex_pointer(int s, enum_type t, int st, std::span<const float> p) { glVertexPointer(s, t, st, p.data()); }
    void normal_pointer(enum_type t, int st, std::span<const float> p) { glNormalPointer(t, st, p.data()); }
    void color_pointer(int s, enum_type t, int st, std::span<const float> p) { glColorPointer(s, t, st, p.data()); }
    void color_material(enum_type f, enum_type m) { glColorMaterial(f, m); }
    void enable_client_state(enum_type a) { glEnableClientState(a); }
    void disable_client_state(enum_type a) { glDisableClientState(a); }
    void draw_arrays(enum_type m, int f, int c) { glDrawArrays(m, f, c); }
    void draw_elements(enum_type m, int c, enum_type t, const void* i) { glDrawElements(m, c, t, i); }
    void read_pixels(int x, int y, int w, int h, enum_type f, enum_type t, void* d) { glReadPixels(x, y, w, h, f, t, d); }
    enum_type get_error() { return glGetError(); }
};

/// The facade (its member names are already GL's).
struct illum_gl : context<8> {
    static constexpr bool is_mesa = false;
    illum_gl() : context<8>(W, H) {}
};

// ---------------------------------------------------------------- geometry helpers

template <class G>
void v4(G& gl, enum_type light, enum_type pname, float a, float b, float c, float d) {
    const float v[4] = {a, b, c, d};
    gl.lightfv(light, pname, v);
}
template <class G>
void mat4(G& gl, enum_type face, enum_type pname, float a, float b, float c, float d) {
    const float v[4] = {a, b, c, d};
    gl.materialfv(face, pname, v);
}

/// Viewport, a perspective camera looking down -z at the origin from (0, 0, 3), clear to a
/// colour with alpha 0 (coverage marker), depth test on.
template <class G>
void perspective_camera(G& gl, double near_plane = 1.0) {
    gl.viewport(0, 0, W, H);
    gl.matrix_mode(PROJECTION);
    gl.load_identity();
    const double half = 0.45 * near_plane;
    gl.frustum(-half, half, -half, half, near_plane, 20.0);
    gl.matrix_mode(MODELVIEW);
    gl.load_identity();
    gl.clear_color(0.1f, 0.2f, 0.3f, 0.f);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(DEPTH_TEST);
}

template <class G>
void ortho_camera(G& gl) {
    gl.viewport(0, 0, W, H);
    gl.matrix_mode(PROJECTION);
    gl.load_identity();
    gl.ortho(-1.2, 1.2, -1.2, 1.2, -10, 10);
    gl.matrix_mode(MODELVIEW);
    gl.load_identity();
    gl.clear_color(0.1f, 0.2f, 0.3f, 0.f);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(DEPTH_TEST);
}

struct sphere_point {
    float x, y, z;
};
/// Unit sphere point of ring i (0 = +y pole .. stacks = -y pole), meridian j (0 faces +z).
inline sphere_point sphere_at(int i, int j, int slices, int stacks) {
    const double phi = 3.14159265358979323846 * i / stacks, theta = 2 * 3.14159265358979323846 * j / slices;
    return {float(std::sin(phi) * std::sin(theta)), float(std::cos(phi)), float(std::sin(phi) * std::cos(theta))};
}

template <class G>
void sphere_vertex(G& gl, const sphere_point& p, float r) {
    gl.normal3f(p.x, p.y, p.z);
    gl.vertex3f(r * p.x, r * p.y, r * p.z);
}

/// Sphere of radius r as one triangle strip per band (outside counter-clockwise).
template <class G>
void sphere_strips(G& gl, float r, int slices = 48, int stacks = 32) {
    for (int i = 0; i < stacks; ++i) {
        gl.begin(TRIANGLE_STRIP);
        for (int j = 0; j <= slices; ++j) {
            sphere_vertex(gl, sphere_at(i, j, slices, stacks), r);
            sphere_vertex(gl, sphere_at(i + 1, j, slices, stacks), r);
        }
        gl.end();
    }
}

/// Sphere of radius r as independent triangles (outside counter-clockwise).
template <class G>
void sphere_triangles(G& gl, float r, int slices = 32, int stacks = 20) {
    gl.begin(TRIANGLES);
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const auto t0 = sphere_at(i, j, slices, stacks), t1 = sphere_at(i, j + 1, slices, stacks);
            const auto b0 = sphere_at(i + 1, j, slices, stacks), b1 = sphere_at(i + 1, j + 1, slices, stacks);
            if (i != 0) {
                sphere_vertex(gl, t0, r);
                sphere_vertex(gl, b0, r);
                sphere_vertex(gl, t1, r);
            }
            if (i != stacks - 1) {
                sphere_vertex(gl, t1, r);
                sphere_vertex(gl, b0, r);
                sphere_vertex(gl, b1, r);
            }
        }
    gl.end();
}

/// A per-vertex colour with x y terms (a sum f(x) + g(y) would hide which quad diagonal is used).
template <class G>
void grid_colour(G& gl, float x, float y) {
    gl.color4f(0.5f + 0.45f * std::sin(3.f * x * y), 0.5f + 0.45f * std::cos(2.5f * y), 0.3f * (x * x + y * y) + 0.2f * x * y + 0.2f, 1.f);
}

/// The square [-s, s]^2 at z = 0, normal +z, n x n cells as QUADS (or per-cell POLYGONs).
template <class G>
void grid_quads(G& gl, float s, int n, bool colours, bool as_polygons = false) {
    auto corner = [&](int i, int j) {
        const float x = -s + 2 * s * float(i) / float(n), y = -s + 2 * s * float(j) / float(n);
        if (colours) grid_colour(gl, x, y);
        gl.normal3f(0, 0, 1);
        gl.vertex3f(x, y, 0);
    };
    if (!as_polygons) gl.begin(QUADS);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if (as_polygons) gl.begin(POLYGON);
            corner(i, j);
            corner(i + 1, j);
            corner(i + 1, j + 1);
            corner(i, j + 1);
            if (as_polygons) gl.end();
        }
    if (!as_polygons) gl.end();
}

/// The same square as one triangle strip per row of cells.
template <class G>
void grid_strips(G& gl, float s, int n, bool colours) {
    for (int j = 0; j < n; ++j) {
        gl.begin(TRIANGLE_STRIP);
        for (int i = 0; i <= n; ++i)
            for (int k : {j, j + 1}) {
                const float x = -s + 2 * s * float(i) / float(n), y = -s + 2 * s * float(k) / float(n);
                if (colours) grid_colour(gl, x, y);
                gl.normal3f(0, 0, 1);
                gl.vertex3f(x, y, 0);
            }
        gl.end();
    }
}

/// A disc of radius r at z = 0 as a triangle fan (centre first) or a POLYGON (rim only).
template <class G>
void disc(G& gl, float r, int segments, enum_type mode, bool colours) {
    gl.begin(mode);
    if (mode == TRIANGLE_FAN) {
        if (colours) grid_colour(gl, 0, 0);
        gl.normal3f(0, 0, 1);
        gl.vertex3f(0, 0, 0);
    }
    for (int k = 0; k <= segments - (mode == POLYGON ? 1 : 0); ++k) {
        const double a = 2 * 3.14159265358979323846 * k / segments;
        const float x = r * float(std::cos(a)), y = r * float(std::sin(a));
        if (colours) grid_colour(gl, x, y);
        // tilted normals so the lit colour varies around the rim
        gl.normal3f(0.6f * x, 0.6f * y, 1.f);
        gl.vertex3f(x, y, 0);
    }
    gl.end();
}

template <class G>
void lit_defaults(G& gl) {
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.enable(NORMALIZE);
}

// ---------------------------------------------------------------- scenes

template <class G>
void directional_light(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    v4(gl, LIGHT0, DIFFUSE, 0.9f, 0.6f, 0.3f, 1);
    mat4(gl, FRONT, SPECULAR, 0.7f, 0.7f, 0.7f, 1);
    gl.materialf(FRONT, SHININESS, 30);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void point_light(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1.2f, 1.f, -1.5f, 1);
    v4(gl, LIGHT0, DIFFUSE, 0.4f, 0.8f, 1.0f, 1);
    mat4(gl, FRONT, SPECULAR, 0.5f, 0.5f, 0.5f, 1);
    gl.materialf(FRONT, SHININESS, 12);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void spot_light(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 0.3f, 0.2f, -1.5f, 1);
    const float dir[3] = {-0.1f, -0.05f, -1};
    gl.lightfv(LIGHT0, SPOT_DIRECTION, dir);
    gl.lightf(LIGHT0, SPOT_CUTOFF, 28);
    gl.lightf(LIGHT0, SPOT_EXPONENT, 6);
    gl.translatef(0, 0, -3);
    grid_quads(gl, 1.3f, 64, false);
}

template <class G>
void spot_cone_edges(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, AMBIENT, 0.1f, 0.1f, 0.3f, 1);
    v4(gl, LIGHT0, POSITION, 0.f, 0.f, -1.f, 1);
    const float dir[3] = {0.15f, 0.1f, -1};
    gl.lightfv(LIGHT0, SPOT_DIRECTION, dir);
    gl.lightf(LIGHT0, SPOT_CUTOFF, 21);
    gl.lightf(LIGHT0, SPOT_EXPONENT, 0); // hard edge: spot is 1 inside, 0 outside
    gl.translatef(0, 0, -3);
    grid_quads(gl, 1.3f, 64, false);
}

template <class G>
void attenuation(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, -0.4f, 0.3f, -2.2f, 1);
    v4(gl, LIGHT0, AMBIENT, 0.3f, 0.2f, 0.0f, 1); // attenuated too
    gl.lightf(LIGHT0, CONSTANT_ATTENUATION, 0.4f);
    gl.lightf(LIGHT0, LINEAR_ATTENUATION, 0.6f);
    gl.lightf(LIGHT0, QUADRATIC_ATTENUATION, 1.5f);
    gl.translatef(0, 0, -3);
    grid_quads(gl, 1.3f, 64, false);
}

template <class G>
void eight_lights(G& gl) {
    perspective_camera(gl);
    gl.enable(LIGHTING);
    gl.enable(NORMALIZE);
    const float colours[8][3] = {{0.3f, 0, 0}, {0, 0.3f, 0}, {0, 0, 0.3f}, {0.2f, 0.2f, 0},
                                 {0, 0.2f, 0.2f}, {0.2f, 0, 0.2f}, {0.25f, 0.15f, 0.1f}, {0.1f, 0.1f, 0.25f}};
    for (int i = 0; i < 8; ++i) {
        const enum_type l = LIGHT0 + enum_type(i);
        gl.enable(l);
        const double a = 2 * 3.14159265358979323846 * i / 8;
        const float x = float(2 * std::cos(a)), y = float(2 * std::sin(a));
        v4(gl, l, DIFFUSE, colours[i][0] * 2, colours[i][1] * 2, colours[i][2] * 2, 1);
        v4(gl, l, SPECULAR, colours[i][0], colours[i][1], colours[i][2], 1);
        v4(gl, l, AMBIENT, colours[i][0] * 0.2f, colours[i][1] * 0.2f, colours[i][2] * 0.2f, 1);
        if (i % 3 == 0) {
            v4(gl, l, POSITION, x, y, 1, 0); // directional
        } else {
            v4(gl, l, POSITION, x, y, -1.5f, 1);
            gl.lightf(l, LINEAR_ATTENUATION, 0.2f);
            if (i % 3 == 2) { // spot towards the sphere centre
                const float dir[3] = {-x, -y, -1.5f};
                gl.lightfv(l, SPOT_DIRECTION, dir);
                gl.lightf(l, SPOT_CUTOFF, 35);
                gl.lightf(l, SPOT_EXPONENT, 3);
            }
        }
    }
    mat4(gl, FRONT, SPECULAR, 1, 1, 1, 1);
    gl.materialf(FRONT, SHININESS, 25);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void local_viewer(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    const float one = 1;
    gl.light_modelfv(LIGHT_MODEL_LOCAL_VIEWER, &one);
    v4(gl, LIGHT0, POSITION, -1.5f, 1.5f, 0, 1);
    mat4(gl, FRONT, SPECULAR, 0.9f, 0.9f, 0.9f, 1);
    gl.materialf(FRONT, SHININESS, 40);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void two_sided(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    gl.light_modeli(LIGHT_MODEL_TWO_SIDE, 1);
    v4(gl, LIGHT0, POSITION, 0.3f, 1, 1, 0);
    mat4(gl, FRONT, DIFFUSE, 0.9f, 0.3f, 0.2f, 1);
    mat4(gl, BACK, DIFFUSE, 0.2f, 0.4f, 0.9f, 1);
    mat4(gl, BACK, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(BACK, SHININESS, 20);
    gl.translatef(0, 0, -3.2f);
    gl.rotatef(-55, 1, 0, 0);
    // an open tube (outward normals, outside counter-clockwise) with a gap showing its inside
    const int n = 48, m = 12;
    for (int j = 0; j < m; ++j) {
        gl.begin(TRIANGLE_STRIP);
        for (int i = 0; i <= n; ++i) {
            const double a = 0.8 + 4.6 * i / n;
            const float x = float(std::sin(a)), z = float(std::cos(a));
            for (int k : {j + 1, j}) {
                gl.normal3f(x, 0, z);
                gl.vertex3f(0.8f * x, -0.9f + 1.8f * float(k) / float(m), 0.8f * z);
            }
        }
        gl.end();
    }
}

template <class G>
void separate_specular(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    gl.light_modeli(LIGHT_MODEL_COLOR_CONTROL, int(SEPARATE_SPECULAR_COLOR));
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    v4(gl, LIGHT0, DIFFUSE, 1.6f, 1.6f, 1.6f, 1); // primary saturates in red
    mat4(gl, FRONT, DIFFUSE, 0.9f, 0.2f, 0.1f, 1);
    mat4(gl, FRONT, SPECULAR, 0.8f, 0.8f, 0.8f, 1);
    gl.materialf(FRONT, SHININESS, 10);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void shininess_0(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 0.5f, 0.6f, 0);
    v4(gl, LIGHT0, DIFFUSE, 0.5f, 0.5f, 0.5f, 1);
    mat4(gl, FRONT, SPECULAR, 0.3f, 0.2f, 0.0f, 1); // 0^0 = 1: s_cm * s_cli wherever n.VP > 0
    gl.materialf(FRONT, SHININESS, 0);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void shininess_128(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 0.3f, 0.3f, 1, 0);
    mat4(gl, FRONT, SPECULAR, 1, 1, 1, 1);
    gl.materialf(FRONT, SHININESS, 128);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f, 96, 64);
}

template <class G>
void flat_triangles_last(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    gl.shade_model(FLAT);
    gl.translatef(0, 0, -3);
    sphere_triangles(gl, 1.f);
}

template <class G>
void flat_triangles_first(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION);
    gl.translatef(0, 0, -3);
    sphere_triangles(gl, 1.f);
}

template <class G>
void flat_strip_last(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, -1, 1, 1, 0);
    gl.shade_model(FLAT);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f, 24, 16);
}

template <class G>
void flat_strip_first(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, -1, 1, 1, 0);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f, 24, 16);
}

template <class G>
void flat_fan_last(G& gl) {
    ortho_camera(gl);
    gl.shade_model(FLAT);
    disc(gl, 1.1f, 24, TRIANGLE_FAN, true);
}

template <class G>
void flat_fan_first(G& gl) {
    ortho_camera(gl);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION);
    disc(gl, 1.1f, 24, TRIANGLE_FAN, true);
}

template <class G>
void smooth_strip(G& gl) {
    perspective_camera(gl);
    gl.translatef(0, 0, -3);
    gl.rotatef(25, 0, 1, 0);
    grid_strips(gl, 1.2f, 8, true); // coarse: colours are interpolated over large triangles
}

template <class G>
void smooth_fan(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 0.5f, 0.7f, 1, 0);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(FRONT, SHININESS, 8);
    gl.translatef(0, 0, -3);
    gl.rotatef(-30, 1, 0, 0);
    disc(gl, 1.2f, 40, TRIANGLE_FAN, false);
}

template <class G>
void smooth_quads(G& gl) {
    perspective_camera(gl);
    gl.translatef(0, 0, -3);
    gl.rotatef(-35, 1, 0, 0);
    grid_quads(gl, 1.2f, 6, true); // coarse, non-affine colours: the split diagonal shows
}

template <class G>
void smooth_quads_inside(G& gl) {
    perspective_camera(gl);
    gl.translatef(0, 0, -3);
    gl.rotatef(-10, 1, 0, 0);
    grid_quads(gl, 1.0f, 5, true); // every vertex inside the view volume: Mesa's v0-v2 split
}

template <class G>
void directional_spot(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    // spot cones apply to directional lights too (GL 2.1 2.14.1): a constant factor
    v4(gl, LIGHT0, POSITION, 0, 0, 1, 0);
    const float dir[3] = {0.3f, 0, -1};
    gl.lightfv(LIGHT0, SPOT_DIRECTION, dir);
    gl.lightf(LIGHT0, SPOT_CUTOFF, 60);
    gl.lightf(LIGHT0, SPOT_EXPONENT, 20);
    v4(gl, LIGHT1, POSITION, -1, 1, 1, 0); // outside its cone: spot = 0 scales even its ambient
    v4(gl, LIGHT1, AMBIENT, 0.5f, 0, 0, 1);
    v4(gl, LIGHT1, DIFFUSE, 1, 1, 0, 1);
    const float away[3] = {0, 0, 1};
    gl.lightfv(LIGHT1, SPOT_DIRECTION, away);
    gl.lightf(LIGHT1, SPOT_CUTOFF, 30);
    gl.enable(LIGHT1);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void flat_quads_last(G& gl) {
    perspective_camera(gl);
    gl.shade_model(FLAT);
    gl.translatef(0, 0, -3);
    grid_quads(gl, 1.2f, 10, true);
}

template <class G>
void flat_quads_first(G& gl) {
    perspective_camera(gl);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION);
    gl.translatef(0, 0, -3);
    // "quads_first_convention" (see the top of the file): Mesa keeps 4i for QUADS, so it
    // draws each quad as a POLYGON, whose provoking vertex is its first (4i-3).
    grid_quads(gl, 1.2f, 10, true, G::is_mesa);
}

/// The square as QUAD_STRIPs, one per row of cells.
template <class G>
void grid_quad_strips(G& gl, float s, int n) {
    for (int j = 0; j < n; ++j) {
        gl.begin(QUAD_STRIP);
        for (int i = 0; i <= n; ++i)
            for (int k : {j, j + 1}) {
                const float x = -s + 2 * s * float(i) / float(n), y = -s + 2 * s * float(k) / float(n);
                grid_colour(gl, x, y);
                gl.vertex3f(x, y, 0);
            }
        gl.end();
    }
}

template <class G>
void smooth_quad_strip(G& gl) {
    perspective_camera(gl);
    gl.translatef(0, 0, -3);
    grid_quad_strips(gl, 1.1f, 5);
}

template <class G>
void flat_quad_strip(G& gl) {
    perspective_camera(gl);
    gl.shade_model(FLAT);
    gl.translatef(0, 0, -3);
    grid_quad_strips(gl, 1.1f, 7);
}

template <class G>
void smooth_polygon(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, -0.5f, 0.7f, 1, 0);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(FRONT, SHININESS, 8);
    gl.translatef(0, 0, -3);
    gl.rotatef(20, 0, 1, 0);
    disc(gl, 1.2f, 40, POLYGON, false);
}

template <class G>
void flat_polygon(G& gl) {
    ortho_camera(gl);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION);
    disc(gl, 0.6f, 9, POLYGON, true);
    gl.provoking_vertex(LAST_VERTEX_CONVENTION);
    gl.translatef(0.5f, 0.5f, 0.1f);
    disc(gl, 0.5f, 7, POLYGON, true); // POLYGON uses its first vertex in both conventions
}

template <class G>
void orthographic(G& gl) {
    ortho_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(FRONT, SHININESS, 20);
    gl.rotatef(30, 1, 1, 0);
    sphere_strips(gl, 1.f);
}

template <class G>
void near_plane_crossing(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 0, 1.5f, -2, 1);
    gl.lightf(LIGHT0, LINEAR_ATTENUATION, 0.3f);
    // a floor from z = +4 (behind the eye) to z = -12: every column of triangles crosses z = -1
    gl.translatef(0, -0.6f, 0);
    gl.rotatef(-90, 1, 0, 0); // object y -> eye -z
    gl.scalef(1, 8, 1);
    gl.translatef(0, 0.3f, 0); // y in [-0.7, 1.3] * 8: eye z from +5.6 to -10.4
    grid_quads(gl, 1.f, 8, false);
}

template <class G>
void near_plane_flat(G& gl) {
    perspective_camera(gl);
    gl.shade_model(FLAT);
    gl.provoking_vertex(FIRST_VERTEX_CONVENTION); // clipped pieces keep the original provoking vertex
    gl.translatef(0, -0.5f, -1.5f);
    gl.rotatef(-80, 1, 0, 0);
    gl.scalef(1.5f, 2.5f, 1);
    grid_strips(gl, 1.f, 6, true);
}

template <class G>
void near_plane_colours(G& gl) {
    perspective_camera(gl);
    gl.translatef(0, -0.5f, -1.5f);
    gl.rotatef(-80, 1, 0, 0);
    gl.scalef(1.5f, 2.5f, 1);
    grid_strips(gl, 1.f, 4, true); // lighting off: interpolated colours at the clipped vertices
}

template <class G>
void vertex_arrays(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    mat4(gl, FRONT, DIFFUSE, 0.3f, 0.8f, 0.4f, 1);
    mat4(gl, FRONT, SPECULAR, 0.5f, 0.5f, 0.5f, 1);
    gl.materialf(FRONT, SHININESS, 16);
    static std::vector<float> positions, normals;
    static std::vector<std::uint32_t> indices32;
    static std::vector<std::uint16_t> indices16;
    if (positions.empty()) {
        const int slices = 32, stacks = 20;
        for (int i = 0; i <= stacks; ++i)
            for (int j = 0; j <= slices; ++j) {
                const auto p = sphere_at(i, j, slices, stacks);
                positions.insert(positions.end(), {0.7f * p.x, 0.7f * p.y, 0.7f * p.z});
                normals.insert(normals.end(), {p.x, p.y, p.z});
            }
        for (int i = 0; i < stacks; ++i)
            for (int j = 0; j < slices; ++j) {
                const std::uint32_t t0 = std::uint32_t(i * (slices + 1) + j), b0 = t0 + std::uint32_t(slices + 1);
                for (std::uint32_t k : {t0, b0, t0 + 1, t0 + 1, b0, b0 + 1}) {
                    indices32.push_back(k);
                    indices16.push_back(std::uint16_t(k));
                }
            }
    }
    gl.vertex_pointer(3, FLOAT, 0, positions.data());
    gl.normal_pointer(FLOAT, 0, normals.data());
    gl.enable_client_state(VERTEX_ARRAY);
    gl.enable_client_state(NORMAL_ARRAY);
    gl.translatef(-0.75f, 0.4f, -3);
    gl.draw_elements(TRIANGLES, int(indices32.size()), UNSIGNED_INT, indices32.data());
    gl.translatef(1.5f, 0, 0);
    gl.draw_elements(TRIANGLES, int(indices16.size()), UNSIGNED_SHORT, indices16.data());
    gl.translatef(-0.75f, -1.0f, 0);
    gl.draw_arrays(TRIANGLE_STRIP, 0, 2 * 33); // two rings of the sphere as a strip
    gl.disable_client_state(VERTEX_ARRAY);
    gl.disable_client_state(NORMAL_ARRAY);
}

template <class G>
void rescale_normal(G& gl) {
    perspective_camera(gl);
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.enable(RESCALE_NORMAL); // uniform scale 0.6: normals come back to unit length
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(FRONT, SHININESS, 20);
    gl.translatef(-0.6f, 0, -3);
    gl.scalef(0.6f, 0.6f, 0.6f);
    sphere_strips(gl, 1.f);
    gl.disable(RESCALE_NORMAL);
    gl.load_identity();
    gl.translatef(0.6f, 0, -3);
    gl.scalef(0.5f, 0.5f, 0.5f); // no rescale: normals twice as long -> brighter diffuse
    sphere_strips(gl, 1.f);
}

template <class G>
void culling(G& gl) {
    perspective_camera(gl);
    gl.disable(DEPTH_TEST); // without culling the far side would overdraw
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    gl.enable(CULL_FACE);
    gl.front_face(CW);
    gl.cull_face(FRONT); // CW-front + cull front = draw the outside (CCW) faces
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

template <class G>
void depth_and_matrices(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    gl.translatef(0, 0, -3.5f);
    gl.push_matrix();
    gl.translatef(0.4f, 0.2f, 0.9f); // in front
    mat4(gl, FRONT, DIFFUSE, 0.9f, 0.8f, 0.2f, 1);
    sphere_strips(gl, 0.45f);
    gl.pop_matrix();
    gl.push_matrix();
    gl.translatef(-0.3f, -0.1f, -0.6f); // behind, drawn second
    mat4(gl, FRONT, DIFFUSE, 0.2f, 0.6f, 0.9f, 1);
    sphere_strips(gl, 0.8f);
    gl.pop_matrix();
}

// ---- signed colours, per-vertex materials, COLOR_MATERIAL, colour arrays

/// A subtractive light: a positive directional light and a negative (diffuse and specular)
/// point light plus a negative spot; the lit colour is clamped only at the end.
template <class G>
void subtractive_light(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    v4(gl, LIGHT0, DIFFUSE, 1.0f, 0.9f, 0.8f, 1);
    gl.enable(LIGHT1);
    v4(gl, LIGHT1, POSITION, -1.f, 0.5f, -1.5f, 1);
    v4(gl, LIGHT1, DIFFUSE, -0.6f, -0.3f, -0.9f, 1);
    v4(gl, LIGHT1, SPECULAR, -0.5f, -0.5f, 0.2f, 1);
    v4(gl, LIGHT1, AMBIENT, -0.1f, 0.05f, -0.05f, 1);
    gl.lightf(LIGHT1, LINEAR_ATTENUATION, 0.3f);
    gl.enable(LIGHT2);
    v4(gl, LIGHT2, POSITION, 0.5f, -0.5f, 0, 0); // directional with a spot cone (folded)
    const float dir[3] = {-0.4f, 0.5f, -0.1f};
    gl.lightfv(LIGHT2, SPOT_DIRECTION, dir);
    gl.lightf(LIGHT2, SPOT_CUTOFF, 60);
    gl.lightf(LIGHT2, SPOT_EXPONENT, 2);
    v4(gl, LIGHT2, DIFFUSE, -0.4f, 0.3f, -0.2f, 1);
    mat4(gl, FRONT, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(FRONT, SHININESS, 20);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

/// Negative material ambient and emission, a negative scene ambient, negative material
/// diffuse under a negative light (products of two negatives add).
template <class G>
void negative_material(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    const float scene_ambient[4] = {0.3f, -0.2f, 0.4f, 1};
    gl.light_modelfv(LIGHT_MODEL_AMBIENT, scene_ambient);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    v4(gl, LIGHT0, AMBIENT, 0.5f, 0.5f, 0.5f, 1);
    gl.enable(LIGHT1);
    v4(gl, LIGHT1, POSITION, -1, 0, 0.5f, 0);
    v4(gl, LIGHT1, DIFFUSE, -0.5f, -0.8f, 0.3f, 1);
    mat4(gl, FRONT, AMBIENT, -0.6f, 0.3f, -0.2f, 1);
    mat4(gl, FRONT, EMISSION, -0.2f, 0.1f, 0.3f, 1);
    mat4(gl, FRONT, DIFFUSE, 0.7f, -0.4f, 0.5f, 1);
    mat4(gl, FRONT, SPECULAR, -0.3f, 0.4f, 0.4f, 1);
    gl.materialf(FRONT, SHININESS, 10);
    gl.translatef(0, 0, -3);
    sphere_strips(gl, 1.f);
}

/// glMaterial between vertices: each vertex of a strip grid gets its own diffuse (and every
/// other row its own specular) set inside begin/end.
template <class G>
void material_per_vertex(G& gl, enum_type shading) {
    perspective_camera(gl);
    lit_defaults(gl);
    gl.shade_model(shading);
    v4(gl, LIGHT0, POSITION, 0.3f, 0.5f, 1, 0);
    gl.materialf(FRONT, SHININESS, 12);
    gl.translatef(0, 0, -3);
    gl.rotatef(-20, 1, 0, 0);
    const int n = 24;
    const float s = 1.2f;
    for (int j = 0; j < n; ++j) {
        gl.begin(TRIANGLE_STRIP);
        for (int i = 0; i <= n; ++i)
            for (int k : {j, j + 1}) {
                const float x = -s + 2 * s * float(i) / float(n), y = -s + 2 * s * float(k) / float(n);
                mat4(gl, FRONT, DIFFUSE, 0.5f + 0.45f * std::sin(3.f * x * y), 0.5f + 0.45f * std::cos(2.5f * y),
                     0.3f * (x * x + y * y) + 0.2f, 1);
                if (k % 2 == 0) mat4(gl, FRONT, SPECULAR, 0.2f + 0.3f * x * x, 0.3f, 0.1f, 1);
                gl.normal3f(0.3f * x, 0.2f * y, 1);
                gl.vertex3f(x, y, 0.2f * std::sin(2.f * x));
            }
        gl.end();
    }
}
template <class G>
void material_smooth(G& gl) { material_per_vertex(gl, SMOOTH); }
template <class G>
void material_flat(G& gl) { material_per_vertex(gl, FLAT); }

/// COLOR_MATERIAL with `mode`: a sphere whose vertex colours (glColor3f in immediate mode)
/// feed the tracked parameter; the rest of the material is fixed and non-trivial.
template <class G>
void colour_material_mode(G& gl, enum_type mode) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    v4(gl, LIGHT0, AMBIENT, 0.3f, 0.3f, 0.3f, 1);
    mat4(gl, FRONT, AMBIENT, 0.3f, 0.1f, 0.1f, 1);
    mat4(gl, FRONT, DIFFUSE, 0.3f, 0.4f, 0.6f, 1);
    mat4(gl, FRONT, SPECULAR, 0.4f, 0.4f, 0.4f, 1);
    mat4(gl, FRONT, EMISSION, 0.05f, 0.0f, 0.1f, 1);
    gl.materialf(FRONT, SHININESS, 18);
    gl.color_material(FRONT, mode);
    gl.enable(COLOR_MATERIAL);
    gl.translatef(0, 0, -3);
    const int slices = 40, stacks = 24;
    for (int i = 0; i < stacks; ++i) {
        gl.begin(TRIANGLE_STRIP);
        for (int j = 0; j <= slices; ++j)
            for (int r : {i, i + 1}) {
                const auto p = sphere_at(r, j, slices, stacks);
                gl.color3f(0.5f + 0.5f * p.x, 0.5f + 0.4f * p.y * p.z, 0.6f - 0.5f * p.y);
                sphere_vertex(gl, p, 1.f);
            }
        gl.end();
    }
}
template <class G>
void colour_material_emission(G& gl) { colour_material_mode(gl, EMISSION); }
template <class G>
void colour_material_ambient(G& gl) { colour_material_mode(gl, AMBIENT); }
template <class G>
void colour_material_diffuse(G& gl) { colour_material_mode(gl, DIFFUSE); }
template <class G>
void colour_material_specular(G& gl) { colour_material_mode(gl, SPECULAR); }
template <class G>
void colour_material_amb_diff(G& gl) { colour_material_mode(gl, AMBIENT_AND_DIFFUSE); }

/// COLOR_MATERIAL (AMBIENT_AND_DIFFUSE) fed by a colour array (size 4, interleaved with a
/// stride) through draw_elements, then an unlit draw of the same arrays (array colour =
/// vertex colour), with the facade's checked spans.
template <class G>
void colour_array(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    v4(gl, LIGHT0, POSITION, 1, 1, 1, 0);
    mat4(gl, FRONT, SPECULAR, 0.5f, 0.5f, 0.5f, 1);
    gl.materialf(FRONT, SHININESS, 16);
    static std::vector<float> positions, normals, colours; // colours: r g b a pad
    static std::vector<std::uint32_t> indices;
    if (positions.empty()) {
        const int slices = 32, stacks = 20;
        for (int i = 0; i <= stacks; ++i)
            for (int j = 0; j <= slices; ++j) {
                const auto p = sphere_at(i, j, slices, stacks);
                positions.insert(positions.end(), {0.7f * p.x, 0.7f * p.y, 0.7f * p.z});
                normals.insert(normals.end(), {p.x, p.y, p.z});
                colours.insert(colours.end(), {0.5f + 0.5f * p.x, 0.3f + 0.3f * p.y, 0.8f - 0.4f * p.z * p.z, 1, -7});
            }
        for (int i = 0; i < stacks; ++i)
            for (int j = 0; j < slices; ++j) {
                const std::uint32_t t0 = std::uint32_t(i * (slices + 1) + j), b0 = t0 + std::uint32_t(slices + 1);
                for (std::uint32_t k : {t0, b0, t0 + 1, t0 + 1, b0, b0 + 1}) indices.push_back(k);
            }
    }
    gl.enable(COLOR_MATERIAL);
    gl.vertex_pointer(3, FLOAT, 0, std::span<const float>(positions));
    gl.normal_pointer(FLOAT, 0, std::span<const float>(normals));
    gl.color_pointer(4, FLOAT, 5 * sizeof(float), std::span<const float>(colours));
    gl.enable_client_state(VERTEX_ARRAY);
    gl.enable_client_state(NORMAL_ARRAY);
    gl.enable_client_state(COLOR_ARRAY);
    gl.translatef(-0.6f, 0.3f, -3);
    gl.draw_elements(TRIANGLES, int(indices.size()), UNSIGNED_INT, indices.data());
    gl.disable(LIGHTING);
    gl.translatef(1.2f, -0.6f, 0);
    gl.draw_elements(TRIANGLES, int(indices.size()), UNSIGNED_INT, indices.data());
    gl.disable_client_state(VERTEX_ARRAY);
    gl.disable_client_state(NORMAL_ARRAY);
    gl.disable_client_state(COLOR_ARRAY);
    gl.disable(COLOR_MATERIAL);
}

/// Two-sided lighting with COLOR_MATERIAL on the BACK face only: the tube's inside takes the
/// vertex colours, its outside keeps the front material. Mesa departs from the spec here
/// ("colour_material_back_only" in the header) and draws the spec's image in two culled passes.
template <class G>
void two_sided_colour_material(G& gl) {
    perspective_camera(gl);
    lit_defaults(gl);
    gl.light_modeli(LIGHT_MODEL_TWO_SIDE, 1);
    v4(gl, LIGHT0, POSITION, 0.3f, 1, 1, 0);
    mat4(gl, FRONT, DIFFUSE, 0.9f, 0.3f, 0.2f, 1);
    mat4(gl, BACK, SPECULAR, 0.6f, 0.6f, 0.6f, 1);
    gl.materialf(BACK, SHININESS, 20);
    gl.translatef(0, 0, -3.2f);
    gl.rotatef(-55, 1, 0, 0);
    const auto tube = [&] {
        const int n = 48, m = 12;
        for (int j = 0; j < m; ++j) {
            gl.begin(TRIANGLE_STRIP);
            for (int i = 0; i <= n; ++i) {
                const double a = 0.8 + 4.6 * i / n;
                const float x = float(std::sin(a)), z = float(std::cos(a));
                for (int k : {j + 1, j}) {
                    const float y = -0.9f + 1.8f * float(k) / float(m);
                    gl.color3f(0.5f + 0.4f * x, 0.5f + 0.4f * y, 0.6f + 0.3f * z);
                    gl.normal3f(x, 0, z);
                    gl.vertex3f(0.8f * x, y, 0.8f * z);
                }
            }
            gl.end();
        }
    };
    if constexpr (G::is_mesa) {
        gl.enable(CULL_FACE);
        gl.cull_face(FRONT); // pass 1: back faces, whose back material tracks the colour
        gl.color_material(FRONT_AND_BACK, AMBIENT_AND_DIFFUSE);
        gl.enable(COLOR_MATERIAL);
        tube();
        gl.disable(COLOR_MATERIAL);
        mat4(gl, FRONT, AMBIENT, 0.2f, 0.2f, 0.2f, 1); // the front material as before pass 1
        mat4(gl, FRONT, DIFFUSE, 0.9f, 0.3f, 0.2f, 1);
        gl.cull_face(BACK); // pass 2: front faces
        tube();
        gl.disable(CULL_FACE);
    } else {
        gl.color_material(BACK, AMBIENT_AND_DIFFUSE);
        gl.enable(COLOR_MATERIAL);
        tube();
    }
}

// ---------------------------------------------------------------- running and comparing

using frame = std::vector<std::uint8_t>; // RGBA8, bottom-up rows

struct scene {
    const char* name;
    void (*mesa)(mesa_gl&);
    void (*ours)(illum_gl&);
    bool clips_near;
};
#define ILLUM_SCENE(fn, clips) scene{#fn, &fn<mesa_gl>, &fn<illum_gl>, clips}

const std::vector<scene>& scenes() {
    static const std::vector<scene> all = {
        ILLUM_SCENE(directional_light, false), ILLUM_SCENE(point_light, false),
        ILLUM_SCENE(spot_light, false),        ILLUM_SCENE(spot_cone_edges, false),
        ILLUM_SCENE(attenuation, false),       ILLUM_SCENE(eight_lights, false),
        ILLUM_SCENE(local_viewer, false),      ILLUM_SCENE(two_sided, false),
        ILLUM_SCENE(separate_specular, false), ILLUM_SCENE(shininess_0, false),
        ILLUM_SCENE(shininess_128, false),     ILLUM_SCENE(flat_triangles_last, false),
        ILLUM_SCENE(flat_triangles_first, false), ILLUM_SCENE(flat_strip_last, false),
        ILLUM_SCENE(flat_strip_first, false),  ILLUM_SCENE(flat_fan_last, false),
        ILLUM_SCENE(flat_fan_first, false),    ILLUM_SCENE(smooth_strip, false),
        ILLUM_SCENE(smooth_fan, false),        ILLUM_SCENE(smooth_quads, false),
        ILLUM_SCENE(smooth_quads_inside, false), ILLUM_SCENE(directional_spot, false),
        ILLUM_SCENE(flat_quads_last, false),   ILLUM_SCENE(flat_quads_first, false),
        ILLUM_SCENE(smooth_quad_strip, false), ILLUM_SCENE(flat_quad_strip, false),
        ILLUM_SCENE(smooth_polygon, false),    ILLUM_SCENE(flat_polygon, false),
        ILLUM_SCENE(orthographic, false),      ILLUM_SCENE(near_plane_crossing, true),
        ILLUM_SCENE(near_plane_colours, true),
        ILLUM_SCENE(near_plane_flat, true), ILLUM_SCENE(vertex_arrays, false),
        ILLUM_SCENE(rescale_normal, false),    ILLUM_SCENE(culling, false),
        ILLUM_SCENE(depth_and_matrices, false),
        ILLUM_SCENE(subtractive_light, false), ILLUM_SCENE(negative_material, false),
        ILLUM_SCENE(material_smooth, false),   ILLUM_SCENE(material_flat, false),
        ILLUM_SCENE(colour_material_emission, false), ILLUM_SCENE(colour_material_ambient, false),
        ILLUM_SCENE(colour_material_diffuse, false),  ILLUM_SCENE(colour_material_specular, false),
        ILLUM_SCENE(colour_material_amb_diff, false), ILLUM_SCENE(colour_array, false),
        ILLUM_SCENE(two_sided_colour_material, false),
    };
    return all;
}

/// One OSMesa context per render (fresh GL state, Table 2.10 defaults).
template <class F>
frame render_mesa(F&& draw) {
    std::vector<std::uint8_t> buffer(std::size_t(W) * H * 4, 0);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    REQUIRE(ctx != nullptr);
    REQUIRE(OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H));
    mesa_gl gl;
    draw(gl);
    glFinish();
    CHECK(glGetError() == GL_NO_ERROR);
    frame out(buffer.size());
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
    OSMesaDestroyContext(ctx);
    return out;
}

template <class F>
frame render_illum(F&& draw) {
    illum_gl gl;
    draw(gl);
    CHECK(gl.get_error() == NO_ERROR);
    frame out(std::size_t(W) * H * 4);
    gl.read_pixels(0, 0, W, H, RGBA, UNSIGNED_BYTE, out.data());
    return out;
}

struct comparison {
    long compared = 0, coverage_mismatches = 0, differing_by_more_than_1 = 0, covered_ours = 0, covered_mesa = 0;
    int max_difference = 0;
    double mean_difference = 0;
};

comparison compare(const frame& ours, const frame& mesa, frame* diff_image) {
    comparison c;
    double sum = 0;
    if (diff_image) diff_image->assign(ours.size(), 0);
    for (std::size_t p = 0; p < ours.size(); p += 4) {
        const bool in_ours = ours[p + 3] != 0, in_mesa = mesa[p + 3] != 0;
        c.covered_ours += in_ours;
        c.covered_mesa += in_mesa;
        if (in_ours != in_mesa) {
            ++c.coverage_mismatches;
            if (diff_image) {
                (*diff_image)[p] = 255;
                (*diff_image)[p + 2] = 255;
                (*diff_image)[p + 3] = 255;
            }
            continue;
        }
        if (!in_ours) {
            if (diff_image) (*diff_image)[p + 3] = 255;
            continue;
        }
        ++c.compared;
        int worst = 0;
        for (int k = 0; k < 4; ++k) {
            const int d = std::abs(int(ours[p + std::size_t(k)]) - int(mesa[p + std::size_t(k)]));
            worst = d > worst ? d : worst;
            sum += d;
            if (diff_image && k < 3) (*diff_image)[p + std::size_t(k)] = std::uint8_t(d * 64 > 255 ? 255 : d * 64);
        }
        if (diff_image) (*diff_image)[p + 3] = 255;
        c.max_difference = worst > c.max_difference ? worst : c.max_difference;
        c.differing_by_more_than_1 += worst > 1;
    }
    c.mean_difference = c.compared ? sum / (4.0 * double(c.compared)) : 0;
    return c;
}

void write_png(const std::string& path, const frame& f) {
    stbi_flip_vertically_on_write(1); // GL rows are bottom-up
    stbi_write_png(path.c_str(), W, H, 4, f.data(), W * 4);
}

} // namespace

TEST_CASE("Mesa's premises: llvmpipe, 8 lights, QUADS keep the last vertex", "[gl][mesa]") {
    std::vector<std::uint8_t> buffer(16 * 16 * 4);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    REQUIRE(ctx != nullptr);
    REQUIRE(OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, 16, 16));
    const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    INFO("GL_RENDERER = " << renderer);
    CHECK(renderer.find("llvmpipe") != std::string::npos);
    GLint lights = 0;
    glGetIntegerv(GL_MAX_LIGHTS, &lights);
    CHECK(lights == 8);
    GLboolean quads_follow = GL_TRUE;
    glGetBooleanv(GL_QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION, &quads_follow);
    CHECK(quads_follow == GL_FALSE); // premise of the flat_quads_first exception
    OSMesaDestroyContext(ctx);
    illum::gl::context<> ours(4, 4);
    int follow = 0;
    ours.get_integerv(QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION, &follow);
    CHECK(follow == 1);
}

TEST_CASE("Mesa's premise: COLOR_MATERIAL on BACK alone departs from the spec; the facade does not", "[gl][mesa]") {
    // one back-facing (clockwise) triangle, two-sided lighting, normal (0, 0, -1): the back
    // side is lit with -n = VP = h, n.h = 1. Back material: ambient a, diffuse d, specular
    // 0.1, shininess 0; LIGHT0 ambient 0.5. Back colour = 0.2 a + 0.5 a + d + 0.1.
    const float colour[3] = {0.2f, 0.5f, 0.1f};
    enum class how { back_only, front_and_back, material_calls };
    auto draw = [&](auto& gl, how h) {
        gl.viewport(0, 0, W, H);
        gl.clear_color(0, 0, 0, 0);
        gl.clear(COLOR_BUFFER_BIT);
        gl.enable(LIGHTING);
        gl.enable(LIGHT0);
        gl.light_modeli(LIGHT_MODEL_TWO_SIDE, 1);
        v4(gl, LIGHT0, AMBIENT, 0.5f, 0.5f, 0.5f, 1);
        mat4(gl, FRONT, DIFFUSE, 0.9f, 0.3f, 0.2f, 1);
        mat4(gl, BACK, DIFFUSE, 0.2f, 0.4f, 0.9f, 1);
        mat4(gl, FRONT_AND_BACK, SPECULAR, 0.1f, 0.1f, 0.1f, 1);
        if (h != how::material_calls) {
            gl.color_material(h == how::back_only ? BACK : FRONT_AND_BACK, DIFFUSE);
            gl.enable(COLOR_MATERIAL);
        }
        gl.begin(TRIANGLES);
        if (h == how::material_calls) mat4(gl, BACK, DIFFUSE, colour[0], colour[1], colour[2], 1);
        else gl.color3f(colour[0], colour[1], colour[2]);
        gl.normal3f(0, 0, -1);
        gl.vertex3f(-1, -1, 0);
        gl.vertex3f(-1, 1, 0);
        gl.vertex3f(1, -1, 0);
        gl.end();
    };
    std::uint8_t expected[3];
    for (int k = 0; k < 3; ++k) expected[k] = unorm8_like_mesa(0.7f * 0.2f + colour[k] + 0.1f);
    const std::size_t p = (std::size_t(4) * W + 4) * 4; // window pixel (4, 4): inside
    for (how h : {how::back_only, how::front_and_back, how::material_calls}) {
        const frame mesa = render_mesa([&](mesa_gl& gl) { draw(gl, h); });
        const frame ours = render_illum([&](illum_gl& gl) { draw(gl, h); });
        INFO("variant " << int(h));
        bool mesa_right = true;
        for (int k = 0; k < 3; ++k) {
            CHECK(int(ours[p + std::size_t(k)]) == int(expected[k]));
            mesa_right = mesa_right && mesa[p + std::size_t(k)] == expected[k];
        }
        CHECK(mesa_right == (h == how::front_and_back));
    }
}

TEST_CASE("Mesa converts colours to 8 bits as unorm8_like_mesa (ties to even), not round-half-up", "[gl][mesa]") {
    // 64 x 8 one-pixel flat quads; colour (k + f) / 255 with f around 0.5 (the ties)
    auto draw = [](auto& gl) {
        gl.viewport(0, 0, W, H);
        gl.matrix_mode(PROJECTION);
        gl.load_identity();
        gl.ortho(0, W, 0, H, -1, 1);
        gl.matrix_mode(MODELVIEW);
        gl.load_identity();
        gl.clear_color(0, 0, 0, 0);
        gl.clear(COLOR_BUFFER_BIT);
        gl.shade_model(FLAT);
        gl.begin(QUADS);
        for (int x = 0; x < 64; ++x)
            for (int y = 0; y < 8; ++y) {
                const float f[8] = {0.5f, 0.49f, 0.51f, 0.5f, 0.5f, 0.499f, 0.501f, 0.5f};
                const float v = (float(4 * x + y % 4) + f[y]) / 255.f;
                gl.color4f(v, v, v, 1);
                gl.vertex3f(float(x), float(y), 0);
                gl.vertex3f(float(x + 1), float(y), 0);
                gl.vertex3f(float(x + 1), float(y + 1), 0);
                gl.vertex3f(float(x), float(y + 1), 0);
            }
        gl.end();
    };
    const frame mesa = render_mesa(draw), ours = render_illum(draw);
    int ties_differ = 0;
    for (int x = 0; x < 64; ++x)
        for (int y = 0; y < 8; ++y) {
            const float f[8] = {0.5f, 0.49f, 0.51f, 0.5f, 0.5f, 0.499f, 0.501f, 0.5f};
            const float v = (float(4 * x + y % 4) + f[y]) / 255.f;
            const std::size_t p = (std::size_t(y) * W + std::size_t(x)) * 4;
            INFO("x " << x << " y " << y << " v " << v);
            CHECK(int(mesa[p]) == int(unorm8_like_mesa(v)));
            CHECK(int(ours[p]) == int(mesa[p]));
            ties_differ += int(illum::to_unorm8(v)) != int(mesa[p]);
        }
    CHECK(ties_differ > 0); // the rule matters: plain round-half-up disagrees with Mesa somewhere
}

TEST_CASE("Mesa's fill rule is bottom-left in image orientation, and the facade's too", "[gl][mesa]") {
    // a square whose edges pass exactly through pixel centres (x, y = 10.5 and 20.5)
    auto draw = [](auto& gl) {
        gl.viewport(0, 0, W, H);
        gl.matrix_mode(PROJECTION);
        gl.load_identity();
        gl.ortho(0, W, 0, H, -1, 1);
        gl.clear_color(0, 0, 0, 0);
        gl.clear(COLOR_BUFFER_BIT);
        gl.begin(TRIANGLES);
        const float corners[6][2] = {{10.5f, 10.5f}, {20.5f, 10.5f}, {20.5f, 20.5f},
                                     {10.5f, 10.5f}, {20.5f, 20.5f}, {10.5f, 20.5f}};
        for (const auto& xy : corners) gl.vertex3f(xy[0], xy[1], 0);
        gl.end();
    };
    const frame mesa = render_mesa(draw), ours = render_illum(draw);
    // window (y up): the left column x = 10 and the bottom row y = 10 are in, x = 20 and
    // y = 20 out; the bottom window row is the bottom image row, so in image orientation the
    // owned edges are the bottom and left ones (edge_rule::bottom_left)
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t p = (std::size_t(y) * W + std::size_t(x)) * 4;
            const bool expected = x >= 10 && x < 20 && y >= 10 && y < 20;
            INFO("window pixel " << x << ", " << y);
            CHECK((mesa[p + 3] != 0) == expected);
            CHECK((ours[p + 3] != 0) == expected);
        }
}

TEST_CASE("The facade matches Mesa llvmpipe pixel by pixel on every scene", "[gl][mesa]") {
    const char* dump = std::getenv("ILLUM_GL_DUMP_DIR");
    long total_compared = 0;
    std::printf("%-26s %8s %9s %4s %8s %6s\n", "scene", "compared", "coverage", "max", "mean", ">1");
    for (const scene& s : scenes()) {
        const frame mesa = render_mesa(s.mesa), ours = render_illum(s.ours);
        frame diff;
        const comparison c = compare(ours, mesa, dump ? &diff : nullptr);
        std::printf("%-26s %8ld %9ld %4d %8.4f %6ld\n", s.name, c.compared, c.coverage_mismatches, c.max_difference,
                    c.mean_difference, c.differing_by_more_than_1);
        if (dump) {
            const std::string base = std::string(dump) + "/" + s.name;
            write_png(base + "_illum.png", ours);
            write_png(base + "_mesa.png", mesa);
            write_png(base + "_diff.png", diff);
        }
        INFO("scene " << s.name << ": compared " << c.compared << ", coverage mismatches " << c.coverage_mismatches
                      << ", max " << c.max_difference << ", > 1: " << c.differing_by_more_than_1);
        CHECK(c.compared > W * H / 20); // the scene drew something substantial
        if (!s.clips_near) CHECK(c.coverage_mismatches == 0);
        else CHECK(c.coverage_mismatches * 200 <= c.compared); // <= 0.5% along clipped edges
        CHECK(c.max_difference <= 2);
        CHECK(c.differing_by_more_than_1 * 100 <= c.compared);
        total_compared += c.compared;
    }
    CHECK(total_compared > 0);
}
