// Tests of simd_raster.hpp: simd_fragments renders the same images as scalar_fragments (bit-identical; built without FMA contraction) for every interpolator, light kind, viewer, math policy, depth and cull mode, sequentially and tiled.
#include "simd_raster_common.hpp"

using namespace simd_raster_support;

namespace {

/// An 8-lane batch: fixed-size at the default ISA (SSE2), the AVX2 native batch in a -march=native
/// build on an AVX2 machine, and on an AVX-512 one the 256-bit ABI, which takes store_rgb_lanes'
/// AVX2 stores there too.
using batch8 = stdx::simd<float, stdx::simd_abi::deduce_t<float, 8>>;

/// Whether compare_paths also draws with batch8: for the default lights, viewer, math and
/// interpolation only (every interpolator), since the lane count is independent of those
/// choices and batch8 is, at the default ISA, a fixed-size batch, the costliest renderer to
/// compile; the other configurations are compared with the native batch, sequential and tiled.
template <class Lights, class ViewerT, class Math, class ScreenInterp>
inline constexpr bool with_batch8 = std::is_same_v<Lights, all_lights> && std::is_same_v<ViewerT, infinite_viewer> &&
                                    std::is_same_v<Math, exact_math> && std::is_same_v<ScreenInterp, perspective_correct>;

/// scalar vs SIMD (native batch, and batch8 where with_batch8) for one configuration, over
/// meshes x depth on/off x cull none/back, sequential and tiled, and tiled clearing draws (drawn
/// in the workers' tile stores, whose batches are written whole past a span's end).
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
                if constexpr (with_batch8<Lights, ViewerT, Math, ScreenInterp>)
                    CHECK(same_bits(reference, render<Interp, simd_fragments<batch8>, Lights, ViewerT, Math,
                                                      sequential_execution, ScreenInterp>(lights, meshes[mi], with_depth,
                                                                                          cull, {}, math, viewer)));
                // Phong fragments shaded two native batches a call (batch_pair), sequential and
                // in tile stores
                if constexpr (std::is_same_v<Interp, phong_shading> && with_batch8<Lights, ViewerT, Math, ScreenInterp>) {
                    using interleaved = simd_fragments<batch_f, 2>;
                    CHECK(same_bits(reference, render<Interp, interleaved, Lights, ViewerT, Math, sequential_execution,
                                                      ScreenInterp>(lights, meshes[mi], with_depth, cull, {}, math, viewer)));
                    CHECK(same_bits(reference, render<Interp, interleaved, Lights, ViewerT, Math, tiled_execution,
                                                      ScreenInterp>(lights, meshes[mi], with_depth, cull,
                                                                    tiled_execution{2, 13}, math, viewer, true)));
                }
                for (unsigned threads : {2u, 3u})
                    CHECK(same_bits(reference, render<Interp, simd_fragments<>, Lights, ViewerT, Math,
                                                      tiled_execution, ScreenInterp>(
                                                   lights, meshes[mi], with_depth, cull, tiled_execution{threads, 16},
                                                   math, viewer)));
                // tiles of 13 and 16: rows of a store that are not a multiple of the lanes
                for (const tiled_execution exec : {tiled_execution{2, 13}, tiled_execution{1, 16}}) {
                    INFO("clearing draw, tile " << exec.tile_size());
                    CHECK(same_bits(reference, render<Interp, simd_fragments<>, Lights, ViewerT, Math,
                                                      tiled_execution, ScreenInterp>(lights, meshes[mi], with_depth,
                                                                                     cull, exec, math, viewer, true)));
                    if constexpr (with_batch8<Lights, ViewerT, Math, ScreenInterp>)
                        CHECK(same_bits(reference, render<Interp, simd_fragments<batch8>, Lights, ViewerT, Math,
                                                          tiled_execution, ScreenInterp>(
                                                       lights, meshes[mi], with_depth, cull, exec, math, viewer, true)));
                }
            }
}

} // namespace

TEST_CASE("simd_fragments batches Phong and colour-varying interpolators, and leaves the others scalar",
          "[simd_raster]") {
    using S = shader_for_t<C, all_lights, blinn_phong, infinite_viewer, exact_math>;
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<phong_shading, S>,
                                  detail::batched_phong_program<S, batch_f>>);
    // colour varyings (Gouraud, flat at a provoking vertex) walk in batches; flat with the face
    // normal carries a surface point and stays scalar
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<gouraud_shading, S>,
                                  detail::batched_colour_program<gouraud_shading, S, batch_f>>);
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<flat_shading<>, S>,
                                  detail::batched_colour_program<flat_shading<>, S, batch_f>>);
    STATIC_REQUIRE(std::is_same_v<simd_fragments<>::program<flat_shading<flat_normal::face_normal>, S>,
                                  interpolator_program<flat_shading<flat_normal::face_normal>, S>>);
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

