// Tests of the SIMD pixel walkers (detail/raster_simd.hpp's walk_lanes through simd_fragments):
// spans of every width up to the last column, edges through pixel centres under both fill
// rules, every depth test, viewports, and the scalar fallback for huge triangles, each bit for
// bit against scalar_fragments (built without FMA contraction, as simd_raster_test.cpp); and
// walk_row_pairs (Gouraud into rgba8 in groups of 8 columns by 2 rows with 16 AVX-512 lanes)
// through rgba8 tile stores and directly against walk_lanes.
#include "simd_raster_common.hpp"

#include <map>

using namespace simd_raster_support;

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
    for (int width : {1, 4, 7, 8, 9, 15, 16, 17, 31, 32, 33}) {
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
    const auto pass = [&]<class PassDepth>(PassDepth, const mesh& m, const material<C>& mat) {
        renderer<C, Interp, blinn_phong, all_lights, clamp_overflow, infinite_viewer, exact_math, ScreenInterp,
                 PassDepth, sequential_execution, Fragments>
            r(lights);
        r.options().view = s.view;
        r.options().rule = s.rule;
        r.draw(target, m, mat, model_view, projection);
    };
    pass(depth_less{}, first, material<C>(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.6f), 24.0f));
    pass(Depth{}, second, material<C>(C::gray_level(0.1f), C{{0.2f, 0.6f, 0.8f}}, C::gray_level(0.9f), 8.0f));
    return f;
}

/// The depth tests under which every walked program and lane count is compared: flat as well
/// as Phong and Gouraud, all three also with 16 fixed lanes and Phong with 8; the other depth tests walk
/// Phong and Gouraud with the native batch. Lane count, program and depth function are
/// independent parts of the walker (the depth test is depth_lanes<Depth>::pass on whole
/// batches), so two depth functions, LESS being the one of every other case in this file,
/// cover the pairs; the fixed-size renderers are the costliest to compile (all 8 depth
/// functions with both widths and both interpolations would be 32 of them).
template <class Depth>
inline constexpr bool fully_walked = std::is_same_v<Depth, depth_less> || std::is_same_v<Depth, depth_lequal>;

/// scalar vs SIMD (the native batch; under fully_walked<Depth> also 16 fixed lanes, and 8 for
/// Phong) for one depth test, setup and interpolator; returns the reference frame.
template <class Depth, class ScreenInterp, class Interp>
frame compare_walk_of(const mesh& first, const mesh& second, const walk_setup& s) {
    INFO((std::is_same_v<Interp, phong_shading> ? "Phong" : std::is_same_v<Interp, gouraud_shading> ? "Gouraud" : "flat"));
    const frame reference = render_walk<Depth, scalar_fragments, ScreenInterp, Interp>(first, second, s);
    CHECK(same_bits(reference, render_walk<Depth, simd_fragments<>, ScreenInterp, Interp>(first, second, s)));
    if constexpr (std::is_same_v<Interp, phong_shading> && fully_walked<Depth>)
        CHECK(same_bits(reference, render_walk<Depth, simd_fragments<stdx::fixed_size_simd<float, 8>>, ScreenInterp,
                                               Interp>(first, second, s)));
    // 16 lanes: the colour walks (Gouraud, flat) take boxes of 4 to 7 columns in half batches
    // (detail::half_batch_t), on any ISA
    if constexpr (fully_walked<Depth>)
        CHECK(same_bits(reference, render_walk<Depth, simd_fragments<stdx::fixed_size_simd<float, 16>>, ScreenInterp,
                                               Interp>(first, second, s)));
    return reference;
}

