// Random-scene stress test: thousands of seeded random valid scenes (generated and degenerate/huge meshes, transforms, lights, materials, every interpolator and overflow policy) rendered by illum::renderer in float and double, checking guards, NaN/range rules, float-vs-double agreement, and that tiled execution, SIMD fragments and the tiled clearing draw reproduce the sequential scalar frame bit for bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <illum/mesh_generators.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

namespace {

using namespace illum;

// ------------------------------------------------------------------ scene description

struct light_desc {
    int kind = 0; // 0 ambient, 1 directional, 2 point, 3 spot
    glm::vec3 position{0, 0, 1}, direction{0, 0, -1};
    float ia[3]{}, id[3]{}, is[3]{};
    float cutoff = 180, exponent = 0;
    attenuation att{};
};

struct scene_desc {
    mesh geometry;
    glm::mat4 model_view{1.f}, projection{1.f};
    int width = 1, height = 1, guard = 2;
    bool depth = true;
    raster_options options{};
    float ka[3]{}, kd[3]{}, ks[3]{}, ke[3]{}, shininess = 0;
    std::vector<light_desc> lights;
    int interpolator = 0, overflow = 0;
    int tile = 8; // tile edge (pixels) of the tiled re-render
};

struct rng {
    std::mt19937 engine;
    float uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(engine); }
    int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(engine); }
    bool chance(double p) { return std::bernoulli_distribution(p)(engine); }
    glm::vec3 in_box(float h) { return {uniform(-h, h), uniform(-h, h), uniform(-h, h)}; }
    glm::vec3 unit() {
        for (;;) {
            const glm::vec3 v = in_box(1);
            const float l = glm::length(v);
            if (l > 0.1f && l <= 1) return v / l;
        }
    }
};

/// A triangle soup: random, degenerate (repeated vertex, collinear) and huge triangles
/// (coordinates up to 1e7, far beyond the guard band). Vertex normals lie within 60 degrees of
/// one direction, so every convex combination has length >= cos 60 = 1/2 (Phong's
/// renormalisation stays well conditioned and float/double agree).
mesh soup(rng& r) {
    mesh m;
    const glm::vec3 axis = r.unit();
    const int triangles = r.integer(1, 12);
    for (int t = 0; t < triangles; ++t) {
        const float scale = r.chance(0.15) ? std::pow(10.f, r.uniform(3, 7)) : 1.5f;
        glm::vec3 a = r.in_box(scale), b = r.in_box(scale), c = r.in_box(scale);
        switch (r.integer(0, 5)) {
        case 0: c = a; break;                                  // two coincident vertices
        case 1: c = a + r.uniform(-2, 2) * (b - a); break;     // collinear
        case 2: b = a; c = a; break;                           // a point
        default: break;
        }
        for (const glm::vec3& p : {a, b, c}) {
            m.positions.push_back(p);
            glm::vec3 n;
            do n = r.unit(); while (glm::dot(n, axis) < 0.5f);
            m.normals.push_back(n);
            m.indices.push_back(std::uint32_t(m.indices.size()));
        }
    }
    return m;
}

mesh random_mesh(rng& r) {
    switch (r.integer(0, 6)) {
    case 0: return icosphere(r.uniform(0.3f, 1.5f), std::uint32_t(r.integer(0, 1)));
    case 1: return uv_sphere(r.uniform(0.3f, 1.5f), std::uint32_t(r.integer(2, 8)), std::uint32_t(r.integer(3, 10)));
    case 2: return cube(r.uniform(0.2f, 1.2f));
    case 3: return torus(1.f, r.uniform(0.1f, 0.9f), std::uint32_t(r.integer(3, 10)), std::uint32_t(r.integer(3, 8)));
    case 4: return plane_grid(r.uniform(0.5f, 4), r.uniform(0.5f, 4), std::uint32_t(r.integer(1, 4)),
                              std::uint32_t(r.integer(1, 4)), grid_plane::xy);
    default: return soup(r);
    }
}

void colour3(rng& r, float (&c)[3], float top) {
    for (float& v : c) v = r.uniform(0, top);
}

