// Tests of simd_raster.hpp: simd_fragments renders the same images as scalar_fragments (bit-identical; built without FMA contraction) for every interpolator, light kind, viewer, math policy, depth and cull mode, sequentially and tiled.
#include "simd_raster_common.hpp"

#include <bit>
#include <cstdint>
#include <limits>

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

// ---------------------------------------------------------------- rgba8 tile stores
// A clearing draw into rgba8 pixels draws each tile encoded (as_pixel): Gouraud and flat
// lanes encode in lanes (encode_rgba8_lanes) and store by store_rgba8_lanes, Phong's queue
// encodes a shading batch in lanes. Both must give encode_rgba8's bytes exactly.

namespace {
/// Channel values where to_unorm8 turns: NaN, infinities, signed zeros, the rounding
/// thresholds k/255 +- half a step and +- one ulp around them, 1 and above.
std::vector<float> unorm8_edges() {
    std::vector<float> v = {std::nanf(""), -std::nanf(""), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), 0.0f, -0.0f, 1e-30f, -1e-30f,
                            1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(1.0f, 2.0f), 2.5f, -3.0f,
                            std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min()};
    for (int k = 0; k < 256; ++k) {
        const float t = (float(k) + 0.5f) / 255.0f;
        v.insert(v.end(), {t, std::nextafter(t, 0.0f), std::nextafter(t, 1.0f), float(k) / 255.0f});
    }
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> any(-0.25f, 1.25f);
    for (int i = 0; i < 64 || v.size() % 64 != 0; ++i) v.push_back(any(rng));
    return v;
}

/// encode_rgba8_lanes of colours of type Col (channels from `edges`, rotated per channel so
/// every pairing occurs) against encode_rgba8, lane by lane.
template <class Col>
void check_lane_encoding(const std::vector<float>& edges) {
    constexpr std::size_t n = Col::channels, lanes = batch_f::size();
    const std::size_t count = edges.size();
    int wrong = 0;
    for (std::size_t first = 0; first < count; first += lanes) {
        batch_f c[n];
        Col colour[lanes];
        for (std::size_t ch = 0; ch < n; ++ch)
            for (std::size_t i = 0; i < lanes; ++i) colour[i][ch] = edges[(first + i + 7 * ch) % count];
        for (std::size_t ch = 0; ch < n; ++ch) c[ch] = batch_f([&](auto i) { return colour[i][ch]; });
        const auto words = detail::encode_rgba8_lanes(c);
        for (std::size_t i = 0; i < lanes; ++i) {
            rgba8 got;
            const std::int32_t w = words[i];
            std::memcpy(&got, &w, sizeof got);
            wrong += !(got == encode_rgba8(colour[i]));
        }
    }
    CHECK(wrong == 0);
}
} // namespace

TEST_CASE("rgba8 lanes encode exactly as encode_rgba8: every rounding edge, NaN and infinities", "[simd_raster][rgba8]") {
    const std::vector<float> edges = unorm8_edges();
    check_lane_encoding<rgb_f>(edges);
    check_lane_encoding<gray_f>(edges);                       // replicated
    check_lane_encoding<basic_color<float, 2>>(edges);        // two bands, no alpha: the first replicated
    check_lane_encoding<basic_color<float, 5>>(edges);        // spectra: the first three bands
    STATIC_REQUIRE_FALSE(detail::rgba8_lanes_apply<rgba_f, keep_hdr, batch_f>); // alpha: per pixel
    STATIC_REQUIRE_FALSE(detail::rgba8_lanes_apply<rgb_d, keep_hdr, batch_f>);
    STATIC_REQUIRE(detail::rgba8_lanes_apply<rgb_f, clamp_overflow, batch_f>);
}

TEMPLATE_TEST_CASE("the lane depth clamp is for_each_fragment's: below, above, at the bounds, signed zeros, NaN kept",
                   "[simd_raster]", batch_f, batch8, (stdx::fixed_size_simd<float, 5>)) {
    using B = TestType;
    constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<float> z{-inf, -1.f, -0.f, 0.f, 1e-30f, 0.25f, 0.5f, 0.75f, 1.f, 1.5f, inf, nan, -1e-45f, 0.9999999f};
    // ranges as raster.hpp's context makes them (lo <= hi): glDepthRange(0, 1), a narrow one,
    // one collapsed to a point, and one from -0
    const float ranges[][2] = {{0.f, 1.f}, {0.25f, 0.75f}, {0.5f, 0.5f}, {-0.f, 0.5f}};
    int wrong = 0;
    for (const auto& r : ranges)
        for (std::size_t first = 0; first < z.size(); ++first) {
            const B lanes([&](auto i) { return z[(first + i) % z.size()]; });
            const B got = detail::clamp_depth_lanes(lanes, B(r[0]), B(r[1]));
            for (std::size_t i = 0; i < B::size(); ++i) {
                const float v = z[(first + i) % z.size()];
                const float want = v < r[0] ? r[0] : (v > r[1] ? r[1] : v); // raster.hpp's scalar clamp
                wrong += std::bit_cast<std::uint32_t>(float(got[i])) != std::bit_cast<std::uint32_t>(want);
            }
        }
    CHECK(wrong == 0);
}

