// The speed/accuracy peer: one sphere scene (camera, material, lights, UV sphere mesh) shared by
// the llvmpipe benchmarks, illum's frame benchmarks and the accuracy harness, plus (when
// ILLUM_PEER_OSMESA is defined) a Mesa OSMesa/llvmpipe renderer of that scene.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <illum/analytic.hpp>
#include <illum/color.hpp>
#include <illum/error.hpp>
#include <illum/fast_math.hpp>
#include <illum/gl.hpp>
#include <illum/illumination.hpp>
#include <illum/image.hpp>
#include <illum/light.hpp>
#include <illum/material.hpp>
#include <illum/mesh.hpp>
#include <illum/overflow.hpp>
#include <illum/reflection.hpp>
#include <illum/renderer.hpp>
#include <illum/execution.hpp>
#include <illum/half.hpp>
#include <illum/simd_raster.hpp>

namespace peer {

// ---------------------------------------------------------------- the scene

/// Which lights shine on the sphere: one directional light, one attenuated point light, or
/// eight lights (four directional, four point) of different colours.
enum class light_setup { dir1, point1, mix8 };

inline const char* name(light_setup s) noexcept {
    switch (s) {
    case light_setup::dir1: return "dir1";
    case light_setup::point1: return "point1";
    case light_setup::mix8: return "mix8";
    }
    return "?";
}

/// One light in eye space, as GL's glLightfv receives it with an identity modelview:
/// `position.w == 0` is a light at infinity in direction position.xyz (towards the light),
/// `w == 1` a point light at position.xyz with attenuation 1 / (k0 + k1 d + k2 d^2).
/// Its ambient part is zero; diffuse and specular both equal `intensity` (the seed's I_p).
struct light_desc {
    glm::vec4 position;
    glm::vec3 intensity;
    glm::vec3 attenuation{1, 0, 0}; // k0, k1, k2
};

/// The scene at a given scale: a sphere of radius `radius` centred at `centre` (eye space),
/// seen through glm::perspective(fovy, W/H, near, far) from the eye-space origin looking down -z;
/// GL's default scene ambient 0.2 (LIGHT_MODEL_AMBIENT) and an infinite viewer.
/// Unit scene: radius 1 at (0, 0, -3), near 0.5, far 10. `scale` multiplies every length
/// (radius, centre, light positions, near/far and the attenuation's distance terms are
/// divided accordingly so the image does not change); `offset` moves the whole scene,
/// eye included, by a world-space translation that the modelview matrix then removes.
struct scene {
    double fovy_degrees = 45;
    double scale = 1;
    glm::dvec3 offset{0};
    double shininess = 32;
    light_setup lights = light_setup::dir1;

    double radius() const noexcept { return scale; }
    glm::dvec3 centre() const noexcept { return glm::dvec3(0, 0, -3) * scale; }
    double near_plane() const noexcept { return 0.5 * scale; }
    double far_plane() const noexcept { return 10 * scale; }
    double fovy_radians() const noexcept { return fovy_degrees * std::numbers::pi / 180; }

    glm::vec3 ambient_k() const noexcept { return {0.20f, 0.15f, 0.10f}; }
    glm::vec3 diffuse_k() const noexcept { return {0.70f, 0.45f, 0.25f}; }
    glm::vec3 specular_k() const noexcept { return {0.50f, 0.50f, 0.50f}; }
    glm::vec3 scene_ambient() const noexcept { return {0.2f, 0.2f, 0.2f}; }

    /// Material as illum's material<rgb<T>>.
    template <class T>
    illum::material<illum::rgb<T>> material() const {
        auto c = [](glm::vec3 v) { return illum::rgb<T>{{T(v.x), T(v.y), T(v.z)}}; };
        return illum::material<illum::rgb<T>>(c(ambient_k()), c(diffuse_k()), c(specular_k()), T(shininess));
    }

    /// The lights in eye space (scaled with the scene).
    std::vector<light_desc> light_list() const {
        const float s = float(scale);
        auto dir = [](glm::vec3 d, glm::vec3 i) { return light_desc{glm::vec4(glm::normalize(d), 0), i}; };
        // attenuation 1 / (1 + 0.05 (d/s)^2): k2 scaled by 1/s^2 keeps the image scale-invariant
        auto point = [&](glm::vec3 p, glm::vec3 i) {
            return light_desc{glm::vec4(p * s, 1), i, glm::vec3(1, 0, 0.05f / (s * s))};
        };
        switch (lights) {
        case light_setup::dir1: return {dir({1, 1, 1}, {1, 1, 1})};
        case light_setup::point1: return {point({2, 2, 0}, {1.4f, 1.4f, 1.4f})};
        case light_setup::mix8:
            return {dir({1, 1, 1}, {0.35f, 0.35f, 0.35f}),     dir({-1, 0.5f, 0.6f}, {0.30f, 0.10f, 0.10f}),
                    dir({0.2f, -1, 0.4f}, {0.10f, 0.30f, 0.10f}), dir({0, 0, 1}, {0.15f, 0.15f, 0.30f}),
                    point({2, 2, 0}, {0.5f, 0.5f, 0.4f}),        point({-3, -1, -1}, {0.3f, 0.4f, 0.5f}),
                    point({0, 3, -3}, {0.4f, 0.3f, 0.2f}),       point({1.5f, -2, -1.5f}, {0.3f, 0.3f, 0.3f})};
        }
        return {};
    }

