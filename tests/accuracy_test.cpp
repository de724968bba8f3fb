// Accuracy harness tests (bench/peer.hpp): the metrics and reference themselves, and illum's
// renderer against the exact reference (true sphere, per-pixel Blinn-Phong in double) with
// error bounds derived from the tessellation and the documented math-policy errors.
#include "peer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

namespace {

constexpr int width = 320, height = 240;

// Pixels whose reference normal faces the viewer with N.V >= 0.5 (|tan(angle)| <= sqrt 3):
// the region where the tessellation bound below holds (it grows with tan of the view angle).
illum::image<std::uint8_t> facing_region(const peer::scene& s, double min_n_dot_v = 0.5) {
    illum::image<std::uint8_t> out(width, height, 0);
    const illum::sphere ball{s.centre(), s.radius()};
    const illum::pinhole_camera camera{s.fovy_radians()};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::dvec3 dir = camera.ray_direction(x, y, width, height);
            if (const auto t = ball.hit(glm::dvec3(0), dir))
                out(x, y) = ball.normal_at(*t * dir).z >= min_n_dot_v ? 1 : 0;
        }
    return out;
}

// Largest angle (radians, seen from the centre) spanned by one triangle of the UV sphere: the
// quad diagonal at the equator, hypot(pi / stacks, 2 pi / slices).
double facet_angle(const peer::tessellation& t) {
    return std::hypot(std::numbers::pi / t.stacks, 2 * std::numbers::pi / t.slices);
}

// Bound on the angle between the normal a Phong-shaded pixel uses and the true normal at the
// same pixel. On a UV sphere of unit radius the vertex normals ARE the vertex positions, so
// normalize(sum b_i N_i) is exactly the true normal at the radial projection of the facet point
// the ray hits (perspective-correct barycentrics b_i). What remains is where the ray meets the
// facet instead of the sphere: at most the sagitta 1 - cos(facet/2) deeper along the ray, i.e.
// (1 - cos(facet/2)) tan(view angle) sideways seen from the centre; tan <= sqrt 3 in
// facing_region. Factor 1.5 for the first-order approximations (and float rounding, < 1e-6).
double phong_normal_error(const peer::tessellation& t) {
    return 1.5 * (1 - std::cos(facet_angle(t) / 2)) * std::sqrt(3.0);
}

// Lipschitz constant of one channel's intensity in the normal's angle, for the scene's
// lights (directional, N.L and N.H change by at most the angle): sum_i k_d I_i + n k_s I_i
// (d/dtheta of (N.H)^n is at most n). Largest over the channels.
double intensity_slope(const peer::scene& s) {
    double k = 0;
    for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (const auto& l : s.light_list()) sum += s.diffuse_k()[c] * l.intensity[c] + s.shininess * s.specular_k()[c] * l.intensity[c];
        k = std::max(k, sum);
    }
    return k;
}

// Same for the second derivative (Gouraud's linear interpolation error): |d2/dtheta2 cos| <= 1,
// |d2/dtheta2 cos^n| <= n^2.
double intensity_curvature(const peer::scene& s) {
    double k = 0;
    for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (const auto& l : s.light_list())
            sum += s.diffuse_k()[c] * l.intensity[c] + s.shininess * s.shininess * s.specular_k()[c] * l.intensity[c];
        k = std::max(k, sum);
    }
    return k;
}

template <class Config>
peer::frame render(const peer::scene& s, const peer::tessellation& t) {
    const illum::mesh m = peer::world_mesh(s, t);
    peer::illum_scene_renderer<Config> r(s, width, height, true);
    r.frame(m);
    return r.result();
}

bool all_finite(const peer::frame& f) {
    for (int y = 0; y < f.hdr.height(); ++y)
        for (int x = 0; x < f.hdr.width(); ++x)
            for (std::size_t c = 0; c < 3; ++c)
                if (!std::isfinite(f.hdr(x, y)[c])) return false;
    return true;
}

using phong_float = peer::illum_config<illum::phong_shading, float, illum::exact_math>;
using phong_double = peer::illum_config<illum::phong_shading, double, illum::exact_math>;

} // namespace

