// Tests of raster.hpp: fill rule, watertightness, clipping, robustness, depth, culling, interpolation.
#include <illum/raster.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

using namespace illum;

namespace {

/// Counts fragments per pixel. The varying is the vertex's window position (pixels, y up), so
/// the interpolated value at a pixel centre identifies the pixel (w = 1: exact to rounding).
struct counting_program {
    using varying = glm::vec2;
    using triangle_state = int;
    using colour_type = gray_f;
    image<int>* counts;
    int* setups;
    std::vector<bool>* facing = nullptr;

    int setup(const primitive<varying>& p) const {
        ++*setups;
        if (facing) facing->push_back(p.front_facing);
        return 0;
    }
    gray_f fragment(int, const varying& window) const {
        const int x = int(std::floor(window.x)), y = int(std::floor(window.y));
        if (x >= 0 && y >= 0 && x < counts->width() && y < counts->height()) ++(*counts)(x, counts->height() - 1 - y);
        return gray_f{{1.0f}};
    }
};

/// Writes the interpolated varying as the colour (keep_hdr keeps it unchanged).
struct value_program {
    using varying = rgb_f;
    using triangle_state = int;
    using colour_type = rgb_f;
    int setup(const primitive<varying>&) const { return 0; }
    rgb_f fragment(int, const varying& v) const { return v; }
};

/// A vertex at window position (x, y) in pixels of a width x height viewport at the origin,
/// w = 1, z_ndc given. Exact when width and height are powers of two and x, y on a fine grid.
clip_vertex<glm::vec2> at_window(float x, float y, int width, int height, float z = 0) {
    const float nx = x / (float(width) * 0.5f) - 1, ny = y / (float(height) * 0.5f) - 1;
    return {{nx, ny, z, 1}, {x, y}};
}

raster_options full_view(int width, int height) {
    raster_options o;
    o.view = {0, 0, width, height, 0, 1};
    return o;
}

struct counted_target {
    image<gray_f> colour;
    image<int> counts;
    int setups = 0;
    counted_target(int w, int h) : colour(w, h, gray_f{{0}}), counts(w, h, 0) {}
    counting_program program() { return {&counts, &setups}; }
    render_target<gray_f> target() { return {colour.view(), {}}; }
};

void draw_window_triangle(counted_target& t, const raster_options& o, glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    const int w = t.colour.width(), h = t.colour.height();
    draw_triangle(t.program(), o, at_window(a.x, a.y, w, h), at_window(b.x, b.y, w, h), at_window(c.x, c.y, w, h), 2,
                  t.target());
}

} // namespace

TEST_CASE("top-left rule: centres on a bottom and a left and a diagonal edge", "[raster][fill_rule]") {
    // window (y up): legs on x = 1.5 and y = 1.5 through pixel centres, hypotenuse x + y = 7.
    // In the image (y down) the leg y_w = 1.5 is a BOTTOM edge (interior above), x = 1.5 a LEFT
    // edge, the hypotenuse a RIGHT edge. top_left owns only the left one; bottom_left also the
    // bottom one. Centres (px + .5, py + .5).
    for (edge_rule rule : {edge_rule::top_left, edge_rule::bottom_left}) {
        counted_target t(8, 8);
        raster_options o = full_view(8, 8);
        o.rule = rule;
        draw_window_triangle(t, o, {1.5f, 1.5f}, {5.5f, 1.5f}, {1.5f, 5.5f});
        const int min_row = rule == edge_rule::top_left ? 2 : 1;
        for (int py = 0; py < 8; ++py)
            for (int px = 0; px < 8; ++px) {
                const bool expected = px >= 1 && py >= min_row && px + py < 6;
                INFO("rule " << int(rule) << " pixel " << px << "," << py);
                CHECK(t.counts(px, 7 - py) == (expected ? 1 : 0));
            }
    }
}

TEST_CASE("top-left rule: a horizontal top edge owns its centres", "[raster][fill_rule]") {
    // top edge y_w = 5.5 (image: top, interior below), left edge x = 1.5, diagonal x = y is a
    // right edge (interior to its left, x < y). Expected: 1 <= px < py <= 5 for top_left;
    // bottom_left does not own the top edge: py <= 4.
    for (edge_rule rule : {edge_rule::top_left, edge_rule::bottom_left}) {
        counted_target t(8, 8);
        raster_options o = full_view(8, 8);
        o.rule = rule;
        draw_window_triangle(t, o, {1.5f, 5.5f}, {5.5f, 5.5f}, {1.5f, 1.5f});
        const int max_row = rule == edge_rule::top_left ? 5 : 4;
        for (int py = 0; py < 8; ++py)
            for (int px = 0; px < 8; ++px) {
                const bool expected = px >= 1 && px < py && py <= max_row;
                INFO("rule " << int(rule) << " pixel " << px << "," << py);
                CHECK(t.counts(px, 7 - py) == (expected ? 1 : 0));
            }
    }
}

TEST_CASE("a pixel-aligned rectangle covers exactly its pixels", "[raster][fill_rule]") {
    counted_target t(16, 16);
    // [2, 9) x [3, 12) in pixel units with corners on pixel boundaries: 7 x 9 pixels
    draw_window_triangle(t, full_view(16, 16), {2, 3}, {9, 3}, {9, 12});
    draw_window_triangle(t, full_view(16, 16), {2, 3}, {9, 12}, {2, 12});
    int total = 0;
    for (int py = 0; py < 16; ++py)
        for (int px = 0; px < 16; ++px) {
            const bool inside = px >= 2 && px < 9 && py >= 3 && py < 12;
            CHECK(t.counts(px, 15 - py) == (inside ? 1 : 0));
            total += t.counts(px, 15 - py);
        }
    CHECK(total == 63);
    CHECK(t.setups == 2);
}

namespace {
/// Grid coordinates 0 = c_0 < c_1 < ... < c_n = extent mixing pixel centres (k + .5), pixel
/// boundaries (k) and random 1/256-grid values.
std::vector<float> grid_lines(int extent, std::mt19937& rng, float spacing = 3) {
    std::vector<float> lines{0.0f};
    std::uniform_int_distribution<int> kind(0, 2);
    float at = 0;
    while (true) {
        const float base = at + spacing;
        if (base >= float(extent) - 2) break;
        float next = base;
        switch (kind(rng)) {
        case 0: next = std::floor(base) + 0.5f; break;                                           // pixel centre
        case 1: next = std::floor(base); break;                                                  // boundary
        default: next = base + float(std::uniform_int_distribution<int>(0, 255)(rng)) / 256.0f; // random
        }
        lines.push_back(next);
        at = next;
    }
    lines.push_back(float(extent));
    return lines;
}
} // namespace