    /// Object (unit sphere at the origin) to world: world = offset + centre + radius * object.
    glm::dmat4 model() const noexcept {
        return glm::scale(glm::translate(glm::dmat4(1), offset + centre()), glm::dvec3(radius()));
    }
    /// World to eye: the eye sits at `offset` looking down -z.
    glm::dmat4 view() const noexcept { return glm::translate(glm::dmat4(1), -offset); }
    glm::dmat4 model_view() const noexcept { return view() * model(); }
    glm::dmat4 projection(int width, int height) const noexcept {
        return glm::perspective(fovy_radians(), double(width) / double(height), near_plane(), far_plane());
    }
};

/// illum's light set for a scene in scalar T: {scene ambient, directional lights, point lights}.
template <class T>
auto illum_lights(const scene& s) {
    using C = illum::rgb<T>;
    auto col = [](glm::vec3 v) { return C{{T(v.x), T(v.y), T(v.z)}}; };
    std::vector<illum::directional_light<C>> directional;
    std::vector<illum::point_light<C>> points;
    for (const auto& l : s.light_list()) {
        if (l.position.w == 0)
            directional.emplace_back(glm::vec3(l.position), col(l.intensity));
        else
            points.emplace_back(glm::vec3(l.position), col(l.intensity),
                                illum::attenuation(l.attenuation.x, l.attenuation.y, l.attenuation.z));
    }
    return std::tuple{illum::ambient_light<C>(col(s.scene_ambient())), std::move(directional), std::move(points)};
}

/// A UV sphere of unit radius about the origin: `stacks` bands of latitude, `slices` of
/// longitude, counter-clockwise seen from outside, exact unit normals at the vertices (the
/// seam column is duplicated). 2 * slices * (stacks - 1) triangles; stacks >= 2, slices >= 3.
inline illum::mesh uv_sphere(int stacks, int slices) {
    illum::detail::require(stacks >= 2 && slices >= 3, "peer::uv_sphere", "stacks must be >= 2 and slices >= 3");
    illum::mesh m;
    const double pi = std::numbers::pi;
    for (int i = 0; i <= stacks; ++i) {
        const double theta = pi * i / stacks; // from the +y pole
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2 * pi * j / slices;
            const glm::dvec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            m.positions.emplace_back(n);
            m.normals.emplace_back(n);
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const auto a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {d, b, c});
        }
    return m;
}

/// The tessellation levels the benchmarks and the accuracy harness use, by name.
struct tessellation {
    const char* name;
    int stacks, slices;
};
inline constexpr tessellation tess_2k{"uv2k", 32, 32};     // 1984 triangles
inline constexpr tessellation tess_20k{"uv20k", 100, 100}; // 19 800 triangles
inline constexpr tessellation tess_200k{"uv200k", 317, 316}; // 199 712 triangles

/// Pixels of the frame covered by the true sphere (a disc of angular radius asin(r/d)).
inline double covered_fraction_estimate(const scene& s, int width, int height) {
    const double d = glm::length(s.centre());
    const double t = std::tan(std::asin(s.radius() / d)) / std::tan(s.fovy_radians() / 2) * height / 2;
    return std::numbers::pi * t * t / (double(width) * height);
}

// ---------------------------------------------------------------- accuracy

/// A frame to compare: HDR colour (when the renderer keeps it), 8-bit colour and coverage
/// (1 where the surface was drawn), all row 0 on top.
struct frame {
    illum::image<illum::rgb<double>> hdr;
    illum::image<illum::rgba8> ldr;
    illum::image<std::uint8_t> coverage;
    bool has_hdr = false;
};

/// The reference: the TRUE sphere ray-cast through every pixel centre (illum::ray_cast with
/// a pinhole camera of the scene's fovy, the same pixel mapping as glm::perspective + GL's
/// viewport) and shaded per pixel in double with Blinn-Phong, an infinite viewer and exact
/// math; 8-bit = GL's clamp to [0, 1] then round to nearest. `n_dot_l` (optional out) gets
/// N.L of the first light at each covered pixel (NaN elsewhere), for the grazing-angle figure.
inline frame reference(const scene& s, int width, int height, illum::image<double>* n_dot_l = nullptr) {
    using C = illum::rgb<double>;
    auto shade = illum::make_shader(s.material<double>(), illum_lights<double>(s), illum::blinn_phong{});
    frame out;
    out.hdr = illum::image<C>(width, height);
    // eye space: the offset cancels exactly in the reference
    const illum::sphere ball{s.centre(), s.radius()};
    const illum::pinhole_camera camera{s.fovy_radians()};
    illum::ray_cast(out.hdr.view(), camera, C::splat(-1), illum::keep_hdr{}, illum::shaded{ball, shade});
    out.coverage = illum::image<std::uint8_t>(width, height, 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) out.coverage(x, y) = out.hdr(x, y)[0] >= 0 ? 1 : 0;
    illum::image<C> clamped = out.hdr;
    clamped.view().for_each([](C& c) { c = illum::clamp_overflow{}.map(c); });
    out.ldr = illum::to_rgba8(clamped);
    out.has_hdr = true;
    if (n_dot_l) {
        const light_desc first = s.light_list().front();
        *n_dot_l = illum::image<double>(width, height, std::numeric_limits<double>::quiet_NaN());
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const glm::dvec3 dir = camera.ray_direction(x, y, width, height);
                const auto t = ball.hit(glm::dvec3(0), dir);
                if (!t) continue;
                const glm::dvec3 p = *t * dir;
                const glm::dvec3 l = first.position.w == 0 ? glm::dvec3(first.position)
                                                           : glm::dvec3(first.position) - p;
                (*n_dot_l)(x, y) = glm::dot(ball.normal_at(p), glm::normalize(l));
            }
    }
    return out;
}

/// Error of a frame against the reference over the pixels both cover (and `region` selects,
/// when given). 8-bit figures are in levels of 255 over the R, G, B channels; PSNR = 20
/// log10(peak / RMSE) with peak 255 (8-bit) or 1 (HDR), reported as 999 when RMSE is 0.
/// `differing` = fraction of compared pixels with any 8-bit channel different.
/// HDR figures are NaN when the frame has no HDR values (llvmpipe).
struct error_stats {
    std::size_t compared = 0, reference_only = 0, test_only = 0;
    double max_abs_8bit = 0, rmse_8bit = 0, psnr_8bit = 999, differing = 0;
    double max_abs_hdr = 0, rmse_hdr = 0, psnr_hdr = 999;
};

inline double psnr(double peak_value, double rmse) { return rmse > 0 ? 20 * std::log10(peak_value / rmse) : 999; }

