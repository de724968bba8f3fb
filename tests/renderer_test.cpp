// Tests of renderer.hpp: analytic sphere under Phong shading, flat/Gouraud/Phong differences, depth, culling, policy instantiation.
#include <illum/mesh_cleanup.hpp>
#include <illum/renderer.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <tuple>
#include <type_traits>

#include <glm/gtc/matrix_transform.hpp>

using namespace illum;

namespace {

/// A UV sphere of radius 1 at the origin: `stacks` x `slices` quads (two triangles each,
/// counter-clockwise seen from outside), exact unit normals = positions.
mesh unit_sphere(int stacks, int slices) {
    mesh m;
    const double pi = std::numbers::pi;
    for (int i = 0; i <= stacks; ++i) {
        const double theta = pi * i / stacks; // from +y down
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2 * pi * j / slices;
            const glm::dvec3 p{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
            m.positions.push_back(glm::vec3(p));
            m.normals.push_back(glm::vec3(p));
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            // (i, j) top-left, (i + 1, j) below; phi increases counter-clockwise seen from +y
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

/// The seed's equation in double for one ambient light and one light at infinity, Blinn-Phong:
/// I = k_a I_a + k_d I_p max(N.L, 0) + [N.L > 0] k_s I_p max(N.H, 0)^n, H = normalize(L + V).
struct analytic_blinn_phong {
    double ka, kd, ks, n, ambient, intensity;
    glm::dvec3 light, view{0, 0, 1};
    double operator()(const glm::dvec3& normal) const {
        const double n_dot_l = glm::dot(normal, light);
        const glm::dvec3 h = glm::normalize(light + view);
        const double spec = n_dot_l > 0 ? std::pow(std::max(glm::dot(normal, h), 0.0), n) : 0.0;
        return ka * ambient + kd * intensity * std::max(n_dot_l, 0.0) + ks * intensity * spec;
    }
};

/// A quad [-1, 1]^2 at z = 0 facing +z, two triangles, normals (0, 0, 1).
mesh unit_quad() {
    mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.normals.assign(4, {0, 0, 1});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

/// `m` drawn by renderer<gray_f, I, M, Lights> into a size x size gray image cleared to -1
/// (no depth), model_view and projection as given (the projection by default [-1, 1]^3 ortho).
template <class I, class M, class Lights>
image<gray_f> draw_gray(const Lights& lights, const mesh& m, const material<gray_f>& mat, int size,
                        const glm::mat4& model_view = glm::mat4(1),
                        const glm::mat4& projection = glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -1.0f, 1.0f)) {
    renderer<gray_f, I, M, Lights> r(lights);
    r.options().view = {0, 0, size, size};
    image<gray_f> img(size, size, gray_f::splat(-1));
    r.draw({img.view(), {}}, m, mat, model_view, projection);
    return img;
}

} // namespace

TEST_CASE("Phong shading of a tessellated sphere matches the analytic Blinn-Phong sphere", "[renderer][phong]") {
    // Orthographic view of the unit sphere at z = -3: pixel centre (x, y) in eye units sees
    // the true sphere at N = (x, y, sqrt(1 - x^2 - y^2)). Lights: ambient 0.2, one light at
    // infinity L = normalize(1, 1, 2) with I_p = 0.8; k_a 0.3, k_d 0.6, k_s 0.4, n = 20; no
    // value exceeds 1, so clamping plays no part.
    // Tolerance: a facet of angular size theta (pi/128 here) departs from the sphere by
    // sagitta ~ theta^2/8; the interpolated, renormalised normal at the ray's hit on the
    // facet differs from the true normal by at most ~ theta^2/4 / (N.V) rad. I changes by at
    // most (k_d I_p + k_s I_p n) * that angle = (0.48 + 6.4) * theta^2/4 / N.V, i.e. < 2.2e-3
    // for N.V >= 0.5, the pixels compared. Float rounding adds < 1e-5.
    const int size = 128, stacks = 128, slices = 256;
    const mesh sphere = unit_sphere(stacks, slices);
    using C = rgb_f;
    const glm::vec3 light_dir = glm::normalize(glm::vec3(1, 1, 2));
    renderer<C, phong_shading> r(std::tuple{ambient_light<C>{C::gray_level(0.2f)},
                                            directional_light<C>{light_dir, C::gray_level(0.8f)}});
    r.options().view = {0, 0, size, size};
    image<C> colour(size, size, C::zero());
    image<float> depth(size, size, 1.0f);
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
    const float extent = 1.25f;
    const glm::mat4 projection = glm::ortho(-extent, extent, -extent, extent, 0.5f, 10.0f);
    r.draw({colour.view(), depth.view()}, sphere, material<C>::coefficients(0.3f, 0.6f, 0.4f, 20.0f), model_view,
           projection);
    const analytic_blinn_phong truth{0.3, 0.6, 0.4, 20, 0.2, 0.8, glm::dvec3(light_dir)};
    const double theta = std::numbers::pi / stacks;
    const double tolerance = (0.48 + 0.4 * 0.8 * 20) * theta * theta / 4 / 0.5 + 1e-5;
    int compared = 0;
    double worst = 0;
    for (int py = 0; py < size; ++py)
        for (int px = 0; px < size; ++px) {
            const double x = ((px + 0.5) / size * 2 - 1) * extent, y = ((py + 0.5) / size * 2 - 1) * extent;
            const double r2 = x * x + y * y;
            const C& got = colour(px, size - 1 - py);
            if (r2 > 1.02) {
                CHECK(got == C::zero()); // well outside the silhouette: background
                continue;
            }
            const double nz = std::sqrt(std::max(0.0, 1 - r2));
            if (nz < 0.5) continue; // grazing pixels: the tessellation's silhouette differs
            const double expected = truth(glm::dvec3(x, y, nz));
            for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(double(got[std::size_t(ch)]) - expected));
            ++compared;
            // depth: z_eye = -3 + nz maps through ortho(0.5, 10) to z_ndc = (-2 z_eye - 10.5) / 9.5
            const double z_ndc = (2 * (3 - nz) - 10.5) / 9.5;
            CHECK(double(depth(px, size - 1 - py)) == Approx(z_ndc * 0.5 + 0.5).margin(1e-4));
        }
    INFO("worst |I - I_analytic| = " << worst << ", tolerance " << tolerance);
    CHECK(compared > 6000); // pi * 0.75 * (64 / 1.25)^2 = 6176 pixels have N.V >= 0.5
    CHECK(worst <= tolerance);
}

/// A quad [-1,1]^2 at z = -2 (vertex normals +z), orthographic, 64 x 64 pixels. A point light
/// 1 unit in front of its centre, pure specular k_s = 1, n = 50, infinite viewer V = +z, with
/// specular model M; spec_at(x, y) is its analytic value at the plane's point (x, y).
/// Gouraud: all four vertices equal, so the whole quad is the corner value. Phong: the
/// analytic per-pixel value (the plane is flat, so exact up to float rounding, 1e-4). Flat
/// (face normal): each triangle the value at its centroid (+-1/3, +-1/3).
template <class M, class Spec>
void check_highlight_inside_quad(const Spec& spec_at) {
    const int size = 64;
    using C = gray_f;
    const auto lights = std::tuple{point_light<C>{{0, 0, -1}, C::gray_level(1)}};
    const material<C> shiny = material<C>::coefficients(0, 0, 1, 50);
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0, 0, -2));
    const glm::mat4 projection = glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, 0.5f, 10.0f);
    const auto render = [&]<class I>(I) { return draw_gray<I, M>(lights, unit_quad(), shiny, size, model_view, projection); };
    const image<C> gouraud = render(gouraud_shading{});
    const image<C> phong = render(phong_shading{});
    const image<C> flat = render(flat_shading<flat_normal::face_normal>{});
    const double corner = spec_at(1, 1);
    double max_gouraud = 0, max_phong = 0;
    for (int py = 0; py < size; ++py)
        for (int px = 0; px < size; ++px) {
            const int row = size - 1 - py;
            const double x = (px + 0.5) / 32 - 1, y = (py + 0.5) / 32 - 1;
            CHECK(double(gouraud(px, row)[0]) == Approx(corner).margin(1e-6));
            CHECK(double(phong(px, row)[0]) == Approx(spec_at(x, y)).margin(1e-4));
            // triangle (0,1,2) is below the diagonal y = x, (0,2,3) above; centre on it: skip
            if (px != py) {
                const double c = x > y ? 1.0 / 3 : -1.0 / 3;
                CHECK(double(flat(px, row)[0]) == Approx(spec_at(c, -c)).margin(1e-5));
            }
            max_gouraud = std::max(max_gouraud, double(gouraud(px, row)[0]));
            max_phong = std::max(max_phong, double(phong(px, row)[0]));
        }
    CHECK(max_gouraud < 0.01);
    CHECK(max_phong > 0.98);
}

