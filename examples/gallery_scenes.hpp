// The gallery's rasterized demos (09-12) as functions of the renderer's execution and fragment policies: they return the float panels, so examples/gallery.cpp writes them and tests/gallery_test.cpp renders every one both ways (sequential scalar reference vs tiled and SIMD) and compares the bits.
#pragma once

#include <illum/analytic.hpp>
#include <illum/illum.hpp>
#include <illum/renderer.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace examples {

/// One rasterized demo: its file name, its rasterized panels left to right (rgb<float>, clamped
/// to [0, 1] by the renderers) and, for some, a ray-cast reference panel shown last.
struct raster_demo {
    std::string name;
    std::vector<illum::image<illum::rgb<float>>> panels;
    std::optional<illum::image<illum::rgba8>> exact = std::nullopt;
};

namespace scenes {
using namespace illum;
using F = rgb<float>;
inline constexpr int panel = 256;
inline const F background_f{{0.08f, 0.08f, 0.1f}};
inline const glm::mat4 projection = glm::perspective(glm::radians(45.0f), 1.0f, 0.5f, 50.0f);

/// Renders `m` (placed by `model_view`) with renderer configuration R into a float panel.
template <class R>
image<F> mesh_panel(const R& r, const mesh& m, const material<F>& mat, const glm::mat4& model_view) {
    image<F> colour(panel, panel, background_f);
    image<float> depth(panel, panel, 1.0f);
    r.draw({colour.view(), depth.view()}, m, mat, model_view, projection);
    r.resolve({colour.view(), depth.view()});
    return colour;
}

/// The demos' renderer: F colour, Blinn-Phong unless given, clamped, back faces culled, with
/// the execution policy `exec` and fragment policy Fragments.
template <class Interp, class Exec, class Fragments, class Model = blinn_phong, class Lights,
          class Interpolation = perspective_correct>
auto make_renderer(const Lights& lights, Exec exec, Interpolation = {}) {
    renderer<F, Interp, Model, Lights, clamp_overflow, infinite_viewer, exact_math, Interpolation, depth_less, Exec,
             Fragments>
        r(lights, {}, {}, {}, {}, {}, exec);
    r.options().view = {0, 0, panel, panel};
    r.options().cull = cull_mode::back;
    return r;
}

inline auto shading_lights() {
    return std::tuple{ambient_light<F>{F::gray_level(1)}, directional_light<F>{{-0.35f, 0.45f, 1}, F::gray_level(1)}};
}
} // namespace scenes

/// Demo 09, seed items 8-10 on one low-poly sphere: flat (one colour per triangle, OpenGL's last
/// vertex), Gouraud (lit vertices, interpolated colour: the highlight inside a triangle is lost
/// or smeared), Phong shading (interpolated normals, lit pixels: the highlight is back).
template <class Exec = illum::sequential_execution, class Fragments = illum::scalar_fragments>
raster_demo flat_gouraud_phong(Exec exec = {}) {
    using namespace scenes;
    const mesh ball_mesh = uv_sphere(1.55f, 8, 12);
    const material<F> m(F{{0.2f, 0.05f, 0.05f}}, F{{0.75f, 0.2f, 0.15f}}, F::gray_level(0.8f), 60);
    const glm::mat4 mv = glm::rotate(glm::translate(glm::mat4(1), {0, 0, -5}), 0.3f, glm::vec3(1, 0, 0));
    const auto lights = shading_lights();
    return {"09_flat_gouraud_phong.png",
            {mesh_panel(make_renderer<flat_shading<>, Exec, Fragments>(lights, exec), ball_mesh, m, mv),
             mesh_panel(make_renderer<gouraud_shading, Exec, Fragments>(lights, exec), ball_mesh, m, mv),
             mesh_panel(make_renderer<phong_shading, Exec, Fragments>(lights, exec), ball_mesh, m, mv)}};
}

/// Demo 10, seed item 11, polygonal silhouette: a coarse icosphere, the same mesh subdivided
/// only along its silhouette (view dependent), and subdivided everywhere (projected on the
/// sphere).
template <class Exec = illum::sequential_execution, class Fragments = illum::scalar_fragments>
raster_demo silhouette_subdivision(Exec exec = {}) {
    using namespace scenes;
    const mesh coarse = icosphere(1.55f, 1);
    const glm::mat4 mv = glm::translate(glm::mat4(1), {0, 0, -5});
    const glm::vec3 eye_in_object = glm::vec3(glm::inverse(mv) * glm::vec4(0, 0, 0, 1));
    const sphere_projection onto(glm::vec3(0), 1.55f);
    const mesh along_silhouette = subdivide_silhouette(coarse, eye_in_object, 3, onto);
    const mesh everywhere = midpoint_subdivide(coarse, 3, onto);
    const material<F> m(F{{0.05f, 0.12f, 0.2f}}, F{{0.2f, 0.5f, 0.8f}}, F::gray_level(0.5f), 30);
    const auto r = make_renderer<phong_shading, Exec, Fragments>(shading_lights(), exec);
    return {"10_silhouette_coarse_silhouette-only_everywhere.png",
            {mesh_panel(r, coarse, m, mv), mesh_panel(r, along_silhouette, m, mv), mesh_panel(r, everywhere, m, mv)}};
}