inline error_stats compare(const frame& ref, const frame& test, const illum::image<std::uint8_t>* region = nullptr) {
    illum::detail::require(ref.ldr.width() == test.ldr.width() && ref.ldr.height() == test.ldr.height(),
                           "peer::compare", "frames must have the same size");
    error_stats e;
    double sum8 = 0, sum_hdr = 0;
    std::size_t differing = 0;
    for (int y = 0; y < ref.ldr.height(); ++y)
        for (int x = 0; x < ref.ldr.width(); ++x) {
            if (region && !(*region)(x, y)) continue;
            const bool in_ref = ref.coverage(x, y) != 0, in_test = test.coverage(x, y) != 0;
            if (in_ref != in_test) {
                ++(in_ref ? e.reference_only : e.test_only);
                continue;
            }
            if (!in_ref) continue;
            ++e.compared;
            const illum::rgba8 a = ref.ldr(x, y), b = test.ldr(x, y);
            const int d[3] = {std::abs(int(a.r) - int(b.r)), std::abs(int(a.g) - int(b.g)), std::abs(int(a.b) - int(b.b))};
            bool any = false;
            for (int v : d) {
                e.max_abs_8bit = std::max(e.max_abs_8bit, double(v));
                sum8 += double(v) * v;
                any = any || v != 0;
            }
            differing += any ? 1 : 0;
            if (test.has_hdr)
                for (int c = 0; c < 3; ++c) {
                    const double diff = std::abs(ref.hdr(x, y)[std::size_t(c)] - test.hdr(x, y)[std::size_t(c)]);
                    // a NaN pixel counts as an infinite error
                    const double dd = diff == diff ? diff : std::numeric_limits<double>::infinity();
                    e.max_abs_hdr = std::max(e.max_abs_hdr, dd);
                    sum_hdr += dd * dd;
                }
        }
    const double n = double(e.compared) * 3;
    if (e.compared > 0) {
        e.rmse_8bit = std::sqrt(sum8 / n);
        e.psnr_8bit = psnr(255, e.rmse_8bit);
        e.differing = double(differing) / double(e.compared);
        e.rmse_hdr = std::sqrt(sum_hdr / n);
        e.psnr_hdr = psnr(1, e.rmse_hdr);
    }
    if (!test.has_hdr) e.max_abs_hdr = e.rmse_hdr = e.psnr_hdr = std::numeric_limits<double>::quiet_NaN();
    return e;
}

/// The mesh of the scene's sphere in WORLD coordinates (float), to be drawn with the
/// modelview `scene::view()`: a real application's vertex data, so large scales and offsets
/// lose float precision where they would in practice.
inline illum::mesh world_mesh(const scene& s, const tessellation& t) {
    illum::mesh m = uv_sphere(t.stacks, t.slices);
    const glm::dmat4 model = s.model();
    for (auto& p : m.positions) p = glm::vec3(model * glm::dvec4(glm::dvec3(p), 1));
    return m;
}

} // namespace peer

#if defined(ILLUM_PEER_OSMESA)
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <memory>
#include <stdexcept>

namespace peer {

/// How llvmpipe shades: fixed-function flat (GL_FLAT, provoking = last vertex), fixed-function
/// Gouraud (GL_SMOOTH) or a GLSL 1.20 program doing per-pixel Blinn-Phong with the same lights.
enum class gl_mode { flat, smooth, glsl_blinn_phong };

inline const char* name(gl_mode m) noexcept {
    switch (m) {
    case gl_mode::flat: return "gl_flat";
    case gl_mode::smooth: return "gl_smooth";
    case gl_mode::glsl_blinn_phong: return "glsl_blinn_phong";
    }
    return "?";
}

/// An OSMesa context rendering into an RGBA8 buffer of up to max_width x max_height pixels,
/// with a 24-bit depth buffer. Only one may exist (it is made current on construction).
class osmesa_renderer {
public:
    osmesa_renderer(int max_width, int max_height)
        : buffer_(std::size_t(max_width) * std::size_t(max_height)), max_w_(max_width), max_h_(max_height) {
        ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
        if (!ctx_) throw std::runtime_error("OSMesaCreateContextExt failed");
        resize(max_width, max_height);
        OSMesaPixelStore(OSMESA_Y_UP, 0); // row 0 on top, as illum::image
    }
    osmesa_renderer(const osmesa_renderer&) = delete;
    osmesa_renderer& operator=(const osmesa_renderer&) = delete;
    ~osmesa_renderer() {
        release_mesh();
        if (program_) glDeleteProgram(program_);
        OSMesaDestroyContext(ctx_);
    }

    /// Renders at width x height from now on (<= the maximum given at construction).
    void resize(int width, int height) {
        illum::detail::require(width > 0 && height > 0 && width <= max_w_ && height <= max_h_,
                               "osmesa_renderer::resize", "size must be positive and within the buffer");
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
            throw std::runtime_error("OSMesaMakeCurrent failed");
        OSMesaPixelStore(OSMESA_Y_UP, 0);
        width_ = width;
        height_ = height;
        glViewport(0, 0, width, height);
    }
    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