TEST_CASE("Gouraud misses a highlight inside a big triangle that Phong catches and flat is constant",
          "[renderer][shading_models]") {
    SECTION("Blinn-Phong (N.H)^n") {
        // At the corners N.H = 1.5774 / 1.7763 (L = (-1,-1,1)/sqrt 3): I = 0.8880^50 ~ 2.6e-3
        check_highlight_inside_quad<blinn_phong>([](double x, double y) {
            const glm::dvec3 p{x, y, -2}, l = glm::normalize(glm::dvec3(0, 0, -1) - p);
            return std::pow(glm::normalize(l + glm::dvec3(0, 0, 1)).z, 50.0);
        });
    }
    SECTION("Phong (R.V)^n") {
        // L = (-x, -y, 1) / |.|, N = +z: R = 2 (N.L) N - L = (x, y, 1) / |.|, so R.V =
        // 1 / sqrt(1 + x^2 + y^2) and I = (1 + x^2 + y^2)^-25: 3^-25 ~ 1.2e-12 at the corners,
        // (1 + 2 / 4096)^-25 = 0.988 at the pixels next to the centre
        check_highlight_inside_quad<phong>([](double x, double y) { return std::pow(1 + x * x + y * y, -25.0); });
    }
}

TEST_CASE("flat shading is one colour per triangle, Gouraud interpolates intensities, Phong normals",
          "[renderer][shading_models]") {
    // One triangle A(-1,-1) B(1,-1) C(-1,1) with normals n_A = (-1,0,1)/sqrt 2, n_B = (1,0,1)/sqrt 2,
    // n_C = (0,0,1) under a light at infinity along +z (Lambert, k_d 1), orthographic: flat =
    // the equation at the last vertex everywhere (first vertex: at A). At a pixel centre (x, y)
    // the barycentrics are b_B = (1 + x) / 2, b_C = (1 + y) / 2, b_A = 1 - b_B - b_C. Gouraud
    // (the seed's I_p from I_a and I_b, here in barycentric form) = b_A I_A + b_B I_B + b_C I_C
    // with I_A = I_B = 1 / sqrt 2, I_C = 1; Phong = N.L of the interpolated, renormalised normal
    // n = b_A n_A + b_B n_B + b_C n_C: n_z / |n|. At the centroid Gouraud 0.8047, Phong 1.
    using C = gray_f;
    mesh tri;
    tri.positions = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
    tri.normals = {glm::normalize(glm::vec3(-1, 0, 1)), glm::normalize(glm::vec3(1, 0, 1)), {0, 0, 1}};
    tri.indices = {0, 1, 2};
    const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    const material<C> matte = material<C>::coefficients(0, 1, 0, 0);
    const int size = 32;
    const auto render = [&]<class I>(I) { return draw_gray<I, lambert>(lights, tri, matte, size); };
    const image<C> flat = render(flat_shading<>{});
    const image<C> first = render(flat_shading<flat_normal::first_vertex>{});
    const image<C> gouraud = render(gouraud_shading{});
    const image<C> phong = render(phong_shading{});
    const double r = 1 / std::sqrt(2.0);
    float lo = 2, hi = -1;
    int covered = 0, wrong_gouraud = 0, wrong_phong = 0;
    for (int row = 0; row < size; ++row)
        for (int px = 0; px < size; ++px) {
            if (flat(px, row)[0] == -1.0f) continue;
            ++covered;
            CHECK(flat(px, row)[0] == 1.0f);                               // N.L of (0,0,1)
            CHECK(first(px, row)[0] == Approx(1 / std::sqrt(2.0f)).epsilon(1e-6)); // of (-1,0,1)/sqrt 2
            const double x = (px + 0.5) / (size / 2) - 1, y = (size - 1 - row + 0.5) / (size / 2) - 1;
            const double b_b = (1 + x) / 2, b_c = (1 + y) / 2, b_a = 1 - b_b - b_c;
            const glm::dvec3 n{(b_b - b_a) * r, 0, (b_a + b_b) * r + b_c};
            wrong_gouraud += std::abs(double(gouraud(px, row)[0]) - ((b_a + b_b) * r + b_c)) > 1e-5;
            wrong_phong += std::abs(double(phong(px, row)[0]) - n.z / glm::length(n)) > 1e-5;
            lo = std::min(lo, gouraud(px, row)[0]);
            hi = std::max(hi, gouraud(px, row)[0]);
        }
    CHECK(covered == size * size / 2 - size / 2);
    CHECK(wrong_gouraud == 0);
    CHECK(wrong_phong == 0);
    CHECK(hi - lo > 0.2f);
}

