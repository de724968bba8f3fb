// Internals of simd_raster.hpp: the SIMD span walkers (covered, depth-passed pixels a batch of columns at a time, or for Gouraud into rgba8 with AVX-512 half a batch of columns in two rows, exactly as for_each_fragment finds them), the Phong fragment queue shaded a batch at a time, and the batched fills and raster programs of Phong and of colour-varying interpolators (Gouraud, flat).
#pragma once

#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <experimental/simd>
#include <type_traits>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "../interpolate.hpp"
#include "../raster.hpp"
#include "../simd.hpp"

namespace illum::detail {

/// A shading batch SB loaded from `lanes_v<SB>` consecutive floats and stored to them: B
/// itself, or a batch_pair of B (two loads and stores). Element aligned: the queue's rows are
/// `capacity` floats apart, which for odd lane counts (a fixed_size_simd<float, 5>) is not a
/// multiple of the vector alignment.
template <class SB>
struct shading_lanes {
    static SB load(const float* from) noexcept { return SB(from, std::experimental::element_aligned); }
    static void store(const SB& v, float* to) noexcept { v.copy_to(to, std::experimental::element_aligned); }
};
template <class B>
struct shading_lanes<batch_pair<B>> {
    static batch_pair<B> load(const float* from) noexcept {
        return {B(from, std::experimental::element_aligned), B(from + B::size(), std::experimental::element_aligned)};
    }
    static void store(const batch_pair<B>& v, float* to) noexcept {
        v.lo.copy_to(to, std::experimental::element_aligned);
        v.hi.copy_to(to + B::size(), std::experimental::element_aligned);
    }
};

/// Whether colours of type C mapped by Overflow can be encoded to rgba8 in lanes of B
/// (encode_rgba8_lanes): float colours without an alpha channel, and a policy with map_lit
/// (map's rule for each lit channel, overflow.hpp), so map + encode_rgba8 of a pixel is
/// map_lit and to_unorm8 of its channels.
template <class C, class Overflow, class B>
inline constexpr bool rgba8_lanes_apply =
    std::is_same_v<typename C::value_type, float> && std::is_same_v<element_t<B>, float> &&
    C::lit_channels == C::channels && requires(const Overflow& o, const B& v) {
        { o.map_lit(v) } -> std::same_as<B>;
    };

/// to_unorm8 in lanes, as 32-bit integers: v <= 0 and NaN -> 0, v >= 1 -> 255, else
/// v * 255 + 0.5 truncated (the same comparisons and IEEE operations as the scalar): max(v, 0)
/// is v > 0 ? v : 0 (NaN -> 0) and min(u, 1) is u < 1 ? u : 1, one instruction each on native
/// x86 batches (illum::max and min, simd.hpp; with AVX2 8 lanes, A/B Gouraud 20k into rgba8 1.02x
/// faster than compares and blends, with AVX-512 16 lanes 1.04x, docs/speed.md "Session 25").
template <class B>
ILLUM_ALWAYS_INLINE auto unorm8_of_lanes(const B& v) noexcept {
    namespace stdx = std::experimental;
    using I = stdx::rebind_simd_t<std::int32_t, B>;
    const B unit = illum::min(illum::max(v, B(0.0f)), B(1.0f));
    return stdx::static_simd_cast<I>(unit * B(255.0f) + B(0.5f));
}

/// z clamped to [lo, hi] (lo <= hi) per lane with for_each_fragment's rule: z < lo -> lo,
/// z > hi -> hi, NaN kept. As max(lo, min(hi, z)): min(hi, z) is hi < z ? hi : z and max(lo, t)
/// lo > t ? lo : t, so a NaN z passes through both and a zero keeps its sign; one instruction
/// each on native x86 batches instead of two compares and two blends (A/B with unorm8_of_lanes'
/// max and min: Gouraud 20k into rgba8 1.07x, 200k 1.06x, flat 1.02x, docs/speed.md "Session 25").
template <class B>
ILLUM_ALWAYS_INLINE B clamp_depth_lanes(const B& z, const B& lo, const B& hi) noexcept {
    return illum::max(lo, illum::min(hi, z));
}

/// How many leading channels of an N-channel colour encode_rgba8 reads: r, g, b (three), or
/// with fewer than three channels the first one (gray).
template <std::size_t N>
inline constexpr std::size_t rgba8_encoded_channels = N < 3 ? 1 : 3;

/// encode_rgba8 of a colour without alpha whose channels are given in lanes, each lane's four
/// bytes as one 32-bit integer in memory order (r in the low byte): r, g, b from channels 0,
/// 1, 2 (fewer than three channels: channel 0 replicated), alpha 255.
template <class B, std::size_t N>
ILLUM_ALWAYS_INLINE auto encode_rgba8_lanes(const B (&c)[N]) noexcept {
    using I = std::experimental::rebind_simd_t<std::int32_t, B>;
    static_assert(std::endian::native == std::endian::little, "rgba8 lanes assume little-endian words");
    const I r = unorm8_of_lanes(c[0]);
    if constexpr (N < 3) {
        return I(r | (r << 8) | (r << 16) | I(std::int32_t(0xff000000u)));
    } else {
        const I g = unorm8_of_lanes(c[1]), b = unorm8_of_lanes(c[2]);
        return I(r | (g << 8) | (b << 16) | I(std::int32_t(0xff000000u)));
    }
}

/// Each byte of each lane of `word` clamped to [lo, hi]'s byte at the same place (unsigned):
/// for rgba8 words of a monotonic encoding E, clamp_bytes(E(v), E(lo), E(hi)) is
/// E(clamp(v, lo, hi)) channel by channel, two instructions on native x86 words instead of
/// a min and a max a channel in float.
template <class I>
ILLUM_ALWAYS_INLINE I clamp_bytes_lanes(const I& word, const I& lo, const I& hi) noexcept {
#if defined(__AVX512BW__)
    if constexpr (requires { static_cast<__m512i>(word); })
        return I(_mm512_max_epu8(static_cast<__m512i>(lo), _mm512_min_epu8(static_cast<__m512i>(hi), static_cast<__m512i>(word))));
#endif
#if defined(__AVX2__)
    if constexpr (requires { static_cast<__m256i>(word); })
        return I(_mm256_max_epu8(static_cast<__m256i>(lo), _mm256_min_epu8(static_cast<__m256i>(hi), static_cast<__m256i>(word))));
#endif
    I out(0);
    for (int shift = 0; shift < 32; shift += 8) {
        const I mask(std::int32_t(0xff) << shift);
        I b = word & mask, l = lo & mask, h = hi & mask;
        // as unsigned bytes: the top byte's values compare as signed int32 once shifted down
        b = (b >> shift) & I(0xff);
        l = (l >> shift) & I(0xff);
        h = (h >> shift) & I(0xff);
        where(h < b, b) = h;
        where(b < l, b) = l;
        out = out | (b << shift);
    }
    return out;
}

#if defined(__AVX2__)
/// Mask `pass` of an 8-lane native batch B as a vector whose lanes are -1.0f where it passes and
/// 0 elsewhere: the sign bits blendv selects by and movemask reads.
template <class B>
ILLUM_ALWAYS_INLINE __m256 sign_lanes(const typename B::mask_type& pass) noexcept {
    B passing(0.0f);
    where(pass, passing) = B(-1.0f);
    return static_cast<__m256>(passing);
}
#endif

/// Stores the lanes of `pass` of rgba8 words (encode_rgba8_lanes) to pixel + i. With AVX-512
/// and 16 native lanes: one store under the pass mask. With AVX2 and 8: when `whole` (all 8
/// pixels may be read and written back) one load, a blend by the pass mask and one store
/// (vector loads and stores of __m256i, which may alias the pixels). Otherwise lane by lane.
template <class B, class I>
ILLUM_ALWAYS_INLINE void store_rgba8_lanes(rgba8* pixel, const I& word, const typename B::mask_type& pass,
                                           bool whole) noexcept {
    namespace stdx = std::experimental;
    constexpr std::size_t lanes = B::size();
    static_assert(sizeof(rgba8) == sizeof(std::int32_t));
#if defined(__AVX512F__)
    if constexpr (lanes == 16 && requires(const typename B::mask_type& m) {
                      static_cast<__m512i>(word);
                      static_cast<__mmask16>(stdx::__data(m));
                  }) {
        (void)whole; // masked stores are fast where AVX-512 is
        _mm512_mask_storeu_epi32(pixel, static_cast<__mmask16>(stdx::__data(pass)), static_cast<__m512i>(word));
        return;
    }
#endif
#if defined(__AVX2__)
    if constexpr (lanes == 8 && requires(const B& v) {
                      static_cast<__m256>(v);
                      static_cast<__m256i>(word);
                  }) {
        if (whole) {
            __m256i* at = reinterpret_cast<__m256i*>(pixel);
            const __m256 stored = _mm256_castsi256_ps(_mm256_loadu_si256(at));
            _mm256_storeu_si256(at, _mm256_castps_si256(_mm256_blendv_ps(
                                        stored, _mm256_castsi256_ps(static_cast<__m256i>(word)), sign_lanes<B>(pass))));
            return;
        }
    }
#endif
    (void)whole;
    std::int32_t value[lanes];
    word.copy_to(value, stdx::element_aligned);
    for (std::size_t i = 0; i < lanes; ++i)
        if (pass[i]) std::memcpy(pixel + i, &value[i], sizeof(rgba8));
}

/// The pixels of a group of lanes in two rows (walk_row_pairs): lanes [0, L/2) at first + i,
/// lanes [L/2, L) at second + i - L/2 (the next row's pixels at the same columns).
template <class Pixel>
struct lane_rows {
    Pixel* first;
    Pixel* second;
};

/// Whether walk_row_pairs walks batch B in pairs of rows (and store_rgba8_lanes stores rgba8
/// pixels that way): 16 native AVX-512 lanes, whose masked loads and stores touch only the
/// lanes of their mask.
template <class B>
inline constexpr bool row_pairs_apply =
#if defined(__AVX512F__)
    B::size() == 16 && std::is_same_v<element_t<B>, float> && requires(const typename B::mask_type& m) {
        static_cast<__mmask16>(std::experimental::__data(m));
    };
#else
    false;
#endif

#if defined(__AVX512F__)
/// store_rgba8_lanes for a group in two rows: two stores under the halves of the pass mask.
template <class B, class I>
    requires row_pairs_apply<B>
ILLUM_ALWAYS_INLINE void store_rgba8_lanes(const lane_rows<rgba8>& pixel, const I& word,
                                           const typename B::mask_type& pass, bool) noexcept {
    const auto m = static_cast<__mmask16>(std::experimental::__data(pass));
    const __m512i w = static_cast<__m512i>(word);
    _mm512_mask_storeu_epi32(pixel.first, __mmask16(m & 0x00ffu), w);
    _mm512_mask_storeu_epi32(pixel.second - 8, __mmask16(m & 0xff00u), w);
}
#endif

/// Covered, depth-passed fragments waiting to be shaded together: their interpolated Phong
/// varyings (eye-space position and unnormalised normal), one aligned array per component
/// (structure of arrays: a batch loads each with one vector load), and where their colours
/// go. The walk appends B's lanes, the shader takes SB's (`shade_lanes`: B itself, or a
/// batch_pair of B, two interleaved chains); room for one shading batch and one walk batch
/// more, so a SIMD span appends its lanes without a check per lane.
/// Stored colours land in push order, so a pixel written twice keeps the later fragment's
/// colour, exactly as with immediate stores. Destinations are pixels of one type Pixel from
/// the first push to the shade_batch or flush that stores them: the colour type, or rgba8
/// (as_pixel; a tile store for an rgba8 target), given to both as their template argument.
template <class Shader, class B, class SB = B>
struct phong_fragment_queue {
    using batch = B;
    using shading_batch = SB;
    static constexpr std::size_t lanes = B::size();
    static constexpr std::size_t shade_lanes = lanes_v<SB>;
    static_assert(shade_lanes % lanes == 0);
    static constexpr std::size_t capacity = shade_lanes + lanes;
    static constexpr std::size_t alignment = std::experimental::memory_alignment_v<B>;
    using varying = surface_point<float>;
    using colour_type = typename Shader::colour_type;
    /// component k of the varying: 0-2 position x, y, z; 3-5 normal x, y, z
    static constexpr std::size_t components = 6;

