// The triangle rasterizer: homogeneous clipping, GL viewport transform, fixed-point edge functions with a top-left fill rule, depth-test and interpolation policies.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include <glm/vec4.hpp>

#include "color.hpp"
#include "detail/raster_clip.hpp"
#include "error.hpp"
#include "image.hpp"
#include "overflow.hpp"

namespace illum {

// ---------------------------------------------------------------- options

/// Which faces are discarded before rasterization (glCullFace with GL_CULL_FACE enabled;
/// `none` = culling disabled, `front_and_back` draws no triangle at all).
enum class cull_mode { none, back, front, front_and_back };

/// The orientation, in GL window coordinates (y up), of a front-facing triangle (glFrontFace).
enum class winding { ccw, cw };

/// Which edges own the pixel centres lying exactly on them. `top_left`: top and left edges,
/// "top" and "left" in the target image's y-down sense (D3D / llvmpipe default).
/// `bottom_left`: the same rule mirrored vertically (bottom and left edges).
enum class edge_rule { top_left, bottom_left };

/// glViewport + glDepthRange: the window rectangle [x, x + width) x [y, y + height) (window
/// origin bottom-left, y up) and the depth range. Limits (checked by the draw functions):
/// |x|, |y| <= 2^18, 0 <= width, height <= 2^18, depth_near and depth_far in [0, 1].
struct viewport {
    int x = 0, y = 0, width = 0, height = 0;
    float depth_near = 0, depth_far = 1;
};

/// Rasterizer state. `subpixel_bits` in [1, 8]: vertices are snapped to 1 / 2^subpixel_bits
/// of a pixel (llvmpipe uses 8).
struct raster_options {
    viewport view;
    int subpixel_bits = 8;
    cull_mode cull = cull_mode::none;
    winding front_face = winding::ccw;
    edge_rule rule = edge_rule::top_left;
};

/// A render target's pixel type: a Colour (pixels as shaded, after the overflow policy's
/// map) or rgba8, 8-bit RGBA as OSMesa and glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE) store it
/// (renderer::draw's clearing draw with tiled_execution: each tile is shaded in the colour
/// type and quantised by encode_rgba8 as it is written out).
template <class P>
concept TargetPixel = Colour<P> || std::same_as<P, rgba8>;

/// What a draw leaves in its target's depth view (Vulkan's store operation of a depth
/// attachment). keep: every pixel's depth after the draw, as an OpenGL depth buffer.
/// discard: depth is cleared, tested and written as usual while the draw runs, but the view's
/// pixels afterwards are unspecified; a clearing draw (renderer::draw with clear values) with
/// tiled_execution then keeps each tile's depth only in its worker's tile store and never
/// writes the view (for a frame of which only the colour image is wanted: 4 bytes a pixel of
/// memory traffic fewer).
enum class depth_store { keep, discard };

/// Where a draw writes: colour image (row 0 = top) and an optional depth image of the same
/// size (empty view: no depth test, no depth writes), and what the draw leaves in the depth
/// view (depth_store). Window row y is image row colour.height() - 1 - y. Targets are at most
/// 2^20 pixels wide and high.
template <TargetPixel P>
struct render_target {
    image_view<P> colour;
    image_view<float> depth;
    depth_store depth_after = depth_store::keep;
};

/// What a clearing draw (renderer::draw with clear values) sets every pixel of its target to
/// before it draws, as glClear of the colour and depth buffers with glClearColor and
/// glClearDepth: the colour as given (every channel finite), the depth (in [0, 1]) where the
/// target has a depth view. Checked by the draw before any pixel is written.
template <Colour C>
struct clear_values {
    C colour = C::zero();
    float depth = 1.0f;
};

/// A per-vertex value interpolated across a triangle: trivially copyable, default
/// constructible, with V + V and V * float (affine combinations), e.g. a colour or a struct
/// of glm::vec3 with those operators.
template <class V>
concept Varying = std::is_trivially_copyable_v<V> && std::default_initializable<V> &&
                  requires(const V& a, const V& b, float s) {
                      { a + b } -> std::convertible_to<V>;
                      { a * s } -> std::convertible_to<V>;
                  };

/// A vertex as the rasterizer takes it: clip-space position (x, y, z, w) and its varying.
template <class V>
struct clip_vertex {
    glm::vec4 position;
    V varying;
};

/// What a program's setup() sees, once per original (unclipped) triangle.
/// `vertices`: the triangle's varyings in submission order; `provoking`: the caller's slot
/// 0..2; `front_facing`: from the sign of the window-space area and raster_options::front_face.
template <class V>
struct primitive {
    const V* vertices[3];
    int provoking;
    bool front_facing;
};

/// A raster program: per-triangle setup (e.g. flat shading's one evaluation, two-sided
/// material choice) and per-fragment colour from the interpolated varying.
template <class P>
concept RasterProgram = requires {
    typename P::varying;
    typename P::triangle_state;
    typename P::colour_type;
} && Varying<typename P::varying> && Colour<typename P::colour_type> &&
    requires(const P& p, const primitive<typename P::varying>& prim, const typename P::triangle_state& state,
             const typename P::varying& v) {
        { p.setup(prim) } -> std::convertible_to<typename P::triangle_state>;
        { p.fragment(state, v) } -> std::convertible_to<typename P::colour_type>;
    };

// ---------------------------------------------------------------- depth tests

/// A depth comparison (glDepthFunc): `pass(incoming, stored)`; a passing fragment is drawn
/// and its depth written.
template <class D>
concept DepthTest = requires(float incoming, float stored) {
    { D::pass(incoming, stored) } -> std::convertible_to<bool>;
};

/// GL_NEVER
struct depth_never { static constexpr bool pass(float, float) noexcept { return false; } };
/// GL_LESS (OpenGL's default): incoming < stored
struct depth_less { static constexpr bool pass(float incoming, float stored) noexcept { return incoming < stored; } };
/// GL_EQUAL
struct depth_equal { static constexpr bool pass(float incoming, float stored) noexcept { return incoming == stored; } };
/// GL_LEQUAL
struct depth_lequal { static constexpr bool pass(float incoming, float stored) noexcept { return incoming <= stored; } };
/// GL_GREATER
struct depth_greater { static constexpr bool pass(float incoming, float stored) noexcept { return incoming > stored; } };
/// GL_NOTEQUAL
struct depth_notequal { static constexpr bool pass(float incoming, float stored) noexcept { return incoming != stored; } };
/// GL_GEQUAL
struct depth_gequal { static constexpr bool pass(float incoming, float stored) noexcept { return incoming >= stored; } };
/// GL_ALWAYS
struct depth_always { static constexpr bool pass(float, float) noexcept { return true; } };

// ---------------------------------------------------------------- interpolation

/// How varyings are weighted at a pixel from its screen-space barycentrics b_i (b_i >= 0,
/// sum 1) and the vertices' 1/w_i (scaled to (0, 1] per triangle; only ratios matter).
/// `weights(b, inv_w)` returns the weights of the three vertices; at a vertex (b = e_i) both
/// policies return exactly e_i.
template <class I>
concept Interpolation = requires(const std::array<float, 3>& b) {
    { I::weights(b, b) } -> std::same_as<std::array<float, 3>>;
};

/// OpenGL's perspective-correct interpolation (GL 2.1 eq. 3.6):
/// w_i = (b_i / w_i) / sum_j (b_j / w_j).
struct perspective_correct {
    template <class S>
    static constexpr std::array<S, 3> weights(const std::array<S, 3>& b, const std::array<S, 3>& inv_w) noexcept {
        const S t0 = b[0] * inv_w[0], t1 = b[1] * inv_w[1], t2 = b[2] * inv_w[2];
        const S sum = t0 + t1 + t2; // > 0: some b_i >= 1/3 and inv_w_i >= 1e-30
        return {t0 / sum, t1 / sum, t2 / sum};
    }
};

/// Plain screen-space (affine) interpolation, the textbook's scanline formulas
/// I_a = I1 + (I2 - I1)(y - y1)/(y2 - y1), ..., I_p = I_a + (I_b - I_a)(x - x_a)/(x_b - x_a).
struct screen_linear {
    template <class S>
    static constexpr std::array<S, 3> weights(const std::array<S, 3>& b, const std::array<S, 3>&) noexcept {
        return b;
    }
};

static_assert(DepthTest<depth_less> && Interpolation<perspective_correct> && Interpolation<screen_linear>);

// ---------------------------------------------------------------- internals

namespace detail {

inline constexpr int max_viewport_extent = 1 << 18;
inline constexpr int max_target_extent = 1 << 20;
/// Half-width of the x/y guard band, in pixels from the viewport centre: window coordinates
/// stay within +-2^21.6 pixels, so 8-bit fixed point stays below 2^30 and every edge
/// function product below 2^62.
inline constexpr double guard_band_pixels = double(1 << 20);
/// Smallest w kept by the w clip plane: 1/w stays finite in float.
inline constexpr double min_clip_w = 1e-30;
/// Smallest scaled 1/w used for perspective weights (keeps the weight sum positive).
inline constexpr double min_scaled_inv_w = 1e-30;

/// Everything derived from raster_options and the target once per draw call.
struct raster_context {
    float scale_x, offset_x, scale_y, offset_y, scale_z, offset_z; // NDC -> image space (y down)
    float depth_min, depth_max;
    double guard_x, guard_y; // |x_ndc| <= guard_x, |y_ndc| <= guard_y
    int column_begin, column_end, row_begin, row_end; // scissor: viewport & target, image rows
    int subpixel_bits;
    cull_mode cull;
    bool ccw_is_front;
    bool top_rule; // top_left (true) or bottom_left (false)
    /// Pixels past the end of any row span, up to the scissor's last column and this many
    /// beyond, that a batched walk may read and write back unchanged (0: none; a worker's
    /// tile_store, whose rows run on into each other and into padding, has some): lets a span's
    /// last, partial batch of depth and colour be blended and stored whole.
    int rewritable_overrun = 0;
};

inline void validate_options(const raster_options& o, int target_width, int target_height, const char* where) {
    const viewport& v = o.view;
    require(v.width >= 0 && v.height >= 0, where, "viewport width and height must be >= 0");
    require(v.width <= max_viewport_extent && v.height <= max_viewport_extent, where,
            "viewport width and height must be <= 2^18");
    require(v.x >= -max_viewport_extent && v.x <= max_viewport_extent && v.y >= -max_viewport_extent &&
                v.y <= max_viewport_extent,
            where, "viewport x and y must be within [-2^18, 2^18]");
    require(v.depth_near >= 0 && v.depth_near <= 1 && v.depth_far >= 0 && v.depth_far <= 1, where,
            "depth_near and depth_far must be in [0, 1]");
    require(o.subpixel_bits >= 1 && o.subpixel_bits <= 8, where, "subpixel_bits must be in [1, 8]");
    // enumerations cast from out-of-range integers would otherwise pick a rule silently
    require(o.cull == cull_mode::none || o.cull == cull_mode::back || o.cull == cull_mode::front ||
                o.cull == cull_mode::front_and_back,
            where, "cull must be a cull_mode enumerator");
    require(o.front_face == winding::ccw || o.front_face == winding::cw, where, "front_face must be a winding enumerator");
    require(o.rule == edge_rule::top_left || o.rule == edge_rule::bottom_left, where,
            "rule must be an edge_rule enumerator");
    require(target_width <= max_target_extent && target_height <= max_target_extent, where,
            "render target width and height must be <= 2^20");
}

template <TargetPixel P>
void validate_target(const render_target<P>& t, const char* where) {
    require(t.depth.empty() || (t.depth.width() == t.colour.width() && t.depth.height() == t.colour.height()),
            where, "target depth view must be empty or the size of the colour view");
    require(t.depth_after == depth_store::keep || t.depth_after == depth_store::discard, where,
            "target depth_after must be depth_store::keep or depth_store::discard");
}

/// What of `t` a clearing draw must leave set for its caller: all of it, or with
/// depth_store::discard its colour only (the depth view dropped).
template <TargetPixel P>
render_target<P> kept_after_draw(render_target<P> t) noexcept {
    if (t.depth_after == depth_store::discard) t.depth = {};
    return t;
}

template <Colour C>
void validate_clear(const clear_values<C>& clear, const char* where) {
    for (std::size_t i = 0; i < C::channels; ++i)
        require(is_finite(clear.colour[i]), where, "clear colour channels must be finite");
    require(clear.depth >= 0.0f && clear.depth <= 1.0f, where, "clear depth must be in [0, 1] (and not NaN)");
}

/// Sets `count` consecutive pixels from `first` to `value`: a run of 16 copies is copied whole,
/// then doubled (a fill of e.g. 12-byte rgb_f pixels from a runtime value is otherwise a store
/// loop per pixel that reloads the value, which may alias the destination).
template <class P>
void fill_run(P* first, std::size_t count, const P& value) noexcept {
    static_assert(std::is_trivially_copyable_v<P>);
    constexpr std::size_t block = 16;
    if (count < block) {
        for (std::size_t i = 0; i < count; ++i) std::memcpy(static_cast<void*>(first + i), &value, sizeof(P));
        return;
    }
    for (std::size_t i = 0; i < block; ++i) std::memcpy(static_cast<void*>(first + i), &value, sizeof(P));
    std::size_t done = block;
    while (done < count) { // first[0, done) holds the value: copy it onwards, doubling
        const std::size_t n = std::min(done, count - done);
        std::memcpy(static_cast<void*>(first + done), first, n * sizeof(P));
        done += n;
    }
}

/// Sets the pixels [column_begin, column_end) x [row_begin, row_end) of `target` (colour, and
/// depth when it has a depth view) to `clear`'s values. The rectangle lies inside the target.
/// An rgba8 target gets encode_rgba8 of the clear colour.
template <TargetPixel P, Colour C>
void clear_rectangle(const render_target<P>& target, const clear_values<C>& clear, int column_begin, int column_end,
                     int row_begin, int row_end) noexcept {
    if (column_end <= column_begin) return;
    const std::size_t n = std::size_t(column_end - column_begin);
    P colour;
    if constexpr (std::is_same_v<P, C>)
        colour = clear.colour;
    else
        colour = encode_rgba8(clear.colour);
    for (int y = row_begin; y < row_end; ++y) {
        fill_run(target.colour.row(y) + column_begin, n, colour);
        if (!target.depth.empty()) fill_run(target.depth.row(y) + column_begin, n, clear.depth);
    }
}

inline raster_context make_context(const raster_options& o, int target_width, int target_height) {
    const viewport& v = o.view;
    raster_context ctx{};
    const float half_w = float(v.width) * 0.5f, half_h = float(v.height) * 0.5f;
    // x_w = x_ndc * w/2 + (x + w/2);  y_image = H - y_w = y_ndc * (-h/2) + (H - (y + h/2))
    ctx.scale_x = half_w;
    ctx.offset_x = float(v.x) + half_w;
    ctx.scale_y = -half_h;
    ctx.offset_y = float(target_height) - (float(v.y) + half_h);
    ctx.scale_z = (v.depth_far - v.depth_near) * 0.5f;
    ctx.offset_z = (v.depth_near + v.depth_far) * 0.5f;
    ctx.depth_min = v.depth_near < v.depth_far ? v.depth_near : v.depth_far;
    ctx.depth_max = v.depth_near < v.depth_far ? v.depth_far : v.depth_near;
    ctx.guard_x = guard_band_pixels / (v.width > 0 ? double(half_w) : 1.0);
    ctx.guard_y = guard_band_pixels / (v.height > 0 ? double(half_h) : 1.0);
    const auto clamp = [](int value, int lo, int hi) { return value < lo ? lo : (value > hi ? hi : value); };
    ctx.column_begin = clamp(v.x, 0, target_width);
    ctx.column_end = clamp(v.x + v.width, 0, target_width);
    ctx.row_begin = clamp(target_height - (v.y + v.height), 0, target_height);
    ctx.row_end = clamp(target_height - v.y, 0, target_height);
    ctx.subpixel_bits = o.subpixel_bits;
    ctx.cull = o.cull;
    ctx.ccw_is_front = o.front_face == winding::ccw;
    ctx.top_rule = o.rule == edge_rule::top_left;
    return ctx;
}

/// A vertex after the viewport transform (image space, y down) with its depth and 1/w.
struct window_vertex {
    float x, y, z, inv_w;
};

/// A triangle snapped to fixed point, oriented so that its edge functions are >= 0 inside.
struct fixed_triangle {
    std::int64_t x[3], y[3];
    std::int64_t twice_area; // > 0 after orientation
    int slot[3];             // which input vertex each corner is
    int column_begin, column_end, row_begin, row_end; // bounding box & scissor, half-open
};

/// llvmpipe's subpixel_snap: round(v * 2^bits), halves away from zero.
inline std::int64_t snap(float v, int bits) noexcept {
    const float scaled = v * float(1 << bits);
    return scaled >= 0.0f ? std::int64_t(scaled + 0.5f) : std::int64_t(scaled - 0.5f);
}

/// Signed doubled area in image space (y down): > 0 is clockwise on screen, i.e. clockwise
/// in GL window coordinates mirrored, so GL counter-clockwise gives < 0.
inline std::int64_t fixed_cross(const std::int64_t* x, const std::int64_t* y) noexcept {
    return (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
}

/// Snaps and orients a window-space triangle; returns false when it has zero area or covers
/// no pixel centre of the scissor box. `cross` gets the signed doubled area before orienting.
inline bool orient_snapped(const raster_context& ctx, const std::int64_t* x, const std::int64_t* y,
                           fixed_triangle& out, std::int64_t& cross) noexcept;
inline bool orient_crossed(const raster_context& ctx, const std::int64_t* x, const std::int64_t* y,
                           std::int64_t cross, fixed_triangle& out) noexcept;

inline bool snap_triangle(const raster_context& ctx, const window_vertex* v, fixed_triangle& out,
                          std::int64_t& cross) noexcept {
    const int bits = ctx.subpixel_bits;
    std::int64_t x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = snap(v[i].x - 0.5f, bits); // pixel centres land on integer multiples of 2^bits
        y[i] = snap(v[i].y - 0.5f, bits);
    }
    return orient_snapped(ctx, x, y, out, cross);
}

/// snap_triangle's second half, for corners already snapped (x, y: 2^bits fixed point, pixel
/// centres on integer multiples of 2^bits).
inline bool orient_snapped(const raster_context& ctx, const std::int64_t* x, const std::int64_t* y,
                           fixed_triangle& out, std::int64_t& cross) noexcept {
    cross = fixed_cross(x, y);
    return cross != 0 && orient_crossed(ctx, x, y, cross, out);
}

/// orient_snapped for a triangle whose signed doubled area `cross` = fixed_cross(x, y) != 0 is
/// known.
inline bool orient_crossed(const raster_context& ctx, const std::int64_t* x, const std::int64_t* y,
                           std::int64_t cross, fixed_triangle& out) noexcept {
    const int bits = ctx.subpixel_bits;
    // corners 0, 1, 2 when clockwise on screen (cross > 0), else 0, 2, 1: selects, not loads
    // through an index array (which waited on the corners just stored: 4 % of the Gouraud
    // 200k frame in perf)
    const bool clockwise = cross > 0;
    out.x[0] = x[0];
    out.y[0] = y[0];
    out.slot[0] = 0;
    out.x[1] = clockwise ? x[1] : x[2];
    out.y[1] = clockwise ? y[1] : y[2];
    out.slot[1] = clockwise ? 1 : 2;
    out.x[2] = clockwise ? x[2] : x[1];
    out.y[2] = clockwise ? y[2] : y[1];
    out.slot[2] = clockwise ? 2 : 1;
    std::int64_t xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
    for (int i = 0; i < 3; ++i) {
        xmin = x[i] < xmin ? x[i] : xmin;
        xmax = x[i] > xmax ? x[i] : xmax;
        ymin = y[i] < ymin ? y[i] : ymin;
        ymax = y[i] > ymax ? y[i] : ymax;
    }
    out.twice_area = cross > 0 ? cross : -cross;
    const std::int64_t one = std::int64_t(1) << bits;
    // pixel p is a candidate when p * 2^bits lies in [min, max]
    const std::int64_t c0 = (xmin + one - 1) >> bits, c1 = (xmax >> bits) + 1;
    const std::int64_t r0 = (ymin + one - 1) >> bits, r1 = (ymax >> bits) + 1;
    out.column_begin = int(c0 > ctx.column_begin ? c0 : ctx.column_begin);
    out.column_end = int(c1 < ctx.column_end ? c1 : ctx.column_end);
    out.row_begin = int(r0 > ctx.row_begin ? r0 : ctx.row_begin);
    out.row_end = int(r1 < ctx.row_end ? r1 : ctx.row_end);
    return out.column_begin < out.column_end && out.row_begin < out.row_end;
}

/// Whether a triangle of the given facing survives culling.
inline bool survives_cull(cull_mode cull, bool front_facing) noexcept {
    switch (cull) {
    case cull_mode::none: return true;
    case cull_mode::back: return front_facing;
    case cull_mode::front: return !front_facing;
    case cull_mode::front_and_back: return false;
    }
    return false;
}

/// Facing of a triangle whose image-space doubled area is `cross` (< 0: GL counter-clockwise);
/// the exact integer area of a snapped triangle, or a clipped polygon's sum in double.
template <class T>
inline bool is_front_facing(const raster_context& ctx, T cross) noexcept {
    const bool ccw = cross < T(0);
    return ccw == ctx.ccw_is_front;
}

/// Narrows [begin, end) (not empty) of one row to exactly the columns c where the biased edge
/// value e + step (c - first) >= 0, `e` being its value at column `first` (the row's
/// bounding-box start) and `inv_step` 1 / step in double. The crossing -e / step is estimated
/// in double (one multiplication, relative error a few 2^-53: within a column of the exact one
/// across any row) and settled by exact 64-bit tests of the columns next to it, so the span
/// holds every column the edge admits and no other. Returns false when no column qualifies.
inline bool trim_span(std::int64_t e, std::int64_t step, double inv_step, int first, int& begin, int& end) noexcept {
    const auto admits = [&](int c) { return e + step * std::int64_t(c - first) >= 0; };
    if (step == 0) return e >= 0;
    const auto estimate = [&](int lo, int hi) { // the crossing's column, clamped to [lo, hi]
        const double c = double(first) - double(e) * inv_step;
        return c <= double(lo) ? lo : (c >= double(hi) ? hi : int(c));
    };
    if (step > 0) { // admitted from some column on
        if (admits(begin)) return true;
        if (!admits(end - 1)) return false;
        // the first admitted column, first + ceil(crossing), lies in (begin, end - 1]; the
        // estimate, first + floor of a crossing computed within a column of the exact one, is
        // never past it, at most one short
        int c = estimate(begin + 1, end - 1);
        while (!admits(c)) ++c;
        begin = c;
    } else { // admitted up to some column
        if (admits(end - 1)) return true; // and so does every column before it
        if (!admits(begin)) return false;
        // the last admitted column, first + floor(crossing), lies in [begin, end - 1); the
        // estimate may be one past it (a crossing just short of a column, rounded onto it) or
        // one short (a crossing exactly at a column, rounded below it)
        int c = estimate(begin, end - 2);
        while (!admits(c)) --c;
        while (admits(c + 1)) ++c;
        end = c + 1;
    }
    return true;
}

/// The per-triangle constants of a walk over a snapped triangle (for_each_fragment and the
/// SIMD span walker of detail/raster_simd.hpp share them). Edge k is opposite corner k (from
/// corner k+1 to corner k+2) and its value weights corner k; `bias[k]` is 1 when the edge
/// does not own the centres on it (the fill rule), so a pixel is covered when e_k - bias_k >=
/// 0 for every k.
struct triangle_walk {
    std::int64_t step_x[3], step_y[3], bias[3], origin[3];
    std::int64_t column_step[3]; // edge value increment per pixel column: step_x << bits
    double inv_column_step[3];   // 1 / column_step (trimmed walks only; 0 where the step is 0)
    float area;                  // float(twice_area) > 0
    std::array<float, 3> inv_w;  // 1/w of the corners scaled so the largest is 1
    float z[3];                  // window z of the corners
    int bits;
    bool trim; // wide bounding box: rows are narrowed with trim_span

