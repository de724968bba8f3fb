// Tests of execution.hpp: tiled execution renders bit-identical images to sequential execution for every interpolator, depth mode, cull mode, mesh, thread count and tile size; validation; work splitting.
#include <illum/execution.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

using namespace illum;

namespace {

using C = rgb_f;
using lights_t = std::tuple<ambient_light<C>, directional_light<C>, point_light<C>>;

lights_t scene_lights() {
    return {ambient_light<C>{C::gray_level(0.1f)}, directional_light<C>{{1, 1, 2}, C{{0.6f, 0.5f, 0.4f}}},
            point_light<C>{{1, 2, 0}, C{{0.3f, 0.4f, 0.5f}}, attenuation{1, 0.1f, 0.02f}}};
}

/// Random overlapping triangles of both windings, some large, some crossing the near plane
/// and the eye (clipping path), some far outside the viewport (guard band), so drawing order,
/// clipping and culling all matter.
mesh triangle_soup(unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xy(-2.5f, 2.5f), z(-1.5f, 2.9f), unit(-1, 1);
    mesh m;
    for (int t = 0; t < count; ++t) {
        const float spread = t % 7 == 0 ? 40.0f : 1.0f;
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back({xy(rng) * spread, xy(rng) * spread, z(rng)});
            glm::vec3 n{unit(rng), unit(rng), unit(rng) + 1.5f};
            m.normals.push_back(glm::normalize(n));
            m.indices.push_back(std::uint32_t(m.positions.size() - 1));
        }
    }
    return m;
}

struct frame {
    image<C> colour;
    image<float> depth;
};

template <class Interp, class Exec, class ScreenInterp = perspective_correct>
frame render(const mesh& m, bool with_depth, cull_mode cull, Exec exec, int width, int height) {
    renderer<C, Interp, blinn_phong, lights_t, clamp_overflow, infinite_viewer, exact_math, ScreenInterp, depth_less,
             Exec>
        r(scene_lights(), {}, {}, {}, {}, {}, exec);
    r.options().view = {0, 0, width, height};
    r.options().cull = cull;
    frame f{image<C>(width, height, C{{0.25f, 0.5f, 0.75f}}), image<float>(width, height, 1.0f)};
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection = glm::perspective(glm::radians(50.0f), float(width) / float(height), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.5f), 24.0f);
    r.draw({f.colour.view(), with_depth ? f.depth.view() : image_view<float>{}}, m, mat, model_view, projection);
    return f;
}

bool same_bits(const frame& a, const frame& b) {
    return std::memcmp(a.colour.data(), b.colour.data(), sizeof(C) * std::size_t(a.colour.width()) * a.colour.height()) ==
               0 &&
           std::memcmp(a.depth.data(), b.depth.data(), sizeof(float) * std::size_t(a.depth.width()) * a.depth.height()) ==
               0;
}

int changed_pixels(const frame& f) {
    int n = 0;
    for (int y = 0; y < f.colour.height(); ++y)
        for (int x = 0; x < f.colour.width(); ++x) n += !(f.colour(x, y) == C{{0.25f, 0.5f, 0.75f}});
    return n;
}

template <class Interp, class ScreenInterp = perspective_correct>
void check_all_configurations() {
    const int width = 123, height = 77; // not multiples of any tile size used
    const std::vector<mesh> meshes = {uv_sphere(1.f, 12, 20), triangle_soup(7, 60), triangle_soup(11, 300)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi)
        for (bool with_depth : {false, true})
            for (cull_mode cull : {cull_mode::none, cull_mode::back, cull_mode::front, cull_mode::front_and_back}) {
                const frame reference =
                    render<Interp, sequential_execution, ScreenInterp>(meshes[mi], with_depth, cull, {}, width, height);
                // a comparison of two blank images would prove nothing
                if (cull != cull_mode::front_and_back) REQUIRE(changed_pixels(reference) > 100);
                // every thread count and every tile size appears (not the full product, to keep
                // the sanitizer build's run short)
                const std::pair<unsigned, int> runs[] = {{1u, 16}, {2u, 64}, {3u, 13}, {7u, 1000}, {2u, 13}, {7u, 16}};
                for (const auto& [threads, tile] : runs) {
                    INFO("mesh " << mi << " depth " << with_depth << " cull " << int(cull) << " threads "
                                 << threads << " tile " << tile);
                    const frame tiled = render<Interp, tiled_execution, ScreenInterp>(
                        meshes[mi], with_depth, cull, tiled_execution{threads, tile}, width, height);
                    CHECK(same_bits(reference, tiled));
                }
            }
}

} // namespace