    alignas(alignment) float component[components][capacity];
    void* destination[capacity]; // Pixel* (see above)
    std::size_t count = 0;

    /// Appends one fragment (count < capacity).
    template <class Pixel>
    void push(Pixel* pixel, const varying& v) noexcept {
        component[0][count] = v.position.x;
        component[1][count] = v.position.y;
        component[2][count] = v.position.z;
        component[3][count] = v.normal.x;
        component[4][count] = v.normal.y;
        component[5][count] = v.normal.z;
        destination[count] = pixel;
        ++count;
    }

    /// Appends lanes i in [first, last] with keep[i] of the per-component arrays
    /// value[k][i], destination pixel + i, in lane order (count + last - first < capacity).
    /// Each lane is written at `count` and kept by advancing count: no branch per lane.
    template <class Pixel, std::size_t N>
    void append(Pixel* pixel, const float (&value)[components][N], const bool* keep, std::size_t first,
                std::size_t last) noexcept {
        std::size_t n = count;
        for (std::size_t i = first; i <= last; ++i) {
            for (std::size_t k = 0; k < components; ++k) component[k][n] = value[k][i];
            destination[n] = pixel + i;
            n += keep[i] ? 1 : 0;
        }
        count = n;
    }

    /// Appends the lanes of `pass`, in lane order: component k of lane i is value[k][i], its
    /// destination pixel + i (count < shade_lanes). With AVX-512 and 16-lane native batches the kept
    /// lanes are packed in registers (vcompressps / vpcompressq, register forms: their memory
    /// forms are microcoded on some cores) and stored whole past `count` (the queue has room for
    /// two batches); with AVX2 and 8-lane batches, left-packed by one permute a component from
    /// a table of the 256 masks and stored whole the same way; otherwise lane by lane through
    /// append().
    template <class Pixel>
    void append_lanes(Pixel* pixel, const B (&value)[components], const typename B::mask_type& pass) noexcept {
#if defined(__AVX512F__)
        if constexpr (lanes == 16 && requires(const B& v, const typename B::mask_type& m) {
                          static_cast<__m512>(v);
                          static_cast<__mmask16>(std::experimental::__data(m));
                      }) {
            const __mmask16 keep = static_cast<__mmask16>(std::experimental::__data(pass));
            const std::size_t n = count; // a local: the intrinsic stores may alias any member
            for (std::size_t k = 0; k < components; ++k)
                _mm512_storeu_ps(&component[k][n], _mm512_maskz_compress_ps(keep, static_cast<__m512>(value[k])));
            constexpr long long step = sizeof(Pixel);
            const __m512i base = _mm512_set1_epi64(static_cast<long long>(reinterpret_cast<std::uintptr_t>(pixel)));
            const __m512i low = _mm512_add_epi64(base, _mm512_setr_epi64(0, step, 2 * step, 3 * step, 4 * step,
                                                                         5 * step, 6 * step, 7 * step));
            const __m512i high = _mm512_add_epi64(low, _mm512_set1_epi64(8 * step));
            const auto keep_low = static_cast<__mmask8>(keep & 0xff), keep_high = static_cast<__mmask8>(keep >> 8);
            _mm512_storeu_si512(&destination[n], _mm512_maskz_compress_epi64(keep_low, low));
            const std::size_t after_low = n + std::size_t(__builtin_popcount(keep_low));
            _mm512_storeu_si512(&destination[after_low], _mm512_maskz_compress_epi64(keep_high, high));
            count = after_low + std::size_t(__builtin_popcount(keep_high));
            return;
        }
#endif
#if defined(__AVX2__)
        if constexpr (lanes == 8 && requires(const B& v) { static_cast<__m256>(v); }) {
            // left-packed by a permute whose indices (the kept lanes in order, one byte each)
            // come from a table of the 256 masks; each component and the destinations stored
            // whole past `count` (the queue has room for a walk batch more)
            static constexpr auto packed_lanes = [] {
                std::array<std::uint64_t, 256> t{};
                for (unsigned m = 0; m < 256; ++m)
                    for (unsigned i = 0, n = 0; i < 8; ++i)
                        if (m >> i & 1u) t[m] |= std::uint64_t(i) << (8 * n++);
                return t;
            }();
            const unsigned keep = unsigned(_mm256_movemask_ps(sign_lanes<B>(pass)));
            const std::uint64_t order = packed_lanes[keep];
            const __m128i order_bytes = _mm_cvtsi64_si128(static_cast<long long>(order));
            const __m256i index = _mm256_cvtepu8_epi32(order_bytes);
            const std::size_t n = count; // a local: the intrinsic stores may alias any member
            for (std::size_t k = 0; k < components; ++k)
                _mm256_storeu_ps(&component[k][n], _mm256_permutevar8x32_ps(static_cast<__m256>(value[k]), index));
            const __m256i base = _mm256_set1_epi64x(static_cast<long long>(reinterpret_cast<std::uintptr_t>(pixel)));
            const __m256i step = _mm256_set1_epi64x(static_cast<long long>(sizeof(Pixel)));
            const __m256i low = _mm256_cvtepu8_epi64(order_bytes), high = _mm256_cvtepu8_epi64(_mm_srli_si128(order_bytes, 4));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(&destination[n]),
                                _mm256_add_epi64(base, _mm256_mul_epu32(low, step)));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(&destination[n + 4]),
                                _mm256_add_epi64(base, _mm256_mul_epu32(high, step)));
            count = n + std::size_t(__builtin_popcount(keep));
            return;
        }
#endif
        alignas(alignment) float lane_value[components][lanes];
        for (std::size_t k = 0; k < components; ++k) value[k].copy_to(lane_value[k], std::experimental::element_aligned);
        bool keep[lanes];
        pass.copy_to(keep, std::experimental::element_aligned);
        append(pixel, lane_value, keep, std::size_t(std::experimental::find_first_set(pass)),
               std::size_t(std::experimental::find_last_set(pass)));
    }

    /// Shades the first min(count, shade_lanes) fragments as one batch SB (the same shader
    /// template on batch_vec3<SB>, the normal renormalised as phong_shading::fragment does),
    /// stores as_pixel<Pixel>(overflow.map(colour)) of each in order and moves the rest to the
    /// front. Lanes past `count` repeat the last fragment. count must be > 0. Into rgba8
    /// pixels the colours are mapped and encoded in lanes where rgba8_lanes_apply (the same
    /// operations), then stored four bytes a fragment.
    template <class Pixel = colour_type, class Overflow>
    void shade_batch(const Shader& shader, const Overflow& overflow) noexcept {
        const std::size_t shaded_count = count < shade_lanes ? count : shade_lanes;
        for (std::size_t k = 0; k < components; ++k)
            for (std::size_t i = count; i < shade_lanes; ++i) component[k][i] = component[k][count - 1];
        const auto load = [&](std::size_t k) { return shading_lanes<SB>::load(component[k]); };
        const batch_vec3<SB> p{load(0), load(1), load(2)};
        const batch_vec3<SB> n{load(3), load(4), load(5)};
        using M = std::remove_cvref_t<decltype(shader.math())>;
        const auto colour = [&] {
            if constexpr (M::renormalize)
                return shader(p, safe_normalize(n, shader.math()));
            else
                return shader(p, n);
        }();
        constexpr std::size_t channels = colour_type::channels;
        alignas(alignment) float shaded[channels][shade_lanes];
        for (std::size_t ch = 0; ch < channels; ++ch) shading_lanes<SB>::store(colour.c[ch], shaded[ch]);
        if constexpr (std::is_same_v<Pixel, rgba8> && rgba8_lanes_apply<colour_type, Overflow, B>) {
            namespace stdx = std::experimental;
            alignas(alignment) std::int32_t word[shade_lanes];
            for (std::size_t j = 0; j < shade_lanes; j += lanes) {
                constexpr std::size_t encoded = rgba8_encoded_channels<channels>;
                B c[encoded];
                for (std::size_t ch = 0; ch < encoded; ++ch)
                    c[ch] = overflow.map_lit(B(shaded[ch] + j, stdx::element_aligned));
                encode_rgba8_lanes(c).copy_to(word + j, stdx::element_aligned);
            }
            for (std::size_t i = 0; i < shaded_count; ++i) std::memcpy(destination[i], &word[i], sizeof(rgba8));
        } else {
            for (std::size_t i = 0; i < shaded_count; ++i) {
                colour_type c{};
                for (std::size_t ch = 0; ch < channels; ++ch) c.c[ch] = shaded[ch][i];
                *static_cast<Pixel*>(destination[i]) = as_pixel<Pixel>(overflow.map(c));
            }
        }
        if (count > shade_lanes) { // the walk batch past it to the front, whole (fixed size: vector moves)
            for (std::size_t k = 0; k < components; ++k)
                std::memcpy(component[k], component[k] + shade_lanes, lanes * sizeof(float));
            std::memcpy(destination, destination + shade_lanes, lanes * sizeof(void*));
        }
        count -= shaded_count;
    }

    /// Shades every queued fragment (batches of `shade_lanes`, the last one partial) and
    /// empties the queue.
    template <class Pixel = colour_type, class Overflow>
    void flush(const Shader& shader, const Overflow& overflow) noexcept {
        while (count > 0) shade_batch<Pixel>(shader, overflow);
    }
};

