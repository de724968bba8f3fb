// Tests of execution.hpp: tiled execution renders bit-identical images to sequential execution for every interpolator, depth mode, cull mode, mesh, thread count and tile size; clearing draws equal a clear followed by the draw (tile stores, their fallback, viewports, strides); validation; work splitting.
#include <illum/execution.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#if defined(__unix__)
#include <sys/wait.h>
#include <unistd.h>
#endif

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

TEST_CASE("draw_tiled's late-vertex hook flags exactly the corners of binned triangles", "[execution]") {
    // unshared corners (three per triangle), all in front of the eye and between near and far
    // (no clipping path): a triangle is binned unless culled or entirely outside one side
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> coordinate(-1.4f, 1.4f), depth(-0.9f, 0.9f), w(0.5f, 2.0f);
    std::vector<clip_vertex<gray_f>> vertices;
    std::vector<std::uint32_t> indices;
    const int triangles = 300, outside = 20; // the last `outside` triangles lie right of x = w
    for (int t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) {
            const float ww = w(rng), x = t < triangles - outside ? coordinate(rng) : 1.1f + 0.3f * std::abs(coordinate(rng));
            vertices.push_back({{x * ww, coordinate(rng) * ww, depth(rng) * ww, ww}, gray_f::gray_level(float(t + 1))});
            indices.push_back(std::uint32_t(vertices.size() - 1));
        }
    const int width = 85, height = 71;
    const auto flags_for = [&](cull_mode cull, unsigned threads) {
        raster_options options;
        options.view = {0, 0, width, height};
        options.cull = cull;
        const detail::raster_context ctx = detail::make_context(options, width, height);
        image<gray_f> colour(width, height, gray_f::zero());
        image<float> depth_image(width, height, 1.0f);
        std::vector<std::uint8_t> flags;
        int calls = 0;
        const auto record = [&](std::span<const std::uint8_t> used) {
            ++calls;
            flags.assign(used.begin(), used.end());
        };
        detail::draw_tiled<depth_less, perspective_correct, true>(
            threads, 16, id_program{}, [](id_program&, std::size_t) {}, ctx,
            std::span<const clip_vertex<gray_f>>(vertices), indices, 2,
            render_target<gray_f>{colour.view(), depth_image.view()}, keep_hdr{}, nullptr, record);
        REQUIRE(calls == 1);
        REQUIRE(flags.size() == vertices.size());
        return flags;
    };
    // whether triangle t drawn alone (sequential draw_triangles) writes a pixel
    const auto draws_alone = [&](int t, cull_mode cull) {
        raster_options options;
        options.view = {0, 0, width, height};
        options.cull = cull;
        image<gray_f> colour(width, height, gray_f::zero());
        const std::uint32_t one[3] = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
        draw_triangles<depth_less, perspective_correct, keep_hdr>(id_program{}, options,
                                                                  std::span<const clip_vertex<gray_f>>(vertices), one,
                                                                  2, {colour.view(), {}});
        bool any = false;
        colour.view().for_each([&](const gray_f& g) { any = any || g[0] > 0; });
        return any;
    };
    const auto flagged = [](const std::vector<std::uint8_t>& f, int t) {
        const bool a = f[3 * t] != 0, b = f[3 * t + 1] != 0, c = f[3 * t + 2] != 0;
        CHECK((a == b && b == c)); // a triangle's corners are flagged together
        return a;
    };
    for (unsigned threads : {1u, 2u, 3u}) {
        INFO("threads " << threads);
        const auto none = flags_for(cull_mode::none, threads), back = flags_for(cull_mode::back, threads),
                   front = flags_for(cull_mode::front, threads), both = flags_for(cull_mode::front_and_back, threads);
        int drawn = 0, back_count = 0, front_count = 0;
        for (int t = 0; t < triangles; ++t) {
            INFO("triangle " << t);
            // binned without culling = binned facing front or facing back, never both
            CHECK(flagged(none, t) == (flagged(back, t) || flagged(front, t)));
            CHECK(!(flagged(back, t) && flagged(front, t)));
            CHECK(!flagged(both, t));
            if (t >= triangles - outside) CHECK(!flagged(none, t));
            for (cull_mode cull : {cull_mode::none, cull_mode::back, cull_mode::front}) {
                const auto& f = cull == cull_mode::none ? none : cull == cull_mode::back ? back : front;
                if (draws_alone(t, cull)) {
                    CHECK(flagged(f, t)); // every corner whose varying the draw reads is flagged
                    drawn += cull == cull_mode::none;
                }
            }
            back_count += flagged(back, t);
            front_count += flagged(front, t);
        }
        // both windings occur, and most triangles draw something
        CHECK(back_count > triangles / 4);
        CHECK(front_count > triangles / 4);
        CHECK(drawn > triangles / 2);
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
    CHECK(tiled_execution{}.tile == 96);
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

TEST_CASE("run_workers reuses the pool's helper threads across calls and grows it on demand", "[execution]") {
    const auto helper_ids = [](unsigned workers) {
        std::vector<std::thread::id> ids(workers);
        detail::run_workers(workers, [&](unsigned w) { ids[w] = std::this_thread::get_id(); });
        CHECK(ids[0] == std::this_thread::get_id()); // part 0 runs on the caller
        for (unsigned w = 1; w < workers; ++w) CHECK(ids[w] != ids[0]);
        return ids;
    };
    const auto first = helper_ids(3), second = helper_ids(3);
    CHECK(first == second); // the same helper thread runs the same part every time
    CHECK(detail::worker_pool::shared().size() >= 2);
    const auto wider = helper_ids(6);
    CHECK(detail::worker_pool::shared().size() >= 5);
    CHECK(std::equal(first.begin() + 1, first.end(), wider.begin() + 1)); // the first helpers kept
    for (int round = 0; round < 200; ++round) { // many short jobs: every part runs exactly once
        std::vector<std::atomic<int>> hits(5);
        detail::run_workers(5, [&](unsigned w) { ++hits[w]; });
        for (const auto& h : hits) REQUIRE(h.load() == 1);
    }
}

TEST_CASE("index_distributor: each worker's own share front to back, then the others' from the back", "[execution]") {
    // one caller stands in for every worker in turn: the order is fully determined
    detail::index_distributor d(10, 2);
    std::vector<std::uint32_t> got;
    for (std::uint32_t k; d.next(0, k);) got.push_back(k);
    CHECK(got == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 9, 8, 7, 6, 5});
    std::uint32_t k = 99;
    CHECK_FALSE(d.next(1, k));
    CHECK(k == 99);
    // three shares of 7: [0, 2), [2, 4), [4, 7); worker 1 takes 2, 3, then steals 6 from worker 2
    detail::index_distributor e(7, 3);
    const auto take = [&](unsigned w) {
        std::uint32_t i = 0;
        REQUIRE(e.next(w, i));
        return i;
    };
    CHECK(take(1) == 2);
    CHECK(take(1) == 3);
    CHECK(take(1) == 6); // its share is empty: worker 2's back
    CHECK(take(2) == 4);
    CHECK(take(0) == 0);
    CHECK(take(1) == 5); // victims in the order w + 1, w + 2, ...: worker 2 again, its last index
    CHECK(take(2) == 1); // worker 2's share is empty: worker 0's back
    CHECK_FALSE(e.next(0, k));
    detail::index_distributor empty(0, 4);
    CHECK_FALSE(empty.next(3, k));
}

TEST_CASE("index_distributor hands every index to exactly one of several racing workers", "[execution]") {
    for (const unsigned parts : {1u, 2u, 3u, 8u})
        for (const std::uint32_t n : {0u, 1u, 5u, 1000u, 65536u}) {
            detail::index_distributor d(n, parts);
            std::vector<std::atomic<int>> hits(n);
            std::vector<std::size_t> taken(parts, 0);
            detail::run_workers(parts, [&](unsigned w) {
                for (std::uint32_t k; d.next(w, k);) {
                    ++hits[k];
                    ++taken[w];
                    if (w == 0 && taken[w] % 64 == 0) std::this_thread::yield(); // let the others steal
                }
            });
            std::size_t total = 0;
            for (std::size_t t : taken) total += t;
            CHECK(total == n);
            for (std::uint32_t i = 0; i < n; ++i) REQUIRE(hits[i].load() == 1);
        }
}

TEST_CASE("run_workers from inside a worker, and from two threads at once, runs every part once", "[execution]") {
    std::vector<std::atomic<int>> hits(4 * 3);
    detail::run_workers(4, [&](unsigned outer) { // the pool is busy: the inner calls start threads
        detail::run_workers(3, [&](unsigned inner) { ++hits[outer * 3 + inner]; });
    });
    for (const auto& h : hits) CHECK(h.load() == 1);
    // two callers: one gets the pool, the other (while it is busy) its own threads
    std::vector<std::atomic<long>> sums(2);
    {
        std::jthread a([&] {
            for (int r = 0; r < 300; ++r) detail::parallel_for(2, 1000, [&](std::size_t i) { sums[0] += long(i); });
        });
        std::jthread b([&] {
            for (int r = 0; r < 300; ++r) detail::parallel_for(3, 1000, [&](std::size_t i) { sums[1] += long(i); });
        });
    }
    CHECK(sums[0].load() == 300L * 999 * 1000 / 2);
    CHECK(sums[1].load() == 300L * 999 * 1000 / 2);
}

#if defined(__unix__)
TEST_CASE("run_workers in a forked child, whose parent's pool threads were not copied, runs every part", "[execution]") {
    detail::run_workers(3, [](unsigned) {}); // the parent's pool has helpers now
    REQUIRE(detail::worker_pool::shared().size() >= 2);
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) { // no Catch2 here: report through the exit status only
        alarm(20);    // a child waiting for helpers that do not exist dies of SIGALRM
        std::atomic<int> hits[3] = {0, 0, 0};
        detail::run_workers(3, [&](unsigned w) { ++hits[w]; });
        _exit(hits[0] == 1 && hits[1] == 1 && hits[2] == 1 ? 0 : 1);
    }
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
}
#endif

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

