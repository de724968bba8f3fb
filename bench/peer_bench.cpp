// Mesa llvmpipe (through OSMesa) rendering the peer sphere scene: fixed-function GL_FLAT and
// GL_SMOOTH and a GLSL 1.20 per-pixel Blinn-Phong program; ms/frame and pixels/s per scene.
//
// Each timed frame = glClear + glDrawElements + glFinish (glFinish also copies the colour
// buffer to the user's buffer, so a clear-only frame is measured too). The first frame of each
// configuration (shader compile / JIT) is excluded. llvmpipe's thread count is read from
// LP_NUM_THREADS once, when the first context is created: run the binary once per thread count.
// MESA_SHADER_CACHE_DISABLE=true unless the environment sets it.
// By default main() raises glibc's trim and mmap thresholds (mallopt) so llvmpipe's per-frame
// scratch memory is not handed back to the kernel each frame; --peer_default_malloc keeps
// glibc's defaults (that cost is measured and reported separately).
#include "heap_settings.hpp"
#include "peer.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>

namespace {

struct resolution {
    int width, height;
};
constexpr resolution resolutions[] = {{1920, 1080}, {1024, 1024}};
constexpr peer::tessellation meshes[] = {peer::tess_20k, peer::tess_200k};
constexpr peer::light_setup light_setups[] = {peer::light_setup::dir1, peer::light_setup::point1,
                                              peer::light_setup::mix8};
constexpr peer::gl_mode modes[] = {peer::gl_mode::flat, peer::gl_mode::smooth, peer::gl_mode::glsl_blinn_phong};

// One context for the whole run (LP_NUM_THREADS is fixed at its creation); meshes uploaded on
// first use and kept.
peer::osmesa_renderer& context() {
    static peer::osmesa_renderer r(1920, 1080); // large enough for 1024x1024 too
    return r;
}

struct mesh_cache {
    const peer::tessellation* current = nullptr;
    std::size_t triangles = 0;
    void use(const peer::tessellation& t) {
        if (current == &t) return;
        const illum::mesh m = peer::uv_sphere(t.stacks, t.slices);
        context().upload(m);
        triangles = m.triangle_count();
        current = &t;
    }
};
mesh_cache& meshes_in_gl() {
    static mesh_cache c;
    return c;
}

std::string resolution_name(resolution r) { return std::to_string(r.width) + "x" + std::to_string(r.height); }

void set_counters(benchmark::State& state, resolution r) {
    const double pixels = double(r.width) * r.height;
    state.counters["ms_per_frame"] =
        benchmark::Counter(1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["pixels_per_s"] = benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate);
}

void frame_benchmark(benchmark::State& state, resolution r, const peer::tessellation* t, peer::light_setup lights,
                     peer::gl_mode mode) {
    auto& gl = context();
    gl.resize(r.width, r.height);
    meshes_in_gl().use(*t);
    peer::scene s;
    s.lights = lights;
    gl.configure(s, mode);
    gl.frame(); // first frame: shader compile and JIT, not timed
    for (auto _ : state) gl.frame();
    set_counters(state, r);
    state.counters["triangles"] = double(meshes_in_gl().triangles);
}

void clear_benchmark(benchmark::State& state, resolution r) {
    auto& gl = context();
    gl.resize(r.width, r.height);
    gl.clear_frame();
    for (auto _ : state) gl.clear_frame();
    set_counters(state, r);
}

} // namespace

int main(int argc, char** argv) {
    bool default_malloc = false;
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "--peer_default_malloc") == 0) {
            default_malloc = true;
            for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
            --argc;
            break;
        }
    if (!default_malloc) bench_heap::keep_freed_memory();
    // no on-disk shader cache: every run compiles its shaders the same way (the first frame,
    // where that happens, is not timed anyway); an explicit setting in the environment wins
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    const char* threads = std::getenv("LP_NUM_THREADS");
    benchmark::AddCustomContext("lp_num_threads", threads ? threads : "default (core count)");
    benchmark::AddCustomContext("malloc", default_malloc ? "glibc defaults" : bench_heap::description);
    benchmark::AddCustomContext("gl_renderer", [] {
        context();
        return peer::osmesa_renderer::renderer_name();
    }());

    for (resolution r : resolutions) {
        benchmark::RegisterBenchmark(("peer/" + resolution_name(r) + "/clear_only").c_str(), clear_benchmark, r)
            ->Unit(benchmark::kMillisecond)->UseRealTime();
        for (const auto& t : meshes)
            for (auto l : light_setups)
                for (auto m : modes) {
                    const std::string n = "peer/" + resolution_name(r) + "/" + t.name + "/" + peer::name(l) + "/" +
                                          peer::name(m);
                    benchmark::RegisterBenchmark(n.c_str(), frame_benchmark, r, &t, l, m)->Unit(benchmark::kMillisecond)->UseRealTime();
                }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