scene_desc random_scene(rng& r) {
    scene_desc s;
    s.geometry = random_mesh(r);
    const glm::vec3 axis = r.unit();
    glm::mat4 mv = glm::translate(glm::mat4(1.f), glm::vec3(r.uniform(-1, 1), r.uniform(-1, 1), -r.uniform(2, 8)));
    mv = glm::rotate(mv, r.uniform(-3.14159f, 3.14159f), axis);
    const float base = r.uniform(0.2f, 2.f);
    mv = glm::scale(mv, r.chance(0.3) ? glm::vec3(base, base * r.uniform(0.3f, 3), base * r.uniform(0.3f, 3))
                                      : glm::vec3(base));
    s.model_view = mv;

    const int size_kind = r.integer(0, 9);
    s.width = size_kind == 0 ? 1 : r.integer(1, 64);
    s.height = size_kind == 0 ? 1 : r.integer(1, 64);
    s.guard = r.integer(1, 3);
    s.depth = r.chance(0.7);
    if (r.chance(0.75)) {
        const float n = r.uniform(0.05f, 1.f);
        s.projection = glm::perspective(r.uniform(0.3f, 2.5f), float(s.width) / float(s.height), n, n + r.uniform(1, 100));
    } else {
        const float h = r.uniform(0.5f, 4);
        s.projection = glm::ortho(-h, h, -h, h, r.uniform(0.f, 1.f), r.uniform(5.f, 20.f));
    }
    s.options.view = r.chance(0.8) ? viewport{0, 0, s.width, s.height}
                                   : viewport{r.integer(-8, 8), r.integer(-8, 8), r.integer(0, 50), r.integer(0, 50)};
    s.options.cull = static_cast<cull_mode>(r.integer(0, 3));
    s.options.front_face = r.chance(0.5) ? winding::ccw : winding::cw;
    s.options.rule = r.chance(0.5) ? edge_rule::top_left : edge_rule::bottom_left;
    s.options.subpixel_bits = r.integer(1, 8);

    colour3(r, s.ka, 1);
    colour3(r, s.kd, 1);
    colour3(r, s.ks, 1);
    colour3(r, s.ke, r.chance(0.3) ? 0.3f : 0.f);
    s.shininess = r.chance(0.2) ? 0.f : r.uniform(0, 128);

    const int count = r.integer(0, 5);
    for (int i = 0; i < count; ++i) {
        light_desc l;
        l.kind = r.integer(0, 3);
        colour3(r, l.ia, 0.3f);
        colour3(r, l.id, 1);
        colour3(r, l.is, 1);
        l.position = r.in_box(6);
        l.direction = r.unit();
        if (l.kind >= 2) l.att = attenuation(r.uniform(1, 2), r.chance(0.5) ? r.uniform(0, 1) : 0.f,
                                             r.chance(0.5) ? r.uniform(0, 1) : 0.f);
        l.cutoff = r.chance(0.3) ? 180.f : r.uniform(5, 90);
        l.exponent = r.chance(0.3) ? 0.f : r.uniform(0, 64);
        s.lights.push_back(l);
    }
    s.interpolator = r.integer(0, 2);
    s.overflow = r.integer(0, 2);
    s.tile = r.integer(1, 48);
    return s;
}

// ------------------------------------------------------------------ rendering and checks

template <Colour C>
C rgb_of(const float (&c)[3]) {
    C out = C::zero();
    for (std::size_t i = 0; i < 3; ++i) out[i] = typename C::value_type(c[i]);
    return out;
}

template <Colour C>
struct light_lists {
    std::vector<ambient_light<C>> ambient;
    std::vector<directional_light<C>> directional;
    std::vector<point_light<C>> point;
    std::vector<spot_light<C>> spot;
    explicit light_lists(const scene_desc& s) {
        for (const light_desc& l : s.lights) {
            const C ia = rgb_of<C>(l.ia), id = rgb_of<C>(l.id), is = rgb_of<C>(l.is);
            switch (l.kind) {
            case 0: ambient.emplace_back(ia); break;
            case 1: directional.emplace_back(l.position, ia, id, is); break;
            case 2: point.emplace_back(l.position, ia, id, is, l.att); break;
            default: spot.emplace_back(l.position, l.direction, l.cutoff, l.exponent, ia, id, is, l.att); break;
            }
        }
    }
};

/// A rendered frame: the whole guarded buffer, which pixels the draw wrote, the resolved colours.
template <Colour C>
struct frame {
    int width = 0, height = 0, guard = 0, stride = 0;
    std::vector<C> colour;
    std::vector<float> depth;
    std::vector<bool> covered;
    std::size_t index(int x, int y) const { return std::size_t(y + guard) * std::size_t(stride) + std::size_t(x + guard); }
    bool inside(std::size_t i) const {
        const int x = int(i % std::size_t(stride)) - guard, y = int(i / std::size_t(stride)) - guard;
        return x >= 0 && x < width && y >= 0 && y < height;
    }
};