namespace {

/// Pixel (x, y) of a target's previous contents: different everywhere, so a pixel the clear
/// misses shows.
C stale_colour(int x, int y) { return C{{float(x) * 0.01f, float(y) * 0.02f, -1.0f}}; }
float stale_depth(int x, int y) { return 0.5f + float((x * 7 + y * 3) % 11) * 0.01f; }

/// A target of width x height pixels inside buffers with `pad` columns of padding per row
/// (stride = width + pad), every pixel (padding too) holding stale values.
struct padded_target {
    int width, height, stride;
    std::vector<C> colour;
    std::vector<float> depth;
    padded_target(int w, int h, int pad)
        : width(w), height(h), stride(w + pad), colour(std::size_t(h) * std::size_t(w + pad)),
          depth(std::size_t(h) * std::size_t(w + pad)) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < stride; ++x) {
                colour[std::size_t(y) * std::size_t(stride) + std::size_t(x)] = stale_colour(x, y);
                depth[std::size_t(y) * std::size_t(stride) + std::size_t(x)] = stale_depth(x, y);
            }
    }
    render_target<C> target(bool with_depth, depth_store after = depth_store::keep) {
        return {image_view<C>(colour.data(), width, height, stride),
                with_depth ? image_view<float>(depth.data(), width, height, stride) : image_view<float>{}, after};
    }
    bool same_colours(const padded_target& o) const {
        return std::memcmp(colour.data(), o.colour.data(), colour.size() * sizeof(C)) == 0;
    }
    bool operator==(const padded_target& o) const {
        return same_colours(o) &&
               std::memcmp(depth.data(), o.depth.data(), depth.size() * sizeof(float)) == 0;
    }
};