TEST_CASE("watertight: random triangulations of the screen cover every pixel once", "[raster][watertight]") {
    std::mt19937 rng(1234);
    for (int trial = 0; trial < 16; ++trial) {
        // trials 12..15: cells of ~40 px, so rows are wide enough for span trimming
        const int width = trial < 12 ? 64 : 160, height = trial < 12 ? 64 : 128;
        const float spacing = trial < 12 ? 3.0f : 37.0f;
        counted_target t(width, height);
        raster_options o = full_view(width, height);
        o.rule = trial % 2 ? edge_rule::top_left : edge_rule::bottom_left;
        const std::vector<float> xs = grid_lines(width, rng, spacing), ys = grid_lines(height, rng, spacing);
        // jitter interior vertices by up to 1/4 of the smallest cell on a 1/256 grid
        const int amplitude = int(spacing * 256 / 4) - 2;
        std::uniform_int_distribution<int> jitter(-amplitude, amplitude);
        const bool jittered = trial >= 4;
        std::vector<glm::vec2> points;
        for (std::size_t j = 0; j < ys.size(); ++j)
            for (std::size_t i = 0; i < xs.size(); ++i) {
                glm::vec2 p{xs[i], ys[j]};
                const bool interior = i > 0 && j > 0 && i + 1 < xs.size() && j + 1 < ys.size();
                if (jittered && interior) p += glm::vec2(float(jitter(rng)), float(jitter(rng))) / 256.0f;
                points.push_back(p);
            }
        std::bernoulli_distribution coin(0.5);
        const std::size_t nx = xs.size();
        for (std::size_t j = 0; j + 1 < ys.size(); ++j)
            for (std::size_t i = 0; i + 1 < nx; ++i) {
                const glm::vec2 p00 = points[j * nx + i], p10 = points[j * nx + i + 1];
                const glm::vec2 p01 = points[(j + 1) * nx + i], p11 = points[(j + 1) * nx + i + 1];
                const bool flip = coin(rng);
                // random diagonal, random winding (culling off)
                if (flip) {
                    draw_window_triangle(t, o, p00, p10, p11);
                    draw_window_triangle(t, o, p00, p01, p11);
                } else {
                    draw_window_triangle(t, o, p00, p11, p01);
                    draw_window_triangle(t, o, p10, p11, p00);
                }
            }
        int wrong = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) wrong += t.counts(x, y) != 1;
        INFO("trial " << trial);
        CHECK(wrong == 0);
    }
}

TEST_CASE("watertight: a fan around a shared vertex on a pixel centre", "[raster][watertight]") {
    const int width = 48, height = 32;
    for (glm::vec2 centre : {glm::vec2{20.5f, 13.5f}, glm::vec2{24.0f, 16.0f}, glm::vec2{7.25f, 29.5f}}) {
        counted_target t(width, height);
        // outer ring along the screen border: corners, pixel centres and boundaries
        const std::vector<glm::vec2> ring{{0, 0},   {10.5f, 0}, {17, 0},  {48, 0},  {48, 9.5f}, {48, 20},
                                          {48, 32}, {30.5f, 32}, {24, 32}, {3, 32},  {0, 32},   {0, 16.5f},
                                          {0, 4}};
        for (std::size_t i = 0; i < ring.size(); ++i)
            draw_window_triangle(t, full_view(width, height), centre, ring[i], ring[(i + 1) % ring.size()]);
        int wrong = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) wrong += t.counts(x, y) != 1;
        CHECK(wrong == 0);
        CHECK(t.setups == int(ring.size()));
    }
}

namespace {
/// Writes 1 wherever it is invoked; coverage is counted per triangle from a scratch target.
struct floor_program {
    using varying = glm::vec2;
    using triangle_state = int;
    using colour_type = gray_f;
    image<int>* counts;
    int setup(const primitive<varying>&) const { return 0; }
    gray_f fragment(int, const varying&) const { return gray_f{{1}}; }
};
} // namespace

TEST_CASE("watertight through near-plane clipping under glm::perspective", "[raster][watertight][clip]") {
    // Every pixel of a grid floor that crosses the near plane is written at most once, and every
    // pixel clearly below the far edge's horizon is written exactly once. Each triangle is drawn
    // into a cleared scratch target and its coverage added to the counts.
    const int width = 96, height = 64;
    const glm::mat4 projection = glm::perspective(glm::radians(60.0f), float(width) / float(height), 0.5f, 200.0f);
    image<int> counts(width, height, 0);
    raster_options o = full_view(width, height);
    const int n = 16;
    const float x0 = -100, x1 = 100, z0 = 20, z1 = -60; // wide enough to fill the width
    std::vector<clip_vertex<glm::vec2>> vertices;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const glm::vec4 eye{x0 + (x1 - x0) * float(i) / n, -1.0f, z0 + (z1 - z0) * float(j) / n, 1.0f};
            vertices.push_back({projection * eye, {0, 0}});
        }
    image<gray_f> scratch(width, height, gray_f{{0}});
    floor_program program{&counts};
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n + 1), d = c + 1;
            for (auto tri : {std::array<std::uint32_t, 3>{a, b, d}, std::array<std::uint32_t, 3>{a, d, c}}) {
                scratch.view().fill(gray_f{{0}});
                draw_triangles(program, o, std::span<const clip_vertex<glm::vec2>>(vertices),
                               std::span<const std::uint32_t>(tri), 2, render_target<gray_f>{scratch.view(), {}});
                for (int y = 0; y < height; ++y)
                    for (int x = 0; x < width; ++x) counts(x, y) += scratch(x, y)[0] > 0.5f;
            }
        }
    // the far edge z = -60 at y = -1 projects to y_ndc = -(1/60) / tan(30 deg)
    const double far_ndc = -(1.0 / 60.0) / std::tan(glm::radians(30.0));
    const double far_row_window = (far_ndc + 1) * height / 2; // rows below are covered
    int doubled = 0, holes = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            doubled += counts(x, y) > 1;
            const int window_row = height - 1 - y;
            if (window_row + 0.5 < far_row_window - 2) holes += counts(x, y) != 1;
        }
    CHECK(doubled == 0);
    CHECK(holes == 0);
}

TEST_CASE("near-plane clipping matches the hand-clipped polygon", "[raster][clip]") {
    // glm::perspective(90 deg, 1, near 1, far 10). Eye-space triangle A (0,-1,0) (behind the
    // near plane), B (-2,-1,-2), C (2,-1,-2). Cut at z = -1: (-1,-1,-1) and (1,-1,-1), so the
    // clipped quad projects to x_ndc in [-1, 1], y_ndc in [-1, -0.5]: on a 16 x 16 viewport the
    // window rectangle [0,16) x [0,4): exactly 64 pixels, rows 0..3. Setup runs once.
    const glm::mat4 projection = glm::perspective(glm::radians(90.0f), 1.0f, 1.0f, 10.0f);
    counted_target t(16, 16);
    // varying (x_w w, y_w w, w) is affine in clip space, so perspective-correct interpolation
    // divided by its w component gives the pixel centre's window position, which is counted
    struct homogeneous_counter {
        using varying = glm::vec3; // (x_w w, y_w w, w): perspective-correct -> pixel centre * w
        using triangle_state = int;
        using colour_type = gray_f;
        image<int>* counts;
        int* setups;
        int setup(const primitive<varying>&) const { return ++*setups; }
        gray_f fragment(int, const varying& v) const {
            const int x = int(std::floor(v.x / v.z)), y = int(std::floor(v.y / v.z));
            if (x >= 0 && y >= 0 && x < 16 && y < 16) ++(*counts)(x, 15 - y);
            return gray_f{{1}};
        }
    };
    const auto hvertex = [&](glm::vec3 eye) {
        const glm::vec4 clip = projection * glm::vec4(eye, 1);
        return clip_vertex<glm::vec3>{clip, glm::vec3((clip.x + clip.w) * 8.0f, (clip.y + clip.w) * 8.0f, clip.w)};
    };
    homogeneous_counter counter{&t.counts, &t.setups};
    draw_triangle(counter, full_view(16, 16), hvertex({0, -1, 0}), hvertex({-2, -1, -2}), hvertex({2, -1, -2}), 2,
                  t.target());
    CHECK(t.setups == 1);
    for (int py = 0; py < 16; ++py)
        for (int px = 0; px < 16; ++px) {
            INFO("pixel " << px << "," << py);
            CHECK(t.counts(px, 15 - py) == (py < 4 ? 1 : 0));
            CHECK(t.colour(px, 15 - py)[0] == (py < 4 ? 1.0f : 0.0f));
        }
}