TEST_CASE("tiled execution is bit-identical to sequential: flat shading (last vertex)", "[execution]") {
    check_all_configurations<flat_shading<>>();
}
TEST_CASE("tiled execution is bit-identical to sequential: flat shading (face normal)", "[execution]") {
    check_all_configurations<flat_shading<flat_normal::face_normal>>();
}
TEST_CASE("tiled execution is bit-identical to sequential: Gouraud", "[execution]") {
    check_all_configurations<gouraud_shading>();
}
TEST_CASE("tiled execution is bit-identical to sequential: Phong", "[execution]") {
    check_all_configurations<phong_shading>();
}
TEST_CASE("tiled execution is bit-identical to sequential: Phong with screen-linear interpolation", "[execution]") {
    check_all_configurations<phong_shading, screen_linear>();
}

TEST_CASE("tiled execution draws a 20k-triangle sphere at 1920x1080 bit-identically", "[execution]") {
    const mesh m = uv_sphere(1.f, 100, 100);
    const frame reference = render<phong_shading, sequential_execution>(m, true, cull_mode::back, {}, 1920, 1080);
    REQUIRE(changed_pixels(reference) > 100000);
    for (unsigned threads : {2u, 3u}) {
        const frame tiled =
            render<phong_shading, tiled_execution>(m, true, cull_mode::back, tiled_execution{threads, 64}, 1920, 1080);
        CHECK(same_bits(reference, tiled));
    }
}

namespace {
/// A raster program painting each triangle with its own constant colour (from setup()), so
/// overlaps without depth test expose the drawing order.
struct id_program {
    using varying = gray_f;
    using triangle_state = gray_f;
    using colour_type = gray_f;
    triangle_state setup(const primitive<varying>& prim) const noexcept { return *prim.vertices[2]; }
    colour_type fragment(const triangle_state& s, const varying&) const noexcept { return s; }
};
} // namespace

TEST_CASE("draw_triangles with an execution policy matches draw_triangles", "[execution]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> coordinate(-1.3f, 1.3f), depth(-1.2f, 1.2f), w(0.05f, 2.0f);
    std::vector<clip_vertex<gray_f>> vertices;
    std::vector<std::uint32_t> indices;
    for (int t = 0; t < 400; ++t)
        for (int k = 0; k < 3; ++k) {
            const float ww = w(rng);
            vertices.push_back({{coordinate(rng) * ww, coordinate(rng) * ww, depth(rng) * ww, t % 5 == 0 ? -ww : ww},
                                gray_f::gray_level(float(t + 1))});
            indices.push_back(std::uint32_t(vertices.size() - 1));
        }
    raster_options options;
    options.view = {3, -2, 90, 70}; // viewport partly outside the target
    const int width = 85, height = 71;
    for (bool with_depth : {false, true}) {
        image<gray_f> expected(width, height, gray_f::zero());
        image<float> expected_depth(width, height, 1.0f);
        draw_triangles<depth_less, perspective_correct, keep_hdr>(
            id_program{}, options, std::span<const clip_vertex<gray_f>>(vertices), indices, 2,
            {expected.view(), with_depth ? expected_depth.view() : image_view<float>{}});
        int drawn = 0;
        expected.view().for_each([&](const gray_f& g) { drawn += g[0] > 0; });
        REQUIRE(drawn > 1000);
        for (unsigned threads : {1u, 2u, 5u})
            for (int tile : {1, 8, 31}) {
                image<gray_f> got(width, height, gray_f::zero());
                image<float> got_depth(width, height, 1.0f);
                draw_triangles<depth_less, perspective_correct, keep_hdr>(
                    tiled_execution{threads, tile}, id_program{}, options,
                    std::span<const clip_vertex<gray_f>>(vertices), indices, 2,
                    {got.view(), with_depth ? got_depth.view() : image_view<float>{}});
                INFO("depth " << with_depth << " threads " << threads << " tile " << tile);
                CHECK(std::memcmp(got.data(), expected.data(), sizeof(gray_f) * width * height) == 0);
                CHECK(std::memcmp(got_depth.data(), expected_depth.data(), sizeof(float) * width * height) == 0);
            }
    }
}