struct clear_setup {
    int width = 123, height = 77, pad = 0;
    viewport view{0, 0, 123, 77};
    bool with_depth = true;
    depth_store after = depth_store::keep;
};

const clear_values<C> clear_to{C{{0.125f, 0.25f, 0.375f}}, 0.97f};

/// Draws `m` into a padded target: with the clearing draw (clearing = true) or by
/// clear_rectangle over the whole target followed by the plain draw.
template <class Interp, class Fragments, class Exec>
padded_target draw_cleared(const mesh& m, const clear_setup& s, Exec exec, bool clearing) {
    renderer<C, Interp, blinn_phong, lights_t, clamp_overflow, infinite_viewer, exact_math, perspective_correct,
             depth_less, Exec, Fragments>
        r(scene_lights(), {}, {}, {}, {}, {}, exec);
    r.options().view = s.view;
    r.options().cull = cull_mode::back;
    padded_target t(s.width, s.height, s.pad);
    const render_target<C> target = t.target(s.with_depth, s.after);
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection =
        glm::perspective(glm::radians(50.0f), float(std::max(s.view.width, 1)) / float(std::max(s.view.height, 1)), 0.5f, 10.0f);
    const material<C> mat(C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.5f), 24.0f);
    if (clearing) {
        r.draw(target, m, mat, model_view, projection, clear_to);
    } else {
        detail::clear_rectangle(target, clear_to, 0, s.width, 0, s.height);
        r.draw(target, m, mat, model_view, projection);
    }
    return t;
}