    /// Uploads positions, normals and indices once into buffer objects.
    void upload(const illum::mesh& m) {
        release_mesh();
        std::vector<float> interleaved;
        interleaved.reserve(m.positions.size() * 6);
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            const auto& p = m.positions[i];
            const auto& n = m.normals[i];
            interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
        }
        glGenBuffers(1, &vbo_);
        glBindBuffer(GL_ARRAY_BUFFER, vbo_);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
        glGenBuffers(1, &ibo_);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(),
                     GL_STATIC_DRAW);
        index_count_ = GLsizei(m.indices.size());
        glEnableClientState(GL_VERTEX_ARRAY);
        glEnableClientState(GL_NORMAL_ARRAY);
        glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), nullptr);
        glNormalPointer(GL_FLOAT, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
    }

    /// Sets camera, material, lights and shading for `s`: depth test LESS, back faces culled,
    /// GL_NORMALIZE on (the modelview may scale), clear colour black. The modelview is
    /// s.model_view() for the unit-sphere mesh, or s.view() when `world_space_mesh` (a mesh
    /// from world_mesh()).
    void configure(const scene& s, gl_mode mode, bool world_space_mesh = false) {
        glMatrixMode(GL_PROJECTION);
        load(s.projection(width_, height_));
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity(); // lights are given in eye space
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glEnable(GL_NORMALIZE);
        glClearColor(0, 0, 0, 0);
        glClearDepth(1);

        const glm::vec4 ka(s.ambient_k(), 1), kd(s.diffuse_k(), 1), ks(s.specular_k(), 1), zero(0, 0, 0, 1);
        glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, &ka.x);
        glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, &kd.x);
        glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, &ks.x);
        glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, &zero.x);
        // GL limits the fixed-function exponent to [0, 128]; the GLSL program takes any
        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, float(std::min(s.shininess, 128.0)));
        const glm::vec4 scene_ambient(s.scene_ambient(), 1);
        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, &scene_ambient.x);
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
        const auto lights = s.light_list();
        for (int i = 0; i < 8; ++i) glDisable(GLenum(GL_LIGHT0 + i));
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const GLenum id = GLenum(GL_LIGHT0 + i);
            const glm::vec4 intensity(lights[i].intensity, 1);
            glLightfv(id, GL_AMBIENT, &zero.x);
            glLightfv(id, GL_DIFFUSE, &intensity.x);
            glLightfv(id, GL_SPECULAR, &intensity.x);
            glLightfv(id, GL_POSITION, &lights[i].position.x);
            glLightf(id, GL_CONSTANT_ATTENUATION, lights[i].attenuation.x);
            glLightf(id, GL_LINEAR_ATTENUATION, lights[i].attenuation.y);
            glLightf(id, GL_QUADRATIC_ATTENUATION, lights[i].attenuation.z);
            glEnable(id);
        }
        glEnable(GL_LIGHTING);
        glShadeModel(mode == gl_mode::flat ? GL_FLAT : GL_SMOOTH);
        if (mode == gl_mode::glsl_blinn_phong) {
            use_program(s);
        } else {
            glUseProgram(0);
        }
        glMatrixMode(GL_MODELVIEW);
        load(world_space_mesh ? s.view() : s.model_view());
        if (GLenum e = glGetError(); e != GL_NO_ERROR)
            throw std::runtime_error("GL error " + std::to_string(e) + " while configuring the scene");
    }

    /// One frame: clear colour and depth, draw the mesh, glFinish (which, with OSMesa, also
    /// copies the colour buffer into the user's buffer).
    void frame() {
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
        glFinish();
    }
    /// A frame that only clears (the fixed cost of clear + glFinish's copy-out).
    void clear_frame() {
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glFinish();
    }

    /// The colour buffer, row 0 on top.
    illum::image<illum::rgba8> colour() const {
        illum::image<illum::rgba8> out(width_, height_);
        const auto* px = reinterpret_cast<const std::uint8_t*>(buffer_.data());
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) {
                const std::uint8_t* p = px + 4 * (std::size_t(y) * std::size_t(width_) + std::size_t(x));
                out(x, y) = illum::rgba8{p[0], p[1], p[2], p[3]};
            }
        return out;
    }
    /// The last frame as a peer::frame (8-bit colour and coverage; no HDR).
    peer::frame result() const {
        peer::frame f;
        f.ldr = colour();
        f.coverage = coverage();
        f.hdr = illum::image<illum::rgb<double>>(width_, height_);
        f.has_hdr = false;
        return f;
    }

    /// Coverage: 1 where the depth buffer was written (depth < the cleared 1.0), row 0 on top.
    illum::image<std::uint8_t> coverage() const {
        GLint w = 0, h = 0, bytes = 0;
        void* depth = nullptr;
        illum::image<std::uint8_t> out(width_, height_, 0);
        if (!OSMesaGetDepthBuffer(ctx_, &w, &h, &bytes, &depth) || bytes != 4 || w != width_ || h != height_)
            throw std::runtime_error("OSMesaGetDepthBuffer: unexpected depth buffer layout");
        const auto* d = static_cast<const std::uint32_t*>(depth);
        // the depth buffer keeps GL's bottom-up order whatever OSMESA_Y_UP says
        const std::uint32_t cleared = d[0] > d[std::size_t(w) * h - 1] ? d[0] : d[std::size_t(w) * h - 1];
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                out(x, h - 1 - y) = d[std::size_t(y) * std::size_t(w) + std::size_t(x)] < cleared ? 1 : 0;
        return out;
    }

    /// Renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    static std::string renderer_name() {
        const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
        return std::string(r ? r : "?") + " / " + (v ? v : "?");
    }

