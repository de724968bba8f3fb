// Runs of colour pixels quantised to 8-bit RGBA and written with streaming stores: a tile's
// write-back into a render_target<rgba8> (execution.hpp). Every pixel gets exactly
// encode_rgba8's bytes (image.hpp): with SSE2 (rgba_f) or SSSE3 (rgb_f) four pixels at a time,
// with AVX2 eight, by the same operations lane by lane (max(v, 0) maps NaN to 0, min(., 1),
// * 255, + 0.5, truncate), other colour types pixel by pixel into a small buffer that is then
// streamed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../image.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__SSSE3__)
#include <tmmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace illum::detail {
static_assert(sizeof(rgb_f) == 3 * sizeof(float) && sizeof(rgba_f) == 4 * sizeof(float));

#if defined(__SSE2__)
/// to_unorm8 of four floats as four int32 lanes: truncate(min(max(v, 0), 1) * 255 + 0.5).
inline __m128i unorm8_lanes(__m128 v) noexcept {
    const __m128 unit = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0f)); // NaN -> 0 (max's 2nd)
    return _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(unit, _mm_set1_ps(255.0f)), _mm_set1_ps(0.5f)));
}
#endif

/// Whether stream_encode_rgba8 has a four-pixel SIMD step for colour type C in this build.
template <class C>
inline constexpr bool simd_rgba8_encoding =
#if defined(__SSE2__)
    (std::is_same_v<C, rgba_f> ||
#if defined(__SSSE3__)
     std::is_same_v<C, rgb_f> ||
#endif
     false);
#else
    false;
#endif

#if defined(__SSE2__)
/// encode_rgba8 of the four pixels at `f` (rgba_f or rgb_f floats) as 16 bytes.
template <class C>
inline __m128i encode_rgba8_x4(const float* f) noexcept {
    if constexpr (std::is_same_v<C, rgba_f>) { // r g b a x 4: 16 bytes in pixel order
        const __m128i p01 = _mm_packs_epi32(unorm8_lanes(_mm_loadu_ps(f)), unorm8_lanes(_mm_loadu_ps(f + 4)));
        const __m128i p23 = _mm_packs_epi32(unorm8_lanes(_mm_loadu_ps(f + 8)), unorm8_lanes(_mm_loadu_ps(f + 12)));
        return _mm_packus_epi16(p01, p23);
    } else {
#if defined(__SSSE3__)
        // r0 g0 b0 r1 | g1 b1 r2 g2 | b2 r3 g3 b3 -> 12 bytes, spread to 4 pixels, alpha 255
        const __m128i low = _mm_packs_epi32(unorm8_lanes(_mm_loadu_ps(f)), unorm8_lanes(_mm_loadu_ps(f + 4)));
        const __m128i high = unorm8_lanes(_mm_loadu_ps(f + 8));
        const __m128i packed = _mm_packus_epi16(low, _mm_packs_epi32(high, high));
        const __m128i spread = _mm_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
        return _mm_or_si128(_mm_shuffle_epi8(packed, spread), _mm_set1_epi32(std::int32_t(0xff000000u)));
#else
        return _mm_setzero_si128(); // not instantiated: simd_rgba8_encoding<rgb_f> needs SSSE3
#endif
    }
}
#endif

#if defined(__AVX2__)
/// to_unorm8 of eight floats as eight int32 lanes (unorm8_lanes' operations).
inline __m256i unorm8_lanes(__m256 v) noexcept {
    const __m256 unit = _mm256_min_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(1.0f));
    return _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(unit, _mm256_set1_ps(255.0f)), _mm256_set1_ps(0.5f)));
}

