// Tests of simd_raster.hpp's vertex lighting: with simd_fragments, Gouraud and flat (provoking vertex) light a SIMD batch of vertices per shader call, bit-identical to one call per vertex (built without FMA contraction).
#include <illum/execution.hpp>
#include <illum/fast_math.hpp>
#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

#include <catch2/catch.hpp>

#include "simd_test_lights.hpp"

#include <cstring>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

using namespace illum;
namespace stdx = std::experimental;

namespace {

using C = rgb_f;
using illum_test::all_lights;
using illum_test::every_light_kind;

const material<C> test_material() { return {C::gray_level(0.2f), C{{0.7f, 0.5f, 0.3f}}, C::gray_level(0.6f), 24.0f}; }

/// `count` triangles with unshared vertices (3 count vertices), facing the camera, with
/// varied normals (one zero normal) so that every vertex gets a different colour.
mesh soup(int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xy(-1.6f, 1.6f), z(-0.5f, 0.5f), unit(-1, 1);
    mesh m;
    for (int t = 0; t < count; ++t) {
        const glm::vec3 corner{xy(rng), xy(rng), z(rng)};
        for (int k = 0; k < 3; ++k) {
            // counter-clockwise: corner, corner + 0.7 x, corner + 0.7 y (depth varied)
            const glm::vec3 offset{k == 1 ? 0.7f : 0.0f, k == 2 ? 0.7f : 0.0f, 0.2f * z(rng)};
            m.positions.push_back(corner + offset);
            const glm::vec3 n{unit(rng), unit(rng), unit(rng) + 1.5f};
            m.normals.push_back(t == 0 && k == 2 ? glm::vec3(0) : glm::normalize(n));
            m.indices.push_back(std::uint32_t(m.positions.size() - 1));
        }
    }
    return m;
}

template <class Interp, class Fragments, class Math = exact_math, class Exec = sequential_execution>
image<C> render(const mesh& m, Exec exec = {}, Math math = {}, cull_mode cull = cull_mode::none,
                glm::vec3 offset = glm::vec3(0.0f), const material<C>& mat = test_material()) {
    const int width = 64, height = 48;
    renderer<C, Interp, blinn_phong, all_lights, keep_hdr, infinite_viewer, Math, perspective_correct, depth_less, Exec,
             Fragments>
        r(every_light_kind(), {}, {}, math, {}, {}, exec);
    r.options().view = {0, 0, width, height};
    r.options().cull = cull;
    image<C> colour(width, height, C{{0.25f, 0.5f, 0.75f}});
    image<float> depth(width, height, 1.0f);
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.0f, 0.0f, -3.0f) + offset);
    const glm::mat4 projection = glm::perspective(glm::radians(60.0f), float(width) / float(height), 0.5f, 10.0f);
    r.draw({colour.view(), depth.view()}, m, mat, model_view, projection);
    return colour;
}

bool same_bits(const image<C>& a, const image<C>& b) {
    return std::memcmp(a.data(), b.data(), sizeof(C) * std::size_t(a.width()) * std::size_t(a.height())) == 0;
}

int changed_pixels(const image<C>& f) {
    int n = 0;
    f.view().for_each([&](const C& c) { n += !(c == C{{0.25f, 0.5f, 0.75f}}); });
    return n;
}

/// Vertex counts around the lane counts (3, 12, 15, 18, 33, 48, 51): tails of every length,
/// with the native batch (sequential and tiled) and, for exact math, fixed batches of 8 and 5
/// lanes (the batch fill does not depend on the math policy; fixed-size renderers are the
/// costliest to compile).
template <class Interp, class Math = exact_math>
void compare_vertex_counts(Math math = {}) {
    for (int triangles : {1, 4, 5, 6, 11, 16, 17}) {
        INFO(triangles << " triangles");
        const mesh m = soup(triangles, 7u + unsigned(triangles));
        const image<C> reference = render<Interp, scalar_fragments>(m, {}, math);
        REQUIRE(changed_pixels(reference) > 20 * triangles);
        CHECK(same_bits(reference, render<Interp, simd_fragments<>>(m, {}, math)));
        if constexpr (std::is_same_v<Math, exact_math>) {
            CHECK(same_bits(reference, render<Interp, simd_fragments<stdx::fixed_size_simd<float, 8>>>(m, {}, math)));
            CHECK(same_bits(reference, render<Interp, simd_fragments<stdx::fixed_size_simd<float, 5>>>(m, {}, math)));
        }
        for (unsigned threads : {2u, 3u})
            CHECK(same_bits(reference, render<Interp, simd_fragments<>>(m, tiled_execution{threads, 16}, math)));
    }
}

} // namespace