private:
    static void load(const glm::dmat4& m) {
        const glm::mat4 f(m);
        glLoadMatrixf(&f[0][0]);
    }

    void release_mesh() {
        if (vbo_) glDeleteBuffers(1, &vbo_);
        if (ibo_) glDeleteBuffers(1, &ibo_);
        vbo_ = ibo_ = 0;
    }

    // GLSL 1.20 per-pixel Blinn-Phong, the loop over lights unrolled per light kind; light
    // data as uniforms (Mesa 22.3's gl_LightSource[i].halfVector reads as zero for a
    // directional light along +Z, so no built-in light state is used).
    static std::string fragment_source(const scene& s) {
        const auto lights = s.light_list();
        std::string src = "#version 120\n"
                          "varying vec3 eye_position;\nvarying vec3 eye_normal;\n"
                          "uniform vec3 constant_term;\nuniform float shininess;\n"
                          "uniform vec4 light_position[8];\nuniform vec3 light_diffuse[8];\n"
                          "uniform vec3 light_specular[8];\nuniform vec3 light_attenuation[8];\n"
                          "void main() {\n"
                          "  vec3 n = normalize(eye_normal);\n"
                          "  vec3 diffuse = constant_term;\n  vec3 specular = vec3(0.0);\n"
                          "  vec3 l; float att; float n_dot_l;\n";
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const std::string k = std::to_string(i);
            if (lights[i].position.w == 0) {
                src += "  l = light_position[" + k + "].xyz; att = 1.0;\n";
            } else {
                src += "  { vec3 d = light_position[" + k + "].xyz - eye_position; float dist = length(d);\n"
                       "    l = d / dist; vec3 a = light_attenuation[" + k + "];\n"
                       "    att = 1.0 / (a.x + dist * (a.y + dist * a.z)); }\n";
            }
            src += "  n_dot_l = dot(n, l);\n"
                   "  if (n_dot_l > 0.0) {\n"
                   "    diffuse += att * n_dot_l * light_diffuse[" + k + "];\n"
                   "    vec3 h = normalize(l + vec3(0.0, 0.0, 1.0));\n"
                   "    specular += att * pow(max(dot(n, h), 0.0), shininess) * light_specular[" + k + "];\n"
                   "  }\n";
        }
        src += "  gl_FragColor = vec4(clamp(diffuse + specular, 0.0, 1.0), 1.0);\n}\n";
        return src;
    }

    static GLuint compile(GLenum kind, const std::string& source) {
        const GLuint sh = glCreateShader(kind);
        const char* text = source.c_str();
        glShaderSource(sh, 1, &text, nullptr);
        glCompileShader(sh);
        GLint ok = 0;
        glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[2048] = {};
            glGetShaderInfoLog(sh, sizeof log, nullptr, log);
            throw std::runtime_error(std::string("GLSL compile failed: ") + log);
        }
        return sh;
    }

    void use_program(const scene& s) {
        if (program_) glDeleteProgram(program_);
        const GLuint vs = compile(GL_VERTEX_SHADER, "#version 120\n"
                                                    "varying vec3 eye_position;\nvarying vec3 eye_normal;\n"
                                                    "void main() {\n"
                                                    "  vec4 p = gl_ModelViewMatrix * gl_Vertex;\n"
                                                    "  eye_position = p.xyz;\n"
                                                    "  eye_normal = gl_NormalMatrix * gl_Normal;\n"
                                                    "  gl_Position = gl_ProjectionMatrix * p;\n}\n");
        const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_source(s));
        program_ = glCreateProgram();
        glAttachShader(program_, vs);
        glAttachShader(program_, fs);
        glLinkProgram(program_);
        glDeleteShader(vs);
        glDeleteShader(fs);
        GLint ok = 0;
        glGetProgramiv(program_, GL_LINK_STATUS, &ok);
        if (!ok) throw std::runtime_error("GLSL link failed");
        glUseProgram(program_);
        const auto lights = s.light_list();
        const glm::vec3 ka = s.ambient_k(), kd = s.diffuse_k(), ks = s.specular_k();
        const glm::vec3 constant = ka * s.scene_ambient();
        glUniform3fv(glGetUniformLocation(program_, "constant_term"), 1, &constant.x);
        glUniform1f(glGetUniformLocation(program_, "shininess"), float(s.shininess));
        for (std::size_t i = 0; i < lights.size(); ++i) {
            std::string k = "[";
            k += std::to_string(i);
            k += "]";
            const glm::vec3 d = kd * lights[i].intensity, sp = ks * lights[i].intensity;
            glUniform4fv(glGetUniformLocation(program_, ("light_position" + k).c_str()), 1, &lights[i].position.x);
            glUniform3fv(glGetUniformLocation(program_, ("light_diffuse" + k).c_str()), 1, &d.x);
            glUniform3fv(glGetUniformLocation(program_, ("light_specular" + k).c_str()), 1, &sp.x);
            glUniform3fv(glGetUniformLocation(program_, ("light_attenuation" + k).c_str()), 1,
                         &lights[i].attenuation.x);
        }
    }

    OSMesaContext ctx_ = nullptr;
    std::vector<std::uint32_t> buffer_;
    int max_w_, max_h_, width_ = 0, height_ = 0;
    GLuint vbo_ = 0, ibo_ = 0, program_ = 0;
    GLsizei index_count_ = 0;
};

} // namespace peer
#endif

// ---------------------------------------------------------------- systems under test