TEST_CASE("the rgba8 lane store writes exactly the passing lanes", "[simd_raster][rgba8]") {
    const auto words = stdx::rebind_simd_t<std::int32_t, batch_f>([](auto i) { return std::int32_t(0x01020300 + int(i)); });
    for (const bool whole : {false, true})
        for (const unsigned keep : {0xffffu, 0x0001u, 0x8000u, 0x0080u, 0x00ffu, 0xa5c3u, 0x7ffeu, 0x0000u}) {
            INFO("keep " << keep << " whole " << whole);
            rgba8 pixels[18];
            for (std::size_t i = 0; i < 18; ++i) pixels[i] = rgba8{std::uint8_t(200 + i), 7, 8, 9};
            batch_f::mask_type pass(false);
            for (std::size_t i = 0; i < batch_f::size(); ++i) pass[i] = (keep >> i) & 1u;
            detail::store_rgba8_lanes<batch_f>(&pixels[1], words, pass, whole);
            CHECK(pixels[0] == (rgba8{200, 7, 8, 9})); // neighbours untouched
            CHECK(pixels[17] == (rgba8{217, 7, 8, 9}));
            for (std::size_t i = 0; i < 16; ++i) {
                const bool written = i < batch_f::size() && ((keep >> i) & 1u);
                const rgba8 expected = written ? rgba8{std::uint8_t(i), 3, 2, 1} : rgba8{std::uint8_t(201 + i), 7, 8, 9};
                CHECK(pixels[1 + i] == expected);
            }
        }
}

namespace {
/// store_rgba8_lanes of lane_rows with batch B (walk_row_pairs' groups: with 16 AVX-512 lanes,
/// 8 columns of a row, then the same columns of the next row), every pixel of three rows
/// checked; returns whether it applies to B.
template <class B>
bool check_two_row_store() {
    if constexpr (detail::row_pairs_apply<B>) {
        const auto words = stdx::rebind_simd_t<std::int32_t, B>([](auto i) { return std::int32_t(0x01020300 + int(i)); });
        constexpr int stride = 20;
        for (const unsigned keep : {0xffffu, 0x0001u, 0x8000u, 0x0100u, 0x00ffu, 0xff00u, 0xa5c3u, 0x0000u}) {
            INFO("keep " << keep);
            rgba8 pixels[3 * stride];
            for (int i = 0; i < 3 * stride; ++i) pixels[i] = rgba8{std::uint8_t(i), 7, 8, 9};
            typename B::mask_type pass(false);
            for (std::size_t i = 0; i < B::size(); ++i) pass[i] = (keep >> i) & 1u;
            // the group's first pixels at column 1 of rows 0 and 1
            detail::store_rgba8_lanes<B>(detail::lane_rows<rgba8>{&pixels[1], &pixels[stride + 1]}, words, pass, false);
            for (int i = 0; i < 3 * stride; ++i) {
                const int row = i / stride, column = i % stride - 1; // column in the group
                const int lane = row < 2 && column >= 0 && column < 8 ? row * 8 + column : -1;
                const bool written = lane >= 0 && ((keep >> lane) & 1u);
                const rgba8 expected = written ? rgba8{std::uint8_t(lane), 3, 2, 1} : rgba8{std::uint8_t(i), 7, 8, 9};
                CHECK(pixels[i] == expected);
            }
        }
        return true;
    } else {
        return false;
    }
}
} // namespace

TEST_CASE("the rgba8 lane store in two rows writes exactly the passing lanes of each row", "[simd_raster][rgba8]") {
    // the pairs apply exactly to 16 native AVX-512 lanes
#if defined(__AVX512F__)
    CHECK(check_two_row_store<batch_f>() == (batch_f::size() == 16));
#else
    CHECK_FALSE(check_two_row_store<batch_f>());
#endif
    CHECK_FALSE(check_two_row_store<stdx::fixed_size_simd<float, 16>>());
}

