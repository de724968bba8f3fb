// The seed's demo gallery: one PNG per demo, written into the folder given on the command
// line (default ./gallery). Demos 01-08 ray-cast true spheres and shade every pixel with the
// illumination equation (the exact reference); demos 09-12 (gallery_scenes.hpp) rasterize
// triangle meshes through illum::renderer with the seed's shading models and show the problems
// of interpolated shading.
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

#include "gallery_scenes.hpp"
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
    for (const examples::raster_demo& demo : examples::raster_demos()) {
        std::vector<image<rgba8>> panels;
        for (const auto& p : demo.panels) panels.push_back(to_rgba8(p));
        if (demo.exact) panels.push_back(*demo.exact);
        g.save(demo.name, examples::side_by_side(panels));
    }
    std::printf("gallery: wrote %zu images into %s\n", g.written.size(), fs::absolute(g.dir).string().c_str());
    for (const auto& name : g.written) std::printf("  %s\n", name.c_str());
    return 0;
}