TEST_CASE("compare: a frame against itself has zero error", "[accuracy][metrics]") {
    peer::scene s;
    const peer::frame ref = peer::reference(s, width, height);
    const peer::error_stats e = peer::compare(ref, ref);
    CHECK(e.compared > 0);
    CHECK(e.reference_only == 0);
    CHECK(e.test_only == 0);
    CHECK(e.max_abs_8bit == 0);
    CHECK(e.rmse_8bit == 0);
    CHECK(e.psnr_8bit == 999);
    CHECK(e.differing == 0);
    CHECK(e.max_abs_hdr == 0);
}

TEST_CASE("compare: one level off everywhere gives RMSE 1 and PSNR 20 log10 255", "[accuracy][metrics]") {
    peer::scene s;
    const peer::frame ref = peer::reference(s, width, height);
    peer::frame shifted = ref;
    std::size_t covered = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            auto& p = shifted.ldr(x, y);
            // +1 where possible, -1 at 255: |difference| is exactly 1 on every channel
            p.r = p.r < 255 ? p.r + 1 : 254;
            p.g = p.g < 255 ? p.g + 1 : 254;
            p.b = p.b < 255 ? p.b + 1 : 254;
            for (std::size_t c = 0; c < 3; ++c) shifted.hdr(x, y)[c] += 0.25;
            covered += ref.coverage(x, y);
        }
    const peer::error_stats e = peer::compare(ref, shifted);
    CHECK(e.compared == covered);
    CHECK(e.max_abs_8bit == 1);
    CHECK(e.rmse_8bit == Approx(1).epsilon(1e-12));
    CHECK(e.psnr_8bit == Approx(20 * std::log10(255.0)).epsilon(1e-12));
    CHECK(e.differing == 1);
    CHECK(e.max_abs_hdr == Approx(0.25).epsilon(1e-12));
    CHECK(e.rmse_hdr == Approx(0.25).epsilon(1e-12));
    CHECK(e.psnr_hdr == Approx(20 * std::log10(4.0)).epsilon(1e-12));
}

TEST_CASE("compare: coverage mismatches are counted, not compared", "[accuracy][metrics]") {
    peer::scene s;
    const peer::frame ref = peer::reference(s, width, height);
    peer::frame other = ref;
    other.coverage(width / 2, height / 2) = 0; // the centre is covered by the sphere
    other.coverage(0, 0) = 1;                  // the corner is not
    const peer::error_stats e = peer::compare(ref, other);
    CHECK(e.reference_only == 1);
    CHECK(e.test_only == 1);
    CHECK(e.max_abs_8bit == 0);
    CHECK_THROWS_AS(peer::compare(ref, peer::reference(s, width / 2, height)), illum::invalid_parameter);
}

TEST_CASE("reference: the centre pixel is the equation at the exact hit point", "[accuracy][reference]") {
    peer::scene s;
    s.lights = peer::light_setup::mix8;
    const peer::frame ref = peer::reference(s, width, height);
    const int x = width / 2, y = height / 2;
    const illum::pinhole_camera camera{s.fovy_radians()};
    const glm::dvec3 dir = camera.ray_direction(x, y, width, height);
    const illum::sphere ball{s.centre(), s.radius()};
    const double t = *ball.hit(glm::dvec3(0), dir);
    const glm::dvec3 p = t * dir;
    const illum::rgb<double> expected =
        illum::illuminate(s.material<double>(), peer::illum_lights<double>(s), p, ball.normal_at(p));
    for (std::size_t c = 0; c < 3; ++c) CHECK(ref.hdr(x, y)[c] == Approx(expected[c]).epsilon(1e-14));
}

TEST_CASE("reference: the covered pixels form the sphere's projected disc", "[accuracy][reference]") {
    // sphere of radius r at distance d: silhouette cone of half-angle asin(r/d); centred on the
    // axis its image is a disc of radius R = tan(asin(r/d)) / tan(fovy/2) * H/2 pixels. Pixel
    // centres inside a disc number pi R^2 up to the pixels the boundary crosses (<= 2 pi R + 4).
    peer::scene s;
    const peer::frame ref = peer::reference(s, width, height);
    std::size_t covered = 0;
    ref.coverage.view().for_each([&](std::uint8_t c) { covered += c; });
    const double R = std::tan(std::asin(1.0 / 3.0)) / std::tan(s.fovy_radians() / 2) * height / 2;
    CHECK(std::abs(double(covered) - std::numbers::pi * R * R) <= 2 * std::numbers::pi * R + 4);
    CHECK(peer::covered_fraction_estimate(s, width, height) == Approx(std::numbers::pi * R * R / (width * height)));
}