/// Pixels of the target (not the padding) that hold the clear colour.
int cleared_pixels(const padded_target& t) {
    int n = 0;
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) n += t.colour[std::size_t(y) * std::size_t(t.stride) + std::size_t(x)] == clear_to.colour;
    return n;
}

template <class Interp, class Fragments>
void check_clearing(const clear_setup& s, std::initializer_list<std::pair<unsigned, int>> runs) {
    const std::vector<mesh> meshes = {uv_sphere(1.f, 12, 20), triangle_soup(7, 60)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        const padded_target reference = draw_cleared<Interp, Fragments>(meshes[mi], s, sequential_execution{}, false);
        // pixels drawn, and (the sphere; the soup has triangles over the whole viewport) pixels
        // the clear alone sets
        const int cleared = cleared_pixels(reference);
        REQUIRE(cleared < s.width * s.height - 100);
        if (mi == 0) REQUIRE(cleared > 100);
        INFO("mesh " << mi << " depth " << s.with_depth << " pad " << s.pad);
        CHECK(draw_cleared<Interp, Fragments>(meshes[mi], s, sequential_execution{}, true) == reference);
        for (const auto& [threads, tile] : runs) {
            INFO("threads " << threads << " tile " << tile);
            CHECK(draw_cleared<Interp, Fragments>(meshes[mi], s, tiled_execution{threads, tile}, true) == reference);
        }
    }
}

template <class Interp, class Fragments>
void check_clearing_setups() {
    for (bool with_depth : {true, false}) {
        clear_setup full;
        full.with_depth = with_depth;
        check_clearing<Interp, Fragments>(full, {{1u, 16}, {2u, 64}, {3u, 13}, {2u, 1000}});
        clear_setup partial = full; // viewport partly outside the target; rows with padding
        partial.view = {-9, 11, 110, 60};
        partial.pad = 5;
        check_clearing<Interp, Fragments>(partial, {{2u, 16}, {3u, 29}});
    }
}

} // namespace

TEST_CASE("a clearing draw equals a clear followed by the draw: scalar fragments", "[execution][clear]") {
    check_clearing_setups<flat_shading<>, scalar_fragments>();
    check_clearing_setups<gouraud_shading, scalar_fragments>();
    check_clearing_setups<phong_shading, scalar_fragments>();
}

TEST_CASE("a clearing draw equals a clear followed by the draw: SIMD fragments", "[execution][clear]") {
    // Phong's queued fragments point into the worker's tile store: they must be shaded before
    // the tile is streamed out
    check_clearing_setups<phong_shading, simd_fragments<>>();
    check_clearing_setups<gouraud_shading, simd_fragments<>>();
}

TEST_CASE("a clearing draw whose tile store would be too large clears in the target", "[execution][clear]") {
    // tile 1000 on 600 x 600: a store of 599 * 1000 + 600 pixels is 9.6 MB with depth (over
    // max_tile_store_bytes: tiles cleared in the target) and 7.2 MB without (a store)
    clear_setup big;
    big.width = big.height = 600;
    big.view = {0, 0, 600, 600};
    using G = detail::tile_grid;
    const G grid{1000, 1, 1, 0, 0, 600, 600, -1};
    CHECK_FALSE(detail::tile_store<C>::fits(grid, true));
    CHECK(detail::tile_store<C>::fits(grid, false));
    for (bool with_depth : {true, false}) {
        big.with_depth = with_depth;
        INFO("depth " << with_depth);
        check_clearing<phong_shading, simd_fragments<>>(big, {{2u, 1000}, {2u, 64}});
    }
}

TEST_CASE("a clearing draw of no triangles or outside the viewport clears the whole target", "[execution][clear]") {
    clear_setup s;
    mesh none = uv_sphere(1.f, 4, 6);
    none.indices.clear();
    for (const viewport v : {viewport{0, 0, 123, 77}, viewport{200, 200, 50, 50}, viewport{10, 10, 0, 0}}) {
        s.view = v;
        INFO("viewport " << v.x << " " << v.y << " " << v.width << " " << v.height);
        for (const mesh& m : {none, uv_sphere(1.f, 8, 12)}) {
            const auto check = [&](const padded_target& t) {
                if (v.x == 0 && v.width > 0 && !m.indices.empty()) return; // the sphere is drawn: not all clear
                CHECK(cleared_pixels(t) == s.width * s.height);
                for (std::size_t i = 0; i < t.depth.size(); ++i) REQUIRE(t.depth[i] == clear_to.depth);
            };
            check(draw_cleared<phong_shading, simd_fragments<>>(m, s, sequential_execution{}, true));
            check(draw_cleared<phong_shading, simd_fragments<>>(m, s, tiled_execution{2, 16}, true));
            check(draw_cleared<gouraud_shading, scalar_fragments>(m, s, tiled_execution{3, 64}, true));
        }
    }
}