TEST_CASE("flat shading is exact for a planar face with the light and the viewer at infinity",
          "[renderer][shading_models]") {
    // The seed: with L and V constant and N constant over a planar face, N.L and R.V are the
    // same everywhere, so one evaluation per face is the exact answer. A triangle with all
    // normals (0,0,1), L = (1,1,2)/sqrt 6, V = +z, Phong (R.V)^8, k_a 0.2, k_d 0.5, k_s 0.5,
    // I_a = I_p = 1: N.L = 2/sqrt 6, R = 2 (N.L) N - L = (-1,-1,2)/sqrt 6, R.V = 2/sqrt 6, so
    // I = 0.2 + 0.5 * 2/sqrt 6 + 0.5 * (2/3)^4 = 0.707013 at every pixel, whichever shading.
    using C = gray_f;
    mesh tri;
    tri.positions = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
    tri.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    tri.indices = {0, 1, 2};
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)}, directional_light<C>{{1, 1, 2}, C::gray_level(1)}};
    const material<C> m = material<C>::coefficients(0.2f, 0.5f, 0.5f, 8);
    const double expected = 0.2 + 0.5 * 2 / std::sqrt(6.0) + 0.5 * 16.0 / 81.0;
    const int size = 24;
    const auto check = [&]<class I>(I) {
        const image<C> img = draw_gray<I, phong>(lights, tri, m, size);
        int covered = 0, wrong = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                if (img(x, y)[0] == -1.0f) continue;
                ++covered;
                wrong += std::abs(double(img(x, y)[0]) - expected) > 1e-6;
            }
        CHECK(covered == size * size / 2 - size / 2);
        CHECK(wrong == 0);
    };
    check(flat_shading<>{});
    check(flat_shading<flat_normal::face_normal>{});
    check(gouraud_shading{});
    check(phong_shading{});
}