TEST_CASE("perspective-correct interpolation matches a tilted plane under glm::perspective",
          "[raster][interpolation]") {
    // Plane y = -1 from z = -2 to z = -4 (x = +-2 at z = -2, +-4 at z = -4): with a 90 degree
    // square frustum it projects to x_ndc in [-1, 1], y_ndc in [-0.5, -0.25]. At a pixel centre
    // (x_ndc, y_ndc) the plane point is z_eye = 1 / y_ndc, x_eye = -x_ndc z_eye. The varying is
    // the eye position; perspective_correct must reproduce it (float rounding only: 1e-5 rel.);
    // screen_linear must not (affine in the screen, off by > 0.1 in z mid-plane).
    const glm::mat4 projection = glm::perspective(glm::radians(90.0f), 1.0f, 1.0f, 10.0f);
    const int size = 64;
    const auto vertex = [&](glm::vec3 eye) {
        return clip_vertex<rgb_f>{projection * glm::vec4(eye, 1), rgb_f{{eye.x, eye.y, eye.z}}};
    };
    const auto a = vertex({-2, -1, -2}), b = vertex({2, -1, -2}), c = vertex({4, -1, -4}), d = vertex({-4, -1, -4});
    image<rgb_f> perspective(size, size, rgb_f::splat(-100)), linear(size, size, rgb_f::splat(-100));
    for (auto* img : {&perspective, &linear}) {
        const render_target<rgb_f> target{img->view(), {}};
        if (img == &perspective) {
            draw_triangle<depth_less, perspective_correct>(value_program{}, full_view(size, size), a, b, c, 2, target,
                                                            keep_hdr{});
            draw_triangle<depth_less, perspective_correct>(value_program{}, full_view(size, size), a, c, d, 2, target,
                                                            keep_hdr{});
        } else {
            draw_triangle<depth_less, screen_linear>(value_program{}, full_view(size, size), a, b, c, 2, target,
                                                      keep_hdr{});
            draw_triangle<depth_less, screen_linear>(value_program{}, full_view(size, size), a, c, d, 2, target,
                                                      keep_hdr{});
        }
    }
    int covered = 0;
    double worst_linear = 0;
    for (int py = 0; py < size; ++py)
        for (int px = 0; px < size; ++px) {
            const bool inside = py >= 16 && py < 24; // y_w in [16, 24)
            const rgb_f& p = perspective(px, size - 1 - py);
            if (!inside) {
                CHECK(p[0] == -100.0f);
                continue;
            }
            ++covered;
            const double x_ndc = (px + 0.5) / 32.0 - 1, y_ndc = (py + 0.5) / 32.0 - 1;
            const double z_eye = 1.0 / y_ndc, x_eye = -x_ndc * z_eye;
            INFO("pixel " << px << "," << py);
            CHECK(p[2] == Approx(z_eye).epsilon(1e-5));
            CHECK(p[0] == Approx(x_eye).epsilon(1e-5).margin(1e-5));
            CHECK(p[1] == Approx(-1.0).epsilon(1e-6));
            worst_linear = std::max(worst_linear, std::abs(double(linear(px, size - 1 - py)[2]) - z_eye));
        }
    CHECK(covered == 64 * 8);
    CHECK(worst_linear > 0.1);
}

TEST_CASE("screen_linear reproduces the seed's scanline formulas", "[raster][interpolation]") {
    // I_a = I1 + (I2 - I1)(y - y1)/(y2 - y1), I_b = I1 + (I3 - I1)(y - y1)/(y3 - y1),
    // I_p = I_a + (I_b - I_a)(x - x_a)/(x_b - x_a), at pixel centres, in double; the rasterizer's
    // float result must agree to float rounding (2e-6 of the intensity range). Vertices on the
    // 1/256 grid so snapping is exact; w = 2 at one vertex (screen_linear ignores w).
    const int size = 32;
    struct scan_vertex { double x, y, intensity; };
    const scan_vertex v1{6.25, 28.5, 0.9}, v2{2.75, 3.125, 0.1}, v3{29.5, 10.0, 0.5}; // v1 on top
    image<rgb_f> img(size, size, rgb_f::splat(-1));
    const auto vertex = [&](const scan_vertex& v, float w) {
        const float nx = float(v.x) / 16.0f - 1, ny = float(v.y) / 16.0f - 1;
        return clip_vertex<rgb_f>{{nx * w, ny * w, 0, w}, rgb_f::splat(float(v.intensity))};
    };
    draw_triangle<depth_less, screen_linear>(value_program{}, full_view(size, size), vertex(v1, 1), vertex(v2, 2),
                                              vertex(v3, 1), 2, render_target<rgb_f>{img.view(), {}}, keep_hdr{});
    int checked = 0;
    for (int py = 0; py < size; ++py)
        for (int px = 0; px < size; ++px) {
            const rgb_f& got = img(px, size - 1 - py);
            if (got[0] == -1.0f) continue;
            const double x = px + 0.5, y = py + 0.5;
            // the scanline y meets edge v1-v2 and either v1-v3 (above v3) or v3-v2 (below v3)
            const double ia = v1.intensity + (v2.intensity - v1.intensity) * (y - v1.y) / (v2.y - v1.y);
            const double xa = v1.x + (v2.x - v1.x) * (y - v1.y) / (v2.y - v1.y);
            double ib, xb;
            if (y >= v3.y) {
                ib = v1.intensity + (v3.intensity - v1.intensity) * (y - v1.y) / (v3.y - v1.y);
                xb = v1.x + (v3.x - v1.x) * (y - v1.y) / (v3.y - v1.y);
            } else {
                ib = v3.intensity + (v2.intensity - v3.intensity) * (y - v3.y) / (v2.y - v3.y);
                xb = v3.x + (v2.x - v3.x) * (y - v3.y) / (v2.y - v3.y);
            }
            const double ip = ia + (ib - ia) * (x - xa) / (xb - xa);
            INFO("pixel " << px << "," << py);
            CHECK(double(got[0]) == Approx(ip).margin(2e-6));
            ++checked;
        }
    CHECK(checked > 200);
}

TEST_CASE("both interpolations give the vertex values exactly at the vertices", "[raster][interpolation]") {
    // Vertices exactly on pixel centres (left / top edges so the centres are owned), 1/w differ.
    const int size = 16;
    for (int mode = 0; mode < 2; ++mode) {
        image<rgb_f> img(size, size, rgb_f::splat(-1));
        const rgb_f ia{{0.1f, 0.7f, 0.3f}}, ib{{0.9f, 0.2f, 0.6f}};
        // a: window (2.5, 13.5), the corner between the top and the left edge, both owned, so
        // pixel (2, 13) is drawn with barycentrics exactly (1, 0, 0).
        const auto vertex = [&](float x, float y, float w, rgb_f v) {
            return clip_vertex<rgb_f>{{(x / 8.0f - 1) * w, (y / 8.0f - 1) * w, 0, w}, v};
        };
        const auto a = vertex(2.5f, 13.5f, 0.5f, ia), b = vertex(12.5f, 13.5f, 4.0f, ib),
                   c = vertex(2.5f, 1.5f, 2.0f, ib);
        const render_target<rgb_f> target{img.view(), {}};
        if (mode == 0)
            draw_triangle<depth_less, perspective_correct>(value_program{}, full_view(size, size), a, b, c, 0, target,
                                                            keep_hdr{});
        else
            draw_triangle<depth_less, screen_linear>(value_program{}, full_view(size, size), a, b, c, 0, target,
                                                      keep_hdr{});
        const rgb_f& at_a = img(2, size - 1 - 13);
        CHECK(at_a == ia);
    }
}