template <Colour C>
C guard_colour() { return C::gray_level(typename C::value_type(-5.5)); }
template <Colour C>
C unwritten_colour() { return C::gray_level(typename C::value_type(-1)); }
constexpr float guard_depth = -2.5f;

/// Render with renderer::draw, or (Clearing) with the clearing draw over a target that holds
/// stale values, its clear values the ones the plain render starts from: the frames must match.
template <Colour C, class Interp, class Overflow, class Exec, class Fragments, bool Clearing = false>
frame<C> render(const scene_desc& s) {
    const light_lists<C> lists(s);
    const auto lights = std::tuple{std::span(lists.ambient), std::span(lists.directional), std::span(lists.point),
                                   std::span(lists.spot)};
    using lights_type = std::remove_const_t<decltype(lights)>;
    Exec exec{};
    if constexpr (std::is_same_v<Exec, tiled_execution>) exec = tiled_execution{2, s.tile};
    renderer<C, Interp, blinn_phong, lights_type, Overflow, infinite_viewer, exact_math, perspective_correct, depth_less,
             Exec, Fragments>
        r(lights, blinn_phong{}, infinite_viewer{}, exact_math{}, Overflow{}, Interp{}, exec);
    r.options() = s.options;

    frame<C> f;
    f.width = s.width;
    f.height = s.height;
    f.guard = s.guard;
    f.stride = s.width + 2 * s.guard;
    const std::size_t total = std::size_t(f.stride) * std::size_t(s.height + 2 * s.guard);
    f.colour.assign(total, guard_colour<C>());
    f.depth.assign(total, guard_depth);
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            f.colour[f.index(x, y)] = Clearing ? C::gray_level(typename C::value_type(7)) : unwritten_colour<C>();
            f.depth[f.index(x, y)] = Clearing && s.depth ? 0.25f : 1.f; // no depth view: not cleared
        }
    const render_target<C> target{
        image_view<C>(f.colour.data() + f.index(0, 0), s.width, s.height, f.stride),
        s.depth ? image_view<float>(f.depth.data() + f.index(0, 0), s.width, s.height, f.stride) : image_view<float>()};
    const material<C> mat(rgb_of<C>(s.ka), rgb_of<C>(s.kd), rgb_of<C>(s.ks), typename C::value_type(s.shininess),
                          rgb_of<C>(s.ke));
    if constexpr (Clearing)
        r.draw(target, s.geometry, mat, s.model_view, s.projection, clear_values<C>{unwritten_colour<C>(), 1.f});
    else
        r.draw(target, s.geometry, mat, s.model_view, s.projection);
    f.covered.assign(total, false);
    const C marker = unwritten_colour<C>();
    for (std::size_t i = 0; i < total; ++i)
        f.covered[i] = f.inside(i) && std::memcmp(&f.colour[i], &marker, sizeof(C)) != 0;
    r.resolve(target);
    return f;
}

/// Renders `s` with its interpolator and overflow policy, executed by Exec with Fragments.
/// SIMD fragments are compared on the Phong scenes only (the colour-varying batches are
/// simd_raster_test's), so for them only phong_shading is instantiated: the caller checks
/// s.interpolator == 2.
template <Colour C, class Exec = sequential_execution, class Fragments = scalar_fragments, bool Clearing = false>
frame<C> render_any(const scene_desc& s) {
    const auto by_overflow = [&]<class Interp>() {
        switch (s.overflow) {
        case 0: return render<C, Interp, clamp_overflow, Exec, Fragments, Clearing>(s);
        case 1: return render<C, Interp, keep_hdr, Exec, Fragments, Clearing>(s);
        default: return render<C, Interp, divide_by_peak, Exec, Fragments, Clearing>(s);
        }
    };
    if constexpr (!std::is_same_v<Fragments, scalar_fragments>) {
        return by_overflow.template operator()<phong_shading>();
    } else {
        switch (s.interpolator) {
        case 0: return by_overflow.template operator()<flat_shading<>>();
        case 1: return by_overflow.template operator()<gouraud_shading>();
        default: return by_overflow.template operator()<phong_shading>();
        }
    }
}