namespace {

/// Clearing draws with depth_store::discard against the sequential clear-then-draw with the
/// depth kept: the same colours everywhere (the depth test still runs: the soup's triangles
/// overlap, so its colours differ without a depth view), and a tiled draw whose tile stores
/// fit leaves every depth pixel (padding too) as it was.
template <class Interp, class Fragments>
void check_discard(const clear_setup& s, std::initializer_list<std::pair<unsigned, int>> runs, bool stores_fit) {
    const std::vector<mesh> meshes = {uv_sphere(1.f, 12, 20), triangle_soup(7, 60)};
    clear_setup discard = s;
    discard.after = depth_store::discard;
    const padded_target untouched(s.width, s.height, s.pad);
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        INFO("mesh " << mi << " pad " << s.pad);
        const padded_target reference = draw_cleared<Interp, Fragments>(meshes[mi], s, sequential_execution{}, false);
        if (mi == 1) {
            clear_setup no_depth = s;
            no_depth.with_depth = false;
            REQUIRE_FALSE(draw_cleared<Interp, Fragments>(meshes[mi], no_depth, sequential_execution{}, false)
                              .same_colours(reference));
        }
        CHECK(draw_cleared<Interp, Fragments>(meshes[mi], discard, sequential_execution{}, true).same_colours(reference));
        for (const auto& [threads, tile] : runs) {
            INFO("threads " << threads << " tile " << tile);
            const padded_target t = draw_cleared<Interp, Fragments>(meshes[mi], discard, tiled_execution{threads, tile}, true);
            CHECK(t.same_colours(reference));
            if (stores_fit) CHECK(std::memcmp(t.depth.data(), untouched.depth.data(), t.depth.size() * sizeof(float)) == 0);
        }
    }
}

template <class Interp, class Fragments>
void check_discard_setups() {
    clear_setup full;
    check_discard<Interp, Fragments>(full, {{1u, 16}, {2u, 64}, {3u, 13}, {2u, 1000}}, true);
    clear_setup partial = full; // viewport partly outside the target; rows with padding
    partial.view = {-9, 11, 110, 60};
    partial.pad = 5;
    check_discard<Interp, Fragments>(partial, {{2u, 16}, {3u, 29}}, true);
}

} // namespace

TEST_CASE("a clearing draw with depth_store::discard: the same colours, the depth view not written",
          "[execution][clear][discard]") {
    check_discard_setups<flat_shading<>, scalar_fragments>();
    check_discard_setups<gouraud_shading, simd_fragments<>>();
    check_discard_setups<phong_shading, simd_fragments<>>();
    // stores too large (tile 1000 on 600 x 600 with depth): tiles drawn in the target, which then
    // is their depth buffer; the colours still those of the kept-depth draw
    clear_setup big;
    big.width = big.height = 600;
    big.view = {0, 0, 600, 600};
    check_discard<phong_shading, simd_fragments<>>(big, {{2u, 1000}}, false);
    // nothing drawn (no triangles, or a viewport off the target): the colour clear only
    mesh none = uv_sphere(1.f, 4, 6);
    none.indices.clear();
    const padded_target untouched(123, 77, 0);
    for (const viewport v : {viewport{0, 0, 123, 77}, viewport{200, 200, 50, 50}}) {
        clear_setup s;
        s.view = v;
        s.after = depth_store::discard;
        for (const mesh& m : {none, uv_sphere(1.f, 8, 12)}) {
            if (v.x == 0 && !m.indices.empty()) continue;
            const padded_target t = draw_cleared<gouraud_shading, simd_fragments<>>(m, s, tiled_execution{2, 16}, true);
            CHECK(cleared_pixels(t) == s.width * s.height);
            CHECK(std::memcmp(t.depth.data(), untouched.depth.data(), t.depth.size() * sizeof(float)) == 0);
            CHECK(cleared_pixels(draw_cleared<gouraud_shading, simd_fragments<>>(m, s, sequential_execution{}, true)) ==
                  s.width * s.height);
        }
    }
}

