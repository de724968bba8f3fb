// Whole-frame benchmark of renderer<>: flat / Gouraud / Phong shading x {1, 8} lights x
// {20k, 200k}-triangle spheres at 1920 x 1080. Counters: covered pixels per second and ms/frame.
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

namespace {
using namespace illum;
using C = rgb_f;

const mesh& sphere_with(int triangles) {
    static const mesh small = uv_sphere(1.f, 100, 100); // 19 800 triangles
    static const mesh large = uv_sphere(1.f, 250, 400); // 199 200 triangles
    return triangles <= 20000 ? small : large;
}

using one_light = std::tuple<ambient_light<C>, directional_light<C>>;
using eight_lights = std::tuple<ambient_light<C>, std::array<directional_light<C>, 4>, std::array<point_light<C>, 4>>;

template <class L>
L make_lights();
template <>
one_light make_lights<one_light>() {
    return {ambient_light<C>{C::gray_level(0.1f)}, directional_light<C>{{1, 1, 2}, C::gray_level(0.8f)}};
}
template <>
eight_lights make_lights<eight_lights>() {
    const auto d = [](float x, float y) { return directional_light<C>{{x, y, 1}, C::gray_level(0.15f)}; };
    const auto p = [](float x, float y) {
        return point_light<C>{{x, y, 0}, C::gray_level(0.15f), attenuation{1, 0.05f, 0.01f}};
    };
    return {ambient_light<C>{C::gray_level(0.1f)}, {d(1, 1), d(-1, 1), d(1, -1), d(-1, -1)},
            {p(2, 2), p(-2, 2), p(2, -2), p(-2, -2)}};
}

template <class Interp, class Lights>
void frame(benchmark::State& state) {
    const int width = 1920, height = 1080;
    const mesh& m = sphere_with(int(state.range(0)));
    renderer<C, Interp, blinn_phong, Lights> r(make_lights<Lights>());
    r.options().view = {0, 0, width, height};
    r.options().cull = cull_mode::back;
    image<C> colour(width, height);
    image<float> depth(width, height);
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0, 0, -2.6f));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(width) / float(height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.5f), 32.0f);
    double milliseconds = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        colour.view().fill(C::zero());
        depth.view().fill(1.0f);
        r.draw({colour.view(), depth.view()}, m, mat, model_view, projection);
        r.resolve({colour.view(), depth.view()});
        benchmark::DoNotOptimize(colour.data());
        benchmark::ClobberMemory();
        milliseconds += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    std::int64_t covered = 0;
    depth.view().for_each([&](float z) { covered += z < 1.0f; });
    state.counters["pixels"] = double(covered);
    state.counters["pixels/s"] = benchmark::Counter(double(covered), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["ms/frame"] = benchmark::Counter(milliseconds, benchmark::Counter::kAvgIterations);
    state.counters["triangles"] = double(m.triangle_count());
}

} // namespace

BENCHMARK_TEMPLATE(frame, flat_shading<>, one_light)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(frame, flat_shading<>, eight_lights)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(frame, gouraud_shading, one_light)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(frame, gouraud_shading, eight_lights)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(frame, phong_shading, one_light)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(frame, phong_shading, eight_lights)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