TEST_CASE("interpolated shading of a polygon does not depend on its orientation on the screen",
          "[renderer][shading_models]") {
    // The seed's problem: scan-line interpolation of a polygon's intensities changes as the
    // polygon rotates on the screen. Here polygons are triangulated in the mesh, before
    // projection, and interpolated per triangle in barycentric form, so rotating a quad by 90
    // degrees about the view axis rotates its image: pixel (px, py) of the upright quad (py
    // counted from the bottom) is pixel (size - 1 - py, px) of the rotated one. A quad with four
    // different normals (Lambert, light along +z: a rotation about z keeps every N.L), Gouraud
    // and Phong, every pixel covered in both compared within 1e-6.
    using C = gray_f;
    const std::vector<glm::vec3> corners = {{-0.8f, -0.6f, 0}, {0.7f, -0.8f, 0}, {0.8f, 0.75f, 0}, {-0.5f, 0.6f, 0}};
    const std::uint32_t sizes[] = {4}, polygon[] = {0, 1, 2, 3};
    mesh quad = triangulate_polygons(corners, sizes, polygon);
    quad.normals = {glm::normalize(glm::vec3(-1, 0, 1)), glm::normalize(glm::vec3(0.2f, -0.9f, 1)),
                    glm::normalize(glm::vec3(1, 1, 0.5f)), {0, 0, 1}};
    const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    const material<C> matte = material<C>::coefficients(0, 1, 0, 0);
    glm::mat4 quarter(0.0f); // exactly (x, y) -> (-y, x)
    quarter[0][1] = 1;
    quarter[1][0] = -1;
    quarter[2][2] = 1;
    quarter[3][3] = 1;
    const int size = 40;
    const auto check = [&]<class I>(I) {
        const image<C> upright = draw_gray<I, lambert>(lights, quad, matte, size),
                       rotated = draw_gray<I, lambert>(lights, quad, matte, size, quarter);
        int compared = 0, wrong = 0;
        float lo = 2, hi = -1;
        for (int py = 0; py < size; ++py)
            for (int px = 0; px < size; ++px) {
                const float a = upright(px, size - 1 - py)[0], b = rotated(size - 1 - py, size - 1 - px)[0];
                if (a == -1.0f || b == -1.0f) continue;
                ++compared;
                wrong += std::abs(a - b) > 1e-6f;
                lo = std::min(lo, a);
                hi = std::max(hi, a);
            }
        CHECK(compared > size * size / 3);
        CHECK(hi - lo > 0.3f); // the intensities do vary over the quad
        CHECK(wrong == 0);
    };
    check(gouraud_shading{});
    check(phong_shading{});
}

TEST_CASE("renderer: normals go through the inverse transpose of model_view and are renormalised",
          "[renderer][transform]") {
    // Vertex normals (3, 0, 3) (not unit) on a triangle, model_view = translate * scale(2, 1, 1).
    // The eye-space normal is normalize(M^-T n) = normalize(0.5, 0, 1), so with one light at
    // infinity along +z and k_d = 1 (Lambert, flat at the last vertex), I = 1 / sqrt(1.25).
    // (Transforming by M itself would give normalize(2, 0, 1): I = 1 / sqrt(5).)
    using C = gray_f;
    mesh tri;
    tri.positions = {{-0.4f, -0.8f, 0}, {0.4f, -0.8f, 0}, {-0.4f, 0.8f, 0}};
    tri.normals.assign(3, glm::vec3(3, 0, 3));
    tri.indices = {0, 1, 2};
    const auto lights = std::tuple{directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    using L = std::remove_const_t<decltype(lights)>;
    renderer<C, flat_shading<>, lambert, L> r(lights);
    r.options().view = {0, 0, 16, 16};
    image<C> img(16, 16, C::splat(-1));
    const glm::mat4 mv = glm::scale(glm::translate(glm::mat4(1), glm::vec3(0, 0, -2)), glm::vec3(2, 1, 1));
    r.draw({img.view(), {}}, tri, material<C>::coefficients(0, 1, 0, 0), mv,
           glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, 0.5f, 10.0f));
    int covered = 0;
    img.view().for_each([&](const C& c) {
        if (c[0] == -1.0f) return;
        ++covered;
        CHECK(double(c[0]) == Approx(1 / std::sqrt(1.25)).epsilon(1e-6));
    });
    CHECK(covered > 20);
}

TEST_CASE("renderer: the vertex transform computes GLM's products bit for bit", "[renderer][transform]") {
    // vertex_transform spells out glm's mat4 * vec4 and mat3 * vec3 (so SIMD lanes can run the
    // same operations): its float instance must equal glm's operators exactly
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-3, 3);
    for (int trial = 0; trial < 200; ++trial) {
        glm::mat4 mv, proj;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                mv[c][r] = u(rng);
                proj[c][r] = u(rng);
            }
        const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(mv)));
        const detail::vertex_transform xf{mv, proj, nm};
        const glm::vec3 p{u(rng), u(rng), u(rng)}, n{u(rng), u(rng), u(rng)};
        const auto t = xf.transform<float>(p, &n);
        const glm::vec4 eye = mv * glm::vec4(p, 1.0f);
        const glm::vec4 clip = proj * eye;
        const glm::vec3 normal = safe_normalize(nm * n, exact_math{});
        const glm::vec3 eye3(eye);
        const glm::vec4 clip4(t.clip[0], t.clip[1], t.clip[2], t.clip[3]);
        CHECK(std::memcmp(&t.eye, &eye3, sizeof eye3) == 0);
        CHECK(std::memcmp(&clip4, &clip, sizeof clip) == 0);
        CHECK(std::memcmp(&t.normal, &normal, sizeof normal) == 0);
        const auto bare = xf.transform<float>(p, nullptr);
        CHECK((bare.normal == glm::vec3(0) && bare.eye == t.eye));
    }
}

TEST_CASE("renderer: depth test keeps the nearer of two overlapping quads", "[renderer][depth]") {
    using C = gray_f;
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)}};
    using L = std::remove_const_t<decltype(lights)>;
    renderer<C, gouraud_shading, lambert, L> r(lights);
    r.options().view = {0, 0, 8, 8};
    image<C> colour(8, 8, C::zero());
    image<float> depth(8, 8, 1.0f);
    const glm::mat4 projection = glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, 0.0f, 10.0f);
    const auto at = [](float z) { return glm::translate(glm::mat4(1), glm::vec3(0, 0, z)); };
    // near quad (z = -2, k_a = 0.5) first, far quad (z = -4, k_a = 0.25) second: near stays
    r.draw({colour.view(), depth.view()}, unit_quad(), material<C>::coefficients(0.5f, 0, 0, 0), at(-2), projection);
    r.draw({colour.view(), depth.view()}, unit_quad(), material<C>::coefficients(0.25f, 0, 0, 0), at(-4), projection);
    colour.view().for_each([](const C& c) { CHECK(c[0] == 0.5f); });
    depth.view().for_each([](float d) { CHECK(d == Approx(0.5 * (2.0 * 2 / 10 - 1) + 0.5).margin(1e-6)); });
}