TEST_CASE("an interpolated colour stays within its corners' range: one colour is drawn exactly",
          "[raster][interpolation]") {
    // The exact interpolant is a convex combination of the corners' values; the rounded weights
    // do not sum to exactly 1, so without a bound a triangle of one colour c came out c(1 - e)
    // at some pixels (0.5 -> 0.49999997, 127 instead of 128 in eight bits). Random triangles and
    // 1/w, both interpolations: every covered pixel of a one-colour triangle is c bit for bit, and
    // of a three-colour one within [min, max] of the corners, channel by channel.
    constexpr int size = 64;
    std::mt19937 rng(20261222);
    std::uniform_real_distribution<float> coordinate(-1.2f, 1.2f), w_of(0.125f, 8.0f), value(0.0f, 1.0f);
    int constant_pixels = 0, constant_wrong = 0, range_pixels = 0, range_wrong = 0;
    const rgb_f sentinel = rgb_f::splat(-1);
    for (int round = 0; round < 600; ++round) {
        const bool constant = round % 2 == 0;
        const rgb_f c{{value(rng), value(rng), value(rng)}};
        clip_vertex<rgb_f> v[3];
        for (auto& x : v) {
            const float w = w_of(rng);
            x = {{coordinate(rng) * w, coordinate(rng) * w, 0, w},
                 constant ? c : rgb_f{{value(rng), value(rng), value(rng)}}};
        }
        image<rgb_f> img(size, size, sentinel);
        const render_target<rgb_f> target{img.view(), {}};
        if (round % 4 < 2)
            draw_triangle<depth_less, perspective_correct>(value_program{}, full_view(size, size), v[0], v[1], v[2], 0,
                                                           target, keep_hdr{});
        else
            draw_triangle<depth_less, screen_linear>(value_program{}, full_view(size, size), v[0], v[1], v[2], 0, target,
                                                     keep_hdr{});
        img.view().for_each([&](const rgb_f& p) {
            if (p == sentinel) return;
            if (constant) {
                ++constant_pixels;
                constant_wrong += !(p == c);
                return;
            }
            ++range_pixels;
            for (std::size_t i = 0; i < 3; ++i) {
                const float lo = std::min({v[0].varying[i], v[1].varying[i], v[2].varying[i]});
                const float hi = std::max({v[0].varying[i], v[1].varying[i], v[2].varying[i]});
                range_wrong += !(p[i] >= lo && p[i] <= hi);
            }
        });
    }
    CHECK(constant_pixels > 50000);
    CHECK(range_pixels > 50000);
    CHECK(constant_wrong == 0);
    CHECK(range_wrong == 0);
}

TEST_CASE("a vertex on a pixel centre the triangle covers gets its varying exactly, any triangle and 1/w",
          "[raster][interpolation]") {
    // At a vertex on a covered pixel centre the edge value weighting it is the triangle's whole
    // doubled area and the other two are 0: b = (area / area, 0, 0) = (1, 0, 0) exactly, and
    // perspective_correct's t / sum is t / t = 1, so the varying is the vertex's own, bit for
    // bit, whatever the triangle's shape, winding, slot of the vertex and 1/w at each corner
    // (a reciprocal multiply, x * (1 / x), is not always 1 in float). Random triangles, the
    // vertex at a random centre of a 64 x 64 target; only covered vertices are checked (both
    // edges through it owned by the fill rule).
    constexpr int size = 64; // a power of two: pixel <-> NDC exact in float
    std::mt19937 rng(20261218);
    std::uniform_int_distribution<int> centre(4, size - 5);
    std::uniform_real_distribution<float> offset(-30.0f, 30.0f), w_of(0.125f, 8.0f), value(0.01f, 1.0f);
    const rgb_f sentinel = rgb_f::splat(-1);
    int covered = 0, tried = 0;
    for (int mode = 0; mode < 2; ++mode)
        for (int round = 0; round < 3000; ++round) {
            const float vx = float(centre(rng)) + 0.5f, vy = float(centre(rng)) + 0.5f;
            glm::vec2 win[3] = {{vx, vy},
                                {vx + offset(rng), vy + offset(rng)},
                                {vx + offset(rng), vy + offset(rng)}};
            rgb_f values[3];
            float w[3];
            for (int k = 0; k < 3; ++k) {
                values[k] = rgb_f{{value(rng), value(rng), value(rng)}};
                w[k] = w_of(rng);
            }
            const int slot = round % 3; // which argument is the vertex on the centre
            std::swap(win[0], win[slot]);
            std::swap(values[0], values[slot]);
            clip_vertex<rgb_f> v[3];
            for (int k = 0; k < 3; ++k)
                v[k] = {{(win[k].x / (size / 2.0f) - 1) * w[k], (win[k].y / (size / 2.0f) - 1) * w[k], 0, w[k]},
                        values[k]};
            image<rgb_f> img(size, size, sentinel);
            raster_options o = full_view(size, size);
            o.cull = cull_mode::none;
            const render_target<rgb_f> target{img.view(), {}};
            if (mode == 0)
                draw_triangle<depth_less, perspective_correct>(value_program{}, o, v[0], v[1], v[2], 0, target,
                                                                keep_hdr{});
            else
                draw_triangle<depth_less, screen_linear>(value_program{}, o, v[0], v[1], v[2], 0, target, keep_hdr{});
            ++tried;
            const rgb_f& at_vertex = img(int(win[slot].x), size - 1 - int(win[slot].y));
            if (at_vertex == sentinel) continue; // the vertex's centre belongs to a neighbour
            ++covered;
            INFO("mode " << mode << " round " << round);
            REQUIRE(at_vertex == values[slot]);
        }
    CHECK(tried == 6000);
    CHECK(covered > 1000); // about a quarter of the corners are owned by both of their edges
}

namespace {
/// A target view into a larger buffer: `guard` sentinel pixels on every side.
struct guarded {
    int width, height, guard;
    std::vector<gray_f> colour;
    std::vector<float> depth;
    static constexpr float sentinel = 7.0f;
    guarded(int w, int h, int g)
        : width(w), height(h), guard(g), colour(std::size_t((w + 2 * g) * (h + 2 * g)), gray_f{{sentinel}}),
          depth(std::size_t((w + 2 * g) * (h + 2 * g)), sentinel) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                colour[index(x, y)] = gray_f{{0}};
                depth[index(x, y)] = 1;
            }
    }
    std::size_t index(int x, int y) const { return std::size_t((y + guard) * (width + 2 * guard) + x + guard); }
    render_target<gray_f> target() {
        const std::ptrdiff_t stride = width + 2 * guard;
        gray_f* c = width && height ? colour.data() + index(0, 0) : colour.data();
        float* d = width && height ? depth.data() + index(0, 0) : depth.data();
        return {image_view<gray_f>(c, width, height, stride), image_view<float>(d, width, height, stride)};
    }
    bool guard_intact() const {
        const int full_w = width + 2 * guard, full_h = height + 2 * guard;
        for (int y = 0; y < full_h; ++y)
            for (int x = 0; x < full_w; ++x) {
                const bool inside = x >= guard && x < guard + width && y >= guard && y < guard + height;
                const std::size_t i = std::size_t(y * full_w + x);
                if (!inside && (colour[i][0] != sentinel || depth[i] != sentinel)) return false;
                if (inside && !(std::isfinite(colour[i][0]) && std::isfinite(depth[i]))) return false;
            }
        return true;
    }
};

