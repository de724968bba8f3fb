// Internals of simd_raster.hpp: the fragment queue that shades Phong fragments a SIMD batch at a time, the raster program carrying it, and its triangle fill.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "../interpolate.hpp"
#include "../raster.hpp"
#include "../simd.hpp"

namespace illum::detail {

/// Covered, depth-passed fragments waiting to be shaded together: their interpolated Phong
/// varyings (eye-space position and unnormalised normal) and where their colours go. Stored
/// colours land in push order, so a pixel written twice keeps the later fragment's colour,
/// exactly as with immediate stores.
template <class Shader, class B>
struct phong_fragment_queue {
    static constexpr std::size_t lanes = B::size();
    using varying = surface_point<float>;
    using colour_type = typename Shader::colour_type;

    varying point[lanes];
    colour_type* destination[lanes];
    std::size_t count = 0;

    /// Shades the queued fragments as one batch (the same shader template on batch_vec3<B>,
    /// the normal renormalised as phong_shading::fragment does), stores overflow.map(colour)
    /// of each, and empties the queue. Lanes past `count` repeat the last fragment.
    template <class Overflow>
    void flush(const Shader& shader, const Overflow& overflow) noexcept {
        if (count == 0) return;
        const std::size_t last = count - 1;
        const auto at = [&](std::size_t i) -> const varying& { return point[i < last ? i : last]; };
        const auto lanes_of = [&](auto member) { return B([&](auto i) { return member(at(i)); }); };
        const batch_vec3<B> p{lanes_of([](const varying& v) { return v.position.x; }),
                              lanes_of([](const varying& v) { return v.position.y; }),
                              lanes_of([](const varying& v) { return v.position.z; })};
        const batch_vec3<B> n{lanes_of([](const varying& v) { return v.normal.x; }),
                              lanes_of([](const varying& v) { return v.normal.y; }),
                              lanes_of([](const varying& v) { return v.normal.z; })};
        using M = std::remove_cvref_t<decltype(shader.math())>;
        const auto colour = [&] {
            if constexpr (M::renormalize)
                return shader(p, safe_normalize(n, shader.math()));
            else
                return shader(p, n);
        }();
        for (std::size_t i = 0; i < count; ++i) {
            colour_type c{};
            for (std::size_t ch = 0; ch < colour_type::channels; ++ch) c.c[ch] = colour.c[ch][i];
            *destination[i] = overflow.map(c);
        }
        count = 0;
    }
};

/// The fill of batched_phong_program: fill_triangle's coverage, depth test and interpolation
/// (the same integer edge functions and the same float operations, so the same fragments,
/// depths and varyings), each fragment queued instead of shaded at once.
struct phong_batch_fill {
    template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow>
    static void fill(const Program& program, const typename Program::triangle_state&, const raster_context& ctx,
                     const fixed_triangle& tri, const window_vertex* win, const typename Program::varying* const* vars,
                     const render_target<typename Program::colour_type>& target, const Overflow& overflow) {
        using V = typename Program::varying;
        auto& queue = program.queue;
        const int bits = ctx.subpixel_bits;
        std::int64_t step_x[3], step_y[3], bias[3], origin[3];
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            const std::int64_t dx = tri.x[j] - tri.x[i], dy = tri.y[j] - tri.y[i];
            step_x[k] = -dy;
            step_y[k] = dx;
            origin[k] = -dx * tri.y[i] + dy * tri.x[i];
            const bool owned = dy < 0 || (dy == 0 && (ctx.top_rule ? dx > 0 : dx < 0));
            bias[k] = owned ? 0 : 1;
        }
        const float area = float(tri.twice_area);
        const window_vertex& w0 = win[tri.slot[0]];
        const window_vertex& w1 = win[tri.slot[1]];
        const window_vertex& w2 = win[tri.slot[2]];
        const V& v0 = *vars[tri.slot[0]];
        const V& v1 = *vars[tri.slot[1]];
        const V& v2 = *vars[tri.slot[2]];
        double largest = w0.inv_w > w1.inv_w ? w0.inv_w : w1.inv_w;
        largest = w2.inv_w > largest ? w2.inv_w : largest;
        const auto scaled = [&](float inv_w) {
            const double s = double(inv_w) / largest;
            return float(s > min_scaled_inv_w ? s : min_scaled_inv_w);
        };
        const std::array<float, 3> inv_w{scaled(w0.inv_w), scaled(w1.inv_w), scaled(w2.inv_w)};
        const float z0 = w0.z, z1 = w1.z, z2 = w2.z;
        const float depth_min = ctx.depth_min, depth_max = ctx.depth_max;

        const std::int64_t sx0 = step_x[0] << bits, sx1 = step_x[1] << bits, sx2 = step_x[2] << bits;
        const bool trim = tri.column_end - tri.column_begin > 16;
        for (int row = tri.row_begin; row < tri.row_end; ++row) {
            const std::int64_t py = std::int64_t(row) << bits;
            int begin = tri.column_begin, end = tri.column_end;
            const std::int64_t px = std::int64_t(begin) << bits;
            std::int64_t e0 = origin[0] + step_x[0] * px + step_y[0] * py;
            std::int64_t e1 = origin[1] + step_x[1] * px + step_y[1] * py;
            std::int64_t e2 = origin[2] + step_x[2] * px + step_y[2] * py;
            if (trim) {
                const int first = tri.column_begin;
                if (!trim_span(e0 - bias[0], sx0, first, begin, end) || !trim_span(e1 - bias[1], sx1, first, begin, end) ||
                    !trim_span(e2 - bias[2], sx2, first, begin, end))
                    continue;
                const std::int64_t skipped = begin - tri.column_begin;
                e0 += sx0 * skipped;
                e1 += sx1 * skipped;
                e2 += sx2 * skipped;
            }
            typename Program::colour_type* colour_row = target.colour.row(row);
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
                queue.point[queue.count] = v0 * w[0] + v1 * w[1] + v2 * w[2];
                queue.destination[queue.count] = colour_row + column;
                if (++queue.count == queue.lanes) queue.flush(*program.shader, overflow);
            }
        }
    }
};

/// interpolator_program for phong_shading with a float shader, plus a fragment queue shaded
/// a batch B at a time (raster.hpp's fill_with_program picks phong_batch_fill through
/// `batched_fill`); `finish(overflow)` shades what is left and must follow the last
/// triangle. Each copy has its own queue (copy it empty, one copy per thread).
template <class Shader, class B>
struct batched_phong_program : interpolator_program<phong_shading, Shader> {
    using batched_fill = phong_batch_fill;
    mutable phong_fragment_queue<Shader, B> queue{};

    template <class Overflow>
    void finish(const Overflow& overflow) const noexcept {
        queue.flush(*this->shader, overflow);
    }
};

/// The raster program simd_fragments<B> gives interpolator I: batched for phong_shading with
/// a float shader (B's element type), interpolator_program otherwise (flat and Gouraud
/// fragments do no per-pixel shading, user interpolators have no batch form).
template <class I, class Shader, class B>
struct batched_program_for {
    using type = interpolator_program<I, Shader>;
};
template <class Shader, class B>
    requires std::is_same_v<typename Shader::value_type, element_t<B>> && std::is_same_v<element_t<B>, float>
struct batched_program_for<phong_shading, Shader, B> {
    using type = batched_phong_program<Shader, B>;
};

} // namespace illum::detail