/// The properties every frame must have; returns "" or the first rule broken.
/// Guards: colour and depth outside the view unchanged. Written pixels: no NaN / Inf; clamp and
/// divide_by_peak in [0, 1]; keep_hdr >= 0 (and finite: every light here is bounded). Depth of
/// written pixels in [0, 1].
template <Colour C>
std::string frame_violation(const frame<C>& f, int overflow) {
    using T = typename C::value_type;
    const C g = guard_colour<C>();
    for (std::size_t i = 0; i < f.colour.size(); ++i) {
        if (!f.inside(i)) {
            if (std::memcmp(&f.colour[i], &g, sizeof(C)) != 0) return "guard colour pixel written at " + std::to_string(i);
            if (f.depth[i] != guard_depth) return "guard depth pixel written at " + std::to_string(i);
            continue;
        }
        if (!(f.depth[i] >= 0.f && f.depth[i] <= 1.f)) return "depth outside [0,1] at " + std::to_string(i);
        if (!f.covered[i]) continue;
        for (std::size_t k = 0; k < C::channels; ++k) {
            const T v = f.colour[i][k];
            if (!std::isfinite(v)) return "non-finite pixel at " + std::to_string(i);
            if (v < T(0)) return "negative pixel at " + std::to_string(i);
            if (overflow != 1 && v > T(1)) return "pixel above 1 at " + std::to_string(i);
        }
    }
    return {};
}

/// True when two frames hold the same bits everywhere (guards included) and the same coverage.
template <Colour C>
bool same_frame(const frame<C>& a, const frame<C>& b) {
    return a.covered == b.covered && a.colour.size() == b.colour.size() &&
           std::memcmp(a.colour.data(), b.colour.data(), a.colour.size() * sizeof(C)) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0;
}

} // namespace

TEST_CASE("stress: the frame checker detects guard writes, NaN and out-of-range pixels", "[stress]") {
    // The oracle must be able to fail: plant each defect in a frame that passes.
    frame<rgb_f> f;
    f.width = 2;
    f.height = 1;
    f.guard = 1;
    f.stride = 4;
    f.colour.assign(12, guard_colour<rgb_f>());
    f.depth.assign(12, guard_depth);
    f.covered.assign(12, false);
    for (int x = 0; x < 2; ++x) {
        f.colour[f.index(x, 0)] = rgb_f::gray_level(0.5f);
        f.depth[f.index(x, 0)] = 0.5f;
        f.covered[f.index(x, 0)] = true;
    }
    CHECK(frame_violation(f, 0).empty());
    auto broken = f;
    broken.colour[0] = rgb_f::zero();
    CHECK(frame_violation(broken, 0).find("guard colour") != std::string::npos);
    broken = f;
    broken.colour[f.index(1, 0)][2] = std::nanf("");
    CHECK(frame_violation(broken, 0).find("non-finite") != std::string::npos);
    broken = f;
    broken.colour[f.index(0, 0)][0] = 1.5f;
    CHECK(frame_violation(broken, 0).find("above 1") != std::string::npos);
    CHECK(frame_violation(broken, 1).empty()); // keep_hdr allows > 1
    broken = f;
    broken.depth[f.index(0, 0)] = 2.f;
    CHECK(frame_violation(broken, 0).find("depth") != std::string::npos);
    // the bit-for-bit comparison sees one ulp of colour or depth and one coverage flag
    CHECK(same_frame(f, f));
    broken = f;
    broken.colour[f.index(1, 0)][1] = std::nextafter(0.5f, 1.f);
    CHECK_FALSE(same_frame(f, broken));
    broken = f;
    broken.depth[f.index(0, 0)] = std::nextafter(0.5f, 0.f);
    CHECK_FALSE(same_frame(f, broken));
    broken = f;
    broken.covered[f.index(0, 0)] = false;
    CHECK_FALSE(same_frame(f, broken));
}