struct constant_program {
    using varying = gray_f;
    using triangle_state = int;
    using colour_type = gray_f;
    int setup(const primitive<varying>&) const { return 0; }
    gray_f fragment(int, const varying& v) const { return v; }
};

clip_vertex<gray_f> cv(float x, float y, float z, float w) { return {{x, y, z, w}, gray_f{{0.5f}}}; }
} // namespace

TEST_CASE("degenerate and hostile triangles write only inside the target", "[raster][robust]") {
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float huge = 1e30f, tiny = 1e-30f, big = std::numeric_limits<float>::max();
    const std::vector<std::array<clip_vertex<gray_f>, 3>> cases{
        {cv(0, 0, 0, 1), cv(0.5f, 0.5f, 0, 1), cv(1, 1, 0, 1)},                 // zero area (collinear)
        {cv(0, 0, 0, 1), cv(0, 0, 0, 1), cv(0, 0, 0, 1)},                       // a point
        {cv(-0.5f, 0, 0, 1), cv(0.5f, 1e-7f, 0, 1), cv(0.5f, 0, 0, 1)},         // 1e-6 px sliver
        {cv(-1e7f, -1e7f, 0, 1), cv(1e7f, -1e7f, 0, 1), cv(0, 1e7f, 0, 1)},     // 1e7 px (NDC) triangle
        {cv(-huge, -huge, 0, 1), cv(huge, -huge, 0, 1), cv(0, huge, 0, 1)},     // 1e30 coordinates
        {cv(-big, -big, 0, 1), cv(big, -big, 0, 1), cv(0, big, 0, 1)},          // FLT_MAX
        {cv(5, 5, 0, 1), cv(6, 5, 0, 1), cv(5, 6, 0, 1)},                       // off-screen
        {cv(-0.5f, -0.5f, 0, 1), cv(0.5f, -0.5f, 0, 1), cv(0, 0.5f, 5, 1)},     // crosses far
        {cv(nan, 0, 0, 1), cv(1, 0, 0, 1), cv(0, 1, 0, 1)},                     // NaN
        {cv(inf, 0, 0, 1), cv(1, 0, 0, 1), cv(0, 1, 0, 1)},                     // Inf
        {cv(0, 0, 0, nan), cv(1, 0, 0, 1), cv(0, 1, 0, 1)},                     // NaN w
        {cv(-0.5f, -0.5f, 0, 0), cv(0.5f, -0.5f, 0, 1), cv(0, 0.5f, 0, 1)},     // w = 0
        {cv(0, 0, 0, 0), cv(0, 0, 0, 0), cv(0, 0, 0, 0)},                       // all zero
        {cv(-0.5f, -0.5f, 0, -1), cv(0.5f, -0.5f, 0, 1), cv(0, 0.5f, 0, 1)},    // w < 0
        {cv(-0.5f, -0.5f, 0, -1), cv(0.5f, -0.5f, 0, -1), cv(0, 0.5f, 0, -1)},  // all w < 0
        {cv(-0.5f, -0.5f, 0, tiny), cv(0.5f, -0.5f, 0, 1), cv(0, 0.5f, 0, 1)},  // w = 1e-30
        {cv(-tiny, -tiny, 0, tiny), cv(tiny, -tiny, 0, tiny), cv(0, tiny, 0, tiny)}, // all w = 1e-30
        {cv(1, 1, 0, 1e-38f), cv(-1, 1, 0, 1e-38f), cv(0, -1, 0, 1e-38f)},      // w denormal-ish
        {cv(-1, -1, -huge, huge), cv(1, -1, huge, huge), cv(0, 1, 0, huge)},    // huge w
        {cv(-3, -1, 0, 1), cv(3, -1, 0, 1), cv(0, 1, 0, 1e-6f)},                // vertex near infinity
        {cv(0, 0, 0, huge), cv(1, 0, 0, -huge), cv(0, 1, 0, 1)},                // w = +-1e30: cut w cancels
        {cv(5, 3, 0, big), cv(-7, 1, 0, -big), cv(2, -9, 0, -big)},              // w = +-FLT_MAX
        {cv(huge, -huge, 0, 1), cv(0.5f, 0, 0, -1), cv(0, huge, huge, huge)},    // mixed
    };
    for (int size : {0, 1, 5, 37}) {
        for (int view_case = 0; view_case < 3; ++view_case) {
            guarded g(size, size == 0 ? 0 : size + 3, 4);
            raster_options o;
            // viewport: matching, larger than the target (partly outside), or offset negative
            if (view_case == 0) o.view = {0, 0, g.width, g.height, 0, 1};
            if (view_case == 1) o.view = {-7, -5, g.width + 20, g.height + 11, 0, 1};
            if (view_case == 2) o.view = {3, 2, 9, 6, 0, 1};
            for (std::size_t k = 0; k < cases.size(); ++k) {
                for (int rotation = 0; rotation < 3; ++rotation) {
                    const auto& tri = cases[k];
                    draw_triangle(constant_program{}, o, tri[std::size_t(rotation)], tri[std::size_t((rotation + 1) % 3)],
                                  tri[std::size_t((rotation + 2) % 3)], 2, g.target());
                }
                INFO("size " << size << " viewport case " << view_case << " triangle " << k);
                REQUIRE(g.guard_intact());
                // the 1e7-pixel, 1e30 and FLT_MAX triangles contain the whole viewport: drawn
                // alone, each covers exactly the viewport's pixels inside the target (at depth 0.5)
                if (k >= 3 && k <= 5) {
                    guarded alone(size, size == 0 ? 0 : size + 3, 4);
                    draw_triangle(constant_program{}, o, cases[k][0], cases[k][1], cases[k][2], 2, alone.target());
                    REQUIRE(alone.guard_intact());
                    const render_target<gray_f> t = alone.target();
                    int wrong = 0, drawn = 0;
                    for (int y = 0; y < alone.height; ++y)
                        for (int x = 0; x < alone.width; ++x) {
                            const int window_row = alone.height - 1 - y;
                            const bool in_view = x >= o.view.x && x < o.view.x + o.view.width &&
                                                 window_row >= o.view.y && window_row < o.view.y + o.view.height;
                            const bool written = t.colour(x, y)[0] == 0.5f && t.depth(x, y) == 0.5f;
                            const bool untouched = t.colour(x, y)[0] == 0.0f && t.depth(x, y) == 1.0f;
                            drawn += written;
                            wrong += in_view ? !written : !untouched;
                        }
                    CHECK(wrong == 0);
                    if (size == 37) CHECK(drawn >= 9 * 6); // the smallest viewport's pixels at least
                }
            }
        }
    }
}