namespace {
/// Gouraud or flat on a sphere and a soup, a bright material (channels well above 1), with
/// overflow policy O, fragments F: the colour lanes' overflow maps and stores. The lights and
/// the rest of the configuration are compare_paths' (fewer renderer instantiations).
template <class Interp, class F, class O>
frame render_overflow(const mesh& m, O overflow) {
    const int width = 97, height = 61;
    renderer<C, Interp, blinn_phong, all_lights, O, infinite_viewer, exact_math, perspective_correct, depth_less,
             sequential_execution, F>
        r(every_light_kind(), {}, {}, {}, overflow, {}, {});
    r.options().view = {0, 0, width, height};
    r.options().cull = cull_mode::back;
    frame f{image<C>(width, height, C{{0.25f, 0.5f, 0.75f}}), image<float>(width, height, 1.0f)};
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(width) / float(height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(4.0f), C{{5.0f, 4.0f, 3.0f}}, C::gray_level(3.0f), 12.0f);
    r.draw({f.colour.view(), f.depth.view()}, m, mat, model_view, projection);
    return f;
}

template <class Interp, class O>
void compare_overflow(O overflow, float above) {
    const std::vector<mesh> meshes = {uv_sphere(1.f, 14, 22), triangle_soup(9, 70)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        INFO("mesh " << mi);
        const frame reference = render_overflow<Interp, scalar_fragments>(meshes[mi], overflow);
        REQUIRE(changed_pixels(reference) > 500);
        // the policy is exercised: channels reach `above` (beyond 1 for HDR, the clamp level otherwise)
        float top = 0;
        reference.colour.view().for_each([&](const C& c) { top = std::max({top, c[0], c[1], c[2]}); });
        CHECK(top >= above);
        // the native batch: 16 lanes with AVX-512 take the lane store (other batches and tiling
        // are compared by the cases above)
        CHECK(same_bits(reference, render_overflow<Interp, simd_fragments<>>(meshes[mi], overflow)));
    }
}
} // namespace

TEST_CASE("SIMD colour fragments store what the scalar path stores under every overflow policy",
          "[simd_raster][overflow]") {
    // the lane maps of each policy with Gouraud; flat's triangle colour (not interpolated) with
    // the clamp
    compare_overflow<gouraud_shading>(keep_hdr{}, 2.0f);
    compare_overflow<gouraud_shading>(clamp_overflow{0.6f}, 0.6f);
    compare_overflow<flat_shading<>>(clamp_overflow{0.6f}, 0.6f);
    compare_overflow<gouraud_shading>(divide_by_peak{}, 2.0f);
}

TEST_CASE("the RGB lane store writes exactly the passing lanes, interleaved", "[simd_raster]") {
    // With AVX-512, BMI2 and 16 native lanes store_rgb_lanes packs r, g, b into pixels, with AVX2
    // and 8 native lanes it interleaves them (stored whole when all lanes pass, or, when `whole`
    // allows, after a blend with the pixels' own values); elsewhere it declines (returns false)
    // and writes nothing, and colour_batch_fill stores lane by lane. Either way the pixels of
    // lanes that fail keep their values, whole or not.
    const batch_f r([](auto i) { return float(i) + 0.25f; }), g([](auto i) { return float(i) * 2.0f; }),
        b([](auto i) { return -float(i); });
    // the channels stored directly, and interleaved first (flat shading's one colour a triangle)
    const auto interleaved = detail::interleave_rgb(r, g, b);
    for (const bool pre : {false, true})
    for (const bool whole : {false, true})
        for (const unsigned keep : {0xffffu, 0x0001u, 0x8000u, 0x0080u, 0x00ffu, 0xa5c3u, 0x7ffeu, 0x0000u}) {
            C pixels[18];
            for (std::size_t i = 0; i < 18; ++i) pixels[i] = C::gray_level(99.0f + float(i));
            batch_f::mask_type pass(false);
            for (std::size_t i = 0; i < batch_f::size(); ++i) pass[i] = (keep >> i) & 1u;
            const bool stored = pre ? detail::store_rgb_lanes(&pixels[1], interleaved, pass, whole)
                                    : detail::store_rgb_lanes(&pixels[1], r, g, b, pass, whole);
#if defined(__AVX512F__) && defined(__BMI2__)
            CHECK(stored == (batch_f::size() == 16));
#elif defined(__AVX2__)
            CHECK(stored == (batch_f::size() == 8));
#endif
            INFO("keep " << keep << " whole " << whole << " interleaved first " << pre);
            CHECK(pixels[0] == C::gray_level(99.0f)); // neighbours untouched
            CHECK(pixels[17] == C::gray_level(116.0f));
            for (std::size_t i = 0; i < 16; ++i) {
                const bool written = stored && i < batch_f::size() && ((keep >> i) & 1u);
                const C expected =
                    written ? C{{float(i) + 0.25f, float(i) * 2.0f, -float(i)}} : C::gray_level(100.0f + float(i));
                CHECK(pixels[1 + i] == expected);
            }
        }
}