/// Lane-wise Depth::pass for the built-in depth tests (the same comparison per lane, NaN
/// included); user-defined depth tests have none and take for_each_fragment's scalar walk.
template <class Depth>
struct depth_lanes;
template <>
struct depth_lanes<depth_never> {
    template <class B>
    static typename B::mask_type pass(const B&, const B&) noexcept { return typename B::mask_type(false); }
};
template <>
struct depth_lanes<depth_less> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming < stored; }
};
template <>
struct depth_lanes<depth_equal> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming == stored; }
};
template <>
struct depth_lanes<depth_lequal> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming <= stored; }
};
template <>
struct depth_lanes<depth_greater> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming > stored; }
};
template <>
struct depth_lanes<depth_notequal> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming != stored; }
};
template <>
struct depth_lanes<depth_gequal> {
    template <class B>
    static typename B::mask_type pass(const B& incoming, const B& stored) noexcept { return incoming >= stored; }
};
template <>
struct depth_lanes<depth_always> {
    template <class B>
    static typename B::mask_type pass(const B&, const B&) noexcept { return typename B::mask_type(true); }
};

/// Whether the SIMD span walker handles Depth and Interp on batch B: a built-in depth test and
/// an interpolation whose weights() also takes arrays of batches (perspective_correct and
/// screen_linear do, with the same operations per lane).
template <class Depth, class Interp, class B>
inline constexpr bool walks_in_lanes =
    requires(const B& a) { depth_lanes<Depth>::pass(a, a); } &&
    requires(const std::array<B, 3>& b) {
        { Interp::weights(b, b) } -> std::same_as<std::array<B, 3>>;
    };

/// Whether every edge value the span walker can compute for this triangle (its bounding box,
/// extended by a batch of columns to the right) lies in [-2^29, 2^29], so lanes hold them
/// exactly as 32-bit integers and their differences fit too. Edge values are linear in column
/// and row, so the corners of that box bound them.
inline bool edges_fit_32(const triangle_walk& walk, const fixed_triangle& tri, int lanes, int extra_rows = 0) noexcept {
    constexpr std::int64_t limit = std::int64_t(1) << 29;
    const int columns[2] = {tri.column_begin, tri.column_end + lanes};
    const int rows[2] = {tri.row_begin, tri.row_end - 1 + extra_rows};
    for (int k = 0; k < 3; ++k)
        for (int c : columns)
            for (int r : rows) {
                const std::int64_t e = walk.edge_at(k, c, r);
                if (e > limit || e < -limit) return false;
            }
    return true;
}

/// Whether walk_lanes takes this triangle: its bounding box spans at least `min_columns`
/// columns (narrower ones walk faster scalar) and its edge values fit 32-bit lanes
/// (edges_fit_32, with `extra_rows` rows below the box: 1 for walk_row_pairs).
template <class B>
bool lane_walk_applies(const triangle_walk& walk, const fixed_triangle& tri, int min_columns, int extra_rows = 0) noexcept {
    return tri.column_end - tri.column_begin >= min_columns && edges_fit_32(walk, tri, int(B::size()), extra_rows);
}

