// Compiled, never run: 16-lane (native batch) shading kernels at GCC's default inlining limits,
// -O3 -march=native, as a user's build would make them. The ctest `inline_probe`
// (check_inline.cmake) reads this object's symbols with nm and fails if any ILLUM_ALWAYS_INLINE
// lane operation (select, positive_part, unit_clamp, the fast pow, dot3, the reflection terms,
// a light's incident, ...) was emitted out of line: out of line, every batch goes through
// memory (kernel_bench: the 8-light Blinn-Phong kernel 2.8x slower, docs/kernels.md).
#include <illum/fast_math.hpp>
#include <illum/illum.hpp>
#include <illum/simd.hpp>

#include <cstddef>
#include <span>
#include <tuple>

namespace probe {

using B = illum::batch_f;
using C = illum::rgb_f;

template <class Model, class Light, class Math>
void shade(std::span<const Light> lights, const illum::material<C>& m, std::span<const illum::vec3<B>> positions,
           std::span<const illum::vec3<B>> normals, illum::rebind_color_t<C, B>* out) {
    const auto s = illum::make_shader(m, std::tuple{lights}, Model{}, illum::infinite_viewer{}, Math{});
    for (std::size_t i = 0; i < positions.size(); ++i) out[i] = s(positions[i], normals[i]);
}

template void shade<illum::blinn_phong, illum::directional_light<C>, illum::fast_pow_math>(
    std::span<const illum::directional_light<C>>, const illum::material<C>&, std::span<const illum::vec3<B>>,
    std::span<const illum::vec3<B>>, illum::rebind_color_t<C, B>*);
template void shade<illum::blinn_phong, illum::point_light<C>, illum::fast_pow_math>(
    std::span<const illum::point_light<C>>, const illum::material<C>&, std::span<const illum::vec3<B>>,
    std::span<const illum::vec3<B>>, illum::rebind_color_t<C, B>*);
template void shade<illum::phong, illum::spot_light<C>, illum::fast_pow_math>(
    std::span<const illum::spot_light<C>>, const illum::material<C>&, std::span<const illum::vec3<B>>,
    std::span<const illum::vec3<B>>, illum::rebind_color_t<C, B>*);

} // namespace probe