TEST_CASE("execution policies are checked at the door", "[execution][validation]") {
    const mesh m = uv_sphere(1.f, 4, 6);
    image<C> colour(16, 16);
    const auto draw = [&](tiled_execution exec) {
        renderer<C, gouraud_shading, blinn_phong, lights_t, clamp_overflow, infinite_viewer, exact_math,
                 perspective_correct, depth_less, tiled_execution>
            r(scene_lights(), {}, {}, {}, {}, {}, exec);
        r.options().view = {0, 0, 16, 16};
        r.draw({colour.view(), {}}, m, material<C>{}, glm::mat4(1), glm::mat4(1));
    };
    CHECK_THROWS_WITH(draw(tiled_execution{0, 64}), Catch::Contains("threads must be in [1, 1024]"));
    CHECK_THROWS_WITH(draw(tiled_execution{1025, 64}), Catch::Contains("threads must be in [1, 1024]"));
    CHECK_THROWS_WITH(draw(tiled_execution{2, 0}), Catch::Contains("tile must be in [1, 65536]"));
    CHECK_THROWS_WITH(draw(tiled_execution{2, 65537}), Catch::Contains("tile must be in [1, 65536]"));
    CHECK_THROWS_AS(draw(tiled_execution{2, -5}), invalid_parameter);
    CHECK_NOTHROW(draw(tiled_execution{1, 1}));
    CHECK_NOTHROW(draw(tiled_execution{1024, 65536}));
    CHECK(tiled_execution{}.threads >= 1);
    CHECK(tiled_execution{}.tile == 64);
}

TEST_CASE("work splitting covers every index exactly once", "[execution]") {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(1000), std::size_t(1) << 40})
        for (unsigned parts : {1u, 2u, 3u, 7u, 1024u}) {
            std::size_t expected_begin = 0;
            for (unsigned w = 0; w < parts; ++w) {
                const auto [begin, end] = detail::chunk(n, parts, w);
                CHECK(begin == expected_begin);
                CHECK(end >= begin);
                CHECK(end - begin <= n / parts + 1);
                expected_begin = end;
            }
            CHECK(expected_begin == n);
        }
    std::vector<std::atomic<int>> hits(1001);
    detail::parallel_for(3, hits.size(), [&](std::size_t i) { ++hits[i]; });
    for (const auto& h : hits) CHECK(h.load() == 1);
}

TEST_CASE("an exception in a worker reaches the caller after all workers joined", "[execution]") {
    std::atomic<int> finished{0};
    CHECK_THROWS_AS(detail::run_workers(4,
                                        [&](unsigned w) {
                                            if (w == 2) throw std::runtime_error("worker 2");
                                            ++finished;
                                        }),
                    std::runtime_error);
    CHECK(finished.load() == 3);
}

TEST_CASE("the tile grid is coarsened so it never exceeds 2^16 tiles", "[execution]") {
    detail::raster_context ctx{};
    ctx.column_begin = 0;
    ctx.column_end = 1 << 18;
    ctx.row_begin = 0;
    ctx.row_end = 1 << 18;
    const detail::tile_grid g = detail::make_tile_grid(ctx, 1);
    CHECK(g.count() <= detail::max_tiles);
    CHECK(g.size == 1024); // (2^18 / 1024)^2 = 2^16
    CHECK(std::size_t(g.columns) * g.size >= std::size_t(1) << 18);
    const detail::tile_grid small = detail::make_tile_grid(ctx = {}, 64);
    CHECK(small.count() == 0);
}

TEST_CASE("tile_of divides pixel offsets by the tile size, with a shift for powers of two", "[execution]") {
    detail::raster_context ctx{};
    ctx.column_end = 1000;
    ctx.row_end = 60; // 60,000 tiles of 1 pixel: no coarsening
    for (int size : {1, 2, 13, 64, 100, 128, 1000}) {
        const detail::tile_grid g = detail::make_tile_grid(ctx, size);
        INFO("tile " << size);
        REQUIRE(g.size == size);
        CHECK(g.shift == (size == 1 ? 0 : size == 2 ? 1 : size == 64 ? 6 : size == 128 ? 7 : -1));
        for (int d = 0; d < 1000; ++d) REQUIRE(g.tile_of(d) == d / size);
    }
}