namespace peer {

/// "1e-04" style short number for variant names.
inline std::string format_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

struct config;

/// illum's OpenGL 1.x facade set up as osmesa_renderer::configure sets up llvmpipe (same
/// camera, material, lights; depth LESS, back faces culled, NORMALIZE on), with vertex arrays
/// pointing into `m` (which must outlive the draws). The modelview is s.view() for a
/// world-space mesh (world_mesh()) or s.model_view() for the unit sphere.
template <std::size_t MaxLights>
void configure_facade(illum::gl::context<MaxLights>& gl, const scene& s, bool flat, const illum::mesh& m,
                      bool world_space_mesh) {
    namespace g = illum::gl;
    auto load = [&](const glm::dmat4& matrix) {
        const glm::mat4 f(matrix);
        gl.load_matrixf(&f[0][0]);
    };
    gl.matrix_mode(g::PROJECTION);
    load(s.projection(gl.width(), gl.height()));
    gl.matrix_mode(g::MODELVIEW);
    gl.load_identity();
    gl.enable(g::DEPTH_TEST);
    gl.depth_func(g::LESS);
    gl.enable(g::CULL_FACE);
    gl.cull_face(g::BACK);
    gl.enable(g::NORMALIZE);
    gl.clear_color(0, 0, 0, 0);
    gl.clear_depth(1);
    const glm::vec4 ka(s.ambient_k(), 1), kd(s.diffuse_k(), 1), ks(s.specular_k(), 1), zero(0, 0, 0, 1);
    gl.materialfv(g::FRONT_AND_BACK, g::AMBIENT, &ka.x);
    gl.materialfv(g::FRONT_AND_BACK, g::DIFFUSE, &kd.x);
    gl.materialfv(g::FRONT_AND_BACK, g::SPECULAR, &ks.x);
    gl.materialfv(g::FRONT_AND_BACK, g::EMISSION, &zero.x);
    gl.materialf(g::FRONT_AND_BACK, g::SHININESS, float(std::min(s.shininess, 128.0)));
    const glm::vec4 scene_ambient(s.scene_ambient(), 1);
    gl.light_modelfv(g::LIGHT_MODEL_AMBIENT, &scene_ambient.x);
    const auto lights = s.light_list();
    for (std::size_t i = 0; i < MaxLights; ++i) gl.disable(g::enum_type(g::LIGHT0 + i));
    for (std::size_t i = 0; i < lights.size() && i < MaxLights; ++i) {
        const auto id = g::enum_type(g::LIGHT0 + i);
        const glm::vec4 intensity(lights[i].intensity, 1);
        gl.lightfv(id, g::AMBIENT, &zero.x);
        gl.lightfv(id, g::DIFFUSE, &intensity.x);
        gl.lightfv(id, g::SPECULAR, &intensity.x);
        gl.lightfv(id, g::POSITION, &lights[i].position.x);
        gl.lightf(id, g::CONSTANT_ATTENUATION, lights[i].attenuation.x);
        gl.lightf(id, g::LINEAR_ATTENUATION, lights[i].attenuation.y);
        gl.lightf(id, g::QUADRATIC_ATTENUATION, lights[i].attenuation.z);
        gl.enable(id);
    }
    gl.enable(g::LIGHTING);
    gl.shade_model(flat ? g::FLAT : g::SMOOTH);
    load(world_space_mesh ? s.view() : s.model_view());
    gl.enable_client_state(g::VERTEX_ARRAY);
    gl.enable_client_state(g::NORMAL_ARRAY);
    gl.vertex_pointer(3, g::FLOAT, 0, m.positions.data());
    gl.normal_pointer(g::FLOAT, 0, m.normals.data());
    if (gl.get_error() != g::NO_ERROR) throw std::runtime_error("illum::gl error while configuring the scene");
}

/// One frame of the facade: clear colour and depth, draw the mesh's triangles.
template <std::size_t MaxLights>
void facade_frame(illum::gl::context<MaxLights>& gl, const illum::mesh& m) {
    gl.clear(illum::gl::COLOR_BUFFER_BIT | illum::gl::DEPTH_BUFFER_BIT);
    gl.draw_elements(illum::gl::TRIANGLES, int(m.indices.size()), illum::gl::UNSIGNED_INT, m.indices.data());
}

/// The facade's last frame as a peer::frame (its colours are clamped as GL's: no HDR).
template <std::size_t MaxLights>
frame facade_result(const illum::gl::context<MaxLights>& gl) {
    frame f;
    f.ldr = illum::to_rgba8(gl.colour_buffer());
    f.coverage = illum::image<std::uint8_t>(gl.width(), gl.height(), 0);
    for (int y = 0; y < gl.height(); ++y)
        for (int x = 0; x < gl.width(); ++x) f.coverage(x, y) = gl.depth_buffer()(x, y) < 1.f ? 1 : 0;
    f.hdr = illum::image<illum::rgb<double>>(gl.width(), gl.height());
    f.has_hdr = false;
    return f;
}

/// illum's configurations: the GL facade (flat, gouraud) and, when it exists, the renderer.
template <class F>
void illum_systems(const scene& s, const illum::mesh& m, int width, int height, F&& f);

/// One renderer configuration the accuracy harness measures.
struct config {
    std::string system;       // "llvmpipe" or "illum"
    std::string name;         // the name its benchmark carries (gl_smooth, phong_float_exact, ...)
    std::string interpolator; // flat, gouraud, phong
    std::string precision;    // float, double
    std::string math;         // math policy (llvmpipe: "gl")
};

/// Every renderer configuration available in this build, rendering a scene at width x height:
/// llvmpipe's three modes (when built with ILLUM_PEER_OSMESA) and illum's configurations
/// (see illum_configs below).
class systems {
public:
    systems(int width, int height) : width_(width), height_(height)
#if defined(ILLUM_PEER_OSMESA)
        , gl_(width, height)
#endif
    {
    }

    std::vector<std::string> descriptions() const {
        std::vector<std::string> d;
#if defined(ILLUM_PEER_OSMESA)
        d.push_back("llvmpipe: " + osmesa_renderer::renderer_name());
#endif
        d.push_back("illum");
        return d;
    }

    /// Renders `s` with the sphere tessellated as `t` (world-space mesh) in every configuration
    /// and calls f(config, frame) for each.
    template <class F>
    void for_each(const scene& s, const tessellation& t, F&& f) {
        const illum::mesh m = world_mesh(s, t);
#if defined(ILLUM_PEER_OSMESA)
        gl_.upload(m);
        for (gl_mode mode : {gl_mode::flat, gl_mode::smooth, gl_mode::glsl_blinn_phong}) {
            if (mode != gl_mode::glsl_blinn_phong && s.shininess > 128) continue; // not expressible in GL
            gl_.configure(s, mode, true);
            gl_.frame();
            const char* interp = mode == gl_mode::flat ? "flat" : mode == gl_mode::smooth ? "gouraud" : "phong";
            f(config{"llvmpipe", name(mode), interp, "float", "gl"}, gl_.result());
        }
#endif
        illum_systems(s, m, width_, height_, f);
    }

private:
    int width_, height_;
#if defined(ILLUM_PEER_OSMESA)
    osmesa_renderer gl_;
#endif
};

} // namespace peer

