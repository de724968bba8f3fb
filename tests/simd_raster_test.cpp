// Tests of simd_raster.hpp: simd_fragments renders the same images as scalar_fragments (bit-identical; built without FMA contraction) for every interpolator, light kind, viewer, math policy, depth and cull mode, sequentially and tiled.
#include <illum/execution.hpp>
#include <illum/fast_math.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

using namespace illum;
namespace stdx = std::experimental;

namespace {

using C = rgb_f;

/// Every light kind: ambient, directional, point (attenuated) and spot.
using all_lights = std::tuple<ambient_light<C>, directional_light<C>, point_light<C>, spot_light<C>>;
all_lights every_light_kind() {
    return {ambient_light<C>{C::gray_level(0.1f)}, directional_light<C>{{1, 1, 2}, C{{0.5f, 0.4f, 0.3f}}},
            point_light<C>{{1, 2, 0}, C{{0.4f, 0.5f, 0.6f}}, attenuation{1, 0.1f, 0.02f}},
            spot_light<C>{{0, 0, 1}, {0, 0, -1}, 25.0f, 8.0f, C::gray_level(0.05f), C{{0.9f, 0.8f, 0.2f}},
                          C{{0.9f, 0.8f, 0.2f}}, attenuation{1, 0, 0.05f}}};
}

/// Lights given as runtime ranges (the shape bench/peer.hpp uses): one loop per light type.
using range_lights = std::tuple<ambient_light<C>, std::vector<directional_light<C>>, std::vector<point_light<C>>>;
range_lights lights_in_ranges() {
    return {ambient_light<C>{C::gray_level(0.2f)},
            {directional_light<C>{{1, 1, 1}, C::gray_level(0.35f)}, directional_light<C>{{-1, 0.5f, 0.6f}, C{{0.3f, 0.1f, 0.1f}}}},
            {point_light<C>{{2, 2, 0}, C{{0.5f, 0.5f, 0.4f}}, attenuation{1, 0, 0.05f}},
             point_light<C>{{-3, -1, -1}, C{{0.3f, 0.4f, 0.5f}}, attenuation{1, 0, 0.05f}}}};
}

/// Overlapping random triangles of both windings, some crossing the near plane (clipping
/// path), some with zero normals at a vertex (the interpolated normal can vanish).
mesh triangle_soup(unsigned seed, int count) {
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

template <class Interp, class Fragments, class Lights, class ViewerT = infinite_viewer, class Math = exact_math,
          class Exec = sequential_execution, class ScreenInterp = perspective_correct>
frame render(const Lights& lights, const mesh& m, bool with_depth, cull_mode cull, Exec exec = {}, Math math = {},
             ViewerT viewer = {}) {
    const int width = 101, height = 67;
    renderer<C, Interp, blinn_phong, Lights, clamp_overflow, ViewerT, Math, ScreenInterp, depth_less, Exec, Fragments>
        r(lights, {}, viewer, math, {}, {}, exec);
    r.options().view = {0, 0, width, height};
    r.options().cull = cull;
    frame f{image<C>(width, height, C{{0.25f, 0.5f, 0.75f}}), image<float>(width, height, 1.0f)};
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(width) / float(height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.6f), 24.0f);
    r.draw({f.colour.view(), with_depth ? f.depth.view() : image_view<float>{}}, m, mat, model_view, projection);
    return f;
}

bool same_bits(const frame& a, const frame& b) {
    const std::size_t n = std::size_t(a.colour.width()) * std::size_t(a.colour.height());
    return std::memcmp(a.colour.data(), b.colour.data(), sizeof(C) * n) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), sizeof(float) * n) == 0;
}

int changed_pixels(const frame& f) {
    int n = 0;
    f.colour.view().for_each([&](const C& c) { n += !(c == C{{0.25f, 0.5f, 0.75f}}); });
    return n;
}

/// scalar vs SIMD (native batch and an 8-lane fixed-size batch) for one configuration, over
/// meshes x depth on/off x cull none/back, sequential and tiled.
template <class Interp, class Lights, class ViewerT = infinite_viewer, class Math = exact_math,
          class ScreenInterp = perspective_correct>