TEST_CASE("renderer: back-face culling on a closed sphere changes nothing visible", "[renderer][cull]") {
    // With depth, a convex closed mesh shows only front faces; culling back faces must give the
    // same image, and culling front faces must show only back faces (a different image).
    using C = gray_f;
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(0.5f)}, directional_light<C>{{0, 0, 1}, C::gray_level(0.5f)}};
    using L = std::remove_const_t<decltype(lights)>;
    renderer<C, gouraud_shading, lambert, L> r(lights);
    r.options().view = {0, 0, 48, 48};
    const mesh sphere = unit_sphere(12, 24);
    const glm::mat4 mv = glm::translate(glm::mat4(1), glm::vec3(0, 0, -4));
    const glm::mat4 projection = glm::perspective(glm::radians(45.0f), 1.0f, 1.0f, 10.0f);
    const auto render = [&](cull_mode cull) {
        r.options().cull = cull;
        image<C> colour(48, 48, C::zero());
        image<float> depth(48, 48, 1.0f);
        r.draw({colour.view(), depth.view()}, sphere, material<C>::coefficients(1, 1, 0, 0), mv, projection);
        return colour;
    };
    const image<C> none = render(cull_mode::none), back = render(cull_mode::back), front = render(cull_mode::front);
    const image<C> all = render(cull_mode::front_and_back);
    int same = 0, differ = 0, lit = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            same += none(x, y) == back(x, y);
            differ += !(none(x, y) == front(x, y));
            lit += !(all(x, y) == C::zero());
        }
    CHECK(same == 48 * 48);
    CHECK(differ > 100);
    CHECK(lit == 0);
}

TEST_CASE("renderer: resolve runs the overflow policy's frame pass", "[renderer][overflow]") {
    using C = gray_f;
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(4)}};
    using L = std::remove_const_t<decltype(lights)>;
    renderer<C, gouraud_shading, lambert, L, divide_by_peak> r(lights);
    r.options().view = {0, 0, 4, 4};
    image<C> colour(4, 4, C::zero());
    r.draw({colour.view(), {}}, unit_quad(), material<C>::coefficients(0.5f, 0, 0, 0), glm::mat4(1),
           glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -1.0f, 1.0f));
    colour.view().for_each([](const C& c) { CHECK(c[0] == 2.0f); }); // k_a I_a, kept until resolve
    r.resolve({colour.view(), {}});
    colour.view().for_each([](const C& c) { CHECK(c[0] == 1.0f); });
    // a peak within range (0.0625 * 4 = 0.25) is left alone by default; `always` maps it to
    // the maximum too (0.25 / 0.25 * 1 = 1 exactly)
    for (const bool always : {false, true}) {
        renderer<C, gouraud_shading, lambert, L, divide_by_peak> dim(lights, {}, {}, {}, divide_by_peak(1, always));
        dim.options().view = {0, 0, 4, 4};
        image<C> c(4, 4, C::zero());
        dim.draw({c.view(), {}}, unit_quad(), material<C>::coefficients(0.0625f, 0, 0, 0), glm::mat4(1),
                 glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -1.0f, 1.0f));
        dim.resolve({c.view(), {}});
        c.view().for_each([&](const C& p) { CHECK(p[0] == (always ? 1.0f : 0.25f)); });
    }
}

TEST_CASE("renderer: bad input throws invalid_parameter before drawing", "[renderer][errors]") {
    renderer<> r(std::tuple{ambient_light<rgb_f>{rgb_f::gray_level(1)}, directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}});
    r.options().view = {0, 0, 4, 4};
    image<rgb_f> colour(4, 4, rgb_f::zero());
    const render_target<rgb_f> t{colour.view(), {}};
    mesh no_normals = unit_quad();
    no_normals.normals.clear();
    mesh bad_index = unit_quad();
    bad_index.indices.back() = 9;
    const glm::mat4 id(1);
    CHECK_THROWS_AS(r.draw(t, no_normals, material<rgb_f>{}, id, id), invalid_parameter);
    CHECK_THROWS_AS(r.draw(t, bad_index, material<rgb_f>{}, id, id), invalid_parameter);
    CHECK_THROWS_AS(r.draw(t, unit_quad(), material<rgb_f>{}, glm::mat4(0), id), invalid_parameter);
    glm::mat4 nan_matrix(1);
    nan_matrix[3][0] = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_AS(r.draw(t, unit_quad(), material<rgb_f>{}, id, nan_matrix), invalid_parameter);
    colour.view().for_each([](const rgb_f& c) { CHECK(c == rgb_f::zero()); });
    // flat shading with the face normal needs no vertex normals
    renderer<rgb_f, flat_shading<flat_normal::face_normal>> face(r.lights());
    face.options().view = {0, 0, 4, 4};
    CHECK_NOTHROW(face.draw(t, no_normals, material<rgb_f>{}, id, id));
}

// ---------------------------------------------------------------- every policy instantiates

