// Three-component vectors for shading: glm::vec<3, T> for plain scalars, a structure of
// arrays for SIMD batches, and the generic dot / reflect the equation is written in.
#pragma once

#include <type_traits>
#include <utility>

#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

#include "scalar.hpp"

namespace illum {

namespace detail {
/// Structure-of-arrays 3-vector of batch scalars (one vector per lane).
template <class S>
struct batch_vec3 {
    S x, y, z;
    constexpr batch_vec3() = default;
    constexpr batch_vec3(S x_, S y_, S z_) : x(x_), y(y_), z(z_) {}
    // Copies member by member (one whole-vector move per component): GCC 12 copies an
    // implicitly copyable aggregate of vectors in 16-byte pieces under AVX2 tuning (znver3),
    // and the 32-byte loads of the copy that follow then wait for a failed store-to-load
    // forward (a point light's incidence vector: SIMD Phong 20k 8 lights 1.17x faster with
    // this on Zen 3, docs/speed.md)
    ILLUM_ALWAYS_INLINE constexpr batch_vec3(const batch_vec3& o) : x(o.x), y(o.y), z(o.z) {}
    ILLUM_ALWAYS_INLINE constexpr batch_vec3& operator=(const batch_vec3& o) {
        x = o.x;
        y = o.y;
        z = o.z;
        return *this;
    }
    template <class T>
    constexpr batch_vec3(const glm::vec<3, T>& v) : x(S(v.x)), y(S(v.y)), z(S(v.z)) {}
    ILLUM_ALWAYS_INLINE friend constexpr batch_vec3 operator+(const batch_vec3& a, const batch_vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    ILLUM_ALWAYS_INLINE friend constexpr batch_vec3 operator-(const batch_vec3& a, const batch_vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    ILLUM_ALWAYS_INLINE friend constexpr batch_vec3 operator-(const batch_vec3& a) { return {-a.x, -a.y, -a.z}; }
    ILLUM_ALWAYS_INLINE friend constexpr batch_vec3 operator*(const S& s, const batch_vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
    ILLUM_ALWAYS_INLINE friend constexpr batch_vec3 operator*(const batch_vec3& a, const S& s) { return {s * a.x, s * a.y, s * a.z}; }
};

template <class S, bool Plain = std::is_floating_point_v<S>>
struct vec3_of { using type = glm::vec<3, S, glm::defaultp>; };
template <class S>
struct vec3_of<S, false> { using type = batch_vec3<S>; };
} // namespace detail

/// The 3-vector type shading uses for scalar type S: `glm::vec<3, S>` when S is float or
/// double, a batch_vec3 when S is a SIMD batch.
template <class S>
using vec3 = typename detail::vec3_of<S>::type;

/// The scalar type of a 3-vector type (float for glm::vec3, the batch for batch_vec3).
template <class V>
using scalar_of = std::remove_cvref_t<decltype(std::declval<const V&>().x)>;

/// N.L for any 3-vector type with x, y, z members.
template <class V>
ILLUM_ALWAYS_INLINE constexpr auto dot3(const V& a, const V& b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Mirror of L about N: R = 2 (N.L) N - L (N unit length).
template <class V>
ILLUM_ALWAYS_INLINE constexpr V reflect_about(const V& light_vector, const V& normal) noexcept {
    auto twice = dot3(normal, light_vector);
    twice = twice + twice;
    return twice * normal - light_vector;
}

} // namespace illum