TEST_CASE("simd_fragments lights the vertices of Gouraud and provoking-vertex flat shading in batches",
          "[simd_vertex]") {
    using S = shader_for_t<C, all_lights, blinn_phong, infinite_viewer, exact_math>;
    using simd = simd_fragments<>;
    STATIC_REQUIRE(lights_vertices_v<gouraud_shading> && lights_vertices_v<flat_shading<>> &&
                   lights_vertices_v<flat_shading<flat_normal::first_vertex>>);
    STATIC_REQUIRE(!lights_vertices_v<phong_shading> && !lights_vertices_v<flat_shading<flat_normal::face_normal>>);
    STATIC_REQUIRE(detail::batches_vertex_lighting<simd, gouraud_shading, S>);
    STATIC_REQUIRE(detail::batches_vertex_lighting<simd, flat_shading<>, S>);
    STATIC_REQUIRE(detail::batches_vertex_lighting<simd, flat_shading<flat_normal::first_vertex>, S>);
    STATIC_REQUIRE(!detail::batches_vertex_lighting<simd, phong_shading, S>);
    STATIC_REQUIRE(!detail::batches_vertex_lighting<simd, flat_shading<flat_normal::face_normal>, S>);
    STATIC_REQUIRE(!detail::batches_vertex_lighting<scalar_fragments, gouraud_shading, S>);
    // a double shader is not lit by float batches
    using SD = shader_for_t<rgb_d, std::tuple<ambient_light<rgb_d>>, blinn_phong, infinite_viewer, exact_math>;
    STATIC_REQUIRE(!detail::batches_vertex_lighting<simd, gouraud_shading, SD>);
    STATIC_REQUIRE(std::is_same_v<interpolator_varying_t<flat_shading<>, S>, C>);
}

TEST_CASE("batched transform and lighting store each vertex's transform and shader(eye, N), bit for bit; so do "
          "transform_only and light",
          "[simd_vertex]") {
    const auto shader = make_shader(test_material(), every_light_kind());
    using lighting = simd_fragments<stdx::fixed_size_simd<float, 8>>::vertex_lighting;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    const glm::mat4 mv = glm::rotate(glm::translate(glm::mat4(1), glm::vec3(0.3f, -0.2f, -3.0f)), 0.7f,
                                     glm::vec3(0.2f, 1.0f, 0.4f)) *
                         glm::scale(glm::mat4(1), glm::vec3(1.0f, 2.0f, 0.5f));
    const detail::vertex_transform xf{mv, glm::perspective(0.9f, 1.3f, 0.5f, 20.0f),
                                      glm::transpose(glm::inverse(glm::mat3(mv)))};
    glm::vec3 p[8], n[8];
    for (int i = 0; i < 8; ++i) {
        p[i] = {u(rng), u(rng), u(rng)};
        n[i] = {u(rng), u(rng), u(rng) + 1.2f};
    }
    n[2] = glm::vec3(0);           // zero normal: ambient and emission only
    n[5] = glm::vec3(1e-30f, 0, 0); // tiny: safe_normalize's scaled path for the whole batch
    for (const bool with_normals : {true, false})
        for (std::size_t count = 1; count <= 8; ++count) {
            INFO("count " << count << (with_normals ? " with normals" : " without normals"));
            std::vector<std::size_t> order;
            glm::vec3 eye[8]{};
            glm::vec4 clip[8]{};
            C out[8]{};
            lighting::transform_and_light(shader, xf, p, with_normals ? n : nullptr, count,
                                          [&](std::size_t i, const glm::vec3& e, const glm::vec4& c, const C& colour) {
                                              order.push_back(i);
                                              eye[i] = e;
                                              clip[i] = c;
                                              out[i] = colour;
                                          });
            REQUIRE(order.size() == count);
            // the tiled renderer's two steps: transform_only, then light (transform and shader again)
            std::vector<std::size_t> order_transformed, order_lit;
            glm::vec3 eye2[8]{};
            glm::vec4 clip2[8]{};
            C out2[8]{};
            lighting::transform_only(xf, p, count, [&](std::size_t i, const glm::vec3& e, const glm::vec4& c) {
                order_transformed.push_back(i);
                eye2[i] = e;
                clip2[i] = c;
            });
            lighting::light(shader, xf, p, with_normals ? n : nullptr, count, [&](std::size_t i, const C& colour) {
                order_lit.push_back(i);
                out2[i] = colour;
            });
            CHECK(order_transformed == order);
            CHECK(order_lit == order);
            CHECK(std::memcmp(eye2, eye, sizeof eye) == 0);
            CHECK(std::memcmp(clip2, clip, sizeof clip) == 0);
            CHECK(std::memcmp(out2, out, sizeof out) == 0);
            for (std::size_t i = 0; i < count; ++i) {
                CHECK(order[i] == i);
                const auto t = xf.transform<float>(p[i], with_normals ? &n[i] : nullptr);
                const glm::vec4 c(t.clip[0], t.clip[1], t.clip[2], t.clip[3]);
                const C expected = shader(t.eye, t.normal);
                CHECK(std::memcmp(&eye[i], &t.eye, sizeof t.eye) == 0);
                CHECK(std::memcmp(&clip[i], &c, sizeof c) == 0);
                CHECK(std::memcmp(&out[i], &expected, sizeof(C)) == 0);
            }
        }
    const auto t0 = xf.transform<float>(p[0], &n[0]), t1 = xf.transform<float>(p[1], &n[1]);
    CHECK(!(shader(t0.eye, t0.normal) == shader(t1.eye, t1.normal)));
    CHECK(double(glm::length(xf.transform<float>(p[5], &n[5]).normal)) == Approx(1.0).epsilon(1e-6)); // unit
}

