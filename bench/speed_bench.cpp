// Issue 7 frames: illum's renderer on the peer's 1920x1080 sphere scenes (bench/peer.hpp) at 1 and
// 2 threads (tiled_execution), scalar and SIMD fragments. Names pair with peer_bench's:
// illum/1920x1080/<mesh>/<lights>/<gl mode>/t<threads>/<scalar|simd>  <->  peer/1920x1080/<mesh>/<lights>/<gl mode>
// (gl_flat = flat_shading<> with the last vertex, gl_smooth = Gouraud, glsl_blinn_phong = Phong;
// Blinn-Phong, infinite viewer, back faces culled, depth LESS, HDR kept, float), each with
// exact_math (std::pow) and fast_pow_math (polynomial exp2/log2 pow, |error| <= 1e-6, as
// llvmpipe's own pow is an approximation). For flat and Gouraud, simd_fragments batches the
// per-vertex lighting (their fragments do no shading): registered as scalar_exact (the
// reference), simd_exact and simd_fast_pow.
// A timed frame = renderer::draw with clear values (a clearing draw: colour and depth cleared as
// glClear does, then the draw; with tiled_execution each tile is cleared, drawn and streamed
// to the target by one thread, as llvmpipe bins glClear into its tiles); the first frame is
// not timed. Variants *_rgba8 draw into 8-bit RGBA pixels (renderer::draw into
// render_target<rgba8>: shaded in rgb_f, quantised as each tile streams out), the format
// llvmpipe renders and OSMesa copies to the caller; the others into rgb_f. Variants
// *_rgba8_discard_depth draw the same into rgba8 with depth_store::discard: the depth test runs
// in each tile's store as always, but no depth is written to the target's depth view (a frame
// of which only the image is wanted; llvmpipe, a GL depth buffer, always stores its depth).
// glibc's heap trimming is off (mallopt, as peer_bench does for llvmpipe).
#include "heap_settings.hpp"
#include "peer.hpp"

#include <illum/execution.hpp>
#include <illum/fast_math.hpp>
#include <illum/simd_raster.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

