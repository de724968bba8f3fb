// Tests of interpolate.hpp: flat, Gouraud and Phong shading policies, and a user-written interpolator.
#include <illum/interpolate.hpp>
#include <illum/illumination.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>

#include <glm/geometric.hpp>

using namespace illum;

namespace {

/// exact_math without renormalisation of interpolated normals.
struct raw_math {
    static constexpr bool renormalize = false;
    template <class S>
    static S pow(S x, S n) noexcept { return std::pow(x, n); }
    template <class S>
    static S rsqrt(S x) noexcept { return S(1) / std::sqrt(x); }
};

template <class T>
auto lights_for() {
    using C = rgb<T>;
    return std::tuple{ambient_light<C>{C::gray_level(T(0.25))},
                      directional_light<C>{{0.3f, 0.4f, 1.0f}, C::gray_level(T(0.8))},
                      point_light<C>{{1.0f, 2.0f, 3.0f}, C::gray_level(T(0.6))}};
}

template <class T>
material<rgb<T>> test_material() {
    return material<rgb<T>>(rgb<T>{{T(0.2), T(0.3), T(0.4)}}, rgb<T>{{T(0.6), T(0.5), T(0.4)}},
                            rgb<T>{{T(0.5), T(0.5), T(0.5)}}, T(16));
}

/// A user-written interpolator: "cel" shading. Normals and positions are interpolated as in
/// Phong shading; the per-pixel colour is quantised to quarter steps (floor(4 I) / 4).
struct cel_shading {
    template <class Shader>
    using varying = surface_point<typename Shader::value_type>;
    template <class Shader>
    varying<Shader> vertex(const Shader&, const eye_vertex& v) const {
        using T = typename Shader::value_type;
        return {glm::vec<3, T>(v.position), glm::vec<3, T>(v.normal)};
    }
    template <class Shader>
    int triangle(const Shader&, const primitive<varying<Shader>>&, const glm::vec3&) const { return 4; }
    template <class Shader>
    typename Shader::colour_type fragment(const Shader& shader, int levels, const varying<Shader>& p) const {
        using T = typename Shader::value_type;
        auto c = shader(p.position, safe_normalize(p.normal, shader.math()));
        for (std::size_t i = 0; i < Shader::colour_type::channels; ++i) c[i] = std::floor(c[i] * T(levels)) / T(levels);
        return c;
    }
};

struct not_an_interpolator {};
struct missing_fragment {
    template <class Shader>
    using varying = typename Shader::colour_type;
    template <class Shader>
    varying<Shader> vertex(const Shader& s, const eye_vertex& v) const { return s(v.position, v.normal); }
    template <class Shader>
    int triangle(const Shader&, const primitive<varying<Shader>>&, const glm::vec3&) const { return 0; }
};

using float_shader = decltype(make_shader(test_material<float>(), lights_for<float>()));
static_assert(Interpolator<gouraud_shading, float_shader>);
static_assert(Interpolator<phong_shading, float_shader>);
static_assert(Interpolator<flat_shading<>, float_shader>);
static_assert(Interpolator<flat_shading<flat_normal::face_normal>, float_shader>);
static_assert(Interpolator<cel_shading, float_shader>);
static_assert(!Interpolator<not_an_interpolator, float_shader>);
static_assert(!Interpolator<missing_fragment, float_shader>);
static_assert(!Interpolator<gouraud_shading, int>);
static_assert(provoking_slot_v<flat_shading<>> == 2 && provoking_slot_v<flat_shading<flat_normal::first_vertex>> == 0);
static_assert(provoking_slot_v<gouraud_shading> == 2 && !uses_vertex_normals_v<flat_shading<flat_normal::face_normal>>);
// only flat shading with the face normal reads the face normal (the renderer skips it for the
// others); an interpolator that does not say is given it
struct silent_interpolator {};
static_assert(uses_face_normal_v<flat_shading<flat_normal::face_normal>> && !uses_face_normal_v<flat_shading<>> &&
              !uses_face_normal_v<flat_shading<flat_normal::first_vertex>> && !uses_face_normal_v<gouraud_shading> &&
              !uses_face_normal_v<phong_shading> && uses_face_normal_v<silent_interpolator>);
static_assert(lights_vertices_v<gouraud_shading> && lights_vertices_v<flat_shading<>> &&
              !lights_vertices_v<flat_shading<flat_normal::face_normal>> && !lights_vertices_v<phong_shading> &&
              !lights_vertices_v<silent_interpolator>);

} // namespace

