// The seed's demo gallery: one PNG per demo, written into the folder given on the command
// line (default ./gallery). Demos 01-08 ray-cast true spheres and shade every pixel with the
// illumination equation (the exact reference); demos 09-12 rasterize triangle meshes through
// illum::renderer with the seed's shading models and show the problems of interpolated shading.
#include <illum/analytic.hpp>
#include <illum/illum.hpp>
#include <illum/renderer.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <optional>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "png.hpp"

namespace {
using namespace illum;
using C = rgb<double>;
namespace fs = std::filesystem;

constexpr int panel = 256;
const C background{{0.08, 0.08, 0.1}};
const glm::vec3 key_light{-1.f, 1.f, 1.f}; // toward the light: upper left, in front
const sphere ball{{0, 0, -5}, 1.55};

C grey(double v) { return C::gray_level(v); }

/// One sphere lit by `lights` under `model`, as an 8-bit panel.
template <class Lights, class Model, class Overflow = clamp_overflow>
image<rgba8> sphere_panel(const material<C>& m, const Lights& lights, Model model, Overflow overflow = {},
                          const sphere& s = ball) {
    image<C> img(panel, panel, background);
    ray_cast(img.view(), pinhole_camera{}, background, overflow, shaded{s, make_shader(m, lights, model)});
    return to_rgba8(img);
}

/// The seed's single light: ambient I_a = 1 plus a directional I_p = 1 at upper left.
auto seed_lights() { return std::tuple{ambient_light<C>{grey(1)}, directional_light<C>{key_light, grey(1)}}; }

struct gallery {
    fs::path dir;
    std::vector<std::string> written;
    void save(const std::string& name, const image<rgba8>& img) {
        examples::write_png(dir / name, img);
        written.push_back(name);
    }
};

void several_lights(gallery& g) {
    // Seed item 5: I = I_a k_a + sum_i I_pi [k_d (N.L_i) + k_s (R_i.V)^n], three coloured lights.
    const auto lights = std::tuple{ambient_light<C>{grey(0.3)},
                                   directional_light<C>{{-1, 0.6f, 0.8f}, C{{0.9, 0.15, 0.1}}},
                                   directional_light<C>{{1, 0.6f, 0.8f}, C{{0.1, 0.8, 0.2}}},
                                   point_light<C>{{0, -4, -1}, C{{0.2, 0.3, 1.0}}, attenuation{1, 0, 0.02f}}};
    const auto m = material<C>::coefficients(0.2, 0.6, 0.4, 32);
    const auto one = std::tuple{ambient_light<C>{grey(0.3)}, std::get<1>(lights)};
    const auto two = std::tuple{ambient_light<C>{grey(0.3)}, std::get<1>(lights), std::get<2>(lights)};
    g.save("01_several_lights.png", examples::side_by_side({sphere_panel(m, one, phong{}), sphere_panel(m, two, phong{}),
                                                            sphere_panel(m, lights, phong{})}));
}

void ambient_and_diffuse(gallery& g) {
    // Seed item 3: I = I_a k_a + I_p k_d (N.L), k_a = 0.2, k_d = 0.4, 0.6, 0.8.
    std::vector<image<rgba8>> panels;
    for (double kd : {0.4, 0.6, 0.8})
        panels.push_back(sphere_panel(material<C>::coefficients(0.2, kd, 0, 0), seed_lights(), lambert{}));
    g.save("02_ambient_diffuse_kd_0.4_0.6_0.8.png", examples::side_by_side(panels));
}

void phong_n4(gallery& g) {
    // Seed item 4: k_a 0.2, k_d 0.2, k_s 0.6, n 4.
    g.save("03_phong_ka0.2_kd0.2_ks0.6_n4.png",
           examples::side_by_side({sphere_panel(material<C>::coefficients(0.2, 0.2, 0.6, 4), seed_lights(), phong{})}));
}

void shininess(gallery& g) {
    // Seed item 4: higher n, smaller and sharper highlight.
    std::vector<image<rgba8>> panels;
    for (double n : {4.0, 16.0, 64.0})
        panels.push_back(sphere_panel(material<C>::coefficients(0.2, 0.2, 0.6, n), seed_lights(), phong{}));
    g.save("04_shininess_n_4_16_64.png", examples::side_by_side(panels));
}

void diffuse_vs_phong(gallery& g) {
    const auto m = material<C>::coefficients(0.2, 0.5, 0.5, 16);
    g.save("05_diffuse_vs_phong.png",
           examples::side_by_side({sphere_panel(m, seed_lights(), lambert{}), sphere_panel(m, seed_lights(), phong{})}));
}

void coloured_objects(gallery& g) {
    // Seed item 6: k_a and k_d carry the colour, k_s does not (white highlight).
    std::vector<image<rgba8>> panels;
    for (C colour : {C{{0.8, 0.1, 0.1}}, C{{0.1, 0.7, 0.2}}, C{{0.15, 0.25, 0.85}}, C{{0.85, 0.7, 0.1}}}) {
        const material<C> m(colour * 0.25, colour, grey(0.6), 32);
        panels.push_back(sphere_panel(m, seed_lights(), phong{}));
    }
    g.save("06_coloured_objects.png", examples::side_by_side(panels));
}

void many_materials(gallery& g) {
    // Seed item 13 (glMaterial demo): rows = no ambient, grey ambient, coloured ambient;
    // columns = diffuse only, + specular n 5, + specular n 100, + emission. OpenGL's light model.
    const C diffuse{{0.1, 0.5, 0.8}};
    const C ambients[3] = {grey(0), grey(0.7), C{{0.8, 0.8, 0.2}}};
    const auto lights = std::tuple{ambient_light<C>{grey(0.2)},
                                   directional_light<C>{{1, 1, 1}, grey(0), grey(1), grey(1)}};
    std::vector<image<rgba8>> rows;
    for (const C& ambient : ambients) {
        std::vector<image<rgba8>> cells;
        const material<C> variants[4] = {
            material<C>(ambient, diffuse, grey(0), 0), material<C>(ambient, diffuse, grey(1), 5),
            material<C>(ambient, diffuse, grey(1), 100), material<C>(ambient, diffuse, grey(0), 0, C{{0.3, 0.2, 0.2}})};
        for (const auto& m : variants) cells.push_back(sphere_panel(m, lights, blinn_phong{}));
        rows.push_back(examples::side_by_side(cells));
    }
    g.save("07_many_materials.png", examples::stacked(rows));
}

void overflow_remedies(gallery& g) {
    // Seed item 5: four lights of intensity 1 overflow; clamp, divide by the frame's peak,
    // adjust the material.
    const auto lights = std::tuple{ambient_light<C>{grey(0.5)}, directional_light<C>{{-1, 1, 1}, grey(1)},
                                   directional_light<C>{{1, 1, 1}, grey(1)}, directional_light<C>{{0, -1, 1}, grey(1)},
                                   directional_light<C>{{0, 0, 1}, grey(1)}};
    const material<C> m(C{{0.25, 0.1, 0.1}}, C{{0.9, 0.35, 0.3}}, grey(0.5), 16);
    g.save("08_overflow_clamp_peak_adjust.png",
           examples::side_by_side({sphere_panel(m, lights, phong{}, clamp_overflow{}),
                                   sphere_panel(m, lights, phong{}, divide_by_peak{}),
                                   sphere_panel(adjust_material(m, lights), lights, phong{}, clamp_overflow{})}));
}

// ---------------------------------------------------------------- rasterized demos
using F = rgb<float>;
const F background_f{{0.08f, 0.08f, 0.1f}};
const glm::mat4 projection = glm::perspective(glm::radians(45.0f), 1.0f, 0.5f, 50.0f);

/// Renders `m` (placed by `model_view`) with renderer configuration R into an 8-bit panel.
template <class R>
image<rgba8> mesh_panel(const R& r, const mesh& m, const material<F>& mat, const glm::mat4& model_view) {
    image<F> colour(panel, panel, background_f);
    image<float> depth(panel, panel, 1.0f);
    r.draw({colour.view(), depth.view()}, m, mat, model_view, projection);
    r.resolve({colour.view(), depth.view()});
    return to_rgba8(colour);
}

template <class Interp, class Model = blinn_phong, class Lights, class Interpolation = perspective_correct>
auto make_renderer(const Lights& lights, Interpolation = {}) {
    renderer<F, Interp, Model, Lights, clamp_overflow, infinite_viewer, exact_math, Interpolation> r(lights);
    r.options().view = {0, 0, panel, panel};
    r.options().cull = cull_mode::back;
    return r;
}

auto shading_lights() {
    return std::tuple{ambient_light<F>{F::gray_level(1)}, directional_light<F>{{-0.35f, 0.45f, 1}, F::gray_level(1)}};
}

void flat_gouraud_phong(gallery& g) {
    // Seed items 8-10 on one low-poly sphere: flat (one colour per triangle, OpenGL's last
    // vertex), Gouraud (lit vertices, interpolated colour: the highlight inside a triangle is
    // lost or smeared), Phong shading (interpolated normals, lit pixels: the highlight is back).
    const mesh ball_mesh = uv_sphere(1.55f, 8, 12);
    const material<F> m(F{{0.2f, 0.05f, 0.05f}}, F{{0.75f, 0.2f, 0.15f}}, F::gray_level(0.8f), 60);
    const glm::mat4 mv = glm::rotate(glm::translate(glm::mat4(1), {0, 0, -5}), 0.3f, glm::vec3(1, 0, 0));
    const auto lights = shading_lights();
    g.save("09_flat_gouraud_phong.png",
           examples::side_by_side({mesh_panel(make_renderer<flat_shading<>>(lights), ball_mesh, m, mv),
                                   mesh_panel(make_renderer<gouraud_shading>(lights), ball_mesh, m, mv),
                                   mesh_panel(make_renderer<phong_shading>(lights), ball_mesh, m, mv)}));
}

void silhouette_subdivision(gallery& g) {
    // Seed item 11, polygonal silhouette: a coarse icosphere, the same mesh subdivided only
    // along its silhouette (view dependent), and subdivided everywhere (projected on the sphere).
    const mesh coarse = icosphere(1.55f, 1);
    const glm::mat4 mv = glm::translate(glm::mat4(1), {0, 0, -5});
    const glm::vec3 eye_in_object = glm::vec3(glm::inverse(mv) * glm::vec4(0, 0, 0, 1));
    const sphere_projection onto(glm::vec3(0), 1.55f);
    const mesh along_silhouette = subdivide_silhouette(coarse, eye_in_object, 3, onto);
    const mesh everywhere = midpoint_subdivide(coarse, 3, onto);
    const material<F> m(F{{0.05f, 0.12f, 0.2f}}, F{{0.2f, 0.5f, 0.8f}}, F::gray_level(0.5f), 30);
    const auto r = make_renderer<phong_shading>(shading_lights());
    g.save("10_silhouette_coarse_silhouette-only_everywhere.png",
           examples::side_by_side({mesh_panel(r, coarse, m, mv), mesh_panel(r, along_silhouette, m, mv),
                                   mesh_panel(r, everywhere, m, mv)}));
}

void perspective_distortion(gallery& g) {
    // Seed item 11, perspective distortion: a floor of two large triangles under a point light,
    // Phong-shaded. Screen-linear interpolation of position and normal (the textbook's scanline
    // formulas) misplaces the light pool; the seed's remedies: smaller polygons (the same
    // floor as a 16 x 16 grid, still screen-linear), or interpolating in eye space
    // (perspective-correct). The last panel is the exact ray-cast floor.
    const mesh floor = plane_grid(8, 8, 1, 1);
    const mesh fine_floor = plane_grid(8, 8, 16, 16);
    const glm::mat4 mv = glm::rotate(glm::translate(glm::mat4(1), {0, -0.6f, -11}), 0.55f, glm::vec3(1, 0, 0));
    const glm::vec3 light_object(-1.0f, 0.5f, 1.0f); // half a unit above the floor
    const glm::vec3 light_eye = glm::vec3(mv * glm::vec4(light_object, 1));
    const attenuation falloff{0.3f, 0.0f, 1.5f};
    const auto lights = std::tuple{ambient_light<F>{F::gray_level(0.8f)}, point_light<F>{light_eye, F::gray_level(1.0f), falloff}};
    const material<F> m(F{{0.3f, 0.3f, 0.3f}}, F{{0.7f, 0.65f, 0.5f}}, F::gray_level(0.5f), 30);
    // the exact reference: the same plane ray-cast in eye space, clipped to the floor's extent
    using D = rgb<double>;
    const auto lights_d = std::tuple{ambient_light<D>{D::gray_level(0.8)}, point_light<D>{light_eye, D::gray_level(1.0), falloff}};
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
    const floor_square exact_floor{plane{glm::dvec3(mv * glm::vec4(0, 0, 0, 1)), glm::normalize(glm::dvec3(mv * glm::vec4(0, 1, 0, 0)))},
                                   to_object};
    image<D> exact(panel, panel, background);
    ray_cast(exact.view(), pinhole_camera{glm::radians(45.0)}, background, clamp_overflow{},
             shaded{exact_floor, make_shader(md, lights_d, blinn_phong{})});
    auto r_linear = make_renderer<phong_shading>(lights, screen_linear{});
    auto r_correct = make_renderer<phong_shading>(lights, perspective_correct{});
    g.save("11_perspective_linear_linear-fine_correct_exact.png",
           examples::side_by_side({mesh_panel(r_linear, floor, m, mv), mesh_panel(r_linear, fine_floor, m, mv),
                                   mesh_panel(r_correct, floor, m, mv), to_rgba8(exact)}));
}

void unrepresentative_normals(gallery& g) {
    // Seed item 11, unrepresentative vertex normals: a cube whose vertex normals average three
    // faces looks like a blob under Gouraud; splitting vertices at creases (here 30 degrees)
    // restores the faces; a sphere keeps its smooth normals under the same rule.
    const mesh welded = with_vertex_normals(weld_vertices(cube(1.1f), 1e-4f));
    const mesh creased = split_creases(welded, glm::radians(30.0));
    const glm::mat4 mv = glm::rotate(glm::rotate(glm::translate(glm::mat4(1), {0, 0, -5.5f}), 0.6f, glm::vec3(1, 0, 0)),
                                     0.7f, glm::vec3(0, 1, 0));
    const material<F> m(F{{0.2f, 0.15f, 0.05f}}, F{{0.8f, 0.6f, 0.2f}}, F::gray_level(0.4f), 20);
    const auto r = make_renderer<gouraud_shading>(shading_lights());
    g.save("12_normals_averaged_vs_crease-split.png",
           examples::side_by_side({mesh_panel(r, welded, m, mv), mesh_panel(r, creased, m, mv)}));
}
} // namespace

int main(int argc, char** argv) {
    gallery g{argc > 1 ? fs::path(argv[1]) : fs::path("gallery"), {}};
    fs::create_directories(g.dir);
    several_lights(g);
    ambient_and_diffuse(g);
    phong_n4(g);
    shininess(g);
    diffuse_vs_phong(g);
    coloured_objects(g);
    many_materials(g);
    overflow_remedies(g);
    flat_gouraud_phong(g);
    silhouette_subdivision(g);
    perspective_distortion(g);
    unrepresentative_normals(g);
    std::printf("gallery: wrote %zu images into %s\n", g.written.size(), fs::absolute(g.dir).string().c_str());
    for (const auto& name : g.written) std::printf("  %s\n", name.c_str());
    return 0;
}
