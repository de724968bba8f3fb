// SIMD fragment batches for the renderer: the simd_fragments<B> policy (Phong fragments queued and shaded a std::experimental::simd batch at a time); include explicitly (not part of illum.hpp).
#pragma once

#include <cstddef>
#include <type_traits>

#include <glm/vec3.hpp>

#include "detail/raster_simd.hpp"
#include "execution.hpp"
#include "simd.hpp"

namespace illum {

namespace detail {
/// The vertex stage of simd_fragments<B>: interpolators that light their vertices
/// (lights_vertices_v: Gouraud, flat at a provoking vertex) get B::size() vertices lit per
/// shader call. Lanes run the scalar call's IEEE operations, as the fragment batches do.
template <class B>
struct batched_vertex_lighting {
    static constexpr std::size_t lanes = B::size();
    /// Shaders evaluated in B's element type (float for batch_f).
    template <class Shader>
    static constexpr bool accepts = std::is_same_v<typename Shader::value_type, element_t<B>>;

    /// For i in [0, count), 1 <= count <= lanes: store(i, shader(positions[i], normals[i])),
    /// from one batch evaluation (lanes past `count` repeat the last vertex, their colours are
    /// dropped).
    template <class Shader, class Store>
    static void light(const Shader& shader, const glm::vec3* positions, const glm::vec3* normals, std::size_t count,
                      const Store& store) noexcept {
        using E = element_t<B>;
        const std::size_t last = count - 1;
        const auto lanes_of = [&](const glm::vec3* v, int component) {
            return B([&](auto i) { return E(v[std::size_t(i) < last ? std::size_t(i) : last][component]); });
        };
        const batch_vec3<B> p{lanes_of(positions, 0), lanes_of(positions, 1), lanes_of(positions, 2)};
        const batch_vec3<B> n{lanes_of(normals, 0), lanes_of(normals, 1), lanes_of(normals, 2)};
        const auto colour = shader(p, n);
        for (std::size_t i = 0; i < count; ++i) store(i, lane(colour, i));
    }
};
} // namespace detail

/// Fragment policy: Phong shading (phong_shading with a float shader) evaluates fragments B::size()
/// at a time. Coverage, the depth test (before shading: fragments that fail it are never
/// shaded) and the interpolation are fill_triangle's own, per pixel; each surviving fragment's
/// varying is queued with its destination, and full queues (and the last, partial one after
/// the draw's or the thread's final triangle) are shaded by the same shader template on
/// batch_vec3<B>, stored in queue order. Lanes compute the IEEE operations of the scalar path,
/// so without FMA contraction (-ffp-contract=off, or an ISA without FMA) images are
/// bit-identical to scalar_fragments; with contraction each shaded value may differ by a few
/// ulp (tests/simd_raster_test.cpp). Interpolators whose varying is a float colour (Gouraud,
/// flat at a provoking vertex) walk their pixels B::size() columns at a time the same way
/// (coverage, depth, weights and the colour interpolation in lanes; detail/raster_simd.hpp)
/// and light their vertices B::size() per shader call (`vertex_lighting`; interpolators with
/// lights_vertices_v), same bit-identity rule; other interpolators use the scalar program. B: any
/// std::experimental::simd<float, Abi>; the default native_simd<float> has 4 lanes with
/// SSE2, 8 with AVX2, 16 with AVX-512 (-march=native).
/// Interleave (1 or 2): how many batches B of queued Phong fragments one shader call takes;
/// with 2 it shades a batch_pair<B>, two independent chains interleaved instruction by
/// instruction, which the core overlaps where one batch's chain alone is latency-bound (the
/// same bits: each half runs B's operations). The walk and the vertex stage stay on B.
template <class B = batch_f, std::size_t Interleave = 1>
struct simd_fragments {
    static_assert(Interleave == 1 || Interleave == 2, "simd_fragments: Interleave must be 1 or 2");
    static constexpr std::size_t lanes = B::size();
    using shading_batch = std::conditional_t<Interleave == 2, batch_pair<B>, B>;
    template <class I, class Shader>
    using program = typename detail::batched_program_for<I, Shader, B, shading_batch>::type;
    using vertex_lighting = detail::batched_vertex_lighting<B>;
};

static_assert(FragmentPolicy<simd_fragments<>> && FragmentPolicy<simd_fragments<batch_f, 2>>);

} // namespace illum