namespace {

/// peer::speed_frame with Pixel colour: rgb_f (as shaded, 12 bytes) or rgba8 (quantised as each
/// tile streams out, 4 bytes: the format llvmpipe renders and OSMesa copies out).
template <class Interp, class Fragments, class Math, class Pixel = illum::rgb_f,
          illum::depth_store After = illum::depth_store::keep>
void frame(benchmark::State& state, peer::tessellation t, peer::light_setup lights, unsigned threads) {
    peer::speed_frame<Interp, Fragments, Math, Pixel, After> f(t, lights, threads);
    f.draw();
    for (auto _ : state) {
        f.draw();
        benchmark::DoNotOptimize(f.colour().data());
        benchmark::ClobberMemory();
    }
    state.counters["ms_per_frame"] =
        benchmark::Counter(1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["triangles"] = double(f.mesh().triangle_count());
    state.counters["threads"] = double(threads);
}

template <class Interp, class Fragments, class Math, class Pixel = illum::rgb_f,
          illum::depth_store After = illum::depth_store::keep>
void register_one(const char* mode, peer::tessellation t, peer::light_setup l, const char* variant) {
    for (unsigned threads : {1u, 2u}) {
        const std::string name = std::string("illum/1920x1080/") + t.name + "/" + peer::name(l) + "/" + mode + "/t" +
                                 std::to_string(threads) + "/" + variant;
        benchmark::RegisterBenchmark(name.c_str(), frame<Interp, Fragments, Math, Pixel, After>, t, l, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
}

/// The frame's clear alone (Pixel colour + float depth: 12 + 4 bytes a pixel for rgb_f, 4 + 4
/// for rgba8), to pair with peer_bench's clear_only (glClear + glFinish's copy of 8-bit RGBA).
template <class Pixel>
void clear_only(benchmark::State& state, unsigned threads) {
    constexpr int width = 1920, height = 1080;
    illum::image<Pixel> colour(width, height, Pixel{});
    illum::image<float> depth(width, height, 1.0f);
    for (auto _ : state) {
        illum::detail::parallel_for(threads, std::size_t(height), [&](std::size_t y) {
            std::fill_n(colour.view().row(int(y)), width, Pixel{});
            std::fill_n(depth.view().row(int(y)), width, 1.0f);
        });
        benchmark::DoNotOptimize(colour.data());
        benchmark::ClobberMemory();
    }
}

} // namespace

int main(int argc, char** argv) {
    // the same glibc settings peer_bench makes for llvmpipe: freed per-frame buffers (the
    // renderer's vertex and bin arrays) stay in the process instead of mmap/munmap each frame
    bench_heap::keep_freed_memory();
    for (const auto& t : {peer::tess_20k, peer::tess_200k}) {
        using illum::exact_math, illum::fast_pow_math, illum::scalar_fragments;
        using simd = illum::simd_fragments<>;
        using simd2 = illum::simd_fragments<illum::batch_f, 2>; // Phong shaded two batches a call
        const auto mix8 = peer::light_setup::mix8;
        constexpr auto discard = illum::depth_store::discard;
        register_one<illum::phong_shading, scalar_fragments, exact_math>("glsl_blinn_phong", t, mix8, "scalar_exact");
        register_one<illum::phong_shading, simd, exact_math>("glsl_blinn_phong", t, mix8, "simd_exact");
        register_one<illum::phong_shading, scalar_fragments, fast_pow_math>("glsl_blinn_phong", t, mix8, "scalar_fast_pow");
        register_one<illum::phong_shading, simd, fast_pow_math>("glsl_blinn_phong", t, mix8, "simd_fast_pow");
        register_one<illum::phong_shading, simd2, exact_math>("glsl_blinn_phong", t, mix8, "simd2_exact");
        register_one<illum::phong_shading, simd2, fast_pow_math>("glsl_blinn_phong", t, mix8, "simd2_fast_pow");
        register_one<illum::phong_shading, simd2, fast_pow_math, illum::rgba8>("glsl_blinn_phong", t, mix8,
                                                                             "simd2_fast_pow_rgba8");
        register_one<illum::phong_shading, simd2, fast_pow_math, illum::rgba8, discard>(
            "glsl_blinn_phong", t, mix8, "simd2_fast_pow_rgba8_discard_depth");
        for (auto l : {peer::light_setup::dir1, mix8}) {
            register_one<illum::gouraud_shading, scalar_fragments, exact_math>("gl_smooth", t, l, "scalar_exact");
            register_one<illum::gouraud_shading, simd, exact_math>("gl_smooth", t, l, "simd_exact");
            register_one<illum::gouraud_shading, simd, fast_pow_math>("gl_smooth", t, l, "simd_fast_pow");
            register_one<illum::gouraud_shading, simd, fast_pow_math, illum::rgba8>("gl_smooth", t, l,
                                                                                   "simd_fast_pow_rgba8");
            register_one<illum::gouraud_shading, simd, fast_pow_math, illum::rgba8, discard>(
                "gl_smooth", t, l, "simd_fast_pow_rgba8_discard_depth");
            register_one<illum::flat_shading<>, scalar_fragments, exact_math>("gl_flat", t, l, "scalar_exact");
            register_one<illum::flat_shading<>, simd, exact_math>("gl_flat", t, l, "simd_exact");
            register_one<illum::flat_shading<>, simd, fast_pow_math>("gl_flat", t, l, "simd_fast_pow");
            register_one<illum::flat_shading<>, simd, fast_pow_math, illum::rgba8>("gl_flat", t, l,
                                                                                  "simd_fast_pow_rgba8");
            register_one<illum::flat_shading<>, simd, fast_pow_math, illum::rgba8, discard>(
                "gl_flat", t, l, "simd_fast_pow_rgba8_discard_depth");
        }
    }
    for (unsigned threads : {1u, 2u}) {
        benchmark::RegisterBenchmark(("illum/1920x1080/clear_only/t" + std::to_string(threads)).c_str(),
                                     clear_only<illum::rgb_f>, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark(("illum/1920x1080/clear_only_rgba8/t" + std::to_string(threads)).c_str(),
                                     clear_only<illum::rgba8>, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    benchmark::AddCustomContext("simd_lanes", std::to_string(illum::simd_fragments<>::lanes));
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
