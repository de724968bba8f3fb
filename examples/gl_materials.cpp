// The classic many-materials sphere grid (after the OpenGL Programming Guide's "material"
// program), written once against GL's API and run through illum::gl::context and through
// Mesa (OSMesa): writes gl_materials_illum.png and gl_materials_mesa.png into the directory
// given on the command line and prints how far apart the two are.
//
// What it shows: columns are diffuse only, + specular with shininess 5, + specular with
// shininess 100, + emission; rows have no ambient, grey ambient, yellow ambient.
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <illum/gl.hpp>

#include "png.hpp"

namespace {

using namespace illum::gl;

constexpr int width = 640, height = 480;

/// Real GL with the facade's member names (only what this program calls).
struct mesa_gl {
    void enable(enum_type c) { glEnable(c); }
    void lightfv(enum_type l, enum_type p, const float* v) { glLightfv(l, p, v); }
    void light_modelfv(enum_type p, const float* v) { glLightModelfv(p, v); }
    void materialfv(enum_type f, enum_type p, const float* v) { glMaterialfv(f, p, v); }
    void materialf(enum_type f, enum_type p, float v) { glMaterialf(f, p, v); }
    void matrix_mode(enum_type m) { glMatrixMode(m); }
    void load_identity() { glLoadIdentity(); }
    void push_matrix() { glPushMatrix(); }
    void pop_matrix() { glPopMatrix(); }
    void translatef(float x, float y, float z) { glTranslatef(x, y, z); }
    void ortho(double l, double r, double b, double t, double n, double f) { glOrtho(l, r, b, t, n, f); }
    void viewport(int x, int y, int w, int h) { glViewport(x, y, w, h); }
    void clear_color(float r, float g, float b, float a) { glClearColor(r, g, b, a); }
    void clear(bitfield_type m) { glClear(m); }
    void begin(enum_type m) { glBegin(m); }
    void end() { glEnd(); }
    void normal3f(float x, float y, float z) { glNormal3f(x, y, z); }
    void vertex3f(float x, float y, float z) { glVertex3f(x, y, z); }
    void read_pixels(int x, int y, int w, int h, enum_type f, enum_type t, void* d) { glReadPixels(x, y, w, h, f, t, d); }
};

template <class G>
void sphere(G& gl, float radius, int slices, int stacks) {
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < stacks; ++i) {
        gl.begin(TRIANGLE_STRIP);
        for (int j = 0; j <= slices; ++j)
            for (int ring : {i, i + 1}) {
                const double phi = pi * ring / stacks, theta = 2 * pi * j / slices;
                const float x = float(std::sin(phi) * std::sin(theta)), y = float(std::cos(phi)),
                            z = float(std::sin(phi) * std::cos(theta));
                gl.normal3f(x, y, z);
                gl.vertex3f(radius * x, radius * y, radius * z);
            }
        gl.end();
    }
}

template <class G>
void materials_scene(G& gl) {
    const float no_mat[4] = {0, 0, 0, 1}, grey_ambient[4] = {0.7f, 0.7f, 0.7f, 1},
                yellow_ambient[4] = {0.8f, 0.8f, 0.2f, 1}, diffuse[4] = {0.1f, 0.5f, 0.8f, 1},
                specular[4] = {1, 1, 1, 1}, emission[4] = {0.3f, 0.2f, 0.2f, 1};
    const float light_ambient[4] = {0, 0, 0, 1}, light_position[4] = {0, 3, 2, 0}, scene_ambient[4] = {0.4f, 0.4f, 0.4f, 1};

    gl.viewport(0, 0, width, height);
    gl.matrix_mode(PROJECTION);
    gl.load_identity();
    gl.ortho(-6, 6, -4.5, 4.5, -10, 10);
    gl.matrix_mode(MODELVIEW);
    gl.load_identity();
    gl.clear_color(0.1f, 0.1f, 0.1f, 1);
    gl.clear(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT);
    gl.enable(DEPTH_TEST);
    gl.enable(LIGHTING);
    gl.enable(LIGHT0);
    gl.lightfv(LIGHT0, AMBIENT, light_ambient);
    gl.lightfv(LIGHT0, POSITION, light_position);
    gl.light_modelfv(LIGHT_MODEL_AMBIENT, scene_ambient);

    const float* row_ambient[3] = {no_mat, grey_ambient, yellow_ambient};
    for (int row = 0; row < 3; ++row)
        for (int column = 0; column < 4; ++column) {
            gl.push_matrix();
            gl.translatef(-3.75f + 2.5f * float(column), 3.f - 3.f * float(row), 0);
            gl.materialfv(FRONT, AMBIENT, row_ambient[row]);
            gl.materialfv(FRONT, DIFFUSE, diffuse);
            gl.materialfv(FRONT, SPECULAR, column == 1 || column == 2 ? specular : no_mat);
            gl.materialf(FRONT, SHININESS, column == 1 ? 5.f : column == 2 ? 100.f : 0.f);
            gl.materialfv(FRONT, EMISSION, column == 3 ? emission : no_mat);
            sphere(gl, 1.f, 48, 32);
            gl.pop_matrix();
        }
}

/// GL's bottom-up RGBA8 rows as a top-down image.
illum::image<illum::rgba8> to_image(const std::vector<std::uint8_t>& rows) {
    illum::image<illum::rgba8> out(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = &rows[(std::size_t(height - 1 - y) * width + std::size_t(x)) * 4];
            out(x, y) = {p[0], p[1], p[2], p[3]};
        }
    return out;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);

    using clock = std::chrono::steady_clock;
    context<> ours(width, height);
    materials_scene(ours); // the second frame is timed (caches warm on both sides)
    const auto t0 = clock::now();
    materials_scene(ours);
    const auto t1 = clock::now();
    std::vector<std::uint8_t> illum_rows(std::size_t(width) * height * 4);
    ours.read_pixels(0, 0, width, height, RGBA, UNSIGNED_BYTE, illum_rows.data());

    std::vector<std::uint8_t> buffer(std::size_t(width) * height * 4), mesa_rows(buffer.size());
    OSMesaContext mesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!mesa || !OSMesaMakeCurrent(mesa, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
        std::fprintf(stderr, "OSMesa context creation failed\n");
        return 1;
    }
    mesa_gl gl;
    materials_scene(gl); // first frame: llvmpipe compiles its shaders
    glFinish();
    const auto t2 = clock::now();
    materials_scene(gl);
    glFinish();
    const auto t3 = clock::now();
    gl.read_pixels(0, 0, width, height, RGBA, UNSIGNED_BYTE, mesa_rows.data());
    OSMesaDestroyContext(mesa);

    examples::write_png(dir / "gl_materials_illum.png", to_image(illum_rows));
    examples::write_png(dir / "gl_materials_mesa.png", to_image(mesa_rows));

    int worst = 0;
    long above_one = 0;
    for (std::size_t i = 0; i < illum_rows.size(); i += 4) {
        int d = 0;
        for (std::size_t k = 0; k < 4; ++k) d = std::max(d, std::abs(int(illum_rows[i + k]) - int(mesa_rows[i + k])));
        worst = std::max(worst, d);
        above_one += d > 1;
    }
    const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    std::printf("gl_materials: %d x %d, max channel difference to Mesa %d, pixels differing by more than 1: %ld\n"
                "  second-frame time: illum::gl %.2f ms, Mesa llvmpipe %.2f ms (12 spheres, 36864 triangles)\n",
                width, height, worst, above_one, ms(t1 - t0), ms(t3 - t2));
    return 0;
}