namespace {
struct cel_shading { // a user interpolator: Gouraud quantised to quarter steps
    template <class Shader>
    using varying = typename Shader::colour_type;
    template <class Shader>
    varying<Shader> vertex(const Shader& s, const eye_vertex& v) const {
        using T = typename Shader::value_type;
        return s(glm::vec<3, T>(v.position), glm::vec<3, T>(v.normal));
    }
    template <class Shader>
    no_triangle_state triangle(const Shader&, const primitive<varying<Shader>>&, const glm::vec3&) const { return {}; }
    template <class Shader>
    varying<Shader> fragment(const Shader&, no_triangle_state, varying<Shader> c) const {
        for (std::size_t i = 0; i < varying<Shader>::channels; ++i) c[i] = std::floor(c[i] * 4) / 4;
        return c;
    }
};
struct unnormalized_math {
    static constexpr bool renormalize = false;
    template <class S>
    static S pow(S x, S n) noexcept { return std::pow(x, n); }
    template <class S>
    static S rsqrt(S x) noexcept { return S(1) / std::sqrt(x); }
};

template <class C>
auto policy_lights() {
    return std::tuple{ambient_light<C>{C::gray_level(0.1f)}, directional_light<C>{{0, 0, 1}, C::gray_level(0.5f)},
                      point_light<C>{{0, 1, 1}, C::gray_level(0.5f)},
                      spot_light<C>{{0, 0, 2}, {0, 0, -1}, 30.0f, 2.0f, C::gray_level(0.5f)}};
}

const glm::mat4& policy_model_view() {
    static const glm::mat4 m = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
    return m;
}
const glm::mat4& policy_projection() {
    static const glm::mat4 m = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 10.0f);
    return m;
}
const mesh& policy_sphere() {
    static const mesh sphere = unit_sphere(6, 8);
    return sphere;
}

/// The pixels of the 12x12 frame the policy sphere covers (its depth written by a depth_less
/// draw over a depth of 1): coverage depends on the geometry only, not on any shading policy.
const std::vector<bool>& policy_coverage() {
    static const std::vector<bool> covered = [] {
        renderer<gray_f, flat_shading<>, lambert, decltype(policy_lights<gray_f>())> r(policy_lights<gray_f>());
        r.options().view = {0, 0, 12, 12};
        image<gray_f> colour(12, 12, gray_f::zero());
        image<float> depth(12, 12, 1.0f);
        r.draw({colour.view(), depth.view()}, policy_sphere(), material<gray_f>{}, policy_model_view(),
               policy_projection());
        std::vector<bool> c;
        for (int y = 0; y < 12; ++y)
            for (int x = 0; x < 12; ++x) c.push_back(depth(x, y) < 1.0f);
        return c;
    }();
    return covered;
}

/// Draws a small sphere with renderer<...> (material: GL's default plus an emission of 0.25
/// in every lit channel) into a colour cleared to zero, and checks what the policies imply:
/// the depth test passes (depth cleared to 1, or to 0 for depth_greater / depth_gequal) at
/// exactly the covered pixels, and there every lit channel is finite and >= 0.25 (the emission
/// plus non-negative terms; cel_shading's quarter steps keep 0.25), <= 1 under clamp_overflow
/// and divide_by_peak (which divides by the frame's peak when that is above 1), exactly 0.25
/// under the emissive model (no ambient, diffuse or specular term; a peak of 0.25 is left
/// alone by divide_by_peak); depth_never and
/// depth_equal (nothing in the frame is at depth 1) draw nothing; every other pixel keeps the
/// clear values.
template <class C, class I, class M, class O = clamp_overflow, class V = infinite_viewer, class Math = exact_math,
          class SI = perspective_correct, class D = depth_less>
void instantiate_and_draw() {
    using L = decltype(policy_lights<C>());
    using T = typename C::value_type;
    renderer<C, I, M, L, O, V, Math, SI, D> r(policy_lights<C>());
    r.options().view = {0, 0, 12, 12};
    constexpr bool greater = std::is_same_v<D, depth_greater> || std::is_same_v<D, depth_gequal>;
    constexpr bool draws = !std::is_same_v<D, depth_never> && !std::is_same_v<D, depth_equal>;
    const float clear_depth = greater ? 0.0f : 1.0f;
    image<C> colour(12, 12, C::zero());
    image<float> depth(12, 12, clear_depth);
    material<C> m;
    m.set_emission(C::gray_level(T(0.25)));
    r.draw({colour.view(), depth.view()}, policy_sphere(), m, policy_model_view(), policy_projection());
    r.resolve({colour.view(), depth.view()});
    const std::vector<bool>& covered = policy_coverage();
    int drawn = 0, wrong_coverage = 0, wrong_colour = 0, wrong_clear = 0;
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x) {
            const bool written = depth(x, y) != clear_depth;
            const bool expected = draws && covered[std::size_t(y * 12 + x)];
            drawn += written;
            wrong_coverage += written != expected;
            const C& c = colour(x, y);
            if (!written) {
                for (std::size_t i = 0; i < C::channels; ++i) wrong_clear += c[i] != T(0);
                continue;
            }
            for (std::size_t i = 0; i < C::lit_channels; ++i) {
                const double v = double(c[i]);
                bool ok = std::isfinite(v) && v >= 0;
                if constexpr (!std::is_same_v<O, divide_by_peak>) ok = ok && v >= 0.25;
                if constexpr (!std::is_same_v<O, keep_hdr>) ok = ok && v <= 1;
                if constexpr (std::is_same_v<M, emissive>) ok = ok && v == 0.25;
                wrong_colour += !ok;
            }
        }
    INFO(__PRETTY_FUNCTION__);
    INFO("drawn " << drawn << " of " << std::count(covered.begin(), covered.end(), true) << " covered pixels");
    CHECK(wrong_coverage == 0);
    CHECK(wrong_colour == 0);
    CHECK(wrong_clear == 0);
}