namespace {

/// The renderer of the tests of what is checked at the door: tiled Gouraud on 2 threads, a 16 x
/// 16 viewport.
auto validation_renderer() {
    renderer<C, gouraud_shading, blinn_phong, lights_t, clamp_overflow, infinite_viewer, exact_math,
             perspective_correct, depth_less, tiled_execution>
        r(scene_lights(), {}, {}, {}, {}, {}, tiled_execution{2, 8});
    r.options().view = {0, 0, 16, 16};
    return r;
}

} // namespace

TEST_CASE("a target's depth_after is checked at the door", "[execution][validation][discard]") {
    const mesh m = uv_sphere(1.f, 4, 6);
    const auto r = validation_renderer();
    image<C> colour(16, 16, C::gray_level(0.5f));
    image<float> depth(16, 16, 0.5f);
    const render_target<C> bad{colour.view(), depth.view(), static_cast<depth_store>(7)};
    CHECK_THROWS_WITH(r.draw(bad, m, material<C>{}, glm::mat4(1), glm::mat4(1), clear_values<C>{}),
                      Catch::Contains("depth_after must be depth_store::keep or depth_store::discard"));
    CHECK_THROWS_AS(r.draw(bad, m, material<C>{}, glm::mat4(1), glm::mat4(1)), invalid_parameter);
    colour.view().for_each([](const C& c) { REQUIRE(c == C::gray_level(0.5f)); });
    depth.view().for_each([](float d) { REQUIRE(d == 0.5f); });
}

TEST_CASE("clear values are checked before any pixel is written", "[execution][clear][validation]") {
    const mesh m = uv_sphere(1.f, 4, 6);
    const auto r = validation_renderer();
    const float nan = std::nanf("");
    const float inf = std::numeric_limits<float>::infinity();
    for (const clear_values<C>& bad : {clear_values<C>{C{{nan, 0, 0}}, 1.0f}, clear_values<C>{C{{0, inf, 0}}, 1.0f},
                                       clear_values<C>{C::zero(), 1.5f}, clear_values<C>{C::zero(), -0.25f},
                                       clear_values<C>{C::zero(), nan}}) {
        image<C> colour(16, 16, C::gray_level(0.5f));
        image<float> depth(16, 16, 0.5f);
        CHECK_THROWS_AS(r.draw({colour.view(), depth.view()}, m, material<C>{}, glm::mat4(1), glm::mat4(1), bad),
                        invalid_parameter);
        colour.view().for_each([](const C& c) { REQUIRE(c == C::gray_level(0.5f)); });
        depth.view().for_each([](float d) { REQUIRE(d == 0.5f); });
    }
    image<C> colour(16, 16);
    CHECK_THROWS_WITH(r.draw({colour.view(), {}}, m, material<C>{}, glm::mat4(1), glm::mat4(1),
                             clear_values<C>{C::zero(), 2.0f}),
                      Catch::Contains("clear depth must be in [0, 1]"));
    CHECK_NOTHROW(r.draw({colour.view(), {}}, m, material<C>{}, glm::mat4(1), glm::mat4(1),
                         clear_values<C>{C{{-3.0f, 1e30f, 0}}, 0.0f})); // HDR and negative colours are stored as given
    // the corners lie outside the unit sphere's disc (NDC distance 1.33): the clear colour, bit for bit
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{15, 0}, std::pair{0, 15}, std::pair{15, 15}}) {
        INFO("pixel (" << x << ", " << y << ")");
        CHECK(colour(x, y) == C{{-3.0f, 1e30f, 0}});
    }
    CHECK_FALSE(colour(8, 8) == C{{-3.0f, 1e30f, 0}}); // the sphere drawn over it
}