namespace peer {

// ---------------------------------------------------------------- illum's renderer

template <class I> inline constexpr const char* interpolator_name = "user";
template <illum::flat_normal W> inline constexpr const char* interpolator_name<illum::flat_shading<W>> = "flat";
template <> inline constexpr const char* interpolator_name<illum::gouraud_shading> = "gouraud";
template <> inline constexpr const char* interpolator_name<illum::phong_shading> = "phong";

template <class M> inline constexpr const char* math_name = "user";
template <> inline constexpr const char* math_name<illum::exact_math> = "exact";
template <> inline constexpr const char* math_name<illum::fast_pow_math> = "fast_pow";
template <> inline constexpr const char* math_name<illum::schlick_math> = "schlick";
template <> inline constexpr const char* math_name<illum::table_pow_math<256>> = "table_pow256";
template <> inline constexpr const char* math_name<illum::rsqrt_newton_math> = "rsqrt_newton";
template <> inline constexpr const char* math_name<illum::rsqrt_estimate_math> = "rsqrt_estimate";
template <> inline constexpr const char* math_name<illum::no_renormalize_math> = "no_renormalize";

/// A math policy for scene `s`: table_pow_math tabulates the scene's shininess.
template <class Math>
Math make_math(const scene& s) {
    if constexpr (std::is_constructible_v<Math, double>)
        return Math(s.shininess);
    else
        return Math{};
}

/// One illum renderer configuration: interpolator Interp, colour and compute scalar T
/// (float or double), math policy Math; Blinn-Phong, infinite viewer, perspective-correct,
/// depth LESS, back faces culled, keep_hdr (HDR kept; the 8-bit image clamps as GL does).
/// Fragments: scalar_fragments or simd_fragments<> (name suffix `_simd`); Threads 1
/// (sequential_execution) or more (tiled_execution, its default 96-pixel tiles; suffix `_t<Threads>`);
/// HalfStorage: the HDR frame is stored as rgb<half> after the draw (suffix `_half`, the
/// conversion timed as part of the frame).
template <class Interp, class T, class Math, class Fragments = illum::scalar_fragments, int Threads = 1,
          bool HalfStorage = false>
struct illum_config {
    using interpolator = Interp;
    using scalar = T;
    using math = Math;
    using fragments = Fragments;
    using execution = std::conditional_t<Threads == 1, illum::sequential_execution, illum::tiled_execution>;
    static constexpr int threads = Threads;
    static constexpr bool half_storage = HalfStorage;
    static constexpr bool simd = !std::is_same_v<Fragments, illum::scalar_fragments>;
    static execution make_execution() {
        if constexpr (Threads == 1) return {};
        else return illum::tiled_execution{Threads}; // the default tile
    }
    static std::string name() {
        return std::string(interpolator_name<Interp>) + "_" + (sizeof(T) == 4 ? "float" : "double") + "_" +
               math_name<Math> + (simd ? "_simd" : "") + (HalfStorage ? "_half" : "") +
               (Threads == 1 ? "" : "_t" + std::to_string(Threads));
    }
    static config describe() {
        return {"illum", name(), interpolator_name<Interp>,
                std::string(sizeof(T) == 4 ? "float" : "double") + (HalfStorage ? " (half storage)" : ""),
                math_name<Math>};
    }
};

/// The sphere mesh of tessellation t (tess_20k, or tess_200k when t has its stacks), built once
/// per process: the benchmarks' frames share it.
inline const illum::mesh& sphere_mesh(const tessellation& t) {
    static const illum::mesh m20k = uv_sphere(tess_20k.stacks, tess_20k.slices);
    static const illum::mesh m200k = uv_sphere(tess_200k.stacks, tess_200k.slices);
    return t.stacks == tess_200k.stacks ? m200k : m20k;
}

/// Issue 7's frame (speed_bench, and scripts/ab.sh's A/B of two library versions): a clearing
/// draw (colour black and depth 1, as glClear, then the sphere) into Pixel colour (rgb_f, or
/// rgba8 quantised as each tile streams out) and float depth (stored, or discarded: After), at
/// 1920x1080 with tiled_execution{threads}; Blinn-Phong, infinite viewer, back faces culled,
/// depth LESS, HDR kept, float.
template <class Interp, class Fragments, class Math, class Pixel = illum::rgb_f,
          illum::depth_store After = illum::depth_store::keep>
class speed_frame {
public:
    static constexpr int width = 1920, height = 1080;

    speed_frame(const tessellation& t, light_setup lights, unsigned threads)
        : scene_(with_lights(lights)), mesh_(sphere_mesh(t)),
          renderer_(illum_lights<float>(scene_), {}, {}, make_math<Math>(scene_), {}, {},
                    illum::tiled_execution{threads}),
          material_(scene_.material<float>()), model_view_(scene_.model_view()),
          projection_(scene_.projection(width, height)) {
        renderer_.options().view = {0, 0, width, height};
        renderer_.options().cull = illum::cull_mode::back;
    }

    /// One frame.
    void draw() {
        renderer_.draw({colour_.view(), depth_.view(), After}, mesh_, material_, model_view_, projection_,
                       illum::clear_values<colour_type>{colour_type::zero(), 1.0f});
    }

    const illum::image<Pixel>& colour() const noexcept { return colour_; }
    const illum::image<float>& depth() const noexcept { return depth_; }
    const illum::mesh& mesh() const noexcept { return mesh_; }

private:
    using colour_type = illum::rgb_f;
    using lights_type = decltype(illum_lights<float>(std::declval<const scene&>()));
    static scene with_lights(light_setup lights) {
        scene s;
        s.lights = lights;
        return s;
    }

    scene scene_;
    const illum::mesh& mesh_;
    illum::renderer<colour_type, Interp, illum::blinn_phong, lights_type, illum::keep_hdr, illum::infinite_viewer,
                    Math, illum::perspective_correct, illum::depth_less, illum::tiled_execution, Fragments>
        renderer_;
    illum::material<colour_type> material_;
    glm::mat4 model_view_, projection_;
    illum::image<Pixel> colour_{width, height, Pixel{}};
    illum::image<float> depth_{width, height, 1.0f};
};

/// illum's renderer drawing the scene into its own colour (rgb<T>, HDR) and depth images.
template <class Config>
class illum_scene_renderer {
public:
    using T = typename Config::scalar;
    using C = illum::rgb<T>;
    using lights_type = decltype(illum_lights<T>(std::declval<const scene&>()));
    using renderer_type =
        illum::renderer<C, typename Config::interpolator, illum::blinn_phong, lights_type, illum::keep_hdr,
                        illum::infinite_viewer, typename Config::math, illum::perspective_correct, illum::depth_less,
                        typename Config::execution, typename Config::fragments>;