namespace {
constexpr int rgba8_width = 97, rgba8_height = 61;

/// A clearing draw of a bright scene (channels above 1; the clear colour has channels below 0
/// and above 1) by renderer r into `target`.
template <class R, class P>
void draw_bright(const R& r, const render_target<P>& target, const mesh& m) {
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection =
        glm::perspective(glm::radians(50.0f), float(rgba8_width) / float(rgba8_height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.5f), C{{1.6f, 0.9f, 0.3f}}, C::gray_level(1.5f), 12.0f);
    r.draw(target, m, mat, model_view, projection, clear_values<C>{C{{0.25f, -0.5f, 1.75f}}, 1.0f});
}

template <class Interp, class F, class O, class Exec>
auto bright_renderer(O overflow, Exec exec) {
    renderer<C, Interp, blinn_phong, all_lights, O, infinite_viewer, exact_math, perspective_correct, depth_less,
             Exec, F>
        r(every_light_kind(), {}, {}, {}, overflow, {}, exec);
    r.options().view = {0, 0, rgba8_width, rgba8_height};
    r.options().cull = cull_mode::back;
    return r;
}

/// draw_bright tiled into rgba8 pixels with fragments F against encode_rgba8 of the same draw
/// with scalar fragments, sequential, into rgb_f (and the same depths), over stale targets.
template <class Interp, class F, class O>
void compare_rgba8(O overflow) {
    const std::vector<mesh> meshes = {uv_sphere(1.f, 14, 22), triangle_soup(9, 70)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        frame reference{image<C>(rgba8_width, rgba8_height, C::gray_level(-7.0f)),
                        image<float>(rgba8_width, rgba8_height, 0.125f)};
        draw_bright(bright_renderer<Interp, scalar_fragments>(overflow, sequential_execution{}),
                    render_target<C>{reference.colour.view(), reference.depth.view()}, meshes[mi]);
        // the encoding saturates: shaded channels above 1 (HDR), clear channels below 0 and above 1
        int above = 0, shaded = 0;
        reference.colour.view().for_each([&](const C& c) {
            above += c[0] > 1.0f;
            shaded += !(c == C{{0.25f, -0.5f, 1.75f}});
        });
        REQUIRE(shaded > 500);
        if constexpr (std::is_same_v<O, keep_hdr>) CHECK(above > 50);
        for (const tiled_execution exec : {tiled_execution{1, 16}, tiled_execution{2, 13}, tiled_execution{2, 96}}) {
            INFO("mesh " << mi << " threads " << exec.thread_count() << " tile " << exec.tile_size());
            image<rgba8> colour(rgba8_width, rgba8_height, rgba8{1, 2, 3, 4});
            image<float> depth(rgba8_width, rgba8_height, 0.125f);
            draw_bright(bright_renderer<Interp, F>(overflow, exec), render_target<rgba8>{colour.view(), depth.view()},
                        meshes[mi]);
            int wrong = 0;
            for (int y = 0; y < rgba8_height; ++y)
                for (int x = 0; x < rgba8_width; ++x) wrong += !(colour(x, y) == encode_rgba8(reference.colour(x, y)));
            CHECK(wrong == 0);
            CHECK(std::memcmp(depth.data(), reference.depth.data(), sizeof(float) * rgba8_width * rgba8_height) == 0);
        }
    }
}
} // namespace

TEST_CASE("clearing draws into rgba8 pixels encode in the tile store exactly as encode_rgba8", "[simd_raster][rgba8]") {
    // colour lanes (Gouraud, provoking-vertex flat), per-lane fragments (face-normal flat), the
    // Phong queue one batch and two batches a call; HDR and clamped colours
    compare_rgba8<gouraud_shading, simd_fragments<>>(keep_hdr{});
    compare_rgba8<gouraud_shading, simd_fragments<>>(clamp_overflow{0.6f});
    compare_rgba8<flat_shading<>, simd_fragments<>>(keep_hdr{});
    compare_rgba8<flat_shading<flat_normal::face_normal>, simd_fragments<>>(clamp_overflow{0.6f});
    compare_rgba8<phong_shading, simd_fragments<>>(keep_hdr{});
    compare_rgba8<phong_shading, simd_fragments<batch_f, 2>>(clamp_overflow{0.6f});
    compare_rgba8<gouraud_shading, scalar_fragments>(keep_hdr{});
    // 16 lanes on any ISA: boxes of 4 to 7 columns walked and encoded in half batches
    compare_rgba8<gouraud_shading, simd_fragments<stdx::fixed_size_simd<float, 16>>>(keep_hdr{});
    compare_rgba8<flat_shading<>, simd_fragments<stdx::fixed_size_simd<float, 16>>>(clamp_overflow{0.6f});
}