TEMPLATE_TEST_CASE("Gouraud: vertex() is the equation at the vertex and fragment() the interpolated colour",
                   "[interpolate][gouraud]", float, double) {
    using T = TestType;
    const auto shader = make_shader(test_material<T>(), lights_for<T>());
    const eye_vertex v{{0.5f, -0.25f, -2.0f}, glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f))};
    const gouraud_shading g;
    const rgb<T> at_vertex = g.vertex(shader, v);
    CHECK(at_vertex == shader(glm::vec<3, T>(v.position), glm::vec<3, T>(v.normal)));
    const rgb<T> other{{T(0.1), T(0.2), T(0.3)}};
    CHECK(g.fragment(shader, no_triangle_state{}, other) == other);
}

TEMPLATE_TEST_CASE("flat: one evaluation at the provoking vertex or at the centroid with the face normal",
                   "[interpolate][flat]", float, double) {
    using T = TestType;
    using V = glm::vec<3, T>;
    const auto shader = make_shader(test_material<T>(), lights_for<T>());
    using S = decltype(shader);
    const eye_vertex e[3] = {{{0, 0, -2}, glm::normalize(glm::vec3(-1, 0, 1))},
                             {{1, 0, -2}, glm::normalize(glm::vec3(1, 0, 1))},
                             {{0, 1, -3}, glm::normalize(glm::vec3(0, 1, 1))}};
    const glm::vec3 face = glm::normalize(glm::cross(e[1].position - e[0].position, e[2].position - e[0].position));

    const auto run = [&](auto policy) {
        using I = decltype(policy);
        interpolator_varying_t<I, S> vary[3];
        for (int i = 0; i < 3; ++i) vary[i] = policy.vertex(shader, e[i]);
        const primitive<interpolator_varying_t<I, S>> prim{{&vary[0], &vary[1], &vary[2]}, 2, true};
        const rgb<T> state = policy.triangle(shader, prim, face);
        // fragment ignores the interpolated varying: constant over the triangle
        const interpolator_varying_t<I, S> anywhere = vary[0] * 0.2f + vary[1] * 0.3f + vary[2] * 0.5f;
        CHECK(policy.fragment(shader, state, anywhere) == state);
        CHECK(policy.fragment(shader, state, vary[1]) == state);
        return state;
    };
    CHECK(run(flat_shading<>{}) == shader(V(e[2].position), V(e[2].normal)));
    CHECK(run(flat_shading<flat_normal::first_vertex>{}) == shader(V(e[0].position), V(e[0].normal)));
    const V centroid = (V(e[0].position) + V(e[1].position) + V(e[2].position)) / T(3);
    const rgb<T> at_centroid = run(flat_shading<flat_normal::face_normal>{});
    const rgb<T> expected = shader(centroid, V(face));
    for (std::size_t i = 0; i < 3; ++i) CHECK(double(at_centroid[i]) == Approx(double(expected[i])).epsilon(1e-6));
    // and the three modes differ here (the vertex normals are not the face normal)
    CHECK(!(run(flat_shading<>{}) == run(flat_shading<flat_normal::first_vertex>{})));
}