/// The lane walks' coverage from exact edge values as floats `f`: float(e) >= bias <=> e >=
/// bias (bias is 0 or 1, both exact, and the conversion is monotonic).
template <class B>
ILLUM_ALWAYS_INLINE typename B::mask_type lane_covered(const std::array<B, 3>& f, const B (&bias)[3]) noexcept {
    return f[0] >= bias[0] && f[1] >= bias[1] && f[2] >= bias[2];
}

/// The lane walks' barycentrics b_i = float(e_i) / area from edge values `f` (floats of the
/// exact integers), with e_i = area (b_i = 1) in lanes not covered: finite, positive weight
/// sums there.
template <class B>
ILLUM_ALWAYS_INLINE std::array<B, 3> lane_barycentrics(const std::array<B, 3>& f, const typename B::mask_type& covered,
                                                       const B& area) noexcept {
    std::array<B, 3> b;
    for (int k = 0; k < 3; ++k) {
        B e = f[k];
        where(!covered, e) = area;
        b[k] = e / area;
    }
    return b;
}

/// The lane walks' depth b0 z0 + b1 z1 + b2 z2 (in that order), clamped to [lo, hi].
template <class B>
ILLUM_ALWAYS_INLINE B lane_depth(const std::array<B, 3>& b, const std::array<B, 3>& z, const B& lo,
                                 const B& hi) noexcept {
    return clamp_depth_lanes(b[0] * z[0] + b[1] * z[1] + b[2] * z[2], lo, hi);
}

/// Walks the rows of a snapped triangle B::size() columns at a time (preconditions:
/// walks_in_lanes<Depth, Interp, B> and edges_fit_32(walk, tri, B::size())): per lane the exact
/// integer edge values and fill rule of for_each_fragment, the same IEEE operations for
/// b_i = float(e_i) / area, z, its clamp, the depth test and its write, and the weights. For
/// every group of columns with a lane that passes, in row order and left to right, calls
/// chunk(first pixel of the group, pass mask, weights, whole), where `whole` says that all
/// B::size() pixels from the first may be read and written back (lanes that do not pass
/// unchanged): the group lies inside the row's span, or ctx.rewritable_overrun covers it.
/// Depth is read and written only at columns of the row's span, or as a whole batch when
/// `whole` (the pixels of lanes that do not pass get their own values back). A bounding box
/// of at most 2 B::size() columns is walked as one or two groups a row with their lanes' edge
/// values stepped from row to row and tested per lane, instead of three 64-bit edge
/// evaluations, a trimmed span and a loop over the groups a row (A/B: one group, flat
/// 1.02x-1.08x, Gouraud 0.96x-1.03x; then up to two, 1.00x-1.07x more; with 16 lanes, boxes of
/// 17 to 32 columns stepped too instead of trimmed, which make_triangle_walk decides at 16 for
/// the scalar walk: Gouraud 20k 1.08x, flat 20k 1.12x, Phong 1.02x-1.04x, 200k 1.00x,
/// docs/speed.md "Session 27"). SkipEmpty: a group with no covered lane
/// returns before its divisions and one whose lanes all fail the depth test before `chunk`;
/// without it every group of the box runs to `chunk` (with an empty mask where nothing
/// passes, which must then write nothing): branches at a small triangle's edges mispredict,
/// and where the chunk is cheap (flat's one colour stored) that costs more than the work
/// they skip (in-process A/B, flat 20k / 200k rgba8 1.05x / 1.05x; Gouraud 0.98x / 1.01x,
/// docs/speed.md "Session 22").
template <class B, DepthTest Depth, Interpolation Interp, bool HasDepth, bool SkipEmpty = true, class Pixel,
          class Chunk>
void walk_lanes(const raster_context& ctx, const triangle_walk& walk, const fixed_triangle& tri,
                const render_target<Pixel>& target, const Chunk& chunk) {
    namespace stdx = std::experimental;
    using I = stdx::rebind_simd_t<std::int32_t, B>;
    constexpr int lanes = int(B::size());
    static_assert(int(I::size()) == lanes);

    const I lane_index([](auto i) { return std::int32_t(i); });
    const B lane_column([](auto i) { return float(i); });
    I lane_step[3];
    for (int k = 0; k < 3; ++k) lane_step[k] = lane_index * I(std::int32_t(walk.column_step[k]));
    const std::int64_t chunk_step[3] = {walk.column_step[0] * lanes, walk.column_step[1] * lanes,
                                        walk.column_step[2] * lanes};
    const B area(walk.area);
    const B bias[3] = {B(float(walk.bias[0])), B(float(walk.bias[1])), B(float(walk.bias[2]))};
    const std::array<B, 3> inv_w{B(walk.inv_w[0]), B(walk.inv_w[1]), B(walk.inv_w[2])};
    const std::array<B, 3> z{B(walk.z[0]), B(walk.z[1]), B(walk.z[2])};
    const B depth_min(ctx.depth_min), depth_max(ctx.depth_max);
    // a worker's tile store: every batch may be read and written back whole (past the span, the
    // store's next row or its padding, which nothing else touches while the tile is drawn)
    const bool overrun_rewritable = ctx.rewritable_overrun >= lanes;

    // one group of columns from `column` (n of them inside the row's span), its exact edge
    // values in lanes `ev`; Exact: the span holds only covered columns (a trimmed row_span)
    const auto group = [&]<bool Exact>(std::bool_constant<Exact>, int row, int column, int n,
                                       const I (&ev)[3]) ILLUM_LAMBDA_INLINE {
        const bool whole = n == lanes || overrun_rewritable;
        std::array<B, 3> f;
        for (int k = 0; k < 3; ++k) f[k] = stdx::static_simd_cast<B>(ev[k]);
        const auto inside = lane_column < B(float(n)); // columns of the span
        auto covered = inside;
        if constexpr (!Exact) {
            covered = lane_covered(f, bias);
            if (n < lanes) covered = covered && inside;
            if constexpr (SkipEmpty)
                if (stdx::none_of(covered)) return;
        }
        const std::array<B, 3> b = lane_barycentrics(f, covered, area);
        auto pass = covered;
        if constexpr (HasDepth) {
            const B clamped = lane_depth(b, z, depth_min, depth_max);
            float* depth = target.depth.row(row) + column;
            // unless whole (see above), a masked load and store: lanes past the span neither
            // read nor write memory
            B stored(0.0f);
            if (whole)
                stored.copy_from(depth, stdx::element_aligned);
            else
                where(inside, stored).copy_from(depth, stdx::element_aligned);
            pass = pass && depth_lanes<Depth>::pass(clamped, stored);
            if constexpr (SkipEmpty)
                if (stdx::none_of(pass)) return;
            if (whole) { // the stored values kept where lanes fail, one whole store
                // (AVX2's masked store, vmaskmovps, took 4.1 ns in a loop on Zen 3 against
                // 0.95 ns for a blend and a whole store; flat 20k 1 light 1 thread 1.07x
                // faster, Gouraud 1.03x, docs/speed.md)
                where(pass, stored) = clamped;
                stored.copy_to(depth, stdx::element_aligned);
            } else {
                where(pass, clamped).copy_to(depth, stdx::element_aligned);
            }
        }
        chunk(target.colour.row(row) + column, pass, Interp::weights(b, inv_w), whole);
    };

    if (tri.column_end - tri.column_begin <= 2 * lanes) {
        // a bounding box of at most two groups of columns (trimmed or not: each lane tests its
        // edges): one or two groups a row from column_begin, their lanes' edge values stepped
        // from row to row in 32-bit lanes
        // (exact: each is an edge value inside the box that edges_fit_32 bounds; no step past
        // the last row)
        const int width = tri.column_end - tri.column_begin;
        const bool two = width > lanes;
        I ev[3], ev2[3], row_step[3];
        for (int k = 0; k < 3; ++k) {
            ev[k] = I(std::int32_t(walk.edge_at(k, tri.column_begin, tri.row_begin))) + lane_step[k];
            ev2[k] = ev[k] + I(std::int32_t(walk.column_step[k] * lanes));
            row_step[k] = I(std::int32_t(walk.step_y[k] << walk.bits));
        }
        for (int row = tri.row_begin;;) {
            group(std::false_type{}, row, tri.column_begin, two ? lanes : width, ev);
            if (two) group(std::false_type{}, row, tri.column_begin + lanes, width - lanes, ev2);
            if (++row == tri.row_end) break;
            for (int k = 0; k < 3; ++k) {
                ev[k] += row_step[k];
                ev2[k] += row_step[k];
            }
        }
        return;
    }
    const auto rows = [&](auto exact) {
        for (int row = tri.row_begin; row < tri.row_end; ++row) {
            int begin, end;
            std::int64_t e[3];
            if (!walk.row_span(tri, row, begin, end, e)) continue;
            for (int column = begin; column < end;
                 column += lanes, e[0] += chunk_step[0], e[1] += chunk_step[1], e[2] += chunk_step[2]) {
                const I ev[3] = {I(std::int32_t(e[0])) + lane_step[0], I(std::int32_t(e[1])) + lane_step[1],
                                 I(std::int32_t(e[2])) + lane_step[2]};
                group(exact, row, column, end - column < lanes ? end - column : lanes, ev);
            }
        }
    };
    // trimmed rows are exactly their covered columns: no per-lane edge tests
    if (walk.trim)
        rows(std::true_type{});
    else
        rows(std::false_type{});
}