/// compare_walk_of for the walked programs: Phong (queued fragments) and Gouraud (colour
/// varyings) always, flat (Gouraud's batched program with the triangle's colour) under
/// fully_walked<Depth>; returns Phong's reference frame.
template <class Depth, class ScreenInterp = perspective_correct>
frame compare_walk(const mesh& first, const mesh& second, const walk_setup& s) {
    compare_walk_of<Depth, ScreenInterp, gouraud_shading>(first, second, s);
    if constexpr (fully_walked<Depth>) compare_walk_of<Depth, ScreenInterp, flat_shading<>>(first, second, s);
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
    // (screen_linear changes only the weights, not the depth test: it is compared with
    // depth_less, here in the viewport case and in the span and edge cases)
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
        compare_walk<depth_less, screen_linear>(soup, rects, s); // perspective camera: the weights differ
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


namespace {

/// Triangles whose bounding boxes are 2 to 33 columns wide and 1 to 6 rows tall, corners off
/// and on pixel centres, in both windings' shapes and overlapping (so one draw's own depth
/// tests decide pixels): every box width and height of the rgba8 colour walk's pairs of rows
/// (walk_row_pairs with 16 AVX-512 lanes, odd heights leaving the last pair's second row
/// outside the box) and of its rows of whole and half batches.
mesh small_boxes() {
    mesh m;
    int n = 0;
    for (int width = 2; width <= 33; ++width)
        for (int height = 1; height <= 6; ++height, ++n) {
            const float x0 = 0.5f + float((n * 37) % (walk_width - 36)) + (n % 3 == 0 ? 0.25f : 0.0f);
            const float y0 = 0.5f + float((n * 11) % (walk_height - 8));
            const float z = float(n % 7) / 7.0f - 0.4f;
            const float x1 = x0 + float(width) - (n % 2 ? 0.5f : 0.0f), y1 = y0 + float(height) - 0.5f;
            if (n % 2)
                add_triangle(m, at_pixel(x0, y0, z), at_pixel(x0, y1, -z), at_pixel(x1, y0, 0.2f));
            else
                add_triangle(m, at_pixel(x1, y1, z), at_pixel(x1, y0, 0.1f), at_pixel(x0, y1, -z));
        }
    return m;
}

/// A clearing Gouraud draw of `m` into an rgba8 target (and a depth target when
/// s.with_depth) under Depth, tiled with `tile`-pixel tiles on one thread (each tile drawn in
/// a tile store whose rows are `tile` pixels apart), with fragments F.
template <class Depth, class F, class ScreenInterp = perspective_correct>
std::pair<image<rgba8>, image<float>> render_rgba8_walk(const mesh& m, const walk_setup& s, unsigned tile) {
    renderer<C, gouraud_shading, blinn_phong, all_lights, clamp_overflow, infinite_viewer, exact_math, ScreenInterp,
             Depth, tiled_execution, F>
        r(every_light_kind(), {}, {}, {}, {}, {}, tiled_execution{1, int(tile)});
    r.options().view = s.view;
    r.options().rule = s.rule;
    std::pair<image<rgba8>, image<float>> f{image<rgba8>(walk_width, walk_height, rgba8{1, 2, 3, 4}),
                                            image<float>(walk_width, walk_height, 0.375f)};
    glm::mat4 model_view(1), projection(1);
    if (s.perspective_camera) {
        model_view = glm::translate(glm::mat4(1), glm::vec3(0.05f, 0.02f, -2.2f)) *
                     glm::rotate(glm::mat4(1), 0.6f, glm::vec3(0.3f, 1.0f, 0.1f));
        projection = glm::perspective(glm::radians(60.0f), 2.0f, 0.5f, 10.0f);
    }
    r.draw(render_target<rgba8>{f.first.view(), s.with_depth ? f.second.view() : image_view<float>{}}, m,
           material<C>(C::gray_level(0.1f), C{{0.2f, 0.6f, 0.8f}}, C::gray_level(0.9f), 8.0f), model_view, projection,
           clear_values<C>{C{{0.25f, 0.5f, 0.75f}}, s.clear_depth});
    return f;
}

/// render_rgba8_walk with the native batch against scalar_fragments, byte for byte; returns
/// how many pixels the draw changed from the clear colour.
template <class Depth, class ScreenInterp = perspective_correct>
int compare_rgba8_walk(const mesh& m, const walk_setup& s, unsigned tile) {
    INFO("tile " << tile);
    const auto reference = render_rgba8_walk<Depth, scalar_fragments, ScreenInterp>(m, s, tile);
    const auto lanes = render_rgba8_walk<Depth, simd_fragments<>, ScreenInterp>(m, s, tile);
    const std::size_t n = std::size_t(walk_width) * walk_height;
    CHECK(std::memcmp(reference.first.data(), lanes.first.data(), n * sizeof(rgba8)) == 0);
    CHECK(std::memcmp(reference.second.data(), lanes.second.data(), n * sizeof(float)) == 0);
    const rgba8 clear = encode_rgba8(C{{0.25f, 0.5f, 0.75f}});
    int changed = 0;
    for (std::size_t i = 0; i < n; ++i) changed += !(reference.first.data()[i] == clear);
    return changed;
}

} // namespace

TEST_CASE("SIMD walker: Gouraud into rgba8 tile stores, pairs of rows and rows, every box width and height",
          "[simd_raster][walker][rgba8]") {
    // with 16 AVX-512 lanes boxes of 2 to 32 columns walk in groups of 8 columns by 2 rows
    // where the store's rows are at least 16 pixels apart (tiles of 16 and 64; 128 is the
    // whole target in one tile), in rows of 16 and 8 lanes where they are not (13)
    STATIC_REQUIRE(detail::row_pairs_apply<stdx::fixed_size_simd<float, 16>> == false);
#if defined(__AVX512F__)
    STATIC_REQUIRE(detail::row_pairs_apply<batch_f> == (batch_f::size() == 16));
#else
    STATIC_REQUIRE_FALSE(detail::row_pairs_apply<batch_f>);
#endif
    const mesh boxes = small_boxes(), rects = span_rectangles(), fan = centre_fan(), soup = triangle_soup(31, 70);
    for (const unsigned tile : {16u, 13u, 64u, 128u}) {
        walk_setup s;
        for (edge_rule rule : {edge_rule::top_left, edge_rule::bottom_left}) {
            s.rule = rule;
            INFO("rule " << int(rule));
            s.clear_depth = 1.0f;
            CHECK(compare_rgba8_walk<depth_less>(boxes, s, tile) > 1500);
            CHECK(compare_rgba8_walk<depth_lequal>(rects, s, tile) > 600);
            CHECK(compare_rgba8_walk<depth_always>(fan, s, tile) > 3000);
        }
        s.rule = edge_rule::top_left;
        s.perspective_camera = true;
        s.clear_depth = 0.6f; // the clear depth hides some pixels
        CHECK(compare_rgba8_walk<depth_less>(soup, s, tile) > 500);
        CHECK(compare_rgba8_walk<depth_greater>(soup, s, tile) > 100);
        CHECK(compare_rgba8_walk<depth_less, screen_linear>(soup, s, tile) > 500);
        s.with_depth = false;
        CHECK(compare_rgba8_walk<depth_less>(boxes, s, tile) > 1000);
        s.with_depth = true;
        s.perspective_camera = false;
        s.view = viewport{-20, 9, 120, 50, 0.2f, 0.9f};
        s.clear_depth = 1.0f;
        CHECK(compare_rgba8_walk<depth_lequal>(boxes, s, tile) > 800);
    }
}

namespace {

/// Pixel index -> the weights its passing fragment got, as a walk's chunk receives them.
using fragment_record = std::map<std::ptrdiff_t, std::array<float, 3>>;

/// walk_row_pairs against walk_lanes (rows of 16 lanes) on the same snapped triangles, called
/// directly on a plain target with stale values around every triangle: small random triangles
/// (boxes of 2 to 32 columns, 1 to 9 rows) crossing the edges of scissors narrower than the
/// target, over a patterned depth buffer, with and without depth. Both walks must hand their
/// chunks the same passing pixels with the same weights, write the same depths, and touch
/// nothing outside the box (the scissor's rows and columns included). Returns the triangles
/// compared (0 where the pairs do not apply).
template <class B>
int compare_row_pairs_with_rows() {
    if constexpr (!detail::row_pairs_apply<B>) {
        return 0;
    } else {
        using M = typename B::mask_type;
        constexpr int width = 64, height = 40, lanes = int(B::size());
        std::mt19937 rng(17);
        std::uniform_real_distribution<float> corner_x(-4.0f, 68.0f), corner_y(-4.0f, 44.0f), size_x(0.5f, 33.0f),
            size_y(0.5f, 9.0f), depth(0.0f, 1.0f);
        int compared = 0, outside_scissor = 0, pair_fragments = 0;
        for (int t = 0; t < 3000; ++t) {
            raster_options options;
            options.view = {0, 0, width, height, 0, 1};
            detail::raster_context ctx = detail::make_context(options, width, height);
            ctx.column_begin = t % 5;
            ctx.column_end = width - t % 7;
            ctx.row_begin = t % 4;
            ctx.row_end = height - t % 9;
            const float x = corner_x(rng), y = corner_y(rng), w = size_x(rng), h = size_y(rng);
            const float u = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
            detail::window_vertex v[3] = {{x, y, depth(rng), 1.0f},
                                          {t % 2 ? x + w : x + u * w, y + h, depth(rng), 0.5f},
                                          {t % 3 ? x + w : x + (1 - u) * w, t % 2 ? y : y + h * u, depth(rng), 2.0f}};
            detail::fixed_triangle tri;
            std::int64_t cross;
            if (!detail::snap_triangle(ctx, v, tri, cross)) continue;
            if (tri.column_end - tri.column_begin < 2 || tri.column_end - tri.column_begin > 2 * lanes) continue;
            const detail::triangle_walk walk = detail::make_triangle_walk(ctx, tri, v);
            if (!detail::edges_fit_32(walk, tri, lanes, 1)) continue;
            const bool with_depth = t % 4 != 3;
            image<rgba8> colour_rows(width, height, rgba8{9, 9, 9, 9}), colour_pairs(width, height, rgba8{9, 9, 9, 9});
            image<float> depth_rows(width, height), depth_pairs(width, height);
            for (int py = 0; py < height; ++py)
                for (int px = 0; px < width; ++px)
                    depth_rows(px, py) = depth_pairs(px, py) = 0.2f + 0.15f * float((px * 7 + py * 3) % 5);
            const auto target = [&](image<rgba8>& c, image<float>& d) {
                return render_target<rgba8>{c.view(), with_depth ? d.view() : image_view<float>{}};
            };
            fragment_record rows, pairs;
            const auto record = [](fragment_record& into, std::ptrdiff_t at, const std::array<B, 3>& wt, std::size_t i) {
                into[at] = {wt[0][i], wt[1][i], wt[2][i]};
            };
            const auto walk_both = [&]<bool HasDepth>(std::bool_constant<HasDepth>) {
                detail::walk_lanes<B, depth_less, perspective_correct, HasDepth>(
                    ctx, walk, tri, target(colour_rows, depth_rows),
                    [&](rgba8* p, const M& pass, const std::array<B, 3>& wt, bool) {
                        for (std::size_t i = 0; i < B::size(); ++i)
                            if (pass[i]) record(rows, p + i - colour_rows.data(), wt, i);
                    });
                detail::walk_row_pairs<B, depth_less, perspective_correct, HasDepth>(
                    ctx, walk, tri, target(colour_pairs, depth_pairs),
                    [&](detail::lane_rows<rgba8> p, const M& pass, const std::array<B, 3>& wt, bool) {
                        for (std::size_t i = 0; i < B::size(); ++i)
                            if (pass[i])
                                record(pairs, i < B::size() / 2 ? p.first + i - colour_pairs.data()
                                                                : p.second + (i - B::size() / 2) - colour_pairs.data(),
                                       wt, i);
                    });
            };
            if (with_depth)
                walk_both(std::true_type{});
            else
                walk_both(std::false_type{});
            INFO("triangle " << t << " box " << tri.column_begin << "-" << tri.column_end << " x " << tri.row_begin
                             << "-" << tri.row_end);
            CHECK(rows == pairs);
            CHECK(std::memcmp(depth_rows.data(), depth_pairs.data(), sizeof(float) * width * height) == 0);
            int stray = 0;
            for (const auto& [at, weights] : pairs) {
                const int px = int(at % width), py = int(at / width);
                stray += px < tri.column_begin || px >= tri.column_end || py < tri.row_begin || py >= tri.row_end;
            }
            CHECK(stray == 0);
            // depths outside the box: untouched
            int changed_outside = 0;
            for (int py = 0; py < height; ++py)
                for (int px = 0; px < width; ++px)
                    if (px < tri.column_begin || px >= tri.column_end || py < tri.row_begin || py >= tri.row_end)
                        changed_outside += depth_pairs(px, py) != 0.2f + 0.15f * float((px * 7 + py * 3) % 5);
            CHECK(changed_outside == 0);
            // the walks store no colour themselves (the chunk does)
            CHECK(std::memcmp(colour_pairs.data(), colour_rows.data(), sizeof(rgba8) * width * height) == 0);
            ++compared;
            pair_fragments += int(pairs.size());
            // the triangle reaches past the scissor (a box cut by it: rows and columns beyond
            // are inside the triangle, where a walk without its masks would write)
            outside_scissor += tri.row_end == ctx.row_end || tri.column_end == ctx.column_end;
        }
        CHECK(outside_scissor > 100);
        CHECK(pair_fragments > 20000);
        return compared;
    }
}

} // namespace

TEST_CASE("SIMD walker: pairs of rows hand on exactly the fragments rows of lanes do, inside the box",
          "[simd_raster][walker][rgba8]") {
    const int compared = compare_row_pairs_with_rows<batch_f>();
    if constexpr (detail::row_pairs_apply<batch_f>)
        CHECK(compared > 1500);
    else
        CHECK(compared == 0);
}