TEST_CASE("uv_sphere: counts, unit normals, outward counter-clockwise faces", "[accuracy][mesh]") {
    const illum::mesh m = peer::uv_sphere(10, 12);
    REQUIRE_NOTHROW(m.validate());
    CHECK(m.triangle_count() == 2u * 12u * (10u - 1u));
    CHECK(m.positions.size() == 11u * 13u);
    for (const auto& n : m.normals) CHECK(std::abs(glm::length(n) - 1.f) <= 1e-6f);
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
        const glm::vec3 face = glm::cross(b - a, c - a);
        CHECK(glm::length(face) > 0);                   // no degenerate triangle (poles skipped)
        CHECK(glm::dot(face, (a + b + c) / 3.f) > 0.f); // counter-clockwise seen from outside
    }
    CHECK(peer::uv_sphere(peer::tess_20k.stacks, peer::tess_20k.slices).triangle_count() == 19800u);
    CHECK_THROWS_AS(peer::uv_sphere(1, 12), illum::invalid_parameter);
    CHECK_THROWS_AS(peer::uv_sphere(10, 2), illum::invalid_parameter);
}

TEMPLATE_TEST_CASE("Phong shading with exact math is within the tessellation bound", "[accuracy][renderer]", float,
                   double) {
    using Config = peer::illum_config<illum::phong_shading, TestType, illum::exact_math>;
    peer::scene s;
    const auto region = facing_region(s);
    const peer::frame ref = peer::reference(s, width, height);
    for (const auto& t : {peer::tess_20k, peer::tess_200k}) {
        const peer::frame f = render<Config>(s, t);
        REQUIRE(all_finite(f));
        const peer::error_stats e = peer::compare(ref, f, &region);
        // HDR error <= slope * normal error; 8-bit adds at most one level (two roundings of 1/2)
        const double hdr_bound = intensity_slope(s) * phong_normal_error(t);
        INFO(t.name << ": max HDR error " << e.max_abs_hdr << ", bound " << hdr_bound);
        CHECK(double(e.compared) > 0.5 * double(width * height) * peer::covered_fraction_estimate(s, width, height));
        CHECK(e.max_abs_hdr <= hdr_bound);
        CHECK(e.max_abs_8bit <= std::floor(255 * hdr_bound) + 1);
    }
}

TEST_CASE("Gouraud and flat shading errors are within their interpolation bounds", "[accuracy][renderer]") {
    peer::scene s;
    const auto region = facing_region(s);
    const peer::frame ref = peer::reference(s, width, height);
    const peer::tessellation t = peer::tess_200k;
    const double facet = facet_angle(t);
    // Gouraud: linear interpolation of I between vertices at most `facet` apart errs by at most
    // facet^2 / 8 * max |I''|, plus the facet-vs-sphere displacement of the Phong bound.
    const double gouraud_bound =
        facet * facet / 8 * intensity_curvature(s) + intensity_slope(s) * phong_normal_error(t);
    const peer::frame g = render<peer::illum_config<illum::gouraud_shading, float, illum::exact_math>>(s, t);
    const peer::error_stats eg = peer::compare(ref, g, &region);
    INFO("gouraud max HDR error " << eg.max_abs_hdr << ", bound " << gouraud_bound);
    // pixels missing from a frame are not compared: each must cover the sphere
    const double covered = 0.5 * double(width * height) * peer::covered_fraction_estimate(s, width, height);
    CHECK(double(eg.compared) > covered);
    CHECK(eg.max_abs_hdr <= gouraud_bound);
    // Flat: the provoking vertex's normal is at most `facet` (+ displacement) from the true one.
    const double flat_bound = intensity_slope(s) * (facet + phong_normal_error(t));
    const peer::frame f = render<peer::illum_config<illum::flat_shading<>, float, illum::exact_math>>(s, t);
    const peer::error_stats ef = peer::compare(ref, f, &region);
    INFO("flat max HDR error " << ef.max_abs_hdr << ", bound " << flat_bound);
    CHECK(double(ef.compared) > covered);
    CHECK(ef.max_abs_hdr <= flat_bound);
    // and the metric ranks them as the seed says: flat worse than Gouraud worse than Phong
    const peer::error_stats ep = peer::compare(ref, render<phong_float>(s, t), &region);
    CHECK(ef.rmse_hdr > eg.rmse_hdr);
    CHECK(eg.rmse_hdr > ep.rmse_hdr);
}

