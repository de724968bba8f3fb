// libFuzzer target: shades byte-decoded scenes with every built-in model and viewer in float and
// double, and aborts when a colour breaks the oracle (NaN, Inf under a finite bound, negative,
// above the analytic bound, wrong alpha, clamped value outside [0,1]).
#include <cstddef>
#include <cstdint>
#include <span>
#include <tuple>
#include <vector>

#include <illum/color.hpp>
#include <illum/illumination.hpp>
#include <illum/overflow.hpp>
#include <illum/reflection.hpp>

#include "scene_from_bytes.hpp"

namespace {

using namespace illum;

template <Colour C, class Model, class ViewerT>
void shade_all(const fuzz::fuzz_scene<C>& scene, const std::vector<long double>& bound, Model model,
               ViewerT viewer, const char* where) {
    // The lights as a tuple of runtime spans (one per light type), the form a renderer uses.
    const auto lights = std::tuple{std::span(scene.ambient_lights), std::span(scene.directional_lights),
                                   std::span(scene.point_lights), std::span(scene.spot_lights)};
    const auto shade = make_shader(scene.surface, lights, model, viewer);
    std::vector<C> pixels;
    for (std::size_t i = 0; i < scene.positions.size(); ++i) {
        const C hdr = shade(scene.positions[i], scene.normals[i]);
        const C clamped = clamp_overflow{}.map(hdr);
        fuzz::check_shaded(hdr, clamped, bound, scene.surface, where);
        const lit_color<C> parts = shade.shade_parts(scene.positions[i], scene.normals[i]);
        fuzz::check_shaded(parts.primary, clamp_overflow{}.map(parts.primary), bound, scene.surface, where);
        pixels.push_back(hdr);
    }
    // divide_by_peak over the shaded pixels: every lit channel ends in [0, 1].
    const divide_by_peak policy{};
    for (C& p : pixels) p = policy.map(p);
    policy.resolve(image_view<C>(pixels.data(), int(pixels.size()), 1));
    for (const C& p : pixels)
        for (std::size_t i = 0; i < C::lit_channels; ++i)
            if (!(p[i] >= 0 && p[i] <= 1)) fuzz::violation("divide_by_peak output outside [0,1]", where, i, double(p[i]), 1);
}

template <Colour C>
void run(fuzz::byte_source& in) {
    const fuzz::fuzz_scene<C> scene = fuzz::scene_from_bytes<C>(in);
    const auto bound = fuzz::intensity_bound(scene);
    const infinite_viewer far{scene.view_direction};
    const local_viewer near{scene.eye};
    shade_all(scene, bound, lambert{}, far, "lambert/infinite");
    shade_all(scene, bound, phong{}, far, "phong/infinite");
    shade_all(scene, bound, phong{}, near, "phong/local");
    shade_all(scene, bound, blinn_phong{}, far, "blinn_phong/infinite");
    shade_all(scene, bound, blinn_phong{}, near, "blinn_phong/local");
    shade_all(scene, bound, emissive{}, far, "emissive/infinite");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    fuzz::byte_source in(data + 1, size - 1);
    switch (data[0] & 3u) {
    case 0: run<rgb<float>>(in); break;
    case 1: run<rgb<double>>(in); break;
    case 2: run<rgba<float>>(in); break;
    default: run<gray<double>>(in); break;
    }
    return 0;
}
