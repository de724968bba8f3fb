// Tests of color.hpp: element-wise arithmetic, constexpr use, layout, to_unorm8 rounding and
// saturation, color_cast, peak.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

#include <illum/color.hpp>

using namespace illum;

// constexpr use: the operations are usable in constant expressions.
static_assert((rgb<float>{{1, 2, 3}} + rgb<float>{{0.5f, 0.5f, 0.5f}})[2] == 3.5f);
static_assert((rgb<double>{{1, 2, 3}} * rgb<double>{{2, 3, 4}})[1] == 6.0);
static_assert((2.0f * gray<float>{{0.25f}})[0] == 0.5f);
static_assert((rgb<float>{{1, 2, 4}} / 4.f)[2] == 1.f);
static_assert(rgba<float>::gray_level(0.5f).alpha() == 1.f && rgba<float>::gray_level(0.5f)[0] == 0.5f);
static_assert(rgba<float>::splat(0.5f).alpha() == 0.5f);
static_assert(rgb<float>::zero() == rgb<float>{{0, 0, 0}});
static_assert(to_unorm8(0.5f) == 128 && to_unorm8(1.0) == 255 && to_unorm8(-3.f) == 0);
static_assert(peak(rgba<float>{{0.1f, 0.5f, 0.2f, 9.f}}) == 0.5f); // alpha is not a lit channel
static_assert(color_cast<double>(rgb<float>{{0.5f, 0.25f, 2.f}})[1] == 0.25);
static_assert(std::is_same_v<rebind_color_t<rgba<float>, double>, rgba<double>>);
static_assert(spectrum<float, 8>::lit_channels == 8 && rgba<double>::lit_channels == 3 && gray<float>::channels == 1);

TEMPLATE_TEST_CASE("colour arithmetic is element-wise", "[color]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const C a{{T(1), T(2), T(3)}}, b{{T(0.5), T(4), T(-1)}};
    CHECK((a + b) == C{{T(1.5), T(6), T(2)}});
    CHECK((a - b) == C{{T(0.5), T(-2), T(4)}});
    CHECK((a * b) == C{{T(0.5), T(8), T(-3)}});
    CHECK((a * T(2)) == C{{T(2), T(4), T(6)}});
    CHECK((T(2) * a) == (a * T(2)));
    CHECK((a / T(2)) == C{{T(0.5), T(1), T(1.5)}});
    C c = a;
    c += b;
    c -= a;
    CHECK(c == b);
    c *= a;
    CHECK(c == a * b);
    c *= T(0.5);
    c /= T(0.25);
    CHECK(c == (a * b) * T(2));
    CHECK_FALSE(a == b);
    // Alpha is an ordinary channel for arithmetic (lighting decides what to do with it).
    const rgba<T> p{{T(1), T(1), T(1), T(0.5)}};
    CHECK((p * p)[3] == T(0.25));
    // N-band spectra work the same way.
    spectrum<T, 8> s = spectrum<T, 8>::splat(T(1));
    for (std::size_t i = 0; i < 8; ++i) s[i] = T(i);
    const spectrum<T, 8> twice = s + s;
    for (std::size_t i = 0; i < 8; ++i) CHECK(twice[i] == T(2 * i));
}

TEMPLATE_TEST_CASE("NaN channels compare unequal", "[color]", float, double) {
    using T = TestType;
    const rgb<T> n{{std::numeric_limits<T>::quiet_NaN(), 0, 0}};
    CHECK_FALSE(n == n);
}

TEMPLATE_TEST_CASE("to_unorm8 rounds to nearest at the (k + 0.5) / 255 boundaries", "[color][unorm]", float, double) {
    using T = TestType;
    for (int k = 0; k < 255; ++k) {
        INFO("k = " << k);
        // k / 255 maps back to k exactly.
        CHECK(int(to_unorm8(T(k) / T(255))) == k);
        // just below (k + 0.5) / 255 rounds down to k, just above rounds up to k + 1.
        const double boundary = (k + 0.5) / 255;
        CHECK(int(to_unorm8(T(boundary * (1 - 1e-4)))) == k);
        CHECK(int(to_unorm8(T(boundary * (1 + 1e-4)))) == k + 1);
    }
    CHECK(int(to_unorm8(T(1))) == 255);
}

TEMPLATE_TEST_CASE("to_unorm8 saturates: negative, > 1, Inf and NaN", "[color][unorm]", float, double) {
    using T = TestType;
    const T inf = std::numeric_limits<T>::infinity();
    CHECK(int(to_unorm8(T(-0.0))) == 0);
    CHECK(int(to_unorm8(T(-1e-30))) == 0);
    CHECK(int(to_unorm8(T(-5))) == 0);
    CHECK(int(to_unorm8(-inf)) == 0);
    CHECK(int(to_unorm8(std::numeric_limits<T>::quiet_NaN())) == 0);
    CHECK(int(to_unorm8(T(1.0000001))) == 255);
    CHECK(int(to_unorm8(T(300))) == 255);
    CHECK(int(to_unorm8(inf)) == 255);
    CHECK(int(to_unorm8(std::numeric_limits<T>::max())) == 255);
    CHECK(int(to_unorm8(std::numeric_limits<T>::denorm_min())) == 0);
    const auto bytes = to_unorm8(rgba<T>{{T(0.5), T(2), T(-1), T(1)}});
    CHECK(bytes[0] == 128);
    CHECK(bytes[1] == 255);
    CHECK(bytes[2] == 0);
    CHECK(bytes[3] == 255);
}

TEMPLATE_TEST_CASE("gray_level, splat, zero and peak", "[color]", float, double) {
    using T = TestType;
    const auto g = rgba<T>::gray_level(T(0.3));
    CHECK(g[0] == T(0.3));
    CHECK(g[2] == T(0.3));
    CHECK(g.alpha() == T(1));
    CHECK(rgb<T>::gray_level(T(0.3)) == rgb<T>::splat(T(0.3)));
    CHECK(spectrum<T, 5>::zero() == spectrum<T, 5>::splat(T(0)));
    CHECK(peak(rgb<T>{{T(0.2), T(0.9), T(0.4)}}) == T(0.9));
    CHECK(peak(gray<T>{{T(7)}}) == T(7));
    CHECK(peak(rgba<T>{{T(0.2), T(0.1), T(0.4), T(50)}}) == T(0.4));
}

TEST_CASE("color_cast converts every channel, rounding to the target type", "[color]") {
    const rgb<double> d{{0.1, 1e-50, 3.0}};
    const rgb<float> f = color_cast<float>(d);
    CHECK(f[0] == 0.1f);
    CHECK(f[1] == 0.f); // underflows to 0 in float
    CHECK(f[2] == 3.f);
    const rgba<double> back = color_cast<double>(rgba<float>{{0.1f, 0.2f, 0.3f, 0.4f}});
    CHECK(back[0] == double(0.1f));
    CHECK(back[3] == double(0.4f));
}

TEST_CASE("layout: N tightly packed channels", "[color]") {
    STATIC_REQUIRE(sizeof(rgb<float>) == 12);
    STATIC_REQUIRE(sizeof(rgba<double>) == 32);
    STATIC_REQUIRE(sizeof(spectrum<float, 8>) == 32);
    STATIC_REQUIRE(std::is_trivially_copyable_v<rgba<double>>);
    STATIC_REQUIRE(Colour<spectrum<double, 3>>);
    STATIC_REQUIRE_FALSE(Colour<double>);
}
