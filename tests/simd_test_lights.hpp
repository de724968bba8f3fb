// The light set the SIMD-against-scalar tests (simd_raster_test, simd_vertex_test) shade with: one light of every kind, so every light template runs on batches.
#pragma once

#include <illum/color.hpp>
#include <illum/light.hpp>

#include <tuple>

namespace illum_test {

using simd_colour = illum::rgb_f;

/// Every light kind: ambient, directional, point (attenuated) and spot.
using all_lights = std::tuple<illum::ambient_light<simd_colour>, illum::directional_light<simd_colour>,
                              illum::point_light<simd_colour>, illum::spot_light<simd_colour>>;

inline all_lights every_light_kind() {
    using C = simd_colour;
    return {illum::ambient_light<C>{C::gray_level(0.1f)}, illum::directional_light<C>{{1, 1, 2}, C{{0.5f, 0.4f, 0.3f}}},
            illum::point_light<C>{{1, 2, 0}, C{{0.4f, 0.5f, 0.6f}}, illum::attenuation{1, 0.1f, 0.02f}},
            illum::spot_light<C>{{0, 0, 1}, {0, 0, -1}, 25.0f, 8.0f, C::gray_level(0.05f), C{{0.9f, 0.8f, 0.2f}},
                                 C{{0.9f, 0.8f, 0.2f}}, illum::attenuation{1, 0, 0.05f}}};
}

} // namespace illum_test