TEMPLATE_TEST_CASE("Phong: the interpolated normal is renormalised per pixel unless the math policy says not",
                   "[interpolate][phong]", float, double) {
    using T = TestType;
    using V = glm::vec<3, T>;
    const phong_shading p;
    const V position{T(0.1), T(0.2), T(-2)};
    const V unit = glm::normalize(V(T(0.3), T(0.2), T(1)));
    const surface_point<T> interpolated{position, unit * T(0.5)}; // e.g. the mid-point of two normals

    const auto shader = make_shader(test_material<T>(), lights_for<T>());
    const rgb<T> got = p.fragment(shader, no_triangle_state{}, interpolated);
    const rgb<T> want = shader(position, unit);
    for (std::size_t i = 0; i < 3; ++i) CHECK(double(got[i]) == Approx(double(want[i])).epsilon(1e-6));

    // without renormalisation a half-length normal halves N.L: Lambert with one light at
    // infinity gives k_a I_a + k_d I_d (N.L) / 2
    const auto lights = std::tuple{directional_light<rgb<T>>{{0, 0, 1}, rgb<T>::gray_level(1)}};
    const auto raw = make_shader(material<rgb<T>>::coefficients(0, 1, 0, 0), lights, lambert{}, infinite_viewer{}, raw_math{});
    const rgb<T> half = p.fragment(raw, no_triangle_state{}, interpolated);
    CHECK(double(half[0]) == Approx(0.5 * double(unit.z)).epsilon(1e-6));
    const auto renorm = make_shader(material<rgb<T>>::coefficients(0, 1, 0, 0), lights, lambert{});
    CHECK(double(p.fragment(renorm, no_triangle_state{}, interpolated)[0]) == Approx(double(unit.z)).epsilon(1e-6));
}

TEST_CASE("Phong: a zero interpolated normal leaves only ambient and emission", "[interpolate][phong]") {
    const auto shader = make_shader(test_material<float>(), lights_for<float>());
    const surface_point<float> zero{{0, 0, -1}, {0, 0, 0}};
    const rgb_f got = phong_shading{}.fragment(shader, no_triangle_state{}, zero);
    // N = 0: no N.L, no specular (f_i = 0); the point light has no ambient part, so I is the
    // constant term e + k_a I_a = 0 + (0.2, 0.3, 0.4) * 0.25
    const rgb_f expected{{0.2f * 0.25f, 0.3f * 0.25f, 0.4f * 0.25f}};
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(std::isfinite(got[i]));
        CHECK(got[i] == Approx(expected[i]).epsilon(1e-6));
    }
}

TEST_CASE("surface_point interpolates component-wise", "[interpolate]") {
    const surface_point<float> a{{1, 2, 3}, {0, 0, 1}}, b{{3, 6, 9}, {1, 0, 0}};
    const surface_point<float> mid = a * 0.5f + b * 0.5f;
    CHECK(mid.position == glm::vec3(2, 4, 6));
    CHECK(mid.normal == glm::vec3(0.5f, 0, 0.5f));
}

TEST_CASE("a user-written interpolator runs through the rasterizer", "[interpolate][user]") {
    // cel shading of a triangle facing the single light at infinity: N.L = 1 everywhere with
    // k_d = 0.6, I = 0.6 -> floor(4 * 0.6) / 4 = 0.5 on every covered pixel.
    const auto lights = std::tuple{directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}};
    const auto shader = make_shader(material<rgb_f>::coefficients(0, 0.6f, 0, 0), lights, lambert{});
    const cel_shading cel;
    using S = decltype(shader);
    const interpolator_program<cel_shading, S> program{&cel, &shader, {0, 0, 1}};
    const eye_vertex e[3] = {{{-1, -1, -1}, {0, 0, 1}}, {{1, -1, -1}, {0, 0, 1}}, {{-1, 1, -1}, {0, 0, 1}}};
    clip_vertex<surface_point<float>> v[3];
    for (int i = 0; i < 3; ++i) v[i] = {{e[i].position.x, e[i].position.y, 0, 1}, cel.vertex(shader, e[i])};
    image<rgb_f> img(8, 8, rgb_f::splat(-1));
    raster_options o;
    o.view = {0, 0, 8, 8};
    draw_triangle(program, o, v[0], v[1], v[2], 2, render_target<rgb_f>{img.view(), {}});
    int covered = 0;
    img.view().for_each([&](const rgb_f& c) {
        if (c[0] == -1.0f) return;
        ++covered;
        CHECK(c == rgb_f::splat(0.5f));
    });
    CHECK(covered == 28);
}