TEST_CASE("the fragment queue stores in push order and flushes partial batches", "[simd_raster]") {
    // Two fragments for the same pixel: the later one's colour must win, as with immediate
    // stores. Normal (0, 0, 2) renormalises to +z; (0, 0, 0) gives only the constant term.
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(0.25f)}, directional_light<C>{{0, 0, 1}, C::gray_level(0.5f)}};
    const auto shader = make_shader(material<C>::coefficients(1, 1, 0, 1), lights, blinn_phong{});
    using S = std::remove_const_t<decltype(shader)>;
    detail::phong_fragment_queue<S, batch_f> queue;
    C pixel[2] = {C::zero(), C::zero()};
    queue.push(&pixel[0], {{0, 0, -1}, {0, 0, 2}});
    queue.push(&pixel[0], {{0, 0, -1}, {0, 0, 0}});
    queue.push(&pixel[1], {{0, 0, -1}, {0, 0, 2}});
    REQUIRE(queue.count == 3);
    queue.flush(shader, keep_hdr{});
    CHECK(queue.count == 0);
    CHECK(pixel[0] == C::gray_level(0.25f));        // k_a I_a only: the second fragment's
    CHECK(pixel[1] == C::gray_level(0.25f + 0.5f)); // + k_d I_p (N.L = 1)
    queue.flush(shader, keep_hdr{}); // empty: nothing happens
    CHECK(pixel[1] == C::gray_level(0.75f));
}

// ---------------------------------------------------------------- the SIMD span walker
// phong_batch_fill walks row spans a batch of columns at a time (detail/raster_simd.hpp): the
// cases below aim at what a wrong walker would get wrong (partial and full batches, the last
// column of the target, fill-rule edges, every depth test, overlapping fragments, scissors,
// no depth target, screen-linear weights, triangles too large for 32-bit lanes). Each image
// (colour and depth) is compared bit for bit with scalar_fragments.

TEST_CASE("the fragment queue shades more than a batch in push order", "[simd_raster]") {
    // 2 * lanes + 3 fragments through push and shade_batch as the fill does, the pixel k % 5
    // written by fragment k: each pixel keeps its last fragment's colour, a flat ambient +
    // diffuse shade with N.L = z-component of the unit normal (0, sin, cos).
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(0.25f)}, directional_light<C>{{0, 0, 1}, C::gray_level(0.5f)}};
    const auto shader = make_shader(material<C>::coefficients(1, 1, 0, 1), lights, blinn_phong{});
    using S = std::remove_const_t<decltype(shader)>;
    detail::phong_fragment_queue<S, batch_f> queue;
    C pixel[5] = {};
    const std::size_t total = 2 * batch_f::size() + 3;
    std::size_t last_of[5] = {};
    for (std::size_t k = 0; k < total; ++k) {
        const float angle = 0.1f * float(k);
        queue.push(&pixel[k % 5], {{0, 0, -1}, {0, std::sin(angle), std::cos(angle)}});
        last_of[k % 5] = k;
        if (queue.count == queue.lanes) queue.shade_batch(shader, keep_hdr{});
    }
    queue.flush(shader, keep_hdr{});
    CHECK(queue.count == 0);
    for (int p = 0; p < 5; ++p) {
        const float angle = 0.1f * float(last_of[p]);
        const float n_dot_l = std::cos(angle); // the normal is unit up to rounding
        CHECK(pixel[p].c[0] == Approx(0.25f + 0.5f * (n_dot_l > 0 ? n_dot_l : 0.0f)).margin(1e-5));
    }
}

TEST_CASE("SIMD batches of an odd lane count (5) equal the scalar path: Phong, Gouraud, flat", "[simd_raster]") {
    using five = simd_fragments<stdx::fixed_size_simd<float, 5>>;
    const std::vector<mesh> meshes = {uv_sphere(1.f, 10, 16), triangle_soup(5, 80)};
    for (const mesh& m : meshes) {
        const auto lights = every_light_kind();
        const frame phong = render<phong_shading, scalar_fragments>(lights, m, true, cull_mode::back);
        REQUIRE(changed_pixels(phong) > 500);
        CHECK(same_bits(phong, render<phong_shading, five>(lights, m, true, cull_mode::back)));
        CHECK(same_bits(render<gouraud_shading, scalar_fragments>(lights, m, true, cull_mode::none),
                        render<gouraud_shading, five>(lights, m, true, cull_mode::none)));
        CHECK(same_bits(render<flat_shading<>, scalar_fragments>(lights, m, false, cull_mode::back),
                        render<flat_shading<>, five>(lights, m, false, cull_mode::back)));
    }
}