template <class C, class I>
void every_model() {
    instantiate_and_draw<C, I, lambert>();
    instantiate_and_draw<C, I, phong>();
    instantiate_and_draw<C, I, blinn_phong>();
    instantiate_and_draw<C, I, emissive>();
}

// Static instantiation of the full product colour x interpolator x model x overflow x viewer
// x math x screen interpolation (the class and its constraints; drawing is checked below on
// a subset, since each draw instantiates the whole pipeline).
template <class... T>
struct type_list {};
template <class C, class I, class M, class O, class V, class Math, class SI>
constexpr bool one_type() {
    using R = renderer<C, I, M, decltype(policy_lights<C>()), O, V, Math, SI>;
    return sizeof(R) > 0 && std::is_same_v<typename R::colour_type, C>;
}
template <class C, class I, class M, class O, class V, class Math>
constexpr bool over_si() { return one_type<C, I, M, O, V, Math, perspective_correct>() && one_type<C, I, M, O, V, Math, screen_linear>(); }
template <class C, class I, class M, class O, class V>
constexpr bool over_math() { return over_si<C, I, M, O, V, exact_math>() && over_si<C, I, M, O, V, unnormalized_math>(); }
template <class C, class I, class M, class O>
constexpr bool over_viewer() { return over_math<C, I, M, O, infinite_viewer>() && over_math<C, I, M, O, local_viewer>(); }
template <class C, class I, class M>
constexpr bool over_overflow() {
    return over_viewer<C, I, M, clamp_overflow>() && over_viewer<C, I, M, keep_hdr>() && over_viewer<C, I, M, divide_by_peak>();
}
template <class C, class I>
constexpr bool over_model() {
    return over_overflow<C, I, lambert>() && over_overflow<C, I, phong>() && over_overflow<C, I, blinn_phong>() &&
           over_overflow<C, I, emissive>();
}
template <class C>
constexpr bool over_interpolator() {
    return over_model<C, flat_shading<>>() && over_model<C, flat_shading<flat_normal::first_vertex>>() &&
           over_model<C, flat_shading<flat_normal::face_normal>>() && over_model<C, gouraud_shading>() &&
           over_model<C, phong_shading>() && over_model<C, cel_shading>();
}
static_assert(over_interpolator<gray_f>() && over_interpolator<rgb_f>() && over_interpolator<rgba_f>() &&
              over_interpolator<rgb_d>() && over_interpolator<spectrum<float, 5>>());

template <class C>
void every_interpolator_and_model() {
    every_model<C, flat_shading<>>();
    every_model<C, flat_shading<flat_normal::first_vertex>>();
    every_model<C, flat_shading<flat_normal::face_normal>>();
    every_model<C, gouraud_shading>();
    every_model<C, phong_shading>();
    every_model<C, cel_shading>();
}

template <class C, class I>
void every_other_policy() {
    instantiate_and_draw<C, I, blinn_phong, keep_hdr>();
    instantiate_and_draw<C, I, blinn_phong, divide_by_peak>();
    instantiate_and_draw<C, I, emissive, divide_by_peak>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, local_viewer>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, unnormalized_math>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, screen_linear>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_never>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_equal>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_lequal>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_greater>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_notequal>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_gequal>();
    instantiate_and_draw<C, I, blinn_phong, clamp_overflow, infinite_viewer, exact_math, perspective_correct, depth_always>();
}

struct not_a_policy {};
template <class... P>
concept renderer_accepts = requires { typename renderer<P...>; sizeof(renderer<P...>); };

static_assert(renderer_accepts<>);
static_assert(renderer_accepts<rgba_f, phong_shading, phong>);
static_assert(!renderer_accepts<rgb_f, not_a_policy>);                            // not an Interpolator
static_assert(!renderer_accepts<rgb_f, gouraud_shading, not_a_policy>);           // not a ReflectionModel
static_assert(!renderer_accepts<rgb_f, gouraud_shading, blinn_phong, int>);       // not a LightSet
static_assert(!renderer_accepts<rgb_f, gouraud_shading, blinn_phong, std::tuple<ambient_light<rgb_f>>, int>);
static_assert(!renderer_accepts<rgb_f, gouraud_shading, blinn_phong, std::tuple<ambient_light<rgb_f>>,
                                clamp_overflow, infinite_viewer, exact_math, not_a_policy>); // not an Interpolation
static_assert(!renderer_accepts<rgb_f, gouraud_shading, blinn_phong, std::tuple<ambient_light<rgb_f>>,
                                clamp_overflow, infinite_viewer, exact_math, perspective_correct, int>); // not a DepthTest
static_assert(std::is_same_v<renderer<>, renderer<rgb_f, gouraud_shading, blinn_phong,
                                                  std::tuple<ambient_light<rgb_f>, directional_light<rgb_f>>,
                                                  clamp_overflow, infinite_viewer, exact_math, perspective_correct,
                                                  depth_less>>);
} // namespace