TEST_CASE("random hostile triangles never write outside target or viewport", "[raster][robust]") {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> unit(-1, 1);
    std::uniform_int_distribution<int> exponent(-40, 38), pick(0, 9);
    const auto coordinate = [&]() -> float {
        switch (pick(rng)) {
        case 0: return std::numeric_limits<float>::infinity();
        case 1: return 0.0f;
        case 2: return std::ldexp(unit(rng), exponent(rng) / 4);
        default: return unit(rng) * std::pow(10.0f, float(exponent(rng)) * 0.1f);
        }
    };
    guarded g(29, 23, 3);
    raster_options o;
    o.view = {4, 3, 17, 12, 0.25f, 0.75f};
    for (int i = 0; i < 4000; ++i) {
        clip_vertex<gray_f> v[3];
        for (auto& x : v) x = cv(coordinate(), coordinate(), coordinate(), coordinate());
        draw_triangle(constant_program{}, o, v[0], v[1], v[2], 0, g.target());
    }
    CHECK(g.guard_intact());
    // pixels outside the viewport rectangle (columns 4..20, window rows 3..14) are untouched
    const render_target<gray_f> t = g.target();
    int outside_writes = 0, drawn = 0;
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 29; ++x) {
            const int window_row = 22 - y;
            const bool in_view = x >= 4 && x < 21 && window_row >= 3 && window_row < 15;
            if (!in_view) outside_writes += t.colour(x, y)[0] != 0.0f || t.depth(x, y) != 1.0f;
            // inside: untouched (depth 1) or written at a depth within the range [0.25, 0.75]
            if (in_view) {
                const float d = t.depth(x, y);
                CHECK((d == 1.0f || (d >= 0.25f && d <= 0.75f)));
                CHECK((d == 1.0f) == (t.colour(x, y)[0] == 0.0f));
                drawn += d != 1.0f;
            }
        }
    CHECK(outside_writes == 0);
    CHECK(drawn > 17 * 12 / 2); // of 4000 random triangles, many reach the viewport's pixels
}

TEST_CASE("1x1 and 0x0 targets", "[raster][robust]") {
    image<gray_f> one(1, 1, gray_f{{0}});
    raster_options o = full_view(1, 1);
    draw_triangle(constant_program{}, o, cv(-1, -1, 0, 1), cv(3, -1, 0, 1), cv(-1, 3, 0, 1), 0,
                  render_target<gray_f>{one.view(), {}});
    CHECK(one(0, 0)[0] == 0.5f);
    image<gray_f> none(0, 0);
    draw_triangle(constant_program{}, full_view(0, 0), cv(-1, -1, 0, 1), cv(3, -1, 0, 1), cv(-1, 3, 0, 1), 0,
                  render_target<gray_f>{none.view(), {}});
    SUCCEED("no crash on an empty target");
}

TEST_CASE("bad parameters throw invalid_parameter at the door", "[raster][errors]") {
    image<gray_f> img(4, 4);
    image<float> small_depth(3, 4);
    const auto a = cv(-1, -1, 0, 1), b = cv(1, -1, 0, 1), c = cv(-1, 1, 0, 1);
    const render_target<gray_f> t{img.view(), {}};
    raster_options o = full_view(4, 4);
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, 3, t), invalid_parameter);
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, -1, t), invalid_parameter);
    o.subpixel_bits = 0;
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, 0, t), invalid_parameter);
    o = full_view(4, 4);
    o.view.width = -1;
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, 0, t), invalid_parameter);
    o = full_view(4, 4);
    o.view.depth_far = 1.5f;
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, 0, t), invalid_parameter);
    // enumerations cast from integers outside their enumerators
    o = full_view(4, 4);
    o.cull = cull_mode(7);
    CHECK_THROWS_WITH(draw_triangle(constant_program{}, o, a, b, c, 0, t), Catch::Contains("cull_mode"));
    o = full_view(4, 4);
    o.front_face = winding(5);
    CHECK_THROWS_WITH(draw_triangle(constant_program{}, o, a, b, c, 0, t), Catch::Contains("winding"));
    o = full_view(4, 4);
    o.rule = edge_rule(-1);
    CHECK_THROWS_WITH(draw_triangle(constant_program{}, o, a, b, c, 0, t), Catch::Contains("edge_rule"));
    o = full_view(4, 4);
    CHECK_THROWS_AS(draw_triangle(constant_program{}, o, a, b, c, 0, render_target<gray_f>{img.view(), small_depth.view()}),
                    invalid_parameter);
    const std::vector<clip_vertex<gray_f>> vertices{a, b, c};
    const std::vector<std::uint32_t> out_of_range{0, 1, 3}, not_triples{0, 1};
    CHECK_THROWS_AS(draw_triangles(constant_program{}, o, std::span<const clip_vertex<gray_f>>(vertices),
                                   std::span<const std::uint32_t>(out_of_range), 0, t),
                    invalid_parameter);
    CHECK_THROWS_AS(draw_triangles(constant_program{}, o, std::span<const clip_vertex<gray_f>>(vertices),
                                   std::span<const std::uint32_t>(not_triples), 0, t),
                    invalid_parameter);
    img.view().for_each([](const gray_f& p) { CHECK(p[0] == 0.0f); }); // nothing drawn
}

TEST_CASE("depth tests follow glDepthFunc", "[raster][depth]") {
    // A full-screen quad at z_ndc = 0 (z_w = 0.5) is drawn first with depth_always, then one at
    // z_ndc in {-0.5, 0, 0.5} (z_w 0.25, 0.5, 0.75) with the policy under test. Expected from
    // GL's definitions (incoming OP stored), written out as a table.
    struct row { float z_ndc; bool never, less, equal, lequal, greater, notequal, gequal, always; };
    const row table[] = {
        {-0.5f, false, true, false, true, false, true, false, true},
        {0.0f, false, false, true, true, false, false, true, true},
        {0.5f, false, false, false, false, true, true, true, true},
    };
    const auto quad = [](auto depth_policy, float z, float value, render_target<gray_f> t) {
        using D = decltype(depth_policy);
        const raster_options o = full_view(4, 4);
        const clip_vertex<gray_f> a{{-1, -1, z, 1}, gray_f{{value}}}, b{{1, -1, z, 1}, gray_f{{value}}},
            c{{1, 1, z, 1}, gray_f{{value}}}, d{{-1, 1, z, 1}, gray_f{{value}}};
        draw_triangle<D>(constant_program{}, o, a, b, c, 2, t);
        draw_triangle<D>(constant_program{}, o, a, c, d, 2, t);
    };
    const auto run = [&](auto policy, bool expected, float z_ndc) {
        image<gray_f> colour(4, 4, gray_f{{0}});
        image<float> depth(4, 4, 1.0f);
        const render_target<gray_f> t{colour.view(), depth.view()};
        quad(depth_always{}, 0.0f, 0.25f, t);
        quad(policy, z_ndc, 0.75f, t);
        const float expected_depth = expected ? z_ndc * 0.5f + 0.5f : 0.5f;
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
                CHECK(colour(x, y)[0] == (expected ? 0.75f : 0.25f));
                CHECK(depth(x, y) == expected_depth);
            }
    };
    for (const row& r : table) {
        INFO("z_ndc " << r.z_ndc);
        run(depth_never{}, r.never, r.z_ndc);
        run(depth_less{}, r.less, r.z_ndc);
        run(depth_equal{}, r.equal, r.z_ndc);
        run(depth_lequal{}, r.lequal, r.z_ndc);
        run(depth_greater{}, r.greater, r.z_ndc);
        run(depth_notequal{}, r.notequal, r.z_ndc);
        run(depth_gequal{}, r.gequal, r.z_ndc);
        run(depth_always{}, r.always, r.z_ndc);
    }
}

