// SIMD fragment batches for the renderer: the simd_fragments<B> policy (Phong fragments queued and shaded a std::experimental::simd batch at a time); include explicitly (not part of illum.hpp).
#pragma once

#include <cstddef>
#include <span>
#include <type_traits>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "detail/raster_simd.hpp"
#include "execution.hpp"
#include "simd.hpp"

namespace illum {

namespace detail {
/// The vertex stage of simd_fragments<B>: interpolators that light their vertices
/// (lights_vertices_v: Gouraud, flat at a provoking vertex) get B::size() vertices transformed
/// and lit per call (transform_and_light). Lanes run the scalar path's IEEE operations, as the
/// fragment batches do.
template <class B>
struct batched_vertex_lighting {
    static constexpr std::size_t lanes = B::size();
    /// Shaders evaluated in B's element type (float for batch_f).
    template <class Shader>
    static constexpr bool accepts = std::is_same_v<typename Shader::value_type, element_t<B>>;

    /// The renderer's vertex transform `xf` (vertex_transform, renderer.hpp: eye and clip
    /// positions, the unit normal) of vertices [0, count), 1 <= count <= lanes, in lanes, one
    /// batch for all (`normals` null: zero normals). Lanes past `count` repeat the last vertex.
    template <class Transform>
    static auto transform(const Transform& xf, const glm::vec3* positions, const glm::vec3* normals,
                          std::size_t count) noexcept {
        const batch_vec3<B> p = load_lanes<B>(std::span<const glm::vec3>(positions, count), 0);
        if (!normals) return xf.template transform<B>(p, nullptr);
        const batch_vec3<B> n = load_lanes<B>(std::span<const glm::vec3>(normals, count), 0);
        return xf.template transform<B>(p, &n);
    }

    /// A transform's eye and clip positions, lanes copied out once (element access to a batch
    /// goes through memory anyway).
    struct lanes_out {
        using E = element_t<B>;
        alignas(64) E v[7][lanes];
        template <class T>
        explicit lanes_out(const T& t) noexcept {
            const B* parts[7] = {&t.eye.x, &t.eye.y, &t.eye.z, &t.clip[0], &t.clip[1], &t.clip[2], &t.clip[3]};
            for (int k = 0; k < 7; ++k) parts[k]->copy_to(v[k], std::experimental::element_aligned);
        }
        glm::vec3 eye(std::size_t i) const noexcept { return {v[0][i], v[1][i], v[2][i]}; }
        glm::vec4 clip(std::size_t i) const noexcept { return {v[3][i], v[4][i], v[5][i], v[6][i]}; }
    };

    /// The renderer's vertex stage for interpolators that light their vertices: transform() of
    /// vertices [0, count) and the shader at each eye position and normal, one batch for all;
    /// then store(i, eye, clip, colour) for each i in order. The same bits as
    /// xf.transform<float> and the shader per vertex.
    template <class Shader, class Transform, class Store>
    static void transform_and_light(const Shader& shader, const Transform& xf, const glm::vec3* positions,
                                    const glm::vec3* normals, std::size_t count, const Store& store) noexcept {
        const auto t = transform(xf, positions, normals, count);
        const auto colour = shader(t.eye, t.normal);
        const lanes_out out(t);
        for (std::size_t i = 0; i < count; ++i) store(i, out.eye(i), out.clip(i), lane(colour, i));
    }

    /// The tiled renderer's vertex stage in two steps, so that only vertices of triangles that
    /// can draw something are lit: first transform_only() of vertices [0, count) (positions
    /// only), store(i, eye, clip) for each i in order; later, for the batches with such
    /// vertices, light(): the same transform() again with the normals (cheaper than keeping
    /// them in memory) and the shader, then store(i, colour). Together the same bits as
    /// transform_and_light.
    template <class Transform, class Store>
    static void transform_only(const Transform& xf, const glm::vec3* positions, std::size_t count,
                               const Store& store) noexcept {
        const auto t = transform(xf, positions, nullptr, count);
        const lanes_out out(t);
        // count <= lanes (the precondition) spelled out: GCC 12 -O3 otherwise warns of reads
        // past the lanes it cannot bound
        for (std::size_t i = 0; i < count && i < lanes; ++i) store(i, out.eye(i), out.clip(i));
    }

    template <class Shader, class Transform, class Store>
    static void light(const Shader& shader, const Transform& xf, const glm::vec3* positions, const glm::vec3* normals,
                      std::size_t count, const Store& store) noexcept {
        const auto t = transform(xf, positions, normals, count);
        const auto colour = shader(t.eye, t.normal);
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
/// flat at a provoking vertex) walk their pixels B::size() columns at a time (half as many in
/// boxes narrower than half a batch, when B has 16 lanes or more) the same way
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
