// Tests of vec.hpp: vec3<S> is glm's vector for float and double and batch_vec3 for batches,
// dot3 and reflect_about (R = 2 (N.L) N - L) on exact values.
#include <illum/vec.hpp>

#include <catch2/catch.hpp>

#include <type_traits>

#include <glm/vec3.hpp>

using namespace illum;

static_assert(std::is_same_v<vec3<float>, glm::vec3> && std::is_same_v<vec3<double>, glm::dvec3>);
static_assert(std::is_same_v<scalar_of<glm::dvec3>, double> && std::is_same_v<scalar_of<const glm::vec3&>, float>);

TEST_CASE("dot3 and reflect_about on exact values", "[vec]") {
    CHECK(dot3(glm::vec3(1, 2, 3), glm::vec3(4, -5, 6)) == 12.0f);
    // L at 45 degrees in the xz plane about N = +z mirrors to (-1, 0, 1) / sqrt 2 (here unscaled)
    CHECK(reflect_about(glm::vec3(1, 0, 1), glm::vec3(0, 0, 1)) == glm::vec3(-1, 0, 1));
    // along N: R = L; perpendicular to N: R = -L
    CHECK(reflect_about(glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1)) == glm::dvec3(0, 0, 1));
    CHECK(reflect_about(glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)) == glm::dvec3(0, -1, 0));
    // R has L's length for unit N and the same angle to N: R.N = L.N
    const glm::dvec3 l(0.48, 0.6, 0.64), n(0, 0.6, 0.8);
    const glm::dvec3 r = reflect_about(l, n);
    CHECK(dot3(r, n) == Approx(dot3(l, n)).epsilon(1e-15));
    CHECK(dot3(r, r) == Approx(dot3(l, l)).epsilon(1e-15));
}

TEST_CASE("batch_vec3 holds one scalar per axis: arithmetic, dot3 and reflect_about as glm's", "[vec]") {
    using V = detail::batch_vec3<double>;
    const V a(1.0, 2.0, 3.0), b(-1.0, 0.5, 2.0);
    CHECK(dot3(a, b) == 6.0);
    const V sum = a + b, difference = a - b, negated = -a, scaled = 2.0 * a, scaled_right = a * 2.0;
    CHECK((sum.x == 0.0 && sum.y == 2.5 && sum.z == 5.0));
    CHECK((difference.x == 2.0 && difference.y == 1.5 && difference.z == 1.0));
    CHECK((negated.x == -1.0 && negated.y == -2.0 && negated.z == -3.0));
    CHECK((scaled.x == 2.0 && scaled.y == 4.0 && scaled.z == 6.0));
    CHECK((scaled_right.x == 2.0 && scaled_right.y == 4.0 && scaled_right.z == 6.0));
    const V from_glm(glm::vec3(0.5f, -0.25f, 4));
    CHECK((from_glm.x == 0.5 && from_glm.y == -0.25 && from_glm.z == 4.0));
    const V r = reflect_about(V(1.0, 0.0, 1.0), V(0.0, 0.0, 1.0));
    CHECK((r.x == -1.0 && r.y == 0.0 && r.z == 1.0));
}