TEST_CASE("depth range mapping and screen-linear depth and no test without a depth view", "[raster][depth]") {
    // glDepthRange(0.2, 0.6): z_w = z_ndc * 0.2 + 0.4. A tilted triangle's depth is affine in
    // window space: z_w(x, y) evaluated at pixel centres, tolerance 1e-6.
    const int size = 32;
    image<gray_f> colour(size, size, gray_f{{0}});
    image<float> depth(size, size, 1.0f);
    raster_options o = full_view(size, size);
    o.view.depth_near = 0.2f;
    o.view.depth_far = 0.6f;
    // window vertices (0,0) z=-1, (32,0) z=1, (0,32) z=0  => z_ndc = -1 + x/16 + y/32
    const clip_vertex<gray_f> a{{-1, -1, -1, 1}, gray_f{{1}}}, b{{1, -1, 1, 1}, gray_f{{1}}}, c{{-1, 1, 0, 1}, gray_f{{1}}};
    draw_triangle(constant_program{}, o, a, b, c, 0, render_target<gray_f>{colour.view(), depth.view()});
    int checked = 0;
    for (int py = 0; py < size; ++py)
        for (int px = 0; px < size; ++px) {
            if (colour(px, size - 1 - py)[0] == 0) continue;
            const double z_ndc = -1 + (px + 0.5) / 16.0 + (py + 0.5) / 32.0;
            CHECK(double(depth(px, size - 1 - py)) == Approx(z_ndc * 0.2 + 0.4).margin(1e-6));
            ++checked;
        }
    CHECK(checked == 496); // centres with px + py + 1 < 32 (hypotenuse not owned): 31 * 32 / 2

    // without a depth view there is no test: even depth_never draws
    image<gray_f> plain(size, size, gray_f{{0}});
    draw_triangle<depth_never>(constant_program{}, o, a, b, c, 0, render_target<gray_f>{plain.view(), {}});
    int drawn = 0;
    plain.view().for_each([&](const gray_f& p) { drawn += p[0] == 1.0f; });
    CHECK(drawn == 496);
}

TEST_CASE("culling by facing and winding and the facing reported to setup", "[raster][cull]") {
    // window (y up): (1,1) (7,1) (1,7) is counter-clockwise.
    const glm::vec2 a{1, 1}, b{7, 1}, c{1, 7};
    struct expectation { cull_mode cull; winding front; bool draw_ccw, draw_cw; };
    const expectation cases[] = {
        {cull_mode::none, winding::ccw, true, true},          {cull_mode::back, winding::ccw, true, false},
        {cull_mode::front, winding::ccw, false, true},        {cull_mode::front_and_back, winding::ccw, false, false},
        {cull_mode::back, winding::cw, false, true},          {cull_mode::front, winding::cw, true, false},
    };
    for (const expectation& e : cases) {
        for (int order = 0; order < 2; ++order) {
            counted_target t(8, 8);
            std::vector<bool> facing;
            counting_program program{&t.counts, &t.setups, &facing};
            raster_options o = full_view(8, 8);
            o.cull = e.cull;
            o.front_face = e.front;
            const glm::vec2 second = order == 0 ? b : c, third = order == 0 ? c : b; // order 0: ccw
            draw_triangle(program, o, at_window(a.x, a.y, 8, 8), at_window(second.x, second.y, 8, 8),
                          at_window(third.x, third.y, 8, 8), 2, t.target());
            const bool expected = order == 0 ? e.draw_ccw : e.draw_cw;
            int written = 0;
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) written += t.counts(x, y);
            INFO("cull " << int(e.cull) << " front " << int(e.front) << " order " << order);
            // centres (px + .5, py + .5) with px, py >= 1 and px + py + 1 < 8: 1 + 2 + 3 + 4 + 5
            CHECK(written == (expected ? 15 : 0));
            CHECK(t.setups == (expected ? 1 : 0));
            if (expected) {
                REQUIRE(facing.size() == 1);
                const bool ccw = order == 0;
                CHECK(facing[0] == (ccw == (e.front == winding::ccw)));
            }
        }
    }
}

TEST_CASE("viewport offset and scissor by the target", "[raster][viewport]") {
    // viewport (4, 2, 8, 4) on a 16 x 8 target: a full-NDC quad fills window columns 4..11,
    // rows 2..5, i.e. image rows 8-1-5 .. 8-1-2 = 2..5.
    counted_target t(16, 8);
    raster_options o;
    o.view = {4, 2, 8, 4, 0, 1};
    const auto v = [](float x, float y) {
        // varying = window position for the counter: x_w = (x+1)*4 + 4, y_w = (y+1)*2 + 2
        return clip_vertex<glm::vec2>{{x, y, 0, 1}, {(x + 1) * 4 + 4, (y + 1) * 2 + 2}};
    };
    draw_triangle(t.program(), o, v(-1, -1), v(1, -1), v(1, 1), 2, t.target());
    draw_triangle(t.program(), o, v(-1, -1), v(1, 1), v(-1, 1), 2, t.target());
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            const bool inside = x >= 4 && x < 12 && y >= 2 && y < 6;
            CHECK(t.counts(x, y) == (inside ? 1 : 0));
        }
}

TEST_CASE("watertight: front faces of a closed sphere under glm::perspective tile its disc", "[raster][watertight]") {
    // A UV sphere (radius 1, centre (0, 0, -3), 24 x 48 quads) with back faces culled: every
    // pixel is written at most once, and every pixel whose centre lies 2 px inside the true
    // silhouette circle (tan(alpha) / tan(fov / 2) in NDC, sin(alpha) = 1/3) exactly once.
    // The varying (x_w w, y_w w, w) is affine in clip space, so perspective-correct
    // interpolation divided by its last component is the pixel centre (see homogeneous_counter).
    const int size = 96, stacks = 24, slices = 48;
    const glm::mat4 projection = glm::perspective(glm::radians(40.0f), 1.0f, 0.5f, 10.0f);
    struct homogeneous_counter {
        using varying = glm::vec3;
        using triangle_state = int;
        using colour_type = gray_f;
        image<int>* counts;
        int setup(const primitive<varying>&) const { return 0; }
        gray_f fragment(int, const varying& v) const {
            const int x = int(std::floor(v.x / v.z)), y = int(std::floor(v.y / v.z));
            if (x >= 0 && y >= 0 && x < counts->width() && y < counts->height())
                ++(*counts)(x, counts->height() - 1 - y);
            return gray_f{{1}};
        }
    };
    std::vector<clip_vertex<glm::vec3>> vertices;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double theta = std::acos(-1.0) * i / stacks, phi = 2 * std::acos(-1.0) * j / slices;
            const glm::vec4 eye(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                                float(-std::sin(theta) * std::sin(phi)) - 3.0f, 1.0f);
            const glm::vec4 clip = projection * eye;
            const float half = float(size) / 2;
            vertices.push_back({clip, {(clip.x + clip.w) * half, (clip.y + clip.w) * half, clip.w}});
        }
    std::vector<std::uint32_t> indices;
    const auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j)
            indices.insert(indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    image<int> counts(size, size, 0);
    image<gray_f> colour(size, size, gray_f{{0}});
    raster_options o = full_view(size, size);
    o.cull = cull_mode::back;
    draw_triangles(homogeneous_counter{&counts}, o, std::span<const clip_vertex<glm::vec3>>(vertices),
                   std::span<const std::uint32_t>(indices), 2, render_target<gray_f>{colour.view(), {}});
    const double radius_px = std::tan(std::asin(1.0 / 3.0)) / std::tan(glm::radians(20.0)) * size / 2;
    int doubled = 0, holes = 0, inside = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            doubled += counts(x, y) > 1;
            const double dx = x + 0.5 - size / 2.0, dy = y + 0.5 - size / 2.0;
            if (std::sqrt(dx * dx + dy * dy) < radius_px - 2) {
                ++inside;
                holes += counts(x, y) != 1;
            }
        }
    CHECK(doubled == 0);
    CHECK(holes == 0);
    CHECK(inside > 2000);
}