/// walk_lanes' walk for a bounding box of 2 to 2 * B::size() columns, in groups of B::size() / 2
/// columns by 2 rows (preconditions: row_pairs_apply<B>, walks_in_lanes<Depth, Interp, B>,
/// edges_fit_32(walk, tri, B::size(), 1), and the target's colour and depth rows at least
/// B::size() pixels apart): lanes [0, h) are columns column .. column + h - 1 of a row, lanes
/// [h, 2h) the same columns of the next row (h = B::size() / 2). Per lane the same edge
/// values, fill rule, IEEE operations, depth test and write as walk_lanes, so the same pixels
/// get the same values; for every group with a lane that passes, in pairs of rows and left to
/// right, calls chunk(lane_rows{the group's first pixel in its first row, its first pixel in
/// the next row}, pass mask, weights, false). Depth and
/// colour are read and written under masks (AVX-512's masked loads and stores touch no
/// memory of lanes outside the mask): only pixels of the box's rows and columns. Edge values
/// step in 32-bit lanes by a group of columns and by two rows, never past the box's last row
/// (edges_fit_32 with one extra row bounds the second row of an odd box's last pair).
template <class B, DepthTest Depth, Interpolation Interp, bool HasDepth, class Pixel, class Chunk>
void walk_row_pairs(const raster_context& ctx, const triangle_walk& walk, const fixed_triangle& tri,
                    const render_target<Pixel>& target, const Chunk& chunk) {
    namespace stdx = std::experimental;
    static_assert(row_pairs_apply<B>);
    using I = stdx::rebind_simd_t<std::int32_t, B>;
    using M = typename B::mask_type;
    constexpr int lanes = int(B::size()), half = lanes / 2;
    const B area(walk.area);
    const B bias[3] = {B(float(walk.bias[0])), B(float(walk.bias[1])), B(float(walk.bias[2]))};
    const std::array<B, 3> inv_w{B(walk.inv_w[0]), B(walk.inv_w[1]), B(walk.inv_w[2])};
    const std::array<B, 3> z{B(walk.z[0]), B(walk.z[1]), B(walk.z[2])};
    const B depth_min(ctx.depth_min), depth_max(ctx.depth_max);

    const I lane_col([](auto i) { return std::int32_t(i % half); });
    const I lane_row([](auto i) { return std::int32_t(i / half); });
    const B lane_col_f([](auto i) { return float(i % half); });
    const B lane_row_f([](auto i) { return float(i / half); });
    const M first_row = lane_row_f == B(0.0f), both_rows(true);
    const int width = tri.column_end - tri.column_begin;
    const int groups = (width + half - 1) / half; // 1 to 4 with 16 lanes
    // the box's columns in its last group, and in its first (the last too when it is the only one)
    const M last_inside = lane_col_f < B(float(width - (groups - 1) * half));
    const M first_inside = groups == 1 ? last_inside : M(true);
    I ev[3], two_rows[3], group_step[3];
    for (int k = 0; k < 3; ++k) {
        const std::int64_t row_step = walk.step_y[k] << walk.bits;
        ev[k] = I(std::int32_t(walk.edge_at(k, tri.column_begin, tri.row_begin))) +
                lane_col * I(std::int32_t(walk.column_step[k])) + lane_row * I(std::int32_t(row_step));
        two_rows[k] = I(std::int32_t(row_step * 2));
        group_step[k] = I(std::int32_t(walk.column_step[k] * half));
    }

    // one group from `column` in rows `row` and, if `second`, row + 1; `inside`: its lanes
    // in the box; `g`: their exact edge values
    const auto group = [&](int row, int column, bool second, const M& inside, const I (&g)[3]) ILLUM_LAMBDA_INLINE {
        std::array<B, 3> f;
        for (int k = 0; k < 3; ++k) f[k] = stdx::static_simd_cast<B>(g[k]);
        const M covered = lane_covered(f, bias) && inside;
        if (stdx::none_of(covered)) return;
        const std::array<B, 3> b = lane_barycentrics(f, covered, area);
        M pass = covered;
        if constexpr (HasDepth) {
            const B clamped = lane_depth(b, z, depth_min, depth_max);
            // lane i >= half at next + i: `next` is the next row's pixel less half a batch
            // (inside the image, as rows are at least a batch apart); without a next row those
            // lanes are outside `inside` and touch nothing
            float* here = target.depth.row(row) + column;
            float* next = second ? target.depth.row(row + 1) + column - half : here;
            B stored(0.0f);
            where(inside && first_row, stored).copy_from(here, stdx::element_aligned);
            where(inside && !first_row, stored).copy_from(next, stdx::element_aligned);
            pass = pass && depth_lanes<Depth>::pass(clamped, stored);
            if (stdx::none_of(pass)) return;
            where(pass && first_row, clamped).copy_to(here, stdx::element_aligned);
            where(pass && !first_row, clamped).copy_to(next, stdx::element_aligned);
        }
        Pixel* here = target.colour.row(row) + column;
        chunk(lane_rows<Pixel>{here, second ? target.colour.row(row + 1) + column : here + half}, pass,
              Interp::weights(b, inv_w), false);
    };

    for (int row = tri.row_begin;;) {
        const bool second = row + 1 < tri.row_end;
        const M rows_inside = second ? both_rows : first_row;
        group(row, tri.column_begin, second, rows_inside && first_inside, ev);
        if (groups > 1) {
            I g[3];
            for (int k = 0; k < 3; ++k) g[k] = ev[k] + group_step[k];
            for (int j = 1, column = tri.column_begin + half;; ++j, column += half) {
                if (j + 1 == groups) {
                    group(row, column, second, rows_inside && last_inside, g);
                    break;
                }
                group(row, column, second, rows_inside, g);
                for (int k = 0; k < 3; ++k) g[k] += group_step[k];
            }
        }
        row += 2;
        if (row >= tri.row_end) break;
        for (int k = 0; k < 3; ++k) ev[k] += two_rows[k];
    }
}