/// encode_rgba8 of the eight pixels at `f` as 32 bytes. The packs work within 128-bit lanes:
/// a dword permute puts the pixels back in order (rgb_f: pixels 0-3 in the low lane, 4-7 in
/// the high one, then the spread to four bytes each as in encode_rgba8_x4).
template <class C>
inline __m256i encode_rgba8_x8(const float* f) noexcept {
    if constexpr (std::is_same_v<C, rgba_f>) {
        const __m256i ab = _mm256_packs_epi32(unorm8_lanes(_mm256_loadu_ps(f)), unorm8_lanes(_mm256_loadu_ps(f + 8)));
        const __m256i cd = _mm256_packs_epi32(unorm8_lanes(_mm256_loadu_ps(f + 16)), unorm8_lanes(_mm256_loadu_ps(f + 24)));
        // dwords (pixels) 0 2 4 6 | 1 3 5 7
        return _mm256_permutevar8x32_epi32(_mm256_packus_epi16(ab, cd), _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
    } else {
        // floats 0-7, 8-15, 16-23 -> bytes of dwords: F0-3 F8-11 F16-19 F16-19 | F4-7 F12-15 F20-23 F20-23
        const __m256i a = unorm8_lanes(_mm256_loadu_ps(f)), b = unorm8_lanes(_mm256_loadu_ps(f + 8));
        const __m256i c = unorm8_lanes(_mm256_loadu_ps(f + 16));
        const __m256i packed = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, c));
        // low lane: floats 0-11 (pixels 0-3), high lane: floats 12-23 (pixels 4-7)
        const __m256i ordered = _mm256_permutevar8x32_epi32(packed, _mm256_setr_epi32(0, 4, 1, 1, 5, 2, 6, 6));
        const __m256i spread = _mm256_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1, 0, 1, 2, -1, 3,
                                                4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
        return _mm256_or_si256(_mm256_shuffle_epi8(ordered, spread), _mm256_set1_epi32(std::int32_t(0xff000000u)));
    }
}
#endif

/// destination[i] = encode_rgba8(source[i]) for i < n; the 16-byte-aligned part of the
/// destination is written with non-temporal stores (call stream_fence() before publishing it).
template <class C>
void stream_encode_rgba8(rgba8* destination, const C* source, std::size_t n) noexcept {
    std::size_t i = 0;
#if defined(__SSE2__)
    if constexpr (simd_rgba8_encoding<C>) {
        const auto pixels_to = [&](std::size_t bytes) { // pixels before a `bytes` boundary of the destination
            const std::size_t per = bytes / sizeof(rgba8);
            const std::size_t misaligned = (reinterpret_cast<std::uintptr_t>(destination) / sizeof(rgba8)) % per;
            return misaligned ? per - misaligned : 0;
        };
        for (const std::size_t head = pixels_to(16); i < head && i < n; ++i) destination[i] = encode_rgba8(source[i]);
        const auto step4 = [&] {
            _mm_stream_si128(reinterpret_cast<__m128i*>(destination + i),
                             encode_rgba8_x4<C>(reinterpret_cast<const float*>(source + i))); // standard layout
            i += 4;
        };
#if defined(__AVX2__)
        if (pixels_to(32) >= 4 && i + 4 <= n) step4(); // 16-byte aligned; now to a 32-byte boundary
        for (; i + 8 <= n; i += 8)
            _mm256_stream_si256(reinterpret_cast<__m256i*>(destination + i),
                                encode_rgba8_x8<C>(reinterpret_cast<const float*>(source + i)));
#endif
        while (i + 4 <= n) step4();
    } else
#endif
    {
        // encoded into a buffer, then streamed by whole 16-byte blocks where aligned
        constexpr std::size_t block = 64;
        rgba8 buffer[block];
        while (i < n) {
            const std::size_t count = n - i < block ? n - i : block;
            for (std::size_t k = 0; k < count; ++k) buffer[k] = encode_rgba8(source[i + k]);
#if defined(__SSE2__)
            rgba8* d = destination + i;
            std::size_t k = 0;
            for (; k < count && reinterpret_cast<std::uintptr_t>(d + k) % 16 != 0; ++k) d[k] = buffer[k];
            for (; k + 4 <= count; k += 4)
                _mm_stream_si128(reinterpret_cast<__m128i*>(d + k),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(buffer + k)));
            for (; k < count; ++k) d[k] = buffer[k];
#else
            std::memcpy(static_cast<void*>(destination + i), buffer, count * sizeof(rgba8));
#endif
            i += count;
        }
        return;
    }
    for (; i < n; ++i) destination[i] = encode_rgba8(source[i]);
}

} // namespace illum::detail
