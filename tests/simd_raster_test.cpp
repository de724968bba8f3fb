// Tests of simd_raster.hpp: simd_fragments renders the same images as scalar_fragments (bit-identical; built without FMA contraction) for every interpolator, light kind, viewer, math policy, depth and cull mode, sequentially and tiled.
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

namespace {

using C = rgb_f;

using illum_test::all_lights;
using illum_test::every_light_kind;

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
    // With AVX-512, BMI2 and 16 native lanes store_rgb_lanes packs r, g, b into pixels; elsewhere
    // it declines (returns false) and writes nothing, and colour_batch_fill stores lane by lane.
    const batch_f r([](auto i) { return float(i) + 0.25f; }), g([](auto i) { return float(i) * 2.0f; }),
        b([](auto i) { return -float(i); });
    for (const unsigned keep : {0xffffu, 0x0001u, 0x8000u, 0xa5c3u, 0x7ffeu}) {
        C pixels[18];
        for (C& p : pixels) p = C::gray_level(99.0f);
        batch_f::mask_type pass(false);
        for (std::size_t i = 0; i < batch_f::size(); ++i) pass[i] = (keep >> i) & 1u;
        const bool stored = detail::store_rgb_lanes(&pixels[1], r, g, b, pass);
#if defined(__AVX512F__) && defined(__BMI2__)
        CHECK(stored == (batch_f::size() == 16));
#endif
        INFO("keep " << keep);
        CHECK(pixels[0] == C::gray_level(99.0f)); // neighbours untouched
        CHECK(pixels[17] == C::gray_level(99.0f));
        for (std::size_t i = 0; i < 16; ++i) {
            const bool written = stored && i < batch_f::size() && ((keep >> i) & 1u);
            const C expected = written ? C{{float(i) + 0.25f, float(i) * 2.0f, -float(i)}} : C::gray_level(99.0f);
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

namespace {

constexpr int walk_width = 128, walk_height = 64; // powers of two: pixel -> NDC is exact in float

/// A window-space point (pixels, x right, y down from the top of the target) at depth z in
/// NDC, for clip w = 1 (identity matrices).
glm::vec3 at_pixel(float x, float y, float z) {
    return {x / (walk_width / 2.0f) - 1.0f, 1.0f - y / (walk_height / 2.0f), z};
}

/// Appends a triangle (normals tilted differently at each corner, so the varyings vary).
void add_triangle(mesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    for (const glm::vec3& p : {a, b, c}) {
        m.positions.push_back(p);
        m.normals.push_back(glm::normalize(glm::vec3(p.x * 0.7f, p.y * 0.5f - 0.2f, 1.0f)));
        m.indices.push_back(std::uint32_t(m.positions.size() - 1));
    }
}

/// Axis-aligned rectangles (two triangles each, sharing the diagonal) with edges at pixel
/// centres or between them, widths 1 .. 2 * 16 + 3 columns (shorter than, equal to and
/// longer than every lane count used here), on rows of their own; the last group ends at
/// the target's last column (x = width and x = width - 0.5, a centre), with depth sloping
/// across each rectangle.
mesh span_rectangles() {
    mesh m;
    float y = 0.5f;
    for (int width = 1; width <= 35 && y + 2 < walk_height; ++width, y += 1.5f) {
        const float x0 = (width % 3 == 0) ? 0.5f : 3.25f + float(width % 5); // centre-aligned or not
        const float x1 = x0 + float(width);
        const float y1 = y + (width % 2 ? 1.0f : 1.5f);
        add_triangle(m, at_pixel(x0, y, -0.5f), at_pixel(x0, y1, -0.5f), at_pixel(x1, y, 0.5f));
        add_triangle(m, at_pixel(x1, y, 0.5f), at_pixel(x0, y1, -0.5f), at_pixel(x1, y1, 0.5f));
    }
    for (int width : {1, 4, 7, 8, 9, 15, 16, 17, 33}) {
        for (float right : {float(walk_width), float(walk_width) - 0.5f}) {
            const float y0 = float(walk_height) - 8.0f + (right == float(walk_width) ? 0.0f : 4.0f);
            const float x0 = right - float(width);
            add_triangle(m, at_pixel(x0, y0, 0.3f), at_pixel(x0, y0 + 3, 0.3f), at_pixel(right, y0, -0.3f));
            add_triangle(m, at_pixel(right, y0, -0.3f), at_pixel(x0, y0 + 3, 0.3f), at_pixel(right, y0 + 3, -0.3f));
        }
    }
    return m;
}

/// A fan of triangles around a centre with every vertex on a pixel centre: shared edges of
/// every slope (horizontal, vertical, diagonal, shallow, steep) pass through pixel centres,
/// so each fill rule decides which triangle owns them.
mesh centre_fan() {
    mesh m;
    const float cx = 60.5f, cy = 30.5f;
    const float ring[][2] = {{40, 0},  {40, 12}, {40, 25}, {25, 25}, {0, 25},  {-13, 25}, {-40, 25}, {-40, 3},
                             {-40, -25}, {-7, -25}, {0, -25}, {22, -25}, {40, -25}, {40, -9}};
    const std::size_t n = std::size(ring);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& p = ring[i];
        const auto& q = ring[(i + 1) % n];
        add_triangle(m, at_pixel(cx, cy, 0.1f), at_pixel(cx + p[0], cy + p[1], -0.4f),
                     at_pixel(cx + q[0], cy + q[1], 0.6f));
    }
    return m;
}

/// A triangle far larger than the target (corners ~3000 pixels out): its edge values exceed
/// 32 bits, so the walker must fall back to the scalar walk, and small triangles on it.
mesh huge_and_small() {
    mesh m;
    add_triangle(m, at_pixel(-3000, -2000, 0.2f), at_pixel(-2000, 3000, 0.2f), at_pixel(3500, 30, 0.2f));
    for (int i = 0; i < 12; ++i)
        add_triangle(m, at_pixel(5.0f + 9.5f * float(i), 5.0f + 4.0f * float(i), -0.5f),
                     at_pixel(2.5f + 9.5f * float(i), 20.0f + 3.0f * float(i), 0.5f),
                     at_pixel(25.0f + 9.5f * float(i), 12.0f + 3.5f * float(i), 0.0f));
    return m;
}

/// What one walker test varies.
struct walk_setup {
    viewport view{0, 0, walk_width, walk_height, 0, 1};
    edge_rule rule = edge_rule::top_left;
    bool with_depth = true;
    float clear_depth = 0.5f;
    bool perspective_camera = false; // else identity matrices (w = 1 everywhere)
};

/// Draws `first` with depth_less (setting the depth buffer up), then `second` with Depth and
/// another material, both with Fragments.
template <class Depth, class Fragments, class ScreenInterp = perspective_correct, class Interp = phong_shading>
frame render_walk(const mesh& first, const mesh& second, const walk_setup& s) {
    const all_lights lights = every_light_kind();
    frame f{image<C>(walk_width, walk_height, C{{0.25f, 0.5f, 0.75f}}), image<float>(walk_width, walk_height, s.clear_depth)};
    const render_target<C> target{f.colour.view(), s.with_depth ? f.depth.view() : image_view<float>{}};
    glm::mat4 model_view(1), projection(1);
    if (s.perspective_camera) {
        model_view = glm::translate(glm::mat4(1), glm::vec3(0.05f, 0.02f, -2.2f)) *
                     glm::rotate(glm::mat4(1), 0.6f, glm::vec3(0.3f, 1.0f, 0.1f));
        projection = glm::perspective(glm::radians(60.0f), 2.0f, 0.5f, 10.0f);
    }
    renderer<C, Interp, blinn_phong, all_lights, clamp_overflow, infinite_viewer, exact_math, ScreenInterp,
             depth_less, sequential_execution, Fragments>
        setup(lights);
    setup.options().view = s.view;
    setup.options().rule = s.rule;
    setup.draw(target, first, material<C>(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.6f), 24.0f),
               model_view, projection);
    renderer<C, Interp, blinn_phong, all_lights, clamp_overflow, infinite_viewer, exact_math, ScreenInterp,
             Depth, sequential_execution, Fragments>
        r(lights);
    r.options().view = s.view;
    r.options().rule = s.rule;
    r.draw(target, second, material<C>(C::gray_level(0.1f), C{{0.2f, 0.6f, 0.8f}}, C::gray_level(0.9f), 8.0f),
           model_view, projection);
    return f;
}

/// scalar vs SIMD (native batch; for Phong also 8 and 16 fixed lanes) for one depth test,
/// setup and interpolator; returns the reference frame.
template <class Depth, class ScreenInterp, class Interp>
frame compare_walk_of(const mesh& first, const mesh& second, const walk_setup& s) {
    INFO((std::is_same_v<Interp, phong_shading> ? "Phong" : std::is_same_v<Interp, gouraud_shading> ? "Gouraud" : "flat"));
    const frame reference = render_walk<Depth, scalar_fragments, ScreenInterp, Interp>(first, second, s);
    CHECK(same_bits(reference, render_walk<Depth, simd_fragments<>, ScreenInterp, Interp>(first, second, s)));
    if constexpr (std::is_same_v<Interp, phong_shading>) { // the fixed batches once (compile time)
        CHECK(same_bits(reference, render_walk<Depth, simd_fragments<stdx::fixed_size_simd<float, 8>>, ScreenInterp,
                                               Interp>(first, second, s)));
        CHECK(same_bits(reference, render_walk<Depth, simd_fragments<stdx::fixed_size_simd<float, 16>>, ScreenInterp,
                                               Interp>(first, second, s)));
    }
    return reference;
}

/// compare_walk_of for the three walked programs: Phong (queued fragments), Gouraud and flat
/// (colour varyings); returns Phong's reference frame.
template <class Depth, class ScreenInterp = perspective_correct>
frame compare_walk(const mesh& first, const mesh& second, const walk_setup& s) {
    compare_walk_of<Depth, ScreenInterp, gouraud_shading>(first, second, s);
    compare_walk_of<Depth, ScreenInterp, flat_shading<>>(first, second, s);
    return compare_walk_of<Depth, ScreenInterp, phong_shading>(first, second, s);
}

/// Pixels whose colour differs between two frames.
int differing_pixels(const frame& a, const frame& b) {
    int n = 0;
    for (int y = 0; y < a.colour.height(); ++y)
        for (int x = 0; x < a.colour.width(); ++x) n += !(a.colour.view().row(y)[x] == b.colour.view().row(y)[x]);
    return n;
}

} // namespace

TEST_CASE("SIMD walker: spans shorter than, equal to and longer than a batch, up to the last column",
          "[simd_raster][walker]") {
    const mesh rects = span_rectangles();
    for (edge_rule rule : {edge_rule::top_left, edge_rule::bottom_left}) {
        INFO("rule " << int(rule));
        walk_setup s;
        s.rule = rule;
        s.clear_depth = 1.0f;
        const frame reference = compare_walk<depth_less>(mesh{}, rects, s);
        REQUIRE(changed_pixels(reference) > 600);
        // the last column is drawn (a comparison that never reaches it proves nothing)
        int last_column = 0;
        for (int y = 0; y < walk_height; ++y)
            last_column += !(reference.colour.view().row(y)[walk_width - 1] == C{{0.25f, 0.5f, 0.75f}});
        CHECK(last_column >= 3);
        s.with_depth = false;
        compare_walk<depth_less>(mesh{}, rects, s);
        compare_walk<depth_less, screen_linear>(mesh{}, rects, s);
    }
}

TEST_CASE("SIMD walker: edges through pixel centres under both fill rules", "[simd_raster][walker]") {
    const mesh fan = centre_fan();
    walk_setup s;
    s.clear_depth = 1.0f;
    const frame top_left = compare_walk<depth_always>(mesh{}, fan, s);
    s.rule = edge_rule::bottom_left;
    const frame bottom_left = compare_walk<depth_always>(mesh{}, fan, s);
    // the rules give different owners to the horizontal edges through centres: the images
    // differ, so both were really exercised
    CHECK(differing_pixels(top_left, bottom_left) > 0);
    s.with_depth = false;
    compare_walk<depth_less>(mesh{}, fan, s);
    s.rule = edge_rule::top_left;
    compare_walk<depth_less, screen_linear>(mesh{}, fan, s);
}

TEMPLATE_TEST_CASE("SIMD walker: every depth test, over a depth buffer set by overlapping triangles",
                   "[simd_raster][walker]", depth_never, depth_less, depth_equal, depth_lequal, depth_greater,
                   depth_notequal, depth_gequal, depth_always) {
    // the first pass (depth LESS) writes depths; the second pass draws overlapping
    // triangles (several fragments per pixel within one queue) under the tested function;
    // drawing the same soup twice makes EQUAL pass where the depths match
    const mesh soup = triangle_soup(11, 60);
    const mesh other = triangle_soup(12, 60);
    walk_setup s;
    s.perspective_camera = true;
    const frame same = compare_walk<TestType>(soup, soup, s);
    REQUIRE(changed_pixels(same) > 500);
    // the second pass changes pixels (except with NEVER): the tested function really ran
    // (EQUAL where the same soup is drawn again, the others with the second soup)
    const frame first_only = render_walk<depth_never, scalar_fragments>(soup, soup, s);
    const frame different = compare_walk<TestType>(soup, other, s);
    if constexpr (std::is_same_v<TestType, depth_equal>)
        CHECK(differing_pixels(first_only, same) > 100);
    else if constexpr (!std::is_same_v<TestType, depth_never>)
        CHECK(differing_pixels(first_only, different) > 100);
    compare_walk<TestType, screen_linear>(soup, other, s);
    s.clear_depth = 1.0f;
    compare_walk<TestType>(mesh{}, other, s);
}

TEST_CASE("SIMD walker: viewports smaller than the target, no depth target", "[simd_raster][walker]") {
    const mesh soup = triangle_soup(21, 80);
    const mesh rects = span_rectangles();
    for (const viewport v : {viewport{7, 5, 77, 41, 0, 1}, viewport{-20, 9, 120, 50, 0.2f, 0.9f},
                             viewport{50, -10, 78, 70, 1, 0}}) {
        INFO("viewport " << v.x << " " << v.y << " " << v.width << " " << v.height);
        walk_setup s;
        s.view = v;
        s.perspective_camera = true;
        REQUIRE(changed_pixels(compare_walk<depth_less>(soup, soup, s)) > 300);
        compare_walk<depth_greater>(soup, rects, s);
        s.with_depth = false;
        compare_walk<depth_less>(soup, rects, s);
        s.perspective_camera = false;
        compare_walk<depth_lequal>(rects, rects, s);
    }
}

TEST_CASE("SIMD walker: triangles too large for 32-bit lanes fall back to the scalar walk",
          "[simd_raster][walker]") {
    const mesh m = huge_and_small();
    walk_setup s;
    s.clear_depth = 1.0f;
    const frame reference = compare_walk<depth_less>(mesh{}, m, s);
    CHECK(changed_pixels(reference) == walk_width * walk_height); // the huge one covers everything
    s.with_depth = false;
    compare_walk<depth_always>(mesh{}, m, s);
    s.perspective_camera = true;
    s.with_depth = true;
    compare_walk<depth_lequal>(m, m, s);
}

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