/// Demo 11, seed item 11, perspective distortion: a floor of two large triangles under a point
/// light, Phong-shaded. Screen-linear interpolation of position and normal (the textbook's
/// scanline formulas) misplaces the light pool; the seed's remedies: smaller polygons (the same
/// floor as a 16 x 16 grid, still screen-linear), or interpolating in eye space
/// (perspective-correct). The last panel is the exact ray-cast floor.
template <class Exec = illum::sequential_execution, class Fragments = illum::scalar_fragments>
raster_demo perspective_distortion(Exec exec = {}) {
    using namespace scenes;
    const mesh floor = plane_grid(8, 8, 1, 1);
    const mesh fine_floor = plane_grid(8, 8, 16, 16);
    const glm::mat4 mv = glm::rotate(glm::translate(glm::mat4(1), {0, -0.6f, -11}), 0.55f, glm::vec3(1, 0, 0));
    const glm::vec3 light_object(-1.0f, 0.5f, 1.0f); // half a unit above the floor
    const glm::vec3 light_eye = glm::vec3(mv * glm::vec4(light_object, 1));
    const attenuation falloff{0.3f, 0.0f, 1.5f};
    const auto lights =
        std::tuple{ambient_light<F>{F::gray_level(0.8f)}, point_light<F>{light_eye, F::gray_level(1.0f), falloff}};
    const material<F> m(F{{0.3f, 0.3f, 0.3f}}, F{{0.7f, 0.65f, 0.5f}}, F::gray_level(0.5f), 30);
    // the exact reference: the same plane ray-cast in eye space, clipped to the floor's extent
    using D = rgb<double>;
    const D background{{0.08, 0.08, 0.1}};
    const auto lights_d =
        std::tuple{ambient_light<D>{D::gray_level(0.8)}, point_light<D>{light_eye, D::gray_level(1.0), falloff}};
    const material<D> md(D{{0.3, 0.3, 0.3}}, D{{0.7, 0.65, 0.5}}, D::gray_level(0.5), 30);
    const glm::dmat4 to_object = glm::inverse(glm::dmat4(mv));
    struct floor_square {
        plane surface;
        glm::dmat4 to_object;
        std::optional<double> hit(const glm::dvec3& o, const glm::dvec3& d) const {
            const auto t = surface.hit(o, d);
            if (!t) return t;
            const glm::dvec3 q = glm::dvec3(to_object * glm::dvec4(o + *t * d, 1));
            return (std::abs(q.x) <= 4 && std::abs(q.z) <= 4) ? t : std::nullopt;
        }
        glm::dvec3 normal_at(const glm::dvec3& p) const { return surface.normal_at(p); }
    };
    const floor_square exact_floor{
        plane{glm::dvec3(mv * glm::vec4(0, 0, 0, 1)), glm::normalize(glm::dvec3(mv * glm::vec4(0, 1, 0, 0)))},
        to_object};
    image<D> exact(panel, panel, background);
    ray_cast(exact.view(), pinhole_camera{glm::radians(45.0)}, background, clamp_overflow{},
             shaded{exact_floor, make_shader(md, lights_d, blinn_phong{})});
    const auto r_linear = make_renderer<phong_shading, Exec, Fragments>(lights, exec, screen_linear{});
    const auto r_correct = make_renderer<phong_shading, Exec, Fragments>(lights, exec, perspective_correct{});
    return {"11_perspective_linear_linear-fine_correct_exact.png",
            {mesh_panel(r_linear, floor, m, mv), mesh_panel(r_linear, fine_floor, m, mv),
             mesh_panel(r_correct, floor, m, mv)},
            to_rgba8(exact)};
}

/// Demo 12, seed item 11, unrepresentative vertex normals: a cube whose vertex normals average
/// three faces looks like a blob under Gouraud; splitting vertices at creases (here 30 degrees)
/// restores the faces; a sphere keeps its smooth normals under the same rule.
template <class Exec = illum::sequential_execution, class Fragments = illum::scalar_fragments>
raster_demo unrepresentative_normals(Exec exec = {}) {
    using namespace scenes;
    const mesh welded = with_vertex_normals(weld_vertices(cube(1.1f), 1e-4f));
    const mesh creased = split_creases(welded, glm::radians(30.0));
    const glm::mat4 mv = glm::rotate(
        glm::rotate(glm::translate(glm::mat4(1), {0, 0, -5.5f}), 0.6f, glm::vec3(1, 0, 0)), 0.7f, glm::vec3(0, 1, 0));
    const material<F> m(F{{0.2f, 0.15f, 0.05f}}, F{{0.8f, 0.6f, 0.2f}}, F::gray_level(0.4f), 20);
    const auto r = make_renderer<gouraud_shading, Exec, Fragments>(shading_lights(), exec);
    return {"12_normals_averaged_vs_crease-split.png", {mesh_panel(r, welded, m, mv), mesh_panel(r, creased, m, mv)}};
}

/// Every rasterized demo, in gallery order, with execution policy `exec` and fragment policy
/// Fragments.
template <class Exec = illum::sequential_execution, class Fragments = illum::scalar_fragments>
std::vector<raster_demo> raster_demos(Exec exec = {}) {
    std::vector<raster_demo> all;
    all.push_back(flat_gouraud_phong<Exec, Fragments>(exec));
    all.push_back(silhouette_subdivision<Exec, Fragments>(exec));
    all.push_back(perspective_distortion<Exec, Fragments>(exec));
    all.push_back(unrepresentative_normals<Exec, Fragments>(exec));
    return all;
}

} // namespace examples
