// Shared by simd_raster_test.cpp (scalar vs SIMD paths, overflow stores, the fragment queue) and
// simd_raster_walker_test.cpp (the SIMD pixel walker): one test executable in two translation
// units, so a parallel build compiles the halves at once.
#pragma once
#include <illum/execution.hpp>
#include <illum/fast_math.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

#include <catch2/catch.hpp>

#include "simd_test_lights.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

using namespace illum;
namespace stdx = std::experimental;

namespace simd_raster_support {

using C = rgb_f;

using illum_test::all_lights;
using illum_test::every_light_kind;

/// Lights given as runtime ranges (the shape bench/peer.hpp uses): one loop per light type.
using range_lights = std::tuple<ambient_light<C>, std::vector<directional_light<C>>, std::vector<point_light<C>>>;
inline range_lights lights_in_ranges() {
    return {ambient_light<C>{C::gray_level(0.2f)},
            {directional_light<C>{{1, 1, 1}, C::gray_level(0.35f)}, directional_light<C>{{-1, 0.5f, 0.6f}, C{{0.3f, 0.1f, 0.1f}}}},
            {point_light<C>{{2, 2, 0}, C{{0.5f, 0.5f, 0.4f}}, attenuation{1, 0, 0.05f}},
             point_light<C>{{-3, -1, -1}, C{{0.3f, 0.4f, 0.5f}}, attenuation{1, 0, 0.05f}}}};
}

/// Overlapping random triangles of both windings, some crossing the near plane (clipping
/// path), some with zero normals at a vertex (the interpolated normal can vanish).
inline mesh triangle_soup(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xy(-2.5f, 2.5f), z(-1.5f, 2.9f), unit(-1, 1);
    mesh m;
    for (int t = 0; t < count; ++t)
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back({xy(rng), xy(rng), z(rng)});
            const glm::vec3 n{unit(rng), unit(rng), unit(rng) + 1.5f};
            m.normals.push_back(t % 11 == 0 && k == 1 ? glm::vec3(0) : glm::normalize(n));
            m.indices.push_back(std::uint32_t(m.positions.size() - 1));
        }
    return m;
}

struct frame {
    image<C> colour;
    image<float> depth;
};

/// One frame of the test scene. With `clearing`, a clearing draw over a target of stale values
/// (the clear values are the plain draw's starting values, so the frames must be the same);
/// tiled, its workers draw in their tile stores, where whole batches are rewritten past a span.
template <class Interp, class Fragments, class Lights, class ViewerT = infinite_viewer, class Math = exact_math,
          class Exec = sequential_execution, class ScreenInterp = perspective_correct>
frame render(const Lights& lights, const mesh& m, bool with_depth, cull_mode cull, Exec exec = {}, Math math = {},
             ViewerT viewer = {}, bool clearing = false) {
    const int width = 101, height = 67;
    renderer<C, Interp, blinn_phong, Lights, clamp_overflow, ViewerT, Math, ScreenInterp, depth_less, Exec, Fragments>
        r(lights, {}, viewer, math, {}, {}, exec);
    r.options().view = {0, 0, width, height};
    r.options().cull = cull;
    const C background{{0.25f, 0.5f, 0.75f}};
    frame f{image<C>(width, height, clearing ? C::gray_level(-7.0f) : background),
            image<float>(width, height, clearing && with_depth ? 0.125f : 1.0f)};
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(width) / float(height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.6f), 24.0f);
    const render_target<C> target{f.colour.view(), with_depth ? f.depth.view() : image_view<float>{}};
    if (clearing)
        r.draw(target, m, mat, model_view, projection, clear_values<C>{background, 1.0f});
    else
        r.draw(target, m, mat, model_view, projection);
    return f;
}

inline bool same_bits(const frame& a, const frame& b) {
    const std::size_t n = std::size_t(a.colour.width()) * std::size_t(a.colour.height());
    return std::memcmp(a.colour.data(), b.colour.data(), sizeof(C) * n) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), sizeof(float) * n) == 0;
}

inline int changed_pixels(const frame& f) {
    int n = 0;
    f.colour.view().for_each([&](const C& c) { n += !(c == C{{0.25f, 0.5f, 0.75f}}); });
    return n;
}

} // namespace simd_raster_support