/// The fill of batched_phong_program: raster.hpp's for_each_fragment (the same coverage,
/// depth test and interpolation as fill_triangle), each fragment queued instead of shaded.
/// When walks_in_lanes and edges_fit_32 allow (and the bounding box spans at least a quarter
/// of a batch of columns), each row span is walked B::size() columns at a
/// time: per lane the same exact integer edge values and fill rule, the same IEEE operations
/// for b_i = float(e_i) / area, z, its clamp, the depth test and write, the weights and the
/// varying v0 * w0 + v1 * w1 + v2 * w2 (component by component, in surface_point's order),
/// and the surviving lanes are queued left to right, so the queue receives exactly
/// for_each_fragment's fragments, in its order, with its bits. Depth is read and written only
/// at columns of the span.
struct phong_batch_fill {
    template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow, class Pixel>
    static void fill(const Program& program, const typename Program::triangle_state&, const raster_context& ctx,
                     const fixed_triangle& tri, const window_vertex* win, const typename Program::varying* const* vars,
                     const render_target<Pixel>& target, const Overflow& overflow) {
        namespace stdx = std::experimental;
        using V = typename Program::varying;
        using queue_type = std::remove_cvref_t<decltype(program.queue)>;
        using B = typename queue_type::batch;
        constexpr std::size_t lanes = B::size(), components = queue_type::components;
        auto& queue = program.queue;
        if constexpr (walks_in_lanes<Depth, Interp, B>) {
            const triangle_walk walk = make_triangle_walk(ctx, tri, win);
            // a quarter of a batch: Phong fragments cost their shading, the walk is cheap
            if (lane_walk_applies<B>(walk, tri, int(lanes / 4))) {
                // the six varying components of the corners, as queue_type numbers them
                B corner[3][components];
                for (int j = 0; j < 3; ++j) {
                    const V& v = *vars[tri.slot[j]];
                    const float c[components] = {v.position.x, v.position.y, v.position.z,
                                                 v.normal.x,   v.normal.y,   v.normal.z};
                    for (std::size_t k = 0; k < components; ++k) corner[j][k] = B(c[k]);
                }
                walk_lanes<B, Depth, Interp, HasDepth>(
                    ctx, walk, tri, target,
                    [&](Pixel* pixel, const typename B::mask_type& pass, const std::array<B, 3>& w, bool) {
                        B value[components];
                        for (std::size_t k = 0; k < components; ++k)
                            value[k] = corner[0][k] * w[0] + corner[1][k] * w[1] + corner[2][k] * w[2];
                        queue.append_lanes(pixel, value, pass);
                        if (queue.count >= queue.shade_lanes) queue.template shade_batch<Pixel>(*program.shader, overflow);
                    });
                return;
            }
        }
        for_each_fragment<Depth, Interp, HasDepth>(ctx, tri, win, vars, target, [&](Pixel* pixel, const V& varying) {
            queue.push(pixel, varying);
            if (queue.count == queue.shade_lanes) queue.template shade_batch<Pixel>(*program.shader, overflow);
        });
    }
};

/// interpolator_program for phong_shading with a float shader, plus a fragment queue filled
/// a batch B at a time and shaded a batch SB at a time (raster.hpp's fill_with_program picks phong_batch_fill through
/// `batched_fill`); `finish(overflow)` shades what is left and must follow the last
/// triangle. Each copy has its own queue (copy it empty, one copy per thread).
template <class Shader, class B, class SB = B>
struct batched_phong_program : interpolator_program<phong_shading, Shader> {
    using batched_fill = phong_batch_fill;
    mutable phong_fragment_queue<Shader, B, SB> queue{};

    /// Pixel: the type of the pixels the queued fragments were filled into (fill's target).
    template <class Pixel = typename Shader::colour_type, class Overflow>
    void finish(const Overflow& overflow) const noexcept {
        queue.template flush<Pixel>(*this->shader, overflow);
    }
};

/// How a batched_colour_program's fragment() makes a pixel's colour, for the lane stores of
/// colour_batch_fill: `interpolated` = the interpolated varying (Gouraud), `triangle` = the
/// triangle state (flat at a provoking vertex: the provoking vertex's colour), `unknown` =
/// call fragment() per lane (user interpolators).
enum class colour_fragment { unknown, interpolated, triangle };
template <class I>
inline constexpr colour_fragment colour_fragment_of = colour_fragment::unknown;
template <>
inline constexpr colour_fragment colour_fragment_of<gouraud_shading> = colour_fragment::interpolated;
template <>
inline constexpr colour_fragment colour_fragment_of<flat_shading<flat_normal::last_vertex>> = colour_fragment::triangle;
template <>
inline constexpr colour_fragment colour_fragment_of<flat_shading<flat_normal::first_vertex>> = colour_fragment::triangle;

/// An RGB float colour in lanes, as store_rgb_lanes stores it: with AVX-512 + BMI2 and 16
/// native lanes, or AVX2 and 8, the channels interleaved into three native vectors (pixel i's
/// r, g, b at floats 3i, 3i + 1, 3i + 2: the pixels' own layout); elsewhere the channels as
/// given (Interleaved false: store_rgb_lanes stores nothing). Made once per triangle for flat
/// shading's one colour, per batch for Gouraud's. The vectors are held as B (the intrinsic
/// types' attributes would be dropped as template arguments).
template <class B, bool Interleaved>
struct rgb_lanes {
    B v[3];
};

template <class B>
auto interleave_rgb(const B& r, const B& g, const B& b) noexcept {
#if defined(__AVX512F__) && defined(__BMI2__)
    if constexpr (B::size() == 16 && requires(const B& v) { static_cast<__m512>(v); }) {
        // output float p = 16 o + j is channel p % 3 of lane p / 3; first: r of the lane, or g
        // (16 + lane) for channel 1; second: keep element j, or b (16 + lane) for channel 2
        alignas(64) static constexpr auto tables = [] {
            std::array<std::array<std::int32_t, 16>, 6> t{};
            for (int o = 0; o < 3; ++o)
                for (int j = 0; j < 16; ++j) {
                    const int p = 16 * o + j, lane = p / 3, channel = p % 3;
                    t[std::size_t(2 * o)][std::size_t(j)] = channel == 1 ? 16 + lane : lane;
                    t[std::size_t(2 * o + 1)][std::size_t(j)] = channel == 2 ? 16 + lane : j;
                }
            return t;
        }();
        const __m512 vr = static_cast<__m512>(r), vg = static_cast<__m512>(g), vb = static_cast<__m512>(b);
        rgb_lanes<B, true> out;
        for (int o = 0; o < 3; ++o) {
            const __m512 rg = _mm512_permutex2var_ps(vr, _mm512_load_si512(tables[std::size_t(2 * o)].data()), vg);
            out.v[o] = B(_mm512_permutex2var_ps(rg, _mm512_load_si512(tables[std::size_t(2 * o + 1)].data()), vb));
        }
        return out;
    } else
#endif
#if defined(__AVX2__)
    if constexpr (B::size() == 8 && requires(const B& v) { static_cast<__m256>(v); }) {
        // Within each 128-bit half (pixels 0-3, 4-7): r rotated to (r0 r3 r2 r1), g to
        // (g1 g0 g3 g2), b to (b2 b1 b0 b3), then blended into (r0 g0 b0 r1), (g1 b1 r2 g2),
        // (b2 r3 g3 b3); the halves are then paired across the two halves. In-lane shuffles and
        // blends, three lane-crossing permutes (nine with per-vector lane permutes).
        const __m256 a = _mm256_permute_ps(static_cast<__m256>(r), _MM_SHUFFLE(1, 2, 3, 0));
        const __m256 e = _mm256_permute_ps(static_cast<__m256>(g), _MM_SHUFFLE(2, 3, 0, 1));
        const __m256 c = _mm256_permute_ps(static_cast<__m256>(b), _MM_SHUFFLE(3, 0, 1, 2));
        const __m256 o0 = _mm256_blend_ps(_mm256_blend_ps(a, e, 0x22), c, 0x44); // r0 g0 b0 r1 | r4 g4 b4 r5
        const __m256 o1 = _mm256_blend_ps(_mm256_blend_ps(a, e, 0x99), c, 0x22); // g1 b1 r2 g2 | g5 b5 r6 g6
        const __m256 o2 = _mm256_blend_ps(_mm256_blend_ps(a, e, 0x44), c, 0x99); // b2 r3 g3 b3 | b6 r7 g7 b7
        return rgb_lanes<B, true>{{B(_mm256_permute2f128_ps(o0, o1, 0x20)), B(_mm256_permute2f128_ps(o2, o0, 0x30)),
                                   B(_mm256_permute2f128_ps(o1, o2, 0x31))}};
    } else
#endif
    {
        return rgb_lanes<B, false>{{r, g, b}};
    }
}