TEST_CASE("renderer: every interpolator x reflection model draws (gray)", "[renderer][policies]") {
    // the reference coverage: a disc of radius about 3.7 pixels about the centre (the unit
    // sphere at distance 3 subtends asin(1/3); tan(19.47 deg) / tan(30 deg) of 6 pixels)
    const std::vector<bool>& covered = policy_coverage();
    const auto n = std::count(covered.begin(), covered.end(), true);
    CHECK((n >= 30 && n <= 56));
    CHECK(covered[6 * 12 + 6]);
    CHECK(!covered[0]);
    CHECK(!covered[11 * 12 + 11]);
    every_interpolator_and_model<gray_f>();
}

TEST_CASE("renderer: other colour types draw", "[renderer][policies]") {
    instantiate_and_draw<rgba_f, phong_shading, blinn_phong>();
    instantiate_and_draw<rgba_f, gouraud_shading, phong>();
    instantiate_and_draw<rgb_d, phong_shading, blinn_phong>();
    instantiate_and_draw<rgb_d, flat_shading<>, lambert>();
    instantiate_and_draw<spectrum<float, 5>, gouraud_shading, blinn_phong>();
    instantiate_and_draw<spectrum<float, 5>, flat_shading<flat_normal::face_normal>, emissive>();
}

TEST_CASE("renderer: every overflow and viewer and math and interpolation and depth policy draws", "[renderer][policies]") {
    every_other_policy<rgb_f, phong_shading>(); // per-pixel lighting: every policy is on the pixel path
}

TEST_CASE("a sphere reordered for locality draws the same pixels as in its own order", "[renderer][mesh_cleanup]") {
    // the front faces of a convex closed mesh never overlap (shared edges' pixels go to one
    // triangle by the fill rule), so the drawing order cannot show: the images must be equal
    const mesh sphere = unit_sphere(24, 48);
    const mesh reordered = reorder_for_locality(sphere);
    REQUIRE(reordered.indices != sphere.indices);
    using C = rgb_f;
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(0.2f)},
                                   directional_light<C>{glm::normalize(glm::vec3(1, 2, 3)), C::gray_level(0.9f)}};
    const int size = 96;
    const glm::mat4 model_view = glm::translate(glm::mat4(1), glm::vec3(0.1f, -0.2f, -3));
    const glm::mat4 projection = glm::perspective(0.8f, 1.0f, 0.5f, 10.0f);
    const auto draw = [&](auto& r, const mesh& m) {
        r.options().view = {0, 0, size, size};
        r.options().cull = cull_mode::back;
        image<C> colour(size, size, C::zero());
        image<float> depth(size, size, 1.0f);
        r.draw({colour.view(), depth.view()}, m, material<C>::coefficients(0.3f, 0.6f, 0.4f, 20.0f), model_view,
               projection);
        return std::pair{colour, depth};
    };
    const auto same = [&](auto& r) {
        const auto [c0, d0] = draw(r, sphere);
        const auto [c1, d1] = draw(r, reordered);
        int covered = 0, differing = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                covered += d0(x, y) < 1.0f;
                differing += !(c0(x, y) == c1(x, y)) || std::memcmp(&d0(x, y), &d1(x, y), sizeof(float)) != 0;
            }
        CHECK(covered > 2000); // the sphere's disc: about pi (0.42 * 96 / 2 / tan 0.4)^2 pixels
        CHECK(differing == 0);
    };
    renderer<C, gouraud_shading, blinn_phong, decltype(lights)> gouraud(lights);
    same(gouraud);
    renderer<C, flat_shading<>, blinn_phong, decltype(lights)> flat(lights);
    same(flat);
    renderer<C, phong_shading, blinn_phong, decltype(lights)> phong(lights);
    same(phong);
}

TEST_CASE("normals depend on model_view's direction only: scales of 1e-13 and 1e13 shade as a scale of 1",
          "[renderer][normals][extremes]") {
    // model_view = scale(s) * translate and a projection that undoes s: the same clip positions
    // (up to rounding), and the normal matrix (model_view's inverse transpose, normalised
    // normals) the same directions. In float, scale(1e-13)'s determinant is 1e-39 and its inverse
    // infinite; scale(1e13)'s determinant is +Inf.
    using C = gray_f;
    const auto lights = std::tuple{directional_light<C>{glm::vec3(0.3f, 0.4f, 1), C::gray_level(1)}};
    renderer<C, gouraud_shading, lambert, decltype(lights)> r(lights);
    r.options().view = {0, 0, 16, 16};
    const mesh sphere = unit_sphere(12, 24);
    const auto diffuse_only = material<C>::coefficients(0, 1, 0, 0);
    const auto centre_pixel = [&](float s) {
        image<C> colour(16, 16, C::zero());
        image<float> depth(16, 16, 1.0f);
        const glm::mat4 view = glm::translate(glm::scale(glm::mat4(1), glm::vec3(s)), glm::vec3(0, 0, -3));
        const glm::mat4 projection = glm::scale(glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 10.0f), glm::vec3(1 / s));
        r.draw({colour.view(), depth.view()}, sphere, diffuse_only, view, projection);
        return colour(8, 8)[0];
    };
    const float one = centre_pixel(1);
    REQUIRE(one > 0.5f); // lit: N.L about 0.9 at the centre
    CHECK(centre_pixel(1e-13f) == Approx(one).epsilon(1e-5));
    CHECK(centre_pixel(1e13f) == Approx(one).epsilon(1e-5));
    CHECK(centre_pixel(0.5f) == one); // a power of two scales the normal matrix exactly
}
