// Tests of material.hpp: OpenGL defaults, the seed's scalar coefficients, and the validation
// of every parameter (invalid_parameter naming it).
#include <catch2/catch.hpp>

#include "require_invalid.hpp"

#include <limits>
#include <string>

#include <illum/material.hpp>

using namespace illum;

static_assert(material<rgb_f>{}.diffuse()[0] == 0.8f);
static_assert(material<rgb_f>::coefficients(0.2f, 0.4f, 0.f, 0.f).diffuse()[1] == 0.4f);

TEMPLATE_TEST_CASE("the default material is OpenGL's (Table 2.10)", "[material]", float, double) {
    using T = TestType;
    using C = rgba<T>;
    const material<C> m;
    CHECK(m == material<C>::gl_default());
    CHECK(m.ambient() == C{{T(0.2), T(0.2), T(0.2), T(1)}});
    CHECK(m.diffuse() == C{{T(0.8), T(0.8), T(0.8), T(1)}});
    CHECK(m.specular() == C{{T(0), T(0), T(0), T(1)}});
    CHECK(m.emission() == C{{T(0), T(0), T(0), T(1)}});
    CHECK(m.shininess() == T(0));
}

TEMPLATE_TEST_CASE("coefficients() and the full constructor", "[material]", float, double) {
    using T = TestType;
    const auto m = material<rgba<T>>::coefficients(T(0.2), T(0.2), T(0.6), T(4));
    CHECK(m.ambient()[2] == T(0.2));
    CHECK(m.specular()[0] == T(0.6));
    CHECK(m.specular().alpha() == T(1));
    CHECK(m.shininess() == T(4));
    CHECK(m.emission()[0] == T(0));
    using C = rgb<T>;
    const material<C> full(C{{T(0.1), T(0.2), T(0.3)}}, C{{T(0.4), T(0.5), T(0.6)}}, C{{T(0.7), T(0.8), T(0.9)}}, T(32),
                           C{{T(0.01), T(0.02), T(0.03)}});
    CHECK(full.ambient()[2] == T(0.3));
    CHECK(full.diffuse()[0] == T(0.4));
    CHECK(full.specular()[1] == T(0.8));
    CHECK(full.emission()[2] == T(0.03));
    CHECK(full.shininess() == T(32));
    // Zero everywhere and very large (finite) values are allowed.
    CHECK_NOTHROW(material<C>(C::zero(), C::zero(), C::zero(), T(0), C::zero()));
    const T big = std::numeric_limits<T>::max();
    CHECK_NOTHROW(material<C>(C::splat(big), C::splat(big), C::splat(big), big, C::splat(big)));
}

TEMPLATE_TEST_CASE("every invalid coefficient throws invalid_parameter naming it", "[material][errors]", float, double) {
    using T = TestType;
    using C = rgba<T>;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    const C ok = C::gray_level(T(0.5));
    for (const T bad : {T(-1), T(-1e-30), nan, inf, -inf}) {
        INFO("bad value " << bad);
        C bad_colour = ok;
        bad_colour[1] = bad;
        require_invalid([&] { material<C>(bad_colour, ok, ok, T(1)); }, {"material", "ambient (k_a)", ">= 0"});
        require_invalid([&] { material<C>(ok, bad_colour, ok, T(1)); }, {"diffuse (k_d)"});
        require_invalid([&] { material<C>(ok, ok, bad_colour, T(1)); }, {"specular (k_s)"});
        require_invalid([&] { material<C>(ok, ok, ok, T(1), bad_colour); }, {"emission"});
        require_invalid([&] { material<C>(ok, ok, ok, bad); }, {"shininess (n)", ">= 0"});
        require_invalid([&] { (void)material<C>::coefficients(bad, T(0.5), T(0.5), T(1)); }, {"ambient (k_a)"});
        // the alpha channel is checked too
        C bad_alpha = ok;
        bad_alpha[3] = bad;
        require_invalid([&] { material<C>(ok, bad_alpha, ok, T(1)); }, {"diffuse (k_d)"});
    }
}

TEMPLATE_TEST_CASE("a rejected setter leaves the material unchanged", "[material][errors]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    auto m = material<C>::coefficients(T(0.2), T(0.4), T(0.6), T(8));
    const auto before = m;
    CHECK_THROWS_AS(m.set_diffuse(C{{T(0.1), T(-0.1), T(0.1)}}), invalid_parameter);
    CHECK_THROWS_AS(m.set_shininess(T(-2)), invalid_parameter);
    CHECK_THROWS_AS(m.set_emission(C::splat(std::numeric_limits<T>::quiet_NaN())), invalid_parameter);
    CHECK(m == before);
    m.set_specular(C::gray_level(T(1))).set_shininess(T(128));
    CHECK(m.specular()[0] == T(1));
    CHECK(m.shininess() == T(128));
}