TEST_CASE("fast math policies add at most their documented error", "[accuracy][renderer][fast_math]") {
    peer::scene s;
    const auto region = facing_region(s);
    const peer::frame ref = peer::reference(s, width, height);
    const peer::tessellation t = peer::tess_200k;
    const double base = intensity_slope(s) * phong_normal_error(t);
    double ks_is = 0; // sum_i k_s I_si, largest channel: what a pow error is multiplied by
    double kd_id = 0;
    for (int c = 0; c < 3; ++c) {
        double sp = 0, di = 0;
        for (const auto& l : s.light_list()) {
            sp += s.specular_k()[c] * l.intensity[c];
            di += s.diffuse_k()[c] * l.intensity[c];
        }
        ks_is = std::max(ks_is, sp);
        kd_id = std::max(kd_id, di);
    }
    const double covered = 0.5 * double(width * height) * peer::covered_fraction_estimate(s, width, height);
    auto max_hdr = [&]<class Math>(Math) {
        const peer::error_stats e =
            peer::compare(ref, render<peer::illum_config<illum::phong_shading, float, Math>>(s, t), &region);
        CHECK(double(e.compared) > covered); // a frame missing its pixels is not compared
        return e.max_abs_hdr;
    };
    // fast_pow_math: |pow error| <= 2e-6 (fast_math.hpp)
    CHECK(max_hdr(illum::fast_pow_math{}) <= base + ks_is * 2e-6);
    // table_pow_math<256> at n = 32: <= n (n - 1) h^2 / 8 + 1.2e-7, h = 1/255
    CHECK(max_hdr(illum::table_pow_math<256>(32.0)) <= base + ks_is * (32.0 * 31 / (8.0 * 255 * 255) + 1.2e-7));
    // schlick_math: |error| <= 0.2037 for n >= 1
    CHECK(max_hdr(illum::schlick_math{}) <= base + ks_is * 0.2037);
    // rsqrt_newton_math: unit vectors off by a factor (1 +- 1.76e-3): N.L off by ~2 delta (N and L
    // renormalised), (N.H)^n off by a factor (1 + 3 delta)^n (N, L + V and the half vector)
    const double delta = 1.76e-3;
    CHECK(max_hdr(illum::rsqrt_newton_math{}) <= base + kd_id * 2.1 * delta + ks_is * (std::pow(1 + 3.1 * delta, 32) - 1));
}

TEST_CASE("scale 1e-4 .. 1e6 leaves float Phong within the unit-scene bound; offsets stay finite",
          "[accuracy][renderer][extremes]") {
    const peer::tessellation t = peer::tess_20k;
    for (double k : {1e-4, 1e6}) {
        peer::scene s;
        s.scale = k;
        const auto region = facing_region(s);
        const peer::frame ref = peer::reference(s, width, height);
        const peer::frame f = render<phong_float>(s, t);
        REQUIRE(all_finite(f));
        const double bound = intensity_slope(s) * phong_normal_error(t);
        const peer::error_stats e = peer::compare(ref, f, &region);
        INFO("scale " << k << ": max HDR error " << e.max_abs_hdr << ", bound " << bound);
        CHECK(double(e.compared) > 0.5 * double(width * height) * peer::covered_fraction_estimate(s, width, height));
        CHECK(e.max_abs_hdr <= bound);
    }
    // 1e6 from the origin in float: positions quantised to ulp(1e6) = 1/16 on a radius-1 sphere,
    // no accuracy bound is claimed, only that every pixel is finite and something is drawn.
    peer::scene off;
    off.offset = glm::dvec3(1e6, 0, 0);
    const peer::frame f = render<phong_float>(off, t);
    CHECK(all_finite(f));
    std::size_t covered = 0;
    f.coverage.view().for_each([&](std::uint8_t c) { covered += c; });
    CHECK(covered > 0);
}

TEST_CASE("extreme shininess and grazing light give finite pixels", "[accuracy][renderer][extremes]") {
    for (double n : {0.0, 1.0, 128.0, 1e4}) {
        peer::scene s;
        s.shininess = n;
        CHECK(all_finite(render<phong_double>(s, peer::tess_2k)));
        CHECK(all_finite(render<phong_float>(s, peer::tess_2k)));
    }
}