void compare_paths(const Lights& lights, Math math = {}, ViewerT viewer = {}) {
    const std::vector<mesh> meshes = {uv_sphere(1.f, 10, 16), triangle_soup(5, 80)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi)
        for (bool with_depth : {false, true})
            for (cull_mode cull : {cull_mode::none, cull_mode::back}) {
                INFO("mesh " << mi << " depth " << with_depth << " cull " << int(cull));
                const frame reference = render<Interp, scalar_fragments, Lights, ViewerT, Math, sequential_execution,
                                               ScreenInterp>(lights, meshes[mi], with_depth, cull, {}, math, viewer);
                REQUIRE(changed_pixels(reference) > 500); // a comparison of blank images proves nothing
                CHECK(same_bits(reference, render<Interp, simd_fragments<>, Lights, ViewerT, Math,
                                                  sequential_execution, ScreenInterp>(lights, meshes[mi], with_depth,
                                                                                      cull, {}, math, viewer)));
                CHECK(same_bits(reference, render<Interp, simd_fragments<stdx::fixed_size_simd<float, 8>>, Lights,
                                                  ViewerT, Math, sequential_execution, ScreenInterp>(
                                               lights, meshes[mi], with_depth, cull, {}, math, viewer)));
                for (unsigned threads : {2u, 3u})
                    CHECK(same_bits(reference, render<Interp, simd_fragments<>, Lights, ViewerT, Math,
                                                      tiled_execution, ScreenInterp>(
                                                   lights, meshes[mi], with_depth, cull, tiled_execution{threads, 16},
                                                   math, viewer)));
            }
}

} // namespace

TEST_CASE("simd_fragments runs Phong in batches and leaves other interpolators scalar", "[simd_raster]") {
    using S = shader_for_t<C, all_lights, blinn_phong, infinite_viewer, exact_math>;
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<phong_shading, S>,
                                  detail::batched_phong_program<S, batch_f>>);
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<gouraud_shading, S>, interpolator_program<gouraud_shading, S>>);
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<flat_shading<>, S>, interpolator_program<flat_shading<>, S>>);
    using SD = shader_for_t<rgb_d, std::tuple<ambient_light<rgb_d>>, blinn_phong, infinite_viewer, exact_math>;
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<phong_shading, SD>, interpolator_program<phong_shading, SD>>);
    STATIC_REQUIRE(simd_fragments<>::lanes == batch_f::size());
    STATIC_REQUIRE(simd_fragments<stdx::fixed_size_simd<float, 8>>::lanes == 8);
    STATIC_REQUIRE(FragmentPolicy<simd_fragments<>> && FragmentPolicy<scalar_fragments>);
    STATIC_REQUIRE(!FragmentPolicy<int>);
}

TEST_CASE("SIMD Phong equals scalar Phong: every light kind", "[simd_raster]") {
    compare_paths<phong_shading>(every_light_kind());
}
TEST_CASE("SIMD Phong equals scalar Phong: lights in runtime ranges", "[simd_raster]") {
    compare_paths<phong_shading>(lights_in_ranges());
}
TEST_CASE("SIMD Phong equals scalar Phong: local viewer", "[simd_raster]") {
    compare_paths<phong_shading>(every_light_kind(), exact_math{}, local_viewer{{0, 0, 0}});
}
TEST_CASE("SIMD Phong equals scalar Phong: screen-linear interpolation", "[simd_raster]") {
    compare_paths<phong_shading, all_lights, infinite_viewer, exact_math, screen_linear>(every_light_kind());
}
TEST_CASE("SIMD Phong equals scalar Phong: fast math policies", "[simd_raster][fast_math]") {
    compare_paths<phong_shading>(every_light_kind(), fast_pow_math{});
    compare_paths<phong_shading>(every_light_kind(), rsqrt_newton_math{});
    compare_paths<phong_shading>(every_light_kind(), no_renormalize_math{});
}
TEST_CASE("SIMD fragments equal scalar fragments: Gouraud and flat", "[simd_raster]") {
    compare_paths<gouraud_shading>(every_light_kind());
    compare_paths<flat_shading<>>(every_light_kind());
    compare_paths<flat_shading<flat_normal::face_normal>>(every_light_kind());
}

TEST_CASE("the fragment queue stores in push order and flushes partial batches", "[simd_raster]") {
    // Two fragments for the same pixel: the later one's colour must win, as with immediate
    // stores. Normal (0, 0, 2) renormalises to +z; (0, 0, 0) gives only the constant term.
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(0.25f)}, directional_light<C>{{0, 0, 1}, C::gray_level(0.5f)}};
    const auto shader = make_shader(material<C>::coefficients(1, 1, 0, 1), lights, blinn_phong{});
    using S = std::remove_const_t<decltype(shader)>;
    detail::phong_fragment_queue<S, batch_f> queue;
    C pixel[2] = {C::zero(), C::zero()};
    queue.point[0] = {{0, 0, -1}, {0, 0, 2}};
    queue.destination[0] = &pixel[0];
    queue.point[1] = {{0, 0, -1}, {0, 0, 0}};
    queue.destination[1] = &pixel[0];
    queue.point[2] = {{0, 0, -1}, {0, 0, 2}};
    queue.destination[2] = &pixel[1];
    queue.count = 3;
    queue.flush(shader, keep_hdr{});
    CHECK(queue.count == 0);
    CHECK(pixel[0] == C::gray_level(0.25f));        // k_a I_a only: the second fragment's
    CHECK(pixel[1] == C::gray_level(0.25f + 0.5f)); // + k_d I_p (N.L = 1)
    queue.flush(shader, keep_hdr{}); // empty: nothing happens
    CHECK(pixel[1] == C::gray_level(0.75f));
}
