// Tests of the analytic reference renderer: ray directions, exact sphere/plane hits, and a
// ray-cast image that equals the equation evaluated at the analytic point and normal.
#include <illum/analytic.hpp>
#include <illum/illum.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>

using namespace illum;

TEST_CASE("pinhole camera rays follow glm::perspective's frustum", "[analytic]") {
    const pinhole_camera cam{std::atan(1.0) * 2}; // 90 degrees: tan(fovy/2) = 1
    // the centre of a 2x2 target's top-left pixel is at NDC (-0.5, +0.5)
    const glm::dvec3 d = cam.ray_direction(0, 0, 2, 2);
    const glm::dvec3 expected = glm::normalize(glm::dvec3(-0.5, 0.5, -1));
    CHECK(d.x == Approx(expected.x).epsilon(1e-14));
    CHECK(d.y == Approx(expected.y).epsilon(1e-14));
    CHECK(d.z == Approx(expected.z).epsilon(1e-14));
    // aspect 2: x is stretched
    const glm::dvec3 w = cam.ray_direction(3, 0, 4, 2);
    CHECK(w.x / -w.z == Approx(2 * (3.5 / 4 * 2 - 1)).epsilon(1e-14));
}

TEST_CASE("sphere and plane intersections are exact", "[analytic]") {
    const sphere s{{0, 0, -5}, 1};
    const auto t = s.hit({0, 0, 0}, {0, 0, -1});
    REQUIRE(t);
    CHECK(*t == 4.0);
    // grazing rays: at angle a off the axis the ray passes 5 sin a from the centre; the
    // tangent is at sin a = 1/5. Just inside it hits at the near root 5 cos a - sqrt(1 - 25 sin^2 a)
    // (a point of the sphere), just outside it misses.
    const auto ray_at = [](double sin_a) { return glm::dvec3(sin_a, 0, -std::sqrt(1 - sin_a * sin_a)); };
    const double inside = 0.2 - 1e-6;
    const auto tg = s.hit({0, 0, 0}, ray_at(inside));
    REQUIRE(tg);
    const double near_root = 5 * std::sqrt(1 - inside * inside) - std::sqrt(1 - 25 * inside * inside);
    CHECK(*tg == Approx(near_root).epsilon(1e-9));
    CHECK(glm::length(*tg * ray_at(inside) - s.centre) == Approx(1).epsilon(1e-9));
    CHECK_FALSE(s.hit({0, 0, 0}, ray_at(0.2 + 1e-6)));
    CHECK_FALSE(s.hit({0, 0, 0}, {0, 0, 1}));                // behind the eye
    CHECK(*sphere{{0, 0, 0}, 2}.hit({0, 0, 0}, {1, 0, 0}) == 2.0); // eye inside: far root
    const plane p{{0, -1, 0}, {0, 1, 0}};
    CHECK(*p.hit({0, 0, 0}, glm::normalize(glm::dvec3(0, -1, -1))) == Approx(std::sqrt(2.0)));
    CHECK_FALSE(p.hit({0, 0, 0}, {0, 0, -1})); // parallel
}

TEST_CASE("ray_cast shades each pixel with the equation at the exact hit", "[analytic]") {
    using C = rgb<double>;
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(1)}, directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    const auto m = material<C>::coefficients(0.2, 0.6, 0, 0);
    const sphere s{{0, 0, -5}, 2};
    image<C> img(33, 33, C::gray_level(-1));
    const C bg = C::gray_level(0.05);
    ray_cast(img.view(), pinhole_camera{}, bg, keep_hdr{}, shaded{s, make_shader(m, lights, lambert{})});
    const pinhole_camera cam{};
    for (int y = 0; y < 33; ++y)
        for (int x = 0; x < 33; ++x) {
            const glm::dvec3 d = cam.ray_direction(x, y, 33, 33);
            const auto t = s.hit({0, 0, 0}, d);
            if (!t) {
                CHECK(img(x, y) == bg);
                continue;
            }
            const glm::dvec3 n = s.normal_at(*t * d);
            const double expected = 0.2 + 0.6 * std::max(n.z, 0.0);
            CHECK(img(x, y)[0] == Approx(expected).epsilon(1e-12));
        }
    // the centre pixel looks straight at the pole: N = (0,0,1), I = 0.8
    CHECK(img(16, 16)[1] == Approx(0.8).epsilon(1e-12));
}