    /// Edge value k at pixel (column, row), exact.
    std::int64_t edge_at(int k, int column, int row) const noexcept {
        return origin[k] + step_x[k] * (std::int64_t(column) << bits) + step_y[k] * (std::int64_t(row) << bits);
    }

    /// The columns of image row `row` to test, [begin, end), and the edge values at column
    /// `begin`; false when no column can be covered. Every covered pixel of the row lies in the
    /// span; for wide triangles (`trim`) the span is exactly the row's covered columns.
    bool row_span(const fixed_triangle& tri, int row, int& begin, int& end, std::int64_t (&e)[3]) const noexcept {
        begin = tri.column_begin;
        end = tri.column_end;
        for (int k = 0; k < 3; ++k) e[k] = edge_at(k, begin, row);
        if (trim) {
            // the columns every edge admits (with its fill-rule bias): the covered ones, so
            // wide triangles skip the rest of their bounding box
            const int first = tri.column_begin;
            if (!trim_span(e[0] - bias[0], column_step[0], inv_column_step[0], first, begin, end) ||
                !trim_span(e[1] - bias[1], column_step[1], inv_column_step[1], first, begin, end) ||
                !trim_span(e[2] - bias[2], column_step[2], inv_column_step[2], first, begin, end))
                return false;
            const std::int64_t skipped = begin - tri.column_begin;
            for (int k = 0; k < 3; ++k) e[k] += column_step[k] * skipped;
        }
        return true;
    }
};

/// The walk constants of a snapped triangle and its window vertices.
inline triangle_walk make_triangle_walk(const raster_context& ctx, const fixed_triangle& tri,
                                        const window_vertex* win) noexcept {
    triangle_walk w;
    w.bits = ctx.subpixel_bits;
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const std::int64_t dx = tri.x[j] - tri.x[i], dy = tri.y[j] - tri.y[i];
        // E(P) = dx (P_y - y_i) - dy (P_x - x_i); increases towards the interior
        w.step_x[k] = -dy;
        w.step_y[k] = dx;
        w.origin[k] = -dx * tri.y[i] + dy * tri.x[i];
        // interior to the right (dy < 0) = left edge; horizontal edge with interior below
        // (dx > 0) = top edge, interior above (dx < 0) = bottom edge
        const bool owned = dy < 0 || (dy == 0 && (ctx.top_rule ? dx > 0 : dx < 0));
        w.bias[k] = owned ? 0 : 1;
        w.column_step[k] = w.step_x[k] << w.bits;
    }
    w.area = float(tri.twice_area);
    const window_vertex& w0 = win[tri.slot[0]];
    const window_vertex& w1 = win[tri.slot[1]];
    const window_vertex& w2 = win[tri.slot[2]];
    // 1/w scaled so the largest is 1 (weights only depend on ratios), at least
    // min_scaled_inv_w rounded to float: max(float(a / L), float(m)) with a / L and m exact is
    // float(max(a / L, m)) (rounding is monotonic), and the float quotient of floats a and L is
    // their double quotient rounded to float (53 >= 2 * 24 + 2 bits: rounding twice cannot
    // differ from rounding once), so float divisions give what the double ones gave
    float largest = w0.inv_w > w1.inv_w ? w0.inv_w : w1.inv_w;
    largest = w2.inv_w > largest ? w2.inv_w : largest;
    constexpr float floor_inv_w = float(min_scaled_inv_w);
    const auto scaled = [&](float inv_w) {
        const float s = inv_w / largest;
        return s > floor_inv_w ? s : floor_inv_w;
    };
    w.inv_w = {scaled(w0.inv_w), scaled(w1.inv_w), scaled(w2.inv_w)};
    w.z[0] = w0.z;
    w.z[1] = w1.z;
    w.z[2] = w2.z;
    w.trim = tri.column_end - tri.column_begin > 16;
    for (int k = 0; k < 3; ++k)
        w.inv_column_step[k] = w.trim && w.column_step[k] != 0 ? 1.0 / double(w.column_step[k]) : 0.0;
    return w;
}

/// Whether and how an interpolated varying V is kept within its three corners' range,
/// component by component: the exact interpolant, a convex combination, is, but the rounded
/// weights do not sum to exactly 1 (a triangle of one colour 0.5 came out 0.49999997 at some
/// pixels, 127 instead of 128 in eight bits). `of(v0, v1, v2)` gives {lowest, highest} once a
/// triangle, `bound(v, range)` sets v = max(min(v, highest), lowest): a rounded value moves only
/// towards the exact one, a vertex's own value stays exact, one colour is drawn exactly, and a
/// NaN becomes `highest`. For colours (here) and the GL facade's two-sided colours (gl.hpp);
/// other varyings (Phong's position and normal) are used as interpolated.
template <class V>
struct varying_range {
    static constexpr bool applies = false;
};
template <Colour V>
struct varying_range<V> {
    static constexpr bool applies = true;
    static constexpr std::array<V, 2> of(const V& a, const V& b, const V& c) noexcept {
        std::array<V, 2> r{a, a};
        for (std::size_t i = 0; i < V::channels; ++i) {
            r[0][i] = illum::min(illum::min(a[i], b[i]), c[i]);
            r[1][i] = illum::max(illum::max(a[i], b[i]), c[i]);
        }
        return r;
    }
    static constexpr void bound(V& v, const std::array<V, 2>& r) noexcept {
        for (std::size_t i = 0; i < V::channels; ++i) v[i] = illum::max(illum::min(v[i], r[1][i]), r[0][i]);
    }
};

/// Walks one snapped triangle: the hot loop. Edge functions are exact 64-bit integers
/// stepped per pixel; a centre on an edge is inside only when the rule owns that edge. Each
/// covered pixel that passes the depth test (which writes its depth) is handed to
/// emit(destination pixel, interpolated varying), row by row, left to right. fill_triangle
/// shades it at once, the SIMD fragment queue (simd_raster.hpp) stores it for a batch: both
/// see the same fragments.
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class V, class Pixel, class Emit>
void for_each_fragment(const raster_context& ctx, const fixed_triangle& tri, const window_vertex* win,
                       const V* const* vars, const render_target<Pixel>& target, Emit&& emit) {
    const triangle_walk walk = make_triangle_walk(ctx, tri, win);
    const float area = walk.area;
    const std::array<float, 3> inv_w = walk.inv_w;
    const V& v0 = *vars[tri.slot[0]];
    const V& v1 = *vars[tri.slot[1]];
    const V& v2 = *vars[tri.slot[2]];
    // a colour varying stays within its corners' range, channel by channel (varying_range)
    [[maybe_unused]] const auto range = [&] {
        if constexpr (varying_range<V>::applies)
            return varying_range<V>::of(v0, v1, v2);
        else
            return 0;
    }();
    const auto interpolated = [&](const std::array<float, 3>& w) {
        V v = v0 * w[0] + v1 * w[1] + v2 * w[2];
        if constexpr (varying_range<V>::applies) varying_range<V>::bound(v, range);
        return v;
    };
    const float z0 = walk.z[0], z1 = walk.z[1], z2 = walk.z[2];
    const float depth_min = ctx.depth_min, depth_max = ctx.depth_max;
    const std::int64_t bias[3] = {walk.bias[0], walk.bias[1], walk.bias[2]};
    const std::int64_t sx0 = walk.column_step[0], sx1 = walk.column_step[1], sx2 = walk.column_step[2];
    for (int row = tri.row_begin; row < tri.row_end; ++row) {
        int begin, end;
        std::int64_t e[3];
        if (!walk.row_span(tri, row, begin, end, e)) continue;
        std::int64_t e0 = e[0], e1 = e[1], e2 = e[2];
        Pixel* colour_row = target.colour.row(row);
        [[maybe_unused]] float* depth_row = nullptr;
        if constexpr (HasDepth) depth_row = target.depth.row(row);
        for (int column = begin; column < end; ++column, e0 += sx0, e1 += sx1, e2 += sx2) {
            if (((e0 - bias[0]) | (e1 - bias[1]) | (e2 - bias[2])) < 0) continue;
            const std::array<float, 3> b{float(e0) / area, float(e1) / area, float(e2) / area};
            if constexpr (HasDepth) {
                float z = b[0] * z0 + b[1] * z1 + b[2] * z2;
                z = z < depth_min ? depth_min : (z > depth_max ? depth_max : z);
                if (!Depth::pass(z, depth_row[column])) continue;
                depth_row[column] = z;
            }
            const std::array<float, 3> w = Interp::weights(b, inv_w);
            emit(colour_row + column, interpolated(w));
        }
    }
}

/// A shaded colour as a target pixel of type P holds it: the colour itself, or encode_rgba8 of
/// it in an rgba8 pixel (a clearing draw's tile store for an rgba8 target, execution.hpp: the
/// same bytes as quantising the finished float tile, since every pixel write replaces the
/// pixel and nothing reads colours back).
template <class P, Colour C>
constexpr P as_pixel(const C& c) noexcept {
    if constexpr (std::is_same_v<P, C>)
        return c;
    else
        return encode_rgba8(c);
}

/// Fills one snapped triangle, shading each fragment as it is found. The target's pixels are
/// the program's colour type, or rgba8 (as_pixel).
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow, class Pixel>
void fill_triangle(const Program& program, const typename Program::triangle_state& state, const raster_context& ctx,
                   const fixed_triangle& tri, const window_vertex* win, const typename Program::varying* const* vars,
                   const render_target<Pixel>& target, const Overflow& overflow) {
    using V = typename Program::varying;
    for_each_fragment<Depth, Interp, HasDepth>(ctx, tri, win, vars, target, [&](Pixel* pixel, const V& varying) {
        *pixel = as_pixel<Pixel>(overflow.map(program.fragment(state, varying)));
    });
}

/// Fills one snapped triangle with the program's own fill when it provides one (a type
/// `Program::batched_fill` with `fill<Depth, Interp, HasDepth>(...)` taking fill_triangle's
/// arguments, e.g. the SIMD fragment batches of simd_raster.hpp), else with fill_triangle.
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow, class Pixel>
void fill_with_program(const Program& program, const typename Program::triangle_state& state,
                       const raster_context& ctx, const fixed_triangle& tri, const window_vertex* win,
                       const typename Program::varying* const* vars, const render_target<Pixel>& target,
                       const Overflow& overflow) {
    if constexpr (requires { typename Program::batched_fill; })
        Program::batched_fill::template fill<Depth, Interp, HasDepth>(program, state, ctx, tri, win, vars, target,
                                                                      overflow);
    else
        fill_triangle<Depth, Interp, HasDepth>(program, state, ctx, tri, win, vars, target, overflow);
}

/// All four components finite: v - v is 0 for finite v and NaN for +-Inf or NaN.
inline bool finite4(const glm::vec4& p) noexcept {
    return ((p.x - p.x) + (p.y - p.y) + (p.z - p.z) + (p.w - p.w)) == 0.0f;
}

/// Bit k set when p is outside view-volume plane k (x<-w, x>w, y<-w, y>w, z<-w, z>w).
inline unsigned outcode(const glm::vec4& p) noexcept {
    return unsigned(p.x < -p.w) | unsigned(p.x > p.w) << 1 | unsigned(p.y < -p.w) << 2 | unsigned(p.y > p.w) << 3 |
           unsigned(p.z < -p.w) << 4 | unsigned(p.z > p.w) << 5;
}

/// How raster_one treats a triangle (also used to bin triangles into tiles, execution.hpp).
enum class triangle_path { rejected, direct, clipped };

/// A triangle drawn without clipping: window vertices, its snapped form and its facing.
struct direct_triangle {
    window_vertex win[3];
    fixed_triangle tri;
    bool front = true;
};

/// What the classification of a triangle needs of one vertex, computed once per vertex (the tiled driver
/// computes it once for all the triangles sharing the vertex): finiteness, the outcode, whether
/// the vertex can be drawn without clipping (between near and far, w >= min_clip_w, inside
/// the guard band) and, when it can, its window position and snapped corner.
struct prepared_vertex {
    window_vertex win;  // drawable only
    std::int64_t x, y;  // snap(win.x - 0.5), snap(win.y - 0.5): pixel centres on multiples of 2^bits; drawable only
    unsigned code;      // outcode(); finite only
    bool finite, drawable;
};

/// The classification's per-vertex part for clip-space position p.
inline prepared_vertex prepare_vertex(const raster_context& ctx, const glm::vec4& p) noexcept {
    prepared_vertex v{};
    v.finite = finite4(p);
    if (!v.finite) return v;
    v.code = outcode(p);
    const double w = p.w;
    v.drawable = (v.code & 0x30u) == 0 && w >= min_clip_w && std::abs(double(p.x)) <= ctx.guard_x * w &&
                 std::abs(double(p.y)) <= ctx.guard_y * w;
    if (!v.drawable) return v;
    const float inv_w = 1.0f / p.w;
    v.win = {p.x * inv_w * ctx.scale_x + ctx.offset_x, p.y * inv_w * ctx.scale_y + ctx.offset_y,
             p.z * inv_w * ctx.scale_z + ctx.offset_z, inv_w};
    v.x = snap(v.win.x - 0.5f, ctx.subpixel_bits);
    v.y = snap(v.win.y - 0.5f, ctx.subpixel_bits);
    return v;
}

/// Classifies a triangle from its prepared corners: rejects it when it certainly writes nothing
/// (a non-finite corner, all corners outside one view-volume plane; unclipped: zero snapped
/// area, no pixel centre in the scissor, or culled), sends it to the clipper when a corner is
/// beyond the near/far planes, below w = min_clip_w or outside the guard band, and otherwise
/// fills `out` (window corners, snapped triangle, facing). Valid for any scissor of the same
/// draw: the prepared data depends only on the viewport transform, guard band and subpixel_bits.
inline triangle_path classify_prepared(const raster_context& ctx, const prepared_vertex* const v[3],
                                       direct_triangle& out) noexcept {
    if (!v[0]->finite || !v[1]->finite || !v[2]->finite) return triangle_path::rejected;
    if (v[0]->code & v[1]->code & v[2]->code) return triangle_path::rejected; // entirely outside one plane
    if (!(v[0]->drawable && v[1]->drawable && v[2]->drawable)) return triangle_path::clipped;
    const std::int64_t x[3] = {v[0]->x, v[1]->x, v[2]->x}, y[3] = {v[0]->y, v[1]->y, v[2]->y};
    // facing and culling before the bounding box: culled triangles (half of a closed mesh's)
    // skip it; either test alone rejects, so the order does not change the result
    const std::int64_t cross = fixed_cross(x, y);
    if (cross == 0) return triangle_path::rejected;
    out.front = is_front_facing(ctx, cross);
    if (!survives_cull(ctx.cull, out.front)) return triangle_path::rejected;
    if (!orient_crossed(ctx, x, y, cross, out.tri)) return triangle_path::rejected;
    for (int i = 0; i < 3; ++i) out.win[i] = v[i]->win;
    return triangle_path::direct;
}

/// The whole pipeline for one triangle whose corners' prepare_vertex results are given (the
/// tiled driver computes them once per vertex): reject, clip if needed, snap, cull, setup
/// once, fill each piece. The target's pixels are the program's colour type, or rgba8 (a
/// tile store of a clearing draw into rgba8 pixels: fill_triangle's as_pixel).
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow, class Pixel>
void raster_prepared(const Program& program, const raster_context& ctx,
                     const clip_vertex<typename Program::varying>& a, const clip_vertex<typename Program::varying>& b,
                     const clip_vertex<typename Program::varying>& c, const prepared_vertex* const prepared[3],
                     int provoking_slot, const render_target<Pixel>& target, const Overflow& overflow) {
    direct_triangle direct;
    const triangle_path path = classify_prepared(ctx, prepared, direct);
    using V = typename Program::varying;
    const glm::vec4* const pos[3] = {&a.position, &b.position, &c.position};
    const V* original[3] = {&a.varying, &b.varying, &c.varying};
    switch (path) {
    case triangle_path::rejected: return;
    case triangle_path::direct: {
        const primitive<V> prim{{original[0], original[1], original[2]}, provoking_slot, direct.front};
        const typename Program::triangle_state state = program.setup(prim);
        fill_with_program<Depth, Interp, HasDepth>(program, state, ctx, direct.tri, direct.win, original, target,
                                                   overflow);
        return;
    }
    case triangle_path::clipped: break;
    }

    // clipping path: near, far, w >= epsilon, then the guard band when still needed
    clip_polygon_vertex<V> buffer[2][max_clip_vertices];
    std::size_t n = 3;
    for (int i = 0; i < 3; ++i)
        buffer[0][i] = {{double(pos[i]->x), double(pos[i]->y), double(pos[i]->z), double(pos[i]->w)}, *original[i]};
    int current = 0;
    const auto clip = [&](const clip_plane& plane) {
        n = clip_against(plane, buffer[current], n, buffer[1 - current]);
        current = 1 - current;
    };
    clip({0, 0, 1, 1, 0});            // near: z + w >= 0
    clip({0, 0, -1, 1, 0});           // far: w - z >= 0
    clip({0, 0, 0, 1, -min_clip_w});  // w >= epsilon
    bool outside_guard = false;
    for (std::size_t i = 0; i < n; ++i) {
        const clip_position& p = buffer[current][i].position;
        outside_guard = outside_guard || std::abs(p.x) > ctx.guard_x * p.w || std::abs(p.y) > ctx.guard_y * p.w;
    }
    if (outside_guard) {
        clip({-1, 0, 0, ctx.guard_x, 0});
        clip({1, 0, 0, ctx.guard_x, 0});
        clip({0, -1, 0, ctx.guard_y, 0});
        clip({0, 1, 0, ctx.guard_y, 0});
    }
    if (n < 3) return;
    const clip_polygon_vertex<V>* poly = buffer[current];
    window_vertex win[max_clip_vertices];
    const auto clamp = [](double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); };
    for (std::size_t i = 0; i < n; ++i) {
        const clip_position& p = poly[i].position;
        // Cut vertices lie on their planes only up to rounding (w_in + t (w_out - w_in) can
        // cancel to 0): keep w >= epsilon and the NDC inside the guard band and depth range,
        // so the fixed-point conversion can never overflow.
        const double inv_w = 1.0 / (p.w > min_clip_w ? p.w : min_clip_w);
        const double x = clamp(p.x * inv_w, -ctx.guard_x, ctx.guard_x);
        const double y = clamp(p.y * inv_w, -ctx.guard_y, ctx.guard_y);
        const double z = clamp(p.z * inv_w, -1.0, 1.0);
        win[i] = {float(x) * ctx.scale_x + ctx.offset_x, float(y) * ctx.scale_y + ctx.offset_y,
                  float(z) * ctx.scale_z + ctx.offset_z, float(inv_w)};
    }
    // fan (0, i, i + 1); facing from the total area of the snapped pieces
    fixed_triangle pieces[max_clip_vertices];
    bool keep[max_clip_vertices] = {};
    std::int64_t crosses[max_clip_vertices] = {};
    double total = 0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const window_vertex corners[3] = {win[0], win[i], win[i + 1]};
        keep[i] = snap_triangle(ctx, corners, pieces[i], crosses[i]);
        total += double(crosses[i]);
    }
    if (total == 0) return;
    const bool front = is_front_facing(ctx, total);
    if (!survives_cull(ctx.cull, front)) return;
    bool any = false;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        keep[i] = keep[i] && ((crosses[i] > 0) == (total > 0)); // drop slivers flipped by snapping
        any = any || keep[i];
    }
    if (!any) return;
    const primitive<V> prim{{original[0], original[1], original[2]}, provoking_slot, front};
    const typename Program::triangle_state state = program.setup(prim);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        if (!keep[i]) continue;
        const window_vertex corners[3] = {win[0], win[i], win[i + 1]};
        const V* piece_vars[3] = {&poly[0].varying, &poly[i].varying, &poly[i + 1].varying};
        fill_with_program<Depth, Interp, HasDepth>(program, state, ctx, pieces[i], corners, piece_vars, target,
                                                   overflow);
    }
}