// Float vs double tolerance. Both renders use the same float geometry (positions, matrices,
// snapping, edge functions, depth and barycentric weights are float in both), so coverage and
// depth must be IDENTICAL; only the shading arithmetic differs. Per light the float shader
// makes O(50) roundings of unit-sized values (u = 2^-24 = 6e-8), i.e. <= ~3e-6 relative in
// each direction and dot product; the powers (N.H)^n with n <= 128 and the spot factor
// (cos)^e with e <= 64 amplify a relative error d of their base to n*d <= 128 * 3e-6 = 4e-4.
// Each term is <= 1 * 1 (k, I <= 1, attenuation <= 1/k0 <= 1), at most 5 lights + ambient +
// emission: |float - double| <= 5 * 2 * 4e-4 + 1e-5 ~ 4e-3 absolute on values <= ~12; clamp is
// 1-Lipschitz and divide_by_peak (c / top, top > 1) at most doubles it. We allow 8e-3 * max(1, |v|).
// Discontinuities of the equation (specular switched off at N.L = 0, the spot cutoff cone, the
// depth test is identical) can flip a pixel whose centre lies within ~1e-6 of the boundary;
// such pixels are counted as outliers: at most 1 per frame and 1e-4 of all compared pixels.
TEST_CASE("stress: thousands of random scenes in float and double", "[stress]") {
    constexpr int scenes = 6000;
    constexpr double tolerance = 8e-3;
    rng r{std::mt19937(20261213u)};
    std::size_t compared = 0, outliers = 0, frames_with_pixels = 0, coverage_mismatches = 0, simd_compared = 0;
    double worst = 0;
    std::string first_problem;
    for (int i = 0; i < scenes; ++i) {
        const scene_desc s = random_scene(r);
        const frame<rgb_f> f = render_any<rgb_f>(s);
        const frame<rgb<double>> d = render_any<rgb<double>>(s);
        std::string problem = frame_violation(f, s.overflow);
        if (problem.empty()) problem = frame_violation(d, s.overflow);
        // Tiled execution (2 threads, the scene's tile size) and, for Phong, SIMD fragments must
        // reproduce the sequential scalar float frame exactly (this test is built without FMA
        // contraction, where simd_fragments' lanes perform the scalar path's IEEE operations).
        if (problem.empty() && !same_frame(f, render_any<rgb_f, tiled_execution>(s))) problem = "tiled frame differs";
        // the clearing draw (tiles cleared, drawn and streamed out by the workers) over stale pixels
        if (problem.empty() && !same_frame(f, render_any<rgb_f, tiled_execution, scalar_fragments, true>(s)))
            problem = "tiled clearing-draw frame differs";
        if (problem.empty() && s.interpolator == 2) {
            ++simd_compared;
            if (!same_frame(f, render_any<rgb_f, sequential_execution, simd_fragments<>>(s))) problem = "simd frame differs";
            if (problem.empty() && !same_frame(f, render_any<rgb_f, tiled_execution, simd_fragments<>, true>(s)))
                problem = "simd tiled clearing-draw frame differs";
        }
        if (!problem.empty() && first_problem.empty()) first_problem = "scene " + std::to_string(i) + ": " + problem;
        std::size_t frame_outliers = 0, frame_pixels = 0;
        for (std::size_t p = 0; p < f.colour.size(); ++p) {
            if (f.covered[p] != d.covered[p] || f.depth[p] != d.depth[p]) {
                ++coverage_mismatches;
                if (first_problem.empty()) first_problem = "scene " + std::to_string(i) + ": coverage/depth differ";
                continue;
            }
            if (!f.covered[p]) continue;
            ++frame_pixels;
            double diff = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const double a = double(f.colour[p][k]), b = d.colour[p][k];
                diff = std::max(diff, std::abs(a - b) / std::max(1.0, std::abs(b)));
            }
            if (diff > tolerance) ++frame_outliers;
            else worst = std::max(worst, diff);
        }
        compared += frame_pixels;
        frames_with_pixels += frame_pixels > 0;
        outliers += frame_outliers;
        if (frame_outliers > 1 && first_problem.empty())
            first_problem = "scene " + std::to_string(i) + ": " + std::to_string(frame_outliers) + " pixels beyond tolerance";
    }
    INFO("compared " << compared << " pixels in " << frames_with_pixels << " frames; worst in-tolerance difference "
                     << worst << "; outliers " << outliers);
    CHECK(first_problem == "");
    CHECK(coverage_mismatches == 0);
    CHECK(double(outliers) <= 1e-4 * double(compared));
    // The scenes must actually exercise the rasterizer: most frames draw something.
    CHECK(frames_with_pixels > std::size_t(scenes) / 4);
    CHECK(compared > 500000);
    CHECK(simd_compared > std::size_t(scenes) / 4); // a third of the scenes are Phong
    WARN("compared " << compared << " pixels in " << frames_with_pixels << " frames; worst relative difference "
                     << worst << "; outliers " << outliers);
}