namespace {

/// A clearing draw of `m` under keep_hdr with a material bright enough to overflow and a clear
/// colour out of [0, 1], into a padded target of Pixel (rgb_f or rgba8): stale values around
/// and between its rows (every pixel of the padding differs from what a draw could write).
template <class Pixel, class Interp, class Fragments, class Exec>
std::pair<std::vector<Pixel>, std::vector<float>> draw_hdr(const mesh& m, const clear_setup& s, Exec exec,
                                                            const std::vector<Pixel>& stale_colours) {
    renderer<C, Interp, blinn_phong, lights_t, keep_hdr, infinite_viewer, exact_math, perspective_correct, depth_less,
             Exec, Fragments>
        r(scene_lights(), {}, {}, {}, {}, {}, exec);
    r.options().view = s.view;
    r.options().cull = cull_mode::back;
    const int stride = s.width + s.pad;
    std::vector<Pixel> colour = stale_colours;
    std::vector<float> depth(colour.size());
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = stale_depth(int(i % std::size_t(stride)), int(i / std::size_t(stride)));
    const render_target<Pixel> target{image_view<Pixel>(colour.data(), s.width, s.height, stride),
                                      s.with_depth ? image_view<float>(depth.data(), s.width, s.height, stride)
                                                   : image_view<float>{},
                                      s.after};
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.05f, -3.0f));
    const glm::mat4 projection = glm::perspective(
        glm::radians(50.0f), float(std::max(s.view.width, 1)) / float(std::max(s.view.height, 1)), 0.5f, 10.0f);
    const material<C> bright(C::gray_level(0.4f), C{{2.5f, 1.2f, 0.6f}}, C::gray_level(1.5f), 12.0f);
    r.draw(target, m, bright, model_view, projection, clear_values<C>{C{{-0.5f, 0.25f, 3.0f}}, 0.97f});
    return {std::move(colour), std::move(depth)};
}

/// Tiled clearing draws into rgba8 pixels against to_rgba8 (encode_rgba8) of the sequential
/// clearing draw into rgb_f: every pixel, the depths, and the padding left alone.
template <class Interp, class Fragments>
void check_rgba8(const clear_setup& s, std::initializer_list<std::pair<unsigned, int>> runs) {
    const int stride = s.width + s.pad;
    std::vector<C> stale_f(std::size_t(s.height) * std::size_t(stride));
    std::vector<rgba8> stale_8(stale_f.size());
    for (std::size_t i = 0; i < stale_f.size(); ++i) {
        stale_f[i] = stale_colour(int(i % std::size_t(stride)), int(i / std::size_t(stride)));
        stale_8[i] = rgba8{std::uint8_t(i), std::uint8_t(i / 256), 7, 9}; // alpha 9: no draw writes it
    }
    const std::vector<mesh> meshes = {uv_sphere(1.f, 12, 20), triangle_soup(7, 60)};
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        const mesh& m = meshes[mi];
        clear_setup kept = s;
        kept.after = depth_store::keep;
        const auto [ref_colour, ref_depth] = draw_hdr<C, Interp, Fragments>(m, kept, sequential_execution{}, stale_f);
        int lit_over = 0, negative = 0;
        for (const C& c : ref_colour) {
            lit_over += c[0] > 1.0f && c[2] < 3.0f; // a shaded pixel, not the clear colour
            negative += c[0] < 0.0f;
        }
        // the encoding saturates above (shaded) and below (the clear colour around the sphere;
        // the soup covers the viewport)
        REQUIRE(lit_over > 100);
        if (mi == 0) REQUIRE(negative > 100);
        for (const auto& [threads, tile] : runs) {
            INFO("threads " << threads << " tile " << tile << " depth " << s.with_depth << " pad " << s.pad);
            const auto [colour, depth] = draw_hdr<rgba8, Interp, Fragments>(m, s, tiled_execution{threads, tile}, stale_8);
            int wrong = 0, stale = 0;
            for (std::size_t i = 0; i < colour.size(); ++i) {
                const bool inside = int(i % std::size_t(stride)) < s.width;
                if (inside)
                    wrong += !(colour[i] == encode_rgba8(ref_colour[i]));
                else
                    stale += !(colour[i] == stale_8[i]);
            }
            CHECK(wrong == 0);
            CHECK(stale == 0);
            if (s.after == depth_store::keep) {
                CHECK(std::memcmp(depth.data(), ref_depth.data(), depth.size() * sizeof(float)) == 0);
            } else { // discarded: rgba8 tiles are always drawn in stores, so the view is never written
                int written = 0;
                for (std::size_t i = 0; i < depth.size(); ++i)
                    written += depth[i] != stale_depth(int(i % std::size_t(stride)), int(i / std::size_t(stride)));
                CHECK(written == 0);
            }
        }
    }
}

template <class Interp, class Fragments>
void check_rgba8_setups(depth_store after = depth_store::keep) {
    for (bool with_depth : {true, false}) {
        clear_setup full;
        full.with_depth = with_depth;
        full.after = after;
        check_rgba8<Interp, Fragments>(full, {{1u, 16}, {2u, 64}, {3u, 13}});
        clear_setup partial = full; // viewport partly outside the target: the rest is cleared encoded
        partial.view = {-9, 11, 110, 60};
        partial.pad = 5;
        check_rgba8<Interp, Fragments>(partial, {{2u, 16}, {3u, 29}});
    }
}

} // namespace

