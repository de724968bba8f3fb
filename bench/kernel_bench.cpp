// Shading-kernel benchmarks: the illumination equation per point for every model x light count
// x light kind x scalar x colour x math policy, the SIMD batch version, and the
// pay-for-what-you-use pairs. Counter "points/s" is shaded points per second (one thread);
// the first benchmark, peak/fma/simd<lanes>, measures the core's peak rate (counter "flops/s").
// Google Benchmark's CSV reporter needs one counter set: with --benchmark_format=csv, filter
// either the peak or the kernels (console and JSON output take both).
//
// Points are a pre-generated array of random positions and random unit normals (not constant
// foldable); each iteration shades all of them into an output array that is handed to
// DoNotOptimize. The point count is chosen so inputs and outputs stay in L2.
#include <illum/fast_math.hpp>
#include <illum/illum.hpp>
#include <illum/simd.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <random>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

using namespace illum;

namespace {

constexpr std::size_t point_count = 2048;
constexpr float shininess = 32.f;

template <class T>
struct scene {
    std::vector<glm::vec<3, T>> positions, normals;
};

template <class T>
const scene<T>& points() {
    static const scene<T> s = [] {
        std::mt19937 rng(2024);
        std::uniform_real_distribution<T> coord(T(-1), T(1));
        std::normal_distribution<T> gauss(T(0), T(1));
        scene<T> out;
        for (std::size_t i = 0; i < point_count; ++i) {
            out.positions.push_back({coord(rng), coord(rng), coord(rng) - T(2)});
            out.normals.push_back(glm::normalize(glm::vec<3, T>(gauss(rng), gauss(rng), gauss(rng) + T(1))));
        }
        return out;
    }();
    return s;
}

// ------------------------------------------------------------------ configuration axes

struct directional_kind { static constexpr const char* name = "directional"; };
struct point_kind { static constexpr const char* name = "point"; };
struct spot_kind { static constexpr const char* name = "spot"; };

template <class C>
C tint(std::size_t i, float base) {
    C c = C::gray_level(typename C::value_type(base));
    for (std::size_t k = 0; k < C::lit_channels; ++k) c[k] = typename C::value_type(base * (0.6f + 0.05f * float((i + k) % 8)));
    return c;
}

/// Light i of a kind: directions and positions spread over the upper hemisphere.
template <class C, class Kind>
auto make_light(std::size_t i) {
    const float a = 0.7f * float(i);
    const glm::vec3 dir{std::cos(a) * 0.5f, std::sin(a) * 0.5f, 0.8f};
    const C ia = tint<C>(i, 0.02f), id = tint<C>(i, 0.12f), is = tint<C>(i, 0.1f);
    if constexpr (std::is_same_v<Kind, directional_kind>) {
        return directional_light<C>{dir, ia, id, is};
    } else if constexpr (std::is_same_v<Kind, point_kind>) {
        return point_light<C>{3.f * dir, ia, id, is, attenuation{1, 0.05f, 0.01f}};
    } else {
        const glm::vec3 pos = 3.f * dir;
        return spot_light<C>{pos, glm::vec3(0, 0, -2) - pos, 50.f, 8.f, ia, id, is, attenuation{1, 0.05f, 0.01f}};
    }
}

template <class C, class Kind, std::size_t... I>
auto make_lights(std::index_sequence<I...>) {
    return std::tuple{make_light<C, Kind>(I)...};
}

template <class Math>
Math make_math() {
    if constexpr (std::is_same_v<Math, table_pow_math<>>) return Math{double(shininess)};
    else return Math{};
}

template <class C>
material<C> bench_material() {
    return material<C>{C::gray_level(typename C::value_type(0.2)), tint<C>(3, 0.8f), C::gray_level(typename C::value_type(0.5)),
                       typename C::value_type(shininess)};
}

template <class M> constexpr const char* name_of() {
    if constexpr (std::is_same_v<M, lambert>) return "lambert";
    else if constexpr (std::is_same_v<M, phong>) return "phong";
    else if constexpr (std::is_same_v<M, blinn_phong>) return "blinn_phong";
    else if constexpr (std::is_same_v<M, exact_math>) return "exact";
    else if constexpr (std::is_same_v<M, fast_pow_math>) return "fast_pow";
    else if constexpr (std::is_same_v<M, schlick_math>) return "schlick";
    else if constexpr (std::is_same_v<M, table_pow_math<>>) return "table_pow256";
    else if constexpr (std::is_same_v<M, rsqrt_newton_math>) return "rsqrt_newton";
    else if constexpr (std::is_same_v<M, rsqrt_estimate_math>) return "rsqrt_estimate";
    else if constexpr (std::is_same_v<M, no_renormalize_math>) return "no_renormalize";
    else if constexpr (std::is_same_v<M, float>) return "float";
    else if constexpr (std::is_same_v<M, double>) return "double";
    else if constexpr (M::channels == 1) return "gray";
    else if constexpr (M::channels == 3) return "rgb";
    else return "spectrum8";
}

void set_rate(benchmark::State& state, std::size_t points_per_iteration) {
    state.counters["points/s"] =
        benchmark::Counter(double(points_per_iteration) * double(state.iterations()), benchmark::Counter::kIsRate);
}

// ------------------------------------------------------------------ scalar kernels

template <class Shader, class T>
void shade_all(benchmark::State& state, const Shader& shade) {
    using C = typename Shader::colour_type;
    const scene<T>& s = points<T>();
    std::vector<C> out(point_count);
    for (auto _ : state) {
        for (std::size_t i = 0; i < point_count; ++i) out[i] = shade(s.positions[i], s.normals[i]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_rate(state, point_count);
}

template <class T, class C, class Model, class Kind, std::size_t Lights, class Math>
void bm_scalar(benchmark::State& state) {
    const auto lights = make_lights<C, Kind>(std::make_index_sequence<Lights>{});
    const auto shade = make_shader(bench_material<C>(), lights, Model{}, infinite_viewer{}, make_math<Math>());
    shade_all<decltype(shade), T>(state, shade);
}

// ------------------------------------------------------------------ SIMD kernels (RGB float)

template <class B>
struct batch_scene {
    std::vector<vec3<B>> positions, normals;
};

template <class B>
const batch_scene<B>& batch_points() {
    static const batch_scene<B> s = [] {
        const scene<float>& p = points<float>();
        batch_scene<B> out;
        for (std::size_t first = 0; first < point_count; first += lanes_v<B>) {
            out.positions.push_back(load_lanes<B>(std::span<const glm::vec3>(p.positions), first));
            out.normals.push_back(load_lanes<B>(std::span<const glm::vec3>(p.normals), first));
        }
        return out;
    }();
    return s;
}

template <class Model, class Kind, std::size_t Lights, class Math, class B = batch_f>
void bm_simd(benchmark::State& state) {
    using C = rgb_f;
    const auto lights = make_lights<C, Kind>(std::make_index_sequence<Lights>{});
    const auto shade = make_shader(bench_material<C>(), lights, Model{}, infinite_viewer{}, make_math<Math>());
    const batch_scene<B>& s = batch_points<B>();
    std::vector<rebind_color_t<C, B>> out(s.positions.size());
    for (auto _ : state) {
        for (std::size_t i = 0; i < s.positions.size(); ++i) out[i] = shade(s.positions[i], s.normals[i]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_rate(state, s.positions.size() * lanes_v<B>);
}

// ------------------------------------------------------------------ pay for what you use

/// 8 directional lights, as a tuple...
void bm_directional_only(benchmark::State& state) {
    const auto lights = make_lights<rgb_f, directional_kind>(std::make_index_sequence<8>{});
    const auto shade = make_shader(bench_material<rgb_f>(), lights, blinn_phong{}, infinite_viewer{}, exact_math{});
    shade_all<decltype(shade), float>(state, shade);
}

/// ...and the same plus an EMPTY runtime span of spot lights.
void bm_directional_plus_empty_spots(benchmark::State& state) {
    static const std::vector<spot_light<rgb_f>> no_spots;
    const auto lights = std::tuple_cat(make_lights<rgb_f, directional_kind>(std::make_index_sequence<8>{}),
                                       std::tuple{std::span<const spot_light<rgb_f>>(no_spots)});
    const auto shade = make_shader(bench_material<rgb_f>(), lights, blinn_phong{}, infinite_viewer{}, exact_math{});
    shade_all<decltype(shade), float>(state, shade);
}

/// Lambert through the library, 8 directional lights...
void bm_lambert_shader(benchmark::State& state) {
    const auto lights = make_lights<rgb_f, directional_kind>(std::make_index_sequence<8>{});
    const auto shade = make_shader(bench_material<rgb_f>(), lights, lambert{}, infinite_viewer{}, exact_math{});
    shade_all<decltype(shade), float>(state, shade);
}

/// ...and by hand: I = sum_i I_ai k_a + sum_i I_di k_d max(N.L_i, 0) for the same lights,
/// with the products k * I precomputed exactly as make_shader does, light data as structure
/// of arrays, accumulators in locals. Unrolled = false is the plain loop over the lights;
/// true asks the compiler to unroll it (the shape the shader's fold over its tuple has).
template <bool Unrolled>
void bm_lambert_by_hand(benchmark::State& state) {
    const auto lights = make_lights<rgb_f, directional_kind>(std::make_index_sequence<8>{});
    const material<rgb_f> m = bench_material<rgb_f>();
    struct bound {
        glm::vec3 l;
        rgb_f kd_id;
    };
    // const, like the shader's own copy, so the compiler may keep them in registers
    const std::array<bound, 8> b = [&] {
        std::array<bound, 8> r{};
        std::size_t k = 0;
        std::apply([&](const auto&... l) { ((r[k++] = bound{l.direction(), l.diffuse() * m.diffuse()}), ...); }, lights);
        return r;
    }();
    const rgb_f ambient = [&] {
        rgb_f a = m.emission();
        std::apply([&](const auto&... l) { ((a += l.ambient() * m.ambient()), ...); }, lights);
        return a;
    }();
    // structure of arrays of the light data, accumulators in locals
    std::array<float, 8> lx{}, ly{}, lz{}, kr{}, kg{}, kb{};
    for (std::size_t k = 0; k < 8; ++k) {
        lx[k] = b[k].l.x, ly[k] = b[k].l.y, lz[k] = b[k].l.z;
        kr[k] = b[k].kd_id[0], kg[k] = b[k].kd_id[1], kb[k] = b[k].kd_id[2];
    }
    const scene<float>& s = points<float>();
    std::vector<rgb_f> out(point_count);
    const glm::vec3* normals = s.normals.data();
    rgb_f* result = out.data();
    for (auto _ : state) {
        for (std::size_t i = 0; i < point_count; ++i) {
            const float nx = normals[i].x, ny = normals[i].y, nz = normals[i].z;
            float r = ambient[0], g = ambient[1], bl = ambient[2];
            if constexpr (Unrolled) {
#pragma GCC unroll 8
                for (std::size_t k = 0; k < 8; ++k) {
                    const float dot = nx * lx[k] + ny * ly[k] + nz * lz[k];
                    const float d = dot > 0.f ? dot : 0.f;
                    r += d * kr[k], g += d * kg[k], bl += d * kb[k];
                }
            } else {
                for (std::size_t k = 0; k < 8; ++k) {
                    const float dot = nx * lx[k] + ny * ly[k] + nz * lz[k];
                    const float d = dot > 0.f ? dot : 0.f;
                    r += d * kr[k], g += d * kg[k], bl += d * kb[k];
                }
            }
            result[i] = rgb_f{{r, g, bl}};
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_rate(state, point_count);
}

// ------------------------------------------------------------------ registration

template <class... Ts>
struct list {};

template <class F, class... Ts>
void for_each(list<Ts...>, F&& f) {
    (f(static_cast<Ts*>(nullptr)), ...);
}

using models = list<lambert, phong, blinn_phong>;
using specular_models = list<phong, blinn_phong>;
using kinds = list<directional_kind, point_kind, spot_kind>;
using fast_maths = list<fast_pow_math, schlick_math, table_pow_math<>, rsqrt_newton_math, rsqrt_estimate_math, no_renormalize_math>;
using all_maths = list<exact_math, fast_pow_math, schlick_math, table_pow_math<>, rsqrt_newton_math, rsqrt_estimate_math,
                       no_renormalize_math>;

template <std::size_t L>
using light_count = std::integral_constant<std::size_t, L>;
using light_counts = list<light_count<1>, light_count<8>>;

template <class T, class C, class Model, class Kind, std::size_t L, class Math>
void register_scalar() {
    const std::string name = std::string("scalar/") + name_of<Model>() + "/" + Kind::name + "/" + std::to_string(L) + "L/" +
                             name_of<T>() + "/" + name_of<C>() + "/" + name_of<Math>();
    benchmark::RegisterBenchmark(name.c_str(), bm_scalar<T, C, Model, Kind, L, Math>);
}

/// simd<lanes>/... for the native batch; simd<lanes>x2/... for a batch_pair of it (two
/// batches a shader call, simd_fragments<batch_f, 2>'s Phong shading).
template <class Model, class Kind, std::size_t L, class Math, class B = batch_f>
void register_simd() {
    const std::string lanes = std::to_string(lanes_v<batch_f>) + (std::is_same_v<B, batch_f> ? "" : "x2");
    const std::string name = std::string("simd") + lanes + "/" + name_of<Model>() + "/" + Kind::name + "/" +
                             std::to_string(L) + "L/float/rgb/" + name_of<Math>();
    benchmark::RegisterBenchmark(name.c_str(), bm_simd<Model, Kind, L, Math, B>);
}

void register_all() {
    // exact math: the full grid of model x lights x kind x scalar x colour
    for_each(models{}, [](auto* model) {
        for_each(kinds{}, [](auto* kind) {
            for_each(light_counts{}, [](auto* count) {
                for_each(list<float, double>{}, [](auto* t) {
                    using T = std::remove_pointer_t<decltype(t)>;
                    for_each(list<gray<T>, rgb<T>, spectrum<T, 8>>{}, [](auto* c) {
                        register_scalar<T, std::remove_pointer_t<decltype(c)>, std::remove_pointer_t<decltype(model)>,
                                        std::remove_pointer_t<decltype(kind)>, std::remove_pointer_t<decltype(count)>::value,
                                        exact_math>();
                    });
                });
            });
        });
    });
    // the fast policies, RGB, for the models that call pow (Lambert never does)
    for_each(specular_models{}, [](auto* model) {
        for_each(kinds{}, [](auto* kind) {
            for_each(light_counts{}, [](auto* count) {
                for_each(list<float, double>{}, [](auto* t) {
                    using T = std::remove_pointer_t<decltype(t)>;
                    for_each(fast_maths{}, [](auto* math) {
                        register_scalar<T, rgb<T>, std::remove_pointer_t<decltype(model)>, std::remove_pointer_t<decltype(kind)>,
                                        std::remove_pointer_t<decltype(count)>::value, std::remove_pointer_t<decltype(math)>>();
                    });
                });
            });
        });
    });
    // SIMD, RGB float: every model x kind x lights with exact and polynomial pow, and every
    // math policy for Blinn-Phong with directional lights
    for_each(models{}, [](auto* model) {
        for_each(kinds{}, [](auto* kind) {
            for_each(light_counts{}, [](auto* count) {
                for_each(list<exact_math, fast_pow_math>{}, [](auto* math) {
                    register_simd<std::remove_pointer_t<decltype(model)>, std::remove_pointer_t<decltype(kind)>,
                                  std::remove_pointer_t<decltype(count)>::value, std::remove_pointer_t<decltype(math)>>();
                });
            });
        });
    });
    for_each(light_counts{}, [](auto* count) {
        for_each(list<schlick_math, table_pow_math<>, rsqrt_newton_math, rsqrt_estimate_math, no_renormalize_math>{}, [](auto* math) {
            register_simd<blinn_phong, directional_kind, std::remove_pointer_t<decltype(count)>::value,
                          std::remove_pointer_t<decltype(math)>>();
        });
    });
    benchmark::RegisterBenchmark("pay/blinn_phong/8_directional", bm_directional_only);
    benchmark::RegisterBenchmark("pay/blinn_phong/8_directional+empty_spot_span", bm_directional_plus_empty_spots);
    benchmark::RegisterBenchmark("pay/lambert/8_directional/shader", bm_lambert_shader);
    benchmark::RegisterBenchmark("pay/lambert/8_directional/by_hand_loop", bm_lambert_by_hand<false>);
    benchmark::RegisterBenchmark("pay/lambert/8_directional/by_hand_unrolled", bm_lambert_by_hand<true>);
}

// ------------------------------------------------------------------ the machine's peak

/// This core's peak single-precision rate, measured: independent chains of fused
/// multiply-adds on the native batch (more chains than FMA latency x FMA pipes, so the pipes,
/// not the latency, limit it), through the same poly_step the fast pow uses (the FMA
/// instruction with -march=native here). Counter "flops/s": 2 flops per lane per FMA. The
/// kernels' fraction of peak (docs/kernels.md) divides their flops/s by this, from one run.
/// 16 chains with AVX-512's 32 vector registers; 12 with 16 registers (AVX2: 16 chains and the
/// two operands did not fit: 58 GFLOP/s measured on Zen 3 against 98-103 with 12 chains).
void bm_peak_fma(benchmark::State& state) {
    using B = batch_f;
#if defined(__AVX512F__)
    constexpr int chains = 16;
#else
    constexpr int chains = 12;
#endif
    constexpr long steps = 4096;
    B acc[chains];
    for (int i = 0; i < chains; ++i) acc[i] = B(1.0f + 0.001f * float(i));
    B a(0.999999f), b(1e-7f);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    for (auto _ : state) {
        for (long k = 0; k < steps; ++k) {
#pragma GCC unroll 16
            for (int i = 0; i < chains; ++i) acc[i] = detail::poly_step(acc[i], a, b);
        }
        for (int i = 0; i < chains; ++i) benchmark::DoNotOptimize(acc[i]);
    }
    state.counters["flops/s"] = benchmark::Counter(2.0 * double(lanes_v<B>) * chains * double(steps) *
                                                       double(state.iterations()),
                                                   benchmark::Counter::kIsRate);
}

} // namespace

int main(int argc, char** argv) {
    benchmark::RegisterBenchmark((std::string("peak/fma/simd") + std::to_string(lanes_v<batch_f>)).c_str(),
                                 bm_peak_fma);
    register_all();
    // Blinn-Phong fast_pow on two interleaved batches (batch_pair), against the simd rows above
    register_simd<blinn_phong, directional_kind, 1, fast_pow_math, batch_pair<batch_f>>();
    register_simd<blinn_phong, directional_kind, 8, fast_pow_math, batch_pair<batch_f>>();
    register_simd<blinn_phong, point_kind, 1, fast_pow_math, batch_pair<batch_f>>();
    register_simd<blinn_phong, point_kind, 8, fast_pow_math, batch_pair<batch_f>>();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