TEST_CASE("SIMD vertex lighting renders what scalar vertex lighting renders: Gouraud", "[simd_vertex]") {
    compare_vertex_counts<gouraud_shading>();
    compare_vertex_counts<gouraud_shading>(fast_pow_math{});
}

TEST_CASE("SIMD vertex lighting renders what scalar vertex lighting renders: flat", "[simd_vertex]") {
    compare_vertex_counts<flat_shading<>>();
    compare_vertex_counts<flat_shading<flat_normal::first_vertex>>(fast_pow_math{});
}

TEST_CASE("SIMD vertex lighting on a shared-vertex sphere: Gouraud and flat, sequential and tiled", "[simd_vertex]") {
    const mesh sphere = uv_sphere(1.2f, 9, 14);
    for (const image<C>& reference :
         {render<gouraud_shading, scalar_fragments>(sphere), render<flat_shading<>, scalar_fragments>(sphere)})
        REQUIRE(changed_pixels(reference) > 600);
    CHECK(same_bits(render<gouraud_shading, scalar_fragments>(sphere), render<gouraud_shading, simd_fragments<>>(sphere)));
    CHECK(same_bits(render<flat_shading<>, scalar_fragments>(sphere),
                    render<flat_shading<>, simd_fragments<>>(sphere, tiled_execution{2, 8})));
}

TEST_CASE("tiled SIMD vertex lighting lights only the corners of binned triangles, with every cull mode",
          "[simd_vertex]") {
    // a sphere partly outside the viewport: culled and off-screen triangles' vertices are not lit
    // (draw_tiled's late-vertex hook), those shared with drawn triangles are, every cull mode
    const mesh sphere = uv_sphere(1.2f, 11, 16);
    const glm::vec3 offset(1.3f, -0.4f, 0.0f);
    for (cull_mode cull : {cull_mode::none, cull_mode::back, cull_mode::front, cull_mode::front_and_back}) {
        INFO("cull " << int(cull));
        const image<C> gouraud = render<gouraud_shading, scalar_fragments>(sphere, {}, {}, cull, offset);
        const image<C> flat = render<flat_shading<>, scalar_fragments>(sphere, {}, {}, cull, offset);
        if (cull != cull_mode::front_and_back) REQUIRE(changed_pixels(gouraud) > 300);
        // drawn first each time: a draw that lights every vertex in other colours, so that the
        // heap blocks the next draw's vertices are likely to reuse hold wrong colours, not the
        // reference's (a used vertex left unlit would then show)
        const material<C> decoy(C{{0.9f, 0.1f, 0.4f}}, C{{0.1f, 0.8f, 0.2f}}, C::gray_level(0.1f), 3.0f);
        for (unsigned threads : {1u, 2u, 3u}) {
            INFO("threads " << threads);
            render<gouraud_shading, simd_fragments<>>(sphere, {}, {}, cull, offset, decoy);
            CHECK(same_bits(gouraud, render<gouraud_shading, simd_fragments<>>(sphere, tiled_execution{threads, 16}, {},
                                                                               cull, offset)));
            render<flat_shading<>, simd_fragments<>>(sphere, {}, {}, cull, offset, decoy);
            CHECK(same_bits(flat, render<flat_shading<>, simd_fragments<>>(sphere, tiled_execution{threads, 8}, {}, cull,
                                                                           offset)));
        }
    }
}
