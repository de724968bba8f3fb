// SIMD fragment batches for the renderer: the simd_fragments<B> policy (Phong fragments queued and shaded a std::experimental::simd batch at a time); include explicitly (not part of illum.hpp).
#pragma once

#include <cstddef>

#include "detail/raster_simd.hpp"
#include "execution.hpp"
#include "simd.hpp"

namespace illum {

/// Fragment policy: Phong shading (phong_shading with a float shader) evaluates fragments B::size()
/// at a time. Coverage, the depth test (before shading: fragments that fail it are never
/// shaded) and the interpolation are fill_triangle's own, per pixel; each surviving fragment's
/// varying is queued with its destination, and full queues (and the last, partial one after
/// the draw's or the thread's final triangle) are shaded by the same shader template on
/// batch_vec3<B>, stored in queue order. Lanes compute the IEEE operations of the scalar path,
/// so without FMA contraction (-ffp-contract=off, or an ISA without FMA) images are
/// bit-identical to scalar_fragments; with contraction each shaded value may differ by a few
/// ulp (tests/simd_raster_test.cpp). Flat and Gouraud fragments, which do no per-pixel
/// shading, and other interpolators use the scalar program. B: any
/// std::experimental::simd<float, Abi>; the default native_simd<float> has 4 lanes with
/// SSE2, 8 with AVX2, 16 with AVX-512 (-march=native).
template <class B = batch_f>
struct simd_fragments {
    static constexpr std::size_t lanes = B::size();
    template <class I, class Shader>
    using program = typename detail::batched_program_for<I, Shader, B>::type;
};

static_assert(FragmentPolicy<simd_fragments<>>);

} // namespace illum