    /// Modelview s.view() for a world-space mesh (world_mesh()), else s.model_view().
    illum_scene_renderer(const scene& s, int width, int height, bool world_space_mesh)
        : renderer_(illum_lights<T>(s), illum::blinn_phong{}, illum::infinite_viewer{},
                    make_math<typename Config::math>(s), illum::keep_hdr{}, typename Config::interpolator{},
                    Config::make_execution()),
          material_(s.material<T>()), colour_(width, height, C::zero()), depth_(width, height, 1.f),
          model_view_(world_space_mesh ? s.view() : s.model_view()), projection_(s.projection(width, height)) {
        renderer_.options().view = {0, 0, width, height};
        renderer_.options().cull = illum::cull_mode::back;
    }

    /// One frame: clear colour (black) and depth (1), draw.
    void frame(const illum::mesh& m) {
        colour_.view().fill(C::zero());
        depth_.view().fill(1.f);
        renderer_.draw({colour_.view(), depth_.view()}, m, material_, model_view_, projection_);
        if constexpr (Config::half_storage) {
            for (int y = 0; y < colour_.height(); ++y)
                for (int x = 0; x < colour_.width(); ++x) stored_(x, y) = illum::color_cast<illum::half>(colour_(x, y));
        }
    }

    peer::frame result() const {
        peer::frame f;
        f.hdr = illum::image<illum::rgb<double>>(colour_.width(), colour_.height());
        f.coverage = illum::image<std::uint8_t>(colour_.width(), colour_.height(), 0);
        for (int y = 0; y < colour_.height(); ++y)
            for (int x = 0; x < colour_.width(); ++x) {
                f.hdr(x, y) = illum::color_cast<double>(stored(x, y));
                f.coverage(x, y) = depth_(x, y) < 1.f ? 1 : 0;
            }
        if constexpr (Config::half_storage) {
            illum::image<C> widened(colour_.width(), colour_.height());
            for (int y = 0; y < colour_.height(); ++y)
                for (int x = 0; x < colour_.width(); ++x) widened(x, y) = stored(x, y);
            f.ldr = illum::to_rgba8(widened);
        } else {
            f.ldr = illum::to_rgba8(colour_);
        }
        f.has_hdr = true;
        return f;
    }
    const illum::image<C>& colour() const noexcept { return colour_; }

private:
    /// The stored HDR value of a pixel (the half-precision copy when HalfStorage).
    C stored(int x, int y) const {
        if constexpr (Config::half_storage) return illum::color_cast<T>(stored_(x, y));
        else return colour_(x, y);
    }

    renderer_type renderer_;
    illum::material<C> material_;
    illum::image<C> colour_;
    illum::image<illum::rgb_h> stored_{Config::half_storage ? colour_.width() : 0,
                                       Config::half_storage ? colour_.height() : 0};
    illum::image<float> depth_;
    glm::mat4 model_view_, projection_;
};

using flat_last = illum::flat_shading<>;
/// The configurations measured: every interpolator in float and double with exact math; the
/// fast math policies in float where they act (pow per vertex for Gouraud, per pixel for Phong;
/// rsqrt and renormalisation per pixel for Phong); Phong with SIMD fragments (exact and
/// fast_pow), the three interpolators on two threads, and Phong stored in half precision.
using illum_configs = std::tuple<
    illum_config<flat_last, float, illum::exact_math>, illum_config<flat_last, double, illum::exact_math>,
    illum_config<illum::gouraud_shading, float, illum::exact_math>,
    illum_config<illum::gouraud_shading, double, illum::exact_math>,
    illum_config<illum::gouraud_shading, float, illum::fast_pow_math>,
    illum_config<illum::gouraud_shading, float, illum::schlick_math>,
    illum_config<illum::gouraud_shading, float, illum::table_pow_math<256>>,
    illum_config<illum::phong_shading, float, illum::exact_math>,
    illum_config<illum::phong_shading, double, illum::exact_math>,
    illum_config<illum::phong_shading, float, illum::fast_pow_math>,
    illum_config<illum::phong_shading, float, illum::schlick_math>,
    illum_config<illum::phong_shading, float, illum::table_pow_math<256>>,
    illum_config<illum::phong_shading, float, illum::rsqrt_newton_math>,
    illum_config<illum::phong_shading, float, illum::rsqrt_estimate_math>,
    illum_config<illum::phong_shading, float, illum::no_renormalize_math>,
    // SIMD fragments (Phong only), two threads over tiles, half-precision HDR storage
    illum_config<illum::phong_shading, float, illum::exact_math, illum::simd_fragments<>>,
    illum_config<illum::phong_shading, float, illum::fast_pow_math, illum::simd_fragments<>>,
    illum_config<illum::phong_shading, float, illum::exact_math, illum::simd_fragments<>, 2>,
    illum_config<illum::gouraud_shading, float, illum::exact_math, illum::scalar_fragments, 2>,
    illum_config<flat_last, float, illum::exact_math, illum::scalar_fragments, 2>,
    illum_config<illum::phong_shading, float, illum::exact_math, illum::scalar_fragments, 1, true>>;

/// Calls f(Config{}) for every configuration in the tuple type Configs.
template <class Configs, class F>
void for_each_config(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (f(std::tuple_element_t<I, Configs>{}), ...);
    }(std::make_index_sequence<std::tuple_size_v<Configs>>{});
}

template <class F>
void illum_systems(const scene& s, const illum::mesh& m, int width, int height, F&& f) {
    illum::gl::context<8> gl(width, height);
    if (s.shininess <= 128) // GL's limit, kept by the facade
        for (bool flat : {true, false}) {
            configure_facade(gl, s, flat, m, true);
            facade_frame(gl, m);
            f(config{"illum", flat ? "flat_gl_facade" : "gouraud_gl_facade", flat ? "flat" : "gouraud", "float",
                     "gl"},
              facade_result(gl));
        }
    for_each_config<illum_configs>([&]<class Config>(Config) {
        illum_scene_renderer<Config> r(s, width, height, true);
        r.frame(m);
        f(Config::describe(), r.result());
    });
}

} // namespace peer