/// The whole pipeline for one triangle (raster_prepared on its three corners).
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow>
void raster_one(const Program& program, const raster_context& ctx, const clip_vertex<typename Program::varying>& a,
                const clip_vertex<typename Program::varying>& b, const clip_vertex<typename Program::varying>& c,
                int provoking_slot, const render_target<typename Program::colour_type>& target,
                const Overflow& overflow) {
    const prepared_vertex v[3] = {prepare_vertex(ctx, a.position), prepare_vertex(ctx, b.position),
                                  prepare_vertex(ctx, c.position)};
    const prepared_vertex* const corners[3] = {&v[0], &v[1], &v[2]};
    raster_prepared<Depth, Interp, HasDepth>(program, ctx, a, b, c, corners, provoking_slot, target, overflow);
}

} // namespace detail

// ---------------------------------------------------------------- entry points

/// Rasterizes one triangle (OpenGL semantics): clips against near/far (and w > 1e-30, and an
/// x/y guard band only for vertices far outside), divides by w, applies the viewport, snaps
/// to 1/2^subpixel_bits, culls by facing, calls `program.setup()` once, then for every
/// covered pixel centre (top-left rule) inside viewport and target: interpolates z_w in
/// screen space and, with a depth view, tests it with `Depth` (writes it on pass), weights
/// the varyings with `Interp`, and stores `overflow.map(program.fragment(state, varying))`.
/// Non-finite coordinates drop the triangle. Throws invalid_parameter for bad options,
/// a depth view of the wrong size or provoking_slot outside 0..2.
template <DepthTest Depth = depth_less, Interpolation Interp = perspective_correct, class Overflow = clamp_overflow,
          RasterProgram Program>
    requires OverflowPolicy<Overflow, typename Program::colour_type>
