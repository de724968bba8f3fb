// The gallery's rasterized demos (examples/gallery_scenes.hpp) rendered both ways: every panel of every demo from the sequential scalar reference equals, bit for bit, the same panel drawn on tiles by threads and with SIMD fragment and vertex batches (built without FMA contraction).
#include "gallery_scenes.hpp"

#include <illum/execution.hpp>
#include <illum/simd_raster.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

namespace {

using examples::raster_demo;
using illum::rgb;

bool same_bits(const illum::image<rgb<float>>& a, const illum::image<rgb<float>>& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.data(), b.data(), sizeof(rgb<float>) * std::size_t(a.width()) * std::size_t(a.height())) == 0;
}

/// Pixels that differ from the panels' background: a blank panel would compare equal for free.
int drawn_pixels(const illum::image<rgb<float>>& img) {
    int n = 0;
    img.view().for_each([&](const rgb<float>& c) { n += !(c == examples::scenes::background_f); });
    return n;
}

void compare(const std::vector<raster_demo>& reference, const std::vector<raster_demo>& other) {
    REQUIRE(other.size() == reference.size());
    for (std::size_t d = 0; d < reference.size(); ++d) {
        INFO(reference[d].name);
        REQUIRE(other[d].name == reference[d].name);
        REQUIRE(other[d].panels.size() == reference[d].panels.size());
        for (std::size_t p = 0; p < reference[d].panels.size(); ++p) {
            INFO("panel " << p);
            CHECK(same_bits(reference[d].panels[p], other[d].panels[p]));
        }
    }
}

const std::vector<raster_demo>& reference_demos() {
    static const std::vector<raster_demo> demos = examples::raster_demos();
    return demos;
}

} // namespace

TEST_CASE("the reference gallery demos draw something in every panel", "[gallery]") {
    const auto& demos = reference_demos();
    REQUIRE(demos.size() == 4);
    for (const raster_demo& demo : demos)
        for (const auto& panel : demo.panels) {
            INFO(demo.name);
            CHECK(drawn_pixels(panel) > panel.width() * panel.height() / 10);
        }
    // the panels of a demo differ from each other (each shows a different remedy or model)
    for (const raster_demo& demo : demos)
        for (std::size_t p = 1; p < demo.panels.size(); ++p) CHECK(!same_bits(demo.panels[p - 1], demo.panels[p]));
}

TEST_CASE("every gallery demo drawn on tiles by threads equals the sequential reference", "[gallery]") {
    compare(reference_demos(), examples::raster_demos(illum::tiled_execution{2, 16}));
    compare(reference_demos(), examples::raster_demos(illum::tiled_execution{3, 64}));
}

TEST_CASE("every gallery demo drawn with SIMD batches equals the scalar reference", "[gallery][simd]") {
    using simd = illum::simd_fragments<>;
    compare(reference_demos(), examples::raster_demos<illum::sequential_execution, simd>());
    compare(reference_demos(), examples::raster_demos<illum::tiled_execution, simd>(illum::tiled_execution{2, 32}));
    // 8 lanes: AVX2's batch (the native one of an AVX2 build, which compiles nothing new), the
    // 256-bit ABI on AVX-512, a fixed-size batch at the default ISA
    namespace stdx = std::experimental;
    using simd8 = illum::simd_fragments<stdx::simd<float, stdx::simd_abi::deduce_t<float, 8>>>;
    compare(reference_demos(), examples::raster_demos<illum::sequential_execution, simd8>());
}