TEST_CASE("the walk's scaled 1/w: float quotients equal the double quotients rounded to float",
          "[raster][interpolation]") {
    // make_triangle_walk divides in float; the reference is the double quotient, at least
    // min_scaled_inv_w, rounded to float (what it computed before, and what the weights assume)
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> mantissa(1.0f, 2.0f);
    std::uniform_int_distribution<int> exponent(-120, 100), slot(0, 2);
    detail::raster_context ctx{};
    ctx.subpixel_bits = 8;
    detail::fixed_triangle tri{};
    tri.slot[0] = 0, tri.slot[1] = 1, tri.slot[2] = 2;
    tri.twice_area = 1;
    int floors = 0, ones = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        detail::window_vertex win[3]{};
        for (auto& v : win) v.inv_w = std::ldexp(mantissa(rng), exponent(rng));
        if (trial % 7 == 0) win[slot(rng)].inv_w = win[slot(rng)].inv_w; // ties for the largest
        const detail::triangle_walk walk = detail::make_triangle_walk(ctx, tri, win);
        double largest = std::max({double(win[0].inv_w), double(win[1].inv_w), double(win[2].inv_w)});
        for (int k = 0; k < 3; ++k) {
            const double s = double(win[k].inv_w) / largest;
            const float expected = float(std::max(s, detail::min_scaled_inv_w));
            if (walk.inv_w[std::size_t(k)] != expected) {
                INFO("inv_w " << win[0].inv_w << " " << win[1].inv_w << " " << win[2].inv_w << " corner " << k);
                CHECK(walk.inv_w[std::size_t(k)] == expected);
            }
            floors += expected == float(detail::min_scaled_inv_w);
            ones += expected == 1.0f;
        }
    }
    CHECK(floors > 1000); // the floor is reached
    CHECK(ones >= 200000); // the largest is exactly 1
}

TEST_CASE("trimmed row spans are exactly the covered columns of each row", "[raster][fill_rule]") {
    // row_span narrows the rows of wide triangles with a double estimate of each edge's crossing
    // settled by exact tests; the span must be every column whose centre the fill rule covers
    // and nothing else (the SIMD walker takes every column of it as covered)
    std::mt19937 rng(23);
    int spans = 0, empty_rows = 0, trimmed_triangles = 0, clipped = 0;
    for (int trial = 0; trial < 6000; ++trial) {
        const int bits = trial % 3 == 0 ? 4 : 8;
        raster_options o = full_view(300, 200);
        o.subpixel_bits = bits;
        o.rule = trial % 2 ? edge_rule::top_left : edge_rule::bottom_left;
        const detail::raster_context ctx = detail::make_context(o, 300, 200);
        // corners mostly near the target, some far outside it (large edge values), some on
        // pixel centres and edges (exact ties of the fill rule)
        const double reach = trial % 5 == 0 ? 200000.0 : 400.0;
        std::uniform_real_distribution<double> coord(-reach, reach);
        std::uniform_int_distribution<int> grid(-20, 320);
        std::int64_t x[3], y[3];
        for (int i = 0; i < 3; ++i) {
            if (trial % 4 == 1) {
                x[i] = std::int64_t(grid(rng)) << bits;
                y[i] = std::int64_t(grid(rng)) << bits;
            } else {
                x[i] = std::int64_t(std::llround((coord(rng) + 150.0) * double(1 << bits)));
                y[i] = std::int64_t(std::llround((coord(rng) + 100.0) * double(1 << bits)));
            }
        }
        if (trial % 7 == 3) { // a sliver: the third corner near the line through the first two
            x[2] = (x[0] + x[1]) / 2 + (trial % 3) - 1;
            y[2] = (y[0] + y[1]) / 2 + (trial % 5) - 2;
        }
        detail::fixed_triangle tri{};
        std::int64_t cross = 0;
        if (!detail::orient_snapped(ctx, x, y, tri, cross)) continue;
        detail::window_vertex win[3]{};
        for (auto& v : win) v.inv_w = 1.0f;
        const detail::triangle_walk walk = detail::make_triangle_walk(ctx, tri, win);
        if (!walk.trim) continue;
        ++trimmed_triangles;
        clipped += tri.column_begin == 0 || tri.column_end == 300;
        for (int row = tri.row_begin; row < tri.row_end; ++row) {
            int first = tri.column_end, last = tri.column_begin - 1;
            for (int c = tri.column_begin; c < tri.column_end; ++c) {
                bool covered = true;
                for (int k = 0; k < 3; ++k) covered = covered && walk.edge_at(k, c, row) - walk.bias[k] >= 0;
                if (covered) {
                    first = std::min(first, c);
                    last = std::max(last, c);
                }
            }
            int begin = -1, end = -1;
            std::int64_t e[3];
            const bool any = walk.row_span(tri, row, begin, end, e);
            if (first > last) {
                ++empty_rows;
                if (any) {
                    INFO("trial " << trial << " row " << row << ": no covered column, span " << begin << ".." << end);
                    CHECK(begin >= end);
                }
                continue;
            }
            ++spans;
            if (!any || begin != first || end != last + 1) {
                INFO("trial " << trial << " row " << row << ": covered " << first << ".." << last + 1 << ", span "
                              << begin << ".." << end << " (" << any << ")");
                CHECK(any);
                CHECK(begin == first);
                CHECK(end == last + 1);
                continue;
            }
            for (int k = 0; k < 3; ++k) CHECK(e[k] == walk.edge_at(k, begin, row));
        }
    }
    CHECK(trimmed_triangles > 1500);
    CHECK(clipped > 100);
    CHECK(spans > 100000);
    CHECK(empty_rows > 1000);
}

TEST_CASE("trim_span keeps exactly the columns an edge admits, at exact crossings too", "[raster][fill_rule]") {
    // edge values that reach 0 exactly at a column (the double estimate of the crossing is then
    // often a hair short of it) and values one off either side (with steps near 2^46 and
    // crossings thousands of columns on, a crossing one below a column can round onto it),
    // steps of both signs and of 1 to 2^46, ranges anywhere in a row
    std::mt19937_64 rng(29);
    std::uniform_int_distribution<std::int64_t> magnitude(1, std::int64_t(1) << 46);
    std::uniform_int_distribution<int> column(0, 2000), offset(-40, 5000), nudge(-1, 1);
    int narrowed = 0, rejected = 0;
    for (int trial = 0; trial < 100000; ++trial) {
        const std::int64_t step = (trial % 2 ? 1 : -1) * (trial % 3 == 0 ? std::int64_t(1 + trial % 17) : magnitude(rng));
        const int first = column(rng);
        // e reaches 0 at column first + zero_at, then nudged off it; the range around it
        const int zero_at = offset(rng);
        const int begin0 = trial % 4 == 0 ? first : std::max(first, first + zero_at - column(rng) % 130);
        const int end0 = begin0 + 1 + column(rng) % 260;
        const std::int64_t e = -step * zero_at + nudge(rng);
        int begin = begin0, end = end0;
        const bool any = detail::trim_span(e, step, 1.0 / double(step), first, begin, end);
        int lo = end0, hi = begin0 - 1;
        for (int c = begin0; c < end0; ++c)
            if (e + step * std::int64_t(c - first) >= 0) lo = std::min(lo, c), hi = std::max(hi, c);
        if (lo > hi) {
            ++rejected;
            if (any) CHECK(begin >= end);
            continue;
        }
        if (!any || begin != lo || end != hi + 1) {
            INFO("step " << step << " e " << e << " first " << first << " range " << begin0 << ".." << end0 << ": admits "
                         << lo << ".." << hi + 1 << ", span " << begin << ".." << end << " (" << any << ")");
            CHECK(any);
            CHECK(begin == lo);
            CHECK(end == hi + 1);
        }
        narrowed += begin != begin0 || end != end0;
    }
    CHECK(narrowed > 30000);
    CHECK(rejected > 10000);
}