void draw_triangle(const Program& program, const raster_options& options,
                   const clip_vertex<typename Program::varying>& a, const clip_vertex<typename Program::varying>& b,
                   const clip_vertex<typename Program::varying>& c, int provoking_slot,
                   render_target<typename Program::colour_type> target, const Overflow& overflow = {}) {
    detail::validate_options(options, target.colour.width(), target.colour.height(), "draw_triangle");
    detail::validate_target(target, "draw_triangle");
    detail::require(provoking_slot >= 0 && provoking_slot <= 2, "draw_triangle", "provoking_slot must be 0, 1 or 2");
    if (target.colour.empty()) return;
    const detail::raster_context ctx = detail::make_context(options, target.colour.width(), target.colour.height());
    if (target.depth.empty())
        detail::raster_one<Depth, Interp, false>(program, ctx, a, b, c, provoking_slot, target, overflow);
    else
        detail::raster_one<Depth, Interp, true>(program, ctx, a, b, c, provoking_slot, target, overflow);
}

/// Rasterizes indexed triangles: `indices` holds 3 entries per triangle into `vertices`,
/// drawn in order with draw_triangle's semantics. Throws invalid_parameter when
/// indices.size() is not a multiple of 3 or an index is out of range (checked before any
/// pixel is written), and for what draw_triangle rejects.
template <DepthTest Depth = depth_less, Interpolation Interp = perspective_correct, class Overflow = clamp_overflow,
          RasterProgram Program>
    requires OverflowPolicy<Overflow, typename Program::colour_type>