TEST_CASE("a clearing draw into rgba8 pixels is encode_rgba8 of the draw into rgb_f: scalar fragments",
          "[execution][clear][rgba8]") {
    check_rgba8_setups<flat_shading<>, scalar_fragments>();
    check_rgba8_setups<gouraud_shading, scalar_fragments>();
    check_rgba8_setups<phong_shading, scalar_fragments>();
}

TEST_CASE("a clearing draw into rgba8 pixels is encode_rgba8 of the draw into rgb_f: SIMD fragments",
          "[execution][clear][rgba8]") {
    check_rgba8_setups<phong_shading, simd_fragments<>>();
    check_rgba8_setups<gouraud_shading, simd_fragments<>>();
}

TEST_CASE("a clearing draw into rgba8 pixels with depth_store::discard: the same pixels, no depth written",
          "[execution][clear][rgba8][discard]") {
    check_rgba8_setups<gouraud_shading, simd_fragments<>>(depth_store::discard);
    check_rgba8_setups<flat_shading<>, simd_fragments<>>(depth_store::discard);
    check_rgba8_setups<phong_shading, simd_fragments<>>(depth_store::discard);
}

TEST_CASE("a clearing draw into rgba8 pixels uses tile stores beyond max_tile_store_bytes", "[execution][clear][rgba8]") {
    // tile 1000 on 600 x 600 with depth: a store too large for an rgb_f target (tiles cleared in
    // the target), still a store for rgba8, which has no rgb_f pixels to draw in otherwise
    clear_setup big;
    big.width = big.height = 600;
    big.view = {0, 0, 600, 600};
    REQUIRE_FALSE(detail::tile_store<C>::fits(detail::tile_grid{1000, 1, 1, 0, 0, 600, 600, -1}, true));
    check_rgba8<phong_shading, simd_fragments<>>(big, {{2u, 1000}});
}

TEST_CASE("a clearing draw into rgba8 pixels with no triangles or an empty viewport clears to the encoded colour",
          "[execution][clear][rgba8]") {
    clear_setup s;
    mesh none = uv_sphere(1.f, 4, 6);
    none.indices.clear();
    const rgba8 clear_8 = encode_rgba8(C{{-0.5f, 0.25f, 3.0f}});
    REQUIRE(clear_8 == rgba8{0, 64, 255, 255});
    std::vector<rgba8> stale(std::size_t(s.width) * std::size_t(s.height), rgba8{1, 2, 3, 4});
    for (const viewport v : {viewport{0, 0, 123, 77}, viewport{200, 200, 50, 50}, viewport{10, 10, 0, 0}}) {
        s.view = v;
        INFO("viewport " << v.x << " " << v.y << " " << v.width << " " << v.height);
        for (const mesh& m : {none, uv_sphere(1.f, 8, 12)}) {
            if (v.x == 0 && v.width > 0 && !m.indices.empty()) continue; // the sphere is drawn
            const auto [colour, depth] = draw_hdr<rgba8, gouraud_shading, simd_fragments<>>(m, s, tiled_execution{2, 16}, stale);
            for (const rgba8& p : colour) REQUIRE(p == clear_8);
            for (float d : depth) REQUIRE(d == 0.97f);
        }
    }
}

TEST_CASE("a clearing draw into rgba8 pixels checks clear values before any pixel is written",
          "[execution][clear][rgba8][validation]") {
    const mesh m = uv_sphere(1.f, 4, 6);
    const auto r = validation_renderer();
    image<rgba8> colour(16, 16, rgba8{1, 2, 3, 4});
    image<float> depth(16, 16, 0.5f);
    CHECK_THROWS_WITH(r.draw({colour.view(), depth.view()}, m, material<C>{}, glm::mat4(1), glm::mat4(1),
                             clear_values<C>{C{{std::nanf(""), 0, 0}}, 1.0f}),
                      Catch::Contains("clear colour channels must be finite"));
    image<float> small_depth(8, 16, 0.5f);
    CHECK_THROWS_WITH(r.draw({colour.view(), small_depth.view()}, m, material<C>{}, glm::mat4(1), glm::mat4(1),
                             clear_values<C>{}),
                      Catch::Contains("depth view must be empty or the size of the colour view"));
    colour.view().for_each([](const rgba8& p) { REQUIRE(p == rgba8{1, 2, 3, 4}); });
    depth.view().for_each([](float d) { REQUIRE(d == 0.5f); });
}
