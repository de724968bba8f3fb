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

/// The fill of batched_phong_program: raster.hpp's for_each_fragment (the same coverage,
/// depth test and interpolation as fill_triangle), each fragment queued instead of shaded.
struct phong_batch_fill {
    template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow>
    static void fill(const Program& program, const typename Program::triangle_state&, const raster_context& ctx,
                     const fixed_triangle& tri, const window_vertex* win, const typename Program::varying* const* vars,
                     const render_target<typename Program::colour_type>& target, const Overflow& overflow) {
        using V = typename Program::varying;
        auto& queue = program.queue;
        for_each_fragment<Depth, Interp, HasDepth>(ctx, tri, win, vars, target,
                                                   [&](typename Program::colour_type* pixel, const V& varying) {
                                                       queue.point[queue.count] = varying;
                                                       queue.destination[queue.count] = pixel;
                                                       if (++queue.count == queue.lanes)
                                                           queue.flush(*program.shader, overflow);
                                                   });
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