void draw_triangles(const Program& program, const raster_options& options,
                    std::span<const clip_vertex<typename Program::varying>> vertices,
                    std::span<const std::uint32_t> indices, int provoking_slot,
                    render_target<typename Program::colour_type> target, const Overflow& overflow = {}) {
    detail::validate_options(options, target.colour.width(), target.colour.height(), "draw_triangles");
    detail::validate_target(target, "draw_triangles");
    detail::require(provoking_slot >= 0 && provoking_slot <= 2, "draw_triangles", "provoking_slot must be 0, 1 or 2");
    detail::require(indices.size() % 3 == 0, "draw_triangles", "indices.size() must be a multiple of 3");
    for (std::uint32_t i : indices)
        detail::require(i < vertices.size(), "draw_triangles", "every index must be < vertices.size()");
    if (target.colour.empty()) return;
    const detail::raster_context ctx = detail::make_context(options, target.colour.width(), target.colour.height());
    const auto run = [&]<bool HasDepth>() {
        for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
            detail::raster_one<Depth, Interp, HasDepth>(program, ctx, vertices[indices[t]], vertices[indices[t + 1]],
                                                        vertices[indices[t + 2]], provoking_slot, target, overflow);
    };
    if (target.depth.empty())
        run.template operator()<false>();
    else
        run.template operator()<true>();
}

} // namespace illum
