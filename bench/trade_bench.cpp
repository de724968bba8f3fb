// illum's frames of the peer sphere scenes (bench/peer.hpp), named like peer_bench's so the
// report pairs them: illum/<resolution>/<mesh>/<lights>/<configuration>. A frame = clear colour
// and depth + renderer::draw (one thread). Every configuration of peer::illum_configs runs on
// the 1920x1080 one-light and eight-light scenes; the exact-math float configurations (one
// thread, and on two threads: flat, Gouraud, Phong with SIMD fragments) and the GL facade also
// on the point-light scene and at 1024x1024.
#include "peer.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

namespace {

struct resolution {
    int width, height;
};

std::string resolution_name(resolution r) { return std::to_string(r.width) + "x" + std::to_string(r.height); }

void set_counters(benchmark::State& state, resolution r, std::size_t triangles) {
    state.counters["ms_per_frame"] =
        benchmark::Counter(1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["pixels_per_s"] =
        benchmark::Counter(double(r.width) * r.height, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["triangles"] = double(triangles);
}

template <class Config>
void renderer_frame(benchmark::State& state, resolution r, peer::tessellation t, peer::light_setup lights) {
    peer::scene s;
    s.lights = lights;
    const illum::mesh& m = peer::sphere_mesh(t);
    peer::illum_scene_renderer<Config> renderer(s, r.width, r.height, false);
    renderer.frame(m); // same first-frame exclusion as the peer
    for (auto _ : state) {
        renderer.frame(m);
        benchmark::DoNotOptimize(renderer.colour().data());
        benchmark::ClobberMemory();
    }
    set_counters(state, r, m.triangle_count());
}

void facade_frame(benchmark::State& state, resolution r, peer::tessellation t, peer::light_setup lights, bool flat) {
    peer::scene s;
    s.lights = lights;
    const illum::mesh& m = peer::sphere_mesh(t);
    auto gl = std::make_unique<illum::gl::context<8>>(r.width, r.height);
    peer::configure_facade(*gl, s, flat, m, false);
    peer::facade_frame(*gl, m);
    for (auto _ : state) {
        peer::facade_frame(*gl, m);
        benchmark::DoNotOptimize(gl->colour_buffer().data());
        benchmark::ClobberMemory();
    }
    set_counters(state, r, m.triangle_count());
}

std::string bench_name(resolution r, const peer::tessellation& t, peer::light_setup l, const std::string& config) {
    return "illum/" + resolution_name(r) + "/" + t.name + "/" + peer::name(l) + "/" + config;
}

} // namespace

int main(int argc, char** argv) {
    constexpr resolution full_hd{1920, 1080}, square{1024, 1024};
    for (const auto& t : {peer::tess_20k, peer::tess_200k}) {
        for (auto l : {peer::light_setup::dir1, peer::light_setup::mix8})
            peer::for_each_config<peer::illum_configs>([&]<class Config>(Config) {
                benchmark::RegisterBenchmark(bench_name(full_hd, t, l, Config::name()).c_str(), renderer_frame<Config>,
                                             full_hd, t, l)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
            });
        using scalar = illum::scalar_fragments;
        using main_configs =
            std::tuple<peer::illum_config<peer::flat_last, float, illum::exact_math>,
                       peer::illum_config<illum::gouraud_shading, float, illum::exact_math>,
                       peer::illum_config<illum::phong_shading, float, illum::exact_math>,
                       peer::illum_config<peer::flat_last, float, illum::exact_math, scalar, 2>,
                       peer::illum_config<illum::gouraud_shading, float, illum::exact_math, scalar, 2>,
                       peer::illum_config<illum::phong_shading, float, illum::exact_math, illum::simd_fragments<>, 2>>;
        for (resolution r : {full_hd, square})
            for (auto l : {peer::light_setup::dir1, peer::light_setup::point1, peer::light_setup::mix8}) {
                if (r.width == full_hd.width && l != peer::light_setup::point1) {
                    // the full grid above already has these
                } else {
                    peer::for_each_config<main_configs>([&]<class Config>(Config) {
                        benchmark::RegisterBenchmark(bench_name(r, t, l, Config::name()).c_str(),
                                                     renderer_frame<Config>, r, t, l)
                            ->Unit(benchmark::kMillisecond)
                            ->UseRealTime();
                    });
                }
                for (bool flat : {true, false})
                    benchmark::RegisterBenchmark(
                        bench_name(r, t, l, flat ? "flat_gl_facade" : "gouraud_gl_facade").c_str(), facade_frame, r, t,
                        l, flat)
                        ->Unit(benchmark::kMillisecond)
                        ->UseRealTime();
            }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