/// Stores the lanes of `pass` of an RGB float colour (interleave_rgb of its channels) to
/// pixel + i, whose pixels are 3 floats (rgb_f); returns whether it stored them. With AVX-512
/// and BMI2 (16 lanes): stored under the pass mask widened to three bits a lane. With AVX2 (8
/// lanes): stored whole when every lane passes, or when `whole` (all 8 pixels may be read and
/// written back) after a blend with the pixels' own values where lanes fail, else lane by lane.
/// Elsewhere (not interleaved): nothing stored, false.
template <class Pixel, class B, bool Interleaved>
bool store_rgb_lanes(Pixel* pixel, const rgb_lanes<B, Interleaved>& rgb, const typename B::mask_type& pass,
                     bool whole = false) noexcept {
    if constexpr (Interleaved && sizeof(Pixel) == 3 * sizeof(float)) {
        [[maybe_unused]] float* out = reinterpret_cast<float*>(pixel);
#if defined(__AVX512F__) && defined(__BMI2__)
        if constexpr (B::size() == 16) {
            const unsigned keep = static_cast<__mmask16>(std::experimental::__data(pass));
            const std::uint64_t wide = _pdep_u64(keep, 0x249249249249ull) * 7u; // bit i -> bits 3i .. 3i + 2
            (void)whole; // masked stores are fast where AVX-512 is
            for (int o = 0; o < 3; ++o)
                _mm512_mask_storeu_ps(out + 16 * o, static_cast<__mmask16>(wide >> (16 * o)), static_cast<__m512>(rgb.v[o]));
            return true;
        }
#endif
#if defined(__AVX2__)
        if constexpr (B::size() == 8) {
            const bool all = std::experimental::all_of(pass);
            if (all) {
                for (int o = 0; o < 3; ++o) _mm256_storeu_ps(out + 8 * o, static_cast<__m256>(rgb.v[o]));
                return true;
            }
            if (whole) {
                // a blend with the pixels' own values by the pass mask permuted like the
                // channels, three whole stores (AVX2's masked store is slow on Zen 3: these
                // were 0.95-0.97x as fast; docs/speed.md)
                const __m256 keep = sign_lanes<B>(pass);
                const __m256i lane[3] = {_mm256_setr_epi32(0, 0, 0, 1, 1, 1, 2, 2), _mm256_setr_epi32(2, 3, 3, 3, 4, 4, 4, 5),
                                         _mm256_setr_epi32(5, 5, 6, 6, 6, 7, 7, 7)};
                for (int o = 0; o < 3; ++o)
                    _mm256_storeu_ps(out + 8 * o, _mm256_blendv_ps(_mm256_loadu_ps(out + 8 * o), static_cast<__m256>(rgb.v[o]),
                                                                   _mm256_permutevar8x32_ps(keep, lane[o])));
                return true;
            }
            // some lanes fail and the pixels past the span are not ours: 12 bytes a passing lane
            alignas(32) float value[24];
            for (int o = 0; o < 3; ++o) rgb.v[o].copy_to(value + 8 * o, std::experimental::vector_aligned);
            for (int i = 0; i < 8; ++i)
                if (pass[i])
                    for (int ch = 0; ch < 3; ++ch) out[3 * i + ch] = value[3 * i + ch];
            return true;
        }
#endif
    }
    (void)pixel, (void)rgb, (void)pass, (void)whole;
    return false;
}

/// store_rgb_lanes of the channels r, g, b in lanes.
template <class B, class Pixel>
bool store_rgb_lanes(Pixel* pixel, const B& r, const B& g, const B& b, const typename B::mask_type& pass,
                     bool whole = false) noexcept {
    return store_rgb_lanes(pixel, interleave_rgb(r, g, b), pass, whole);
}

/// The batch the colour walk uses for boxes narrower than half of B: B's element type on half
/// of its lanes (the ISA's narrower registers, deduce_t) when B has 16 or more, else void (no
/// narrower walk). With AVX-512's 16 lanes, a box of 4 to 7 columns would take the scalar
/// walk; with 8 lanes (ymm) it is walked in lanes (in-process A/B, docs/speed.md "Session 22":
/// Gouraud and flat 200k 1.09x-1.11x, 20k 1.03x-1.04x). Halving again (4 lanes for 2 or 3
/// columns) measured no faster.
template <class B>
struct half_batch {
    using type = void;
};
template <class B>
    requires(B::size() >= 16)
struct half_batch<B> {
    using type = std::experimental::simd<element_t<B>, std::experimental::simd_abi::deduce_t<element_t<B>, B::size() / 2>>;
};
template <class B>
using half_batch_t = typename half_batch<B>::type;

