// Tests of detail/rgba8_rows.hpp: stream_encode_rgba8 writes exactly encode_rgba8's bytes for
// every pixel (channel values at the rounding boundaries, 0, 1, out of range, NaN, infinities,
// denormals), for every run length and destination alignment, and nothing outside the run.
// Built at the default ISA (SSE2: rgba_f's four-pixel step) and, with GCC, at -march=native
// (SSSE3 and up: rgb_f's too); gray and spectra take the buffered path.
#include <illum/detail/rgba8_rows.hpp>
#include <illum/execution.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

using namespace illum;

namespace {

/// Channel values where rounding or saturation changes: k / 255 and (k + 0.5) / 255 with
/// their neighbouring floats, 0, 1, beyond, and the special values.
std::vector<float> boundary_values() {
    std::vector<float> v;
    for (int k = 0; k <= 255; ++k)
        for (float x : {float(k) / 255.0f, (float(k) + 0.5f) / 255.0f}) {
            v.push_back(x);
            v.push_back(std::nextafter(x, 0.0f));
            v.push_back(std::nextafter(x, 2.0f));
        }
    const float inf = std::numeric_limits<float>::infinity();
    for (float x : {0.0f, -0.0f, 1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(1.0f, 2.0f), 1.5f, 1e30f, -1e-30f,
                    -0.25f, inf, -inf, std::nanf(""), -std::nanf(""), std::numeric_limits<float>::denorm_min(),
                    std::numeric_limits<float>::min(), std::numeric_limits<float>::max()})
        v.push_back(x);
    return v;
}

template <class Colour>
void check_encoding() {
    const std::vector<float> values = boundary_values();
    std::mt19937 rng(17);
    std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
    constexpr std::size_t pixels = 300;
    std::vector<Colour> source(pixels);
    for (std::size_t i = 0; i < pixels; ++i)
        for (std::size_t ch = 0; ch < Colour::channels; ++ch)
            source[i][ch] = values[(i * Colour::channels + ch) % values.size()];
    // every value in every channel position, then shuffled combinations
    std::vector<Colour> shuffled(pixels);
    for (auto& c : shuffled)
        for (std::size_t ch = 0; ch < Colour::channels; ++ch) c[ch] = values[pick(rng)];
    const rgba8 guard{1, 2, 3, 4};
    for (const std::vector<Colour>* src : {&source, &shuffled})
        for (std::size_t offset = 0; offset < 8; ++offset)       // destination alignment, in pixels
            for (std::size_t start : {std::size_t(0), std::size_t(1), std::size_t(3)}) // source offset
                for (std::size_t n = 0; n <= 40; ++n) {
                    std::vector<rgba8> out(n + offset + 8, guard);
                    // out.data() is 16-byte aligned (operator new): offsets 0-7 reach every pixel
                    // position relative to 16- and 32-byte boundaries
                    detail::stream_encode_rgba8(out.data() + offset, src->data() + start, n);
                    detail::stream_fence();
                    INFO("offset " << offset << " start " << start << " n " << n);
                    for (std::size_t i = 0; i < offset; ++i) REQUIRE(out[i] == guard);
                    for (std::size_t i = 0; i < n; ++i) {
                        const rgba8 want = encode_rgba8((*src)[start + i]);
                        INFO("pixel " << i);
                        REQUIRE(out[offset + i] == want);
                    }
                    for (std::size_t i = offset + n; i < out.size(); ++i) REQUIRE(out[i] == guard);
                }
    // long runs (the four-pixel step's main loop), every value through every lane position
    std::vector<rgba8> out(pixels + 1);
    detail::stream_encode_rgba8(out.data() + 1, source.data(), pixels);
    detail::stream_fence();
    for (std::size_t i = 0; i < pixels; ++i) REQUIRE(out[i + 1] == encode_rgba8(source[i]));
}

} // namespace

TEST_CASE("encode_rgba8 saturates, rounds to nearest and maps NaN to 0, as to_unorm8", "[rgba8]") {
    CHECK(encode_rgba8(rgb_f{{0.0f, 1.0f, 0.5f}}) == rgba8{0, 255, 128, 255});
    CHECK(encode_rgba8(rgb_f{{std::nanf(""), -2.0f, 7.0f}}) == rgba8{0, 0, 255, 255});
    CHECK(encode_rgba8(rgb_f{{1.51f / 255.0f, 1.49f / 255.0f, 254.6f / 255.0f}}) == rgba8{2, 1, 255, 255});
    CHECK(encode_rgba8(rgba_f{{0.2f, 0.4f, 0.6f, 0.8f}}) == rgba8{51, 102, 153, 204});
    CHECK(encode_rgba8(gray_f{{0.2f}}) == rgba8{51, 51, 51, 255});
    CHECK(encode_rgba8(basic_color<float, 2, alpha_channel::last>{{0.2f, 0.6f}}) == rgba8{51, 51, 51, 153});
    CHECK(encode_rgba8(spectrum<float, 8>::gray_level(1.0f)) == rgba8{255, 255, 255, 255});
    CHECK(encode_rgba8(rgb<double>{{0.2, 0.4, 0.6}}) == rgba8{51, 102, 153, 255});
}

TEST_CASE("stream_encode_rgba8 writes encode_rgba8 of every pixel and nothing else: rgb_f", "[rgba8]") {
    check_encoding<rgb_f>();
}
TEST_CASE("stream_encode_rgba8 writes encode_rgba8 of every pixel and nothing else: rgba_f", "[rgba8]") {
    check_encoding<rgba_f>();
}
TEST_CASE("stream_encode_rgba8 writes encode_rgba8 of every pixel and nothing else: gray and 8 bands", "[rgba8]") {
    check_encoding<gray_f>();
    check_encoding<spectrum<float, 8>>();
}

TEST_CASE("the four-pixel step exists where the ISA has it", "[rgba8]") {
#if defined(__SSE2__)
    CHECK(detail::simd_rgba8_encoding<rgba_f>);
#endif
#if defined(__SSSE3__)
    CHECK(detail::simd_rgba8_encoding<rgb_f>);
#endif
    CHECK_FALSE(detail::simd_rgba8_encoding<gray_f>);
    CHECK_FALSE(detail::simd_rgba8_encoding<rgb<double>>);
}
