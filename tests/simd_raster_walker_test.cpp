// Tests of the SIMD pixel walker (detail/raster_simd.hpp's walk_lanes through simd_fragments):
// spans of every width up to the last column, edges through pixel centres under both fill
// rules, every depth test, viewports, and the scalar fallback for huge triangles, each bit for
// bit against scalar_fragments (built without FMA contraction, as simd_raster_test.cpp).
#include "simd_raster_common.hpp"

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