/// The fill of batched_colour_program: programs whose varying is a float colour (Gouraud's
/// lit vertex colours; flat's, of which fragment() keeps the provoking one). With walk_lanes
/// where it applies (batch B, or half_batch_t<B> for a box narrower than half of B), the
/// varying v0 * w0 + v1 * w1 + v2 * w2 is interpolated channel by channel in lanes (basic_color's operations, in its order), and each passing lane stores
/// as_pixel(overflow.map(program.fragment(state, its colour))); elsewhere for_each_fragment
/// through fill_triangle. Either way the pixels get exactly fill_triangle's values. For
/// Gouraud or provoking-vertex flat (colour_fragment_of) under a built-in per-pixel overflow
/// policy with map_lit (overflow.hpp), the colour (flat: the triangle's, not interpolated) is
/// mapped in lanes and stored in lanes: into RGB float pixels by store_rgb_lanes where the ISA
/// has it (measured: Gouraud 20k 1 light 6.44 -> 5.44 ms, flat 20k 8 lights 6.22 -> 5.13 ms at
/// 1 thread, medians of 8), into rgba8 pixels (an rgba8 target's tile store) encoded in lanes
/// (encode_rgba8_lanes) and stored by store_rgba8_lanes.
struct colour_batch_fill {
    template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Overflow, class Pixel>
    static void fill(const Program& program, const typename Program::triangle_state& state,
                     const raster_context& ctx, const fixed_triangle& tri, const window_vertex* win,
                     const typename Program::varying* const* vars, const render_target<Pixel>& target,
                     const Overflow& overflow) {
        namespace stdx = std::experimental;
        using B = typename Program::batch;
        using V = typename Program::varying;
        constexpr std::size_t channels = V::channels;
        if constexpr (walks_in_lanes<Depth, Interp, B>) {
            const triangle_walk walk = make_triangle_walk(ctx, tri, win);
            constexpr colour_fragment kind = colour_fragment_of<typename Program::interpolator_type>;
            // channel ch of the triangle's colour (flat's, which fragment() keeps; 0 otherwise,
            // never read): read here, not in walk_with, whose template would name state.c for
            // programs whose triangle state has none (clang checks such non-dependent uses in
            // a generic lambda's discarded branches)
            const auto triangle_channel = [&](std::size_t ch) -> float {
                if constexpr (kind == colour_fragment::triangle) {
                    return state.c[ch];
                } else {
                    (void)ch;
                    return 0.0f;
                }
            };
            // the corners' range of each channel, as for_each_fragment bounds the varying
            // (varying_range; flat's colour is the triangle's, never interpolated)
            const std::array<V, 2> range = kind == colour_fragment::triangle
                                               ? std::array<V, 2>{*vars[tri.slot[0]], *vars[tri.slot[0]]}
                                               : varying_range<V>::of(*vars[tri.slot[0]], *vars[tri.slot[1]], *vars[tri.slot[2]]);
            // the lane walk with batch W (B, or H: half of B's lanes)
            const auto walk_with = [&]<class W, bool Pairs>(std::type_identity<W>, std::bool_constant<Pairs>) {
                W corner[3][channels];
                for (int j = 0; j < 3; ++j)
                    for (std::size_t ch = 0; ch < channels; ++ch) corner[j][ch] = W(vars[tri.slot[j]]->c[ch]);
                constexpr bool lane_colours = kind != colour_fragment::unknown && channels == 3 && V::lit_channels == 3 &&
                                              std::is_same_v<Pixel, V> && requires(const Overflow& o, const W& c) {
                                                  { o.map_lit(c) } -> std::same_as<W>;
                                              };
                constexpr bool lane_words = kind != colour_fragment::unknown && std::is_same_v<Pixel, rgba8> &&
                                            rgba8_lanes_apply<V, Overflow, W>;
                constexpr std::size_t encoded = rgba8_encoded_channels<channels>;
                // flat: the triangle's one colour, mapped and interleaved (or encoded) once for
                // all its pixels
                const auto flat = [&] {
                    if constexpr (lane_colours && kind == colour_fragment::triangle) {
                        return interleave_rgb(overflow.map_lit(W(triangle_channel(0))),
                                              overflow.map_lit(W(triangle_channel(1))),
                                              overflow.map_lit(W(triangle_channel(2))));
                    } else if constexpr (lane_words && kind == colour_fragment::triangle) {
                        W c[encoded];
                        for (std::size_t ch = 0; ch < encoded; ++ch) c[ch] = overflow.map_lit(W(triangle_channel(ch)));
                        return encode_rgba8_lanes(c);
                    } else {
                        return 0;
                    }
                }();
                // an interpolated colour within the corners' range (range, above): in float
                // lanes, or for rgba8 words on the encoded bytes, whose bounds are the scalar
                // path's pixels for the range's ends (the overflow map and the encoding are
                // monotonic, so clamping the bytes gives the float clamp's pixel)
                using I = std::experimental::rebind_simd_t<std::int32_t, W>;
                const auto lane_bound = [&](int end) {
                    if constexpr (lane_colours && kind == colour_fragment::interpolated) {
                        std::array<W, channels> bound;
                        for (std::size_t ch = 0; ch < channels; ++ch) bound[ch] = W(range[end][ch]);
                        return bound;
                    } else if constexpr (lane_words && kind == colour_fragment::interpolated) {
                        const rgba8 pixel = as_pixel<rgba8>(overflow.map(range[end]));
                        std::int32_t word;
                        std::memcpy(&word, &pixel, sizeof word);
                        return I(word);
                    } else {
                        (void)end;
                        return 0;
                    }
                };
                const auto lowest = lane_bound(0), highest = lane_bound(1);
                // flat with its colour stored in lanes: a chunk too cheap for the early returns
                constexpr bool skip_empty = !(kind == colour_fragment::triangle && (lane_colours || lane_words));
                static_assert(!Pairs || (lane_words && skip_empty && row_pairs_apply<W>));
                using pixel_arg = std::conditional_t<Pairs, lane_rows<Pixel>, Pixel*>; // a group's pixels
                const auto chunk = [&](pixel_arg pixel, const typename W::mask_type& pass, const std::array<W, 3>& w, bool whole) {
                        // channel ch of the varying v0 * w0 + v1 * w1 + v2 * w2, and within the
                        // corners' range
                        const auto unbounded = [&](std::size_t ch) {
                            return corner[0][ch] * w[0] + corner[1][ch] * w[1] + corner[2][ch] * w[2];
                        };
                        const auto varying = [&](std::size_t ch) {
                            if constexpr (lane_colours && kind == colour_fragment::interpolated)
                                return illum::max(illum::min(unbounded(ch), highest[ch]), lowest[ch]);
                            else // the scalar fallback (program.fragment), bounded as in for_each_fragment
                                return illum::max(illum::min(unbounded(ch), W(range[1][ch])), W(range[0][ch]));
                        };
                        if constexpr (lane_colours) {
                            if constexpr (kind == colour_fragment::interpolated) {
                                W c[3];
                                for (std::size_t ch = 0; ch < 3; ++ch) c[ch] = overflow.map_lit(varying(ch));
                                if (store_rgb_lanes(pixel, c[0], c[1], c[2], pass, whole)) return;
                            } else if (store_rgb_lanes(pixel, flat, pass, whole)) {
                                return;
                            }
                        }
                        if constexpr (lane_words) {
                            if constexpr (kind == colour_fragment::interpolated) {
                                W c[encoded];
                                for (std::size_t ch = 0; ch < encoded; ++ch) c[ch] = overflow.map_lit(unbounded(ch));
                                store_rgba8_lanes<W>(pixel, clamp_bytes_lanes(encode_rgba8_lanes(c), lowest, highest),
                                                     pass, whole);
                            } else {
                                store_rgba8_lanes<W>(pixel, flat, pass, whole);
                            }
                            return;
                        } else {
                            // element_aligned: rows of a B of e.g. 5 lanes are not vector aligned
                            float value[channels][W::size()];
                            for (std::size_t ch = 0; ch < channels; ++ch)
                                varying(ch).copy_to(value[ch], stdx::element_aligned);
                            for (std::size_t i = 0; i < W::size(); ++i) {
                                if (!pass[i]) continue;
                                V v;
                                for (std::size_t ch = 0; ch < channels; ++ch) v.c[ch] = value[ch][i];
                                pixel[i] = as_pixel<Pixel>(overflow.map(program.fragment(state, v)));
                            }
                        }
                    };
                if constexpr (Pairs)
                    walk_row_pairs<W, Depth, Interp, HasDepth>(ctx, walk, tri, target, chunk);
                else
                    walk_lanes<W, Depth, Interp, HasDepth, skip_empty>(ctx, walk, tri, target, chunk);
            };
            // half a batch of columns: with the per-lane stores a whole batch was needed for the
            // lanes to pay (a quarter batch made the 200k-triangle sphere 13 % slower); with the
            // lane stores half a batch is 1.09-1.18x faster than a whole one on the 20k and 200k
            // spheres (1 thread, 6 rounds) and a quarter batch no better than half. Narrower
            // boxes try half_batch_t<B> by the same rule (4 to 7 columns with 16 lanes).
            constexpr int lanes = int(B::size());
            // Gouraud into rgba8 with 16 AVX-512 lanes: a box of 2 to 32 columns in groups of
            // 8 columns by 2 rows (walk_row_pairs; the boxes' covered pixels fill 21-28 % fewer
            // groups than rows of 16 lanes and half batches do on the 20k / 200k spheres).
            // A/B: Gouraud 20k 1.055x, 200k 1.11x, 2 threads 1.06x / 1.10x; flat, whose group
            // is one colour stored, lost 2-12 % to the second row's loads and stores and keeps
            // rows (docs/speed.md "Session 28"). Rows of the target at least a batch apart, so
            // the next row's address less half a batch stays in the image.
            constexpr bool pair_rows = kind == colour_fragment::interpolated && std::is_same_v<Pixel, rgba8> &&
                                       rgba8_lanes_apply<V, Overflow, B> && row_pairs_apply<B>;
            if constexpr (pair_rows) {
                if (target.colour.stride() >= lanes && (!HasDepth || target.depth.stride() >= lanes) &&
                    tri.column_end - tri.column_begin <= 2 * lanes && lane_walk_applies<B>(walk, tri, 2, 1)) {
                    walk_with(std::type_identity<B>{}, std::true_type{});
                    return;
                }
            }
            if (lane_walk_applies<B>(walk, tri, lanes / 2)) {
                walk_with(std::type_identity<B>{}, std::false_type{});
                return;
            }
            using H = half_batch_t<B>;
            if constexpr (!std::is_void_v<H>)
                if constexpr (walks_in_lanes<Depth, Interp, H>)
                    if (tri.column_end - tri.column_begin < lanes / 2 && lane_walk_applies<H>(walk, tri, lanes / 4)) {
                        walk_with(std::type_identity<H>{}, std::false_type{});
                        return;
                    }
        }
        fill_triangle<Depth, Interp, HasDepth>(program, state, ctx, tri, win, vars, target, overflow);
    }
};

/// interpolator_program for interpolators whose varying is the float shader's colour
/// (Gouraud, flat at a provoking vertex), filled by colour_batch_fill with batch B.
template <class I, class Shader, class B>
struct batched_colour_program : interpolator_program<I, Shader> {
    using batched_fill = colour_batch_fill;
    using batch = B;
    using interpolator_type = I;
};

template <class V>
struct is_float_colour : std::false_type {};
template <std::size_t N, alpha_channel A>
struct is_float_colour<basic_color<float, N, A>> : std::true_type {};

/// The raster program simd_fragments<B, ...> gives interpolator I: batched_phong_program for
/// phong_shading with a float shader (B's element type: fragments queued a batch B at a time
/// and shaded a batch SB at a time); batched_colour_program for interpolators whose varying is
/// a float colour (Gouraud, flat at a provoking vertex, user interpolators of that kind: the
/// pixel walk in batches); interpolator_program otherwise.
template <class I, class Shader, class B, class SB = B>
struct batched_program_for {
    using type = interpolator_program<I, Shader>;
};
template <class I, class Shader, class B, class SB>
    requires is_float_colour<interpolator_varying_t<I, Shader>>::value && std::is_same_v<element_t<B>, float>
struct batched_program_for<I, Shader, B, SB> {
    using type = batched_colour_program<I, Shader, B>;
};
template <class Shader, class B, class SB>
    requires std::is_same_v<typename Shader::value_type, element_t<B>> && std::is_same_v<element_t<B>, float>
struct batched_program_for<phong_shading, Shader, B, SB> {
    using type = batched_phong_program<Shader, B, SB>;
};

} // namespace illum::detail
