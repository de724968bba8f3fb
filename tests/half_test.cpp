// Tests of half.hpp: binary16 decoding of all 65536 patterns, round trips, ties to even at every midpoint, overflow/underflow limits, single rounding from double, and rgb<half> as a storage colour.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <illum/half.hpp>
#include <illum/light.hpp>
#include <illum/material.hpp>

using illum::half;

namespace {

/// The value of a binary16 pattern from its definition (independent of the implementation).
double reference_value(std::uint16_t h) {
    const int sign = h >> 15, exponent = (h >> 10) & 0x1f, fraction = h & 0x3ff;
    double v;
    if (exponent == 0) v = std::ldexp(double(fraction), -24);
    else if (exponent == 31) v = fraction ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    else v = std::ldexp(1.0 + fraction / 1024.0, exponent - 15);
    return sign ? -v : v;
}

bool is_nan_bits(std::uint16_t h) { return (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0; }

} // namespace

TEST_CASE("half: every one of the 65536 patterns decodes to its defined value and round-trips", "[half]") {
    int checked = 0;
    for (std::uint32_t b = 0; b <= 0xffffu; ++b) {
        const auto bits = std::uint16_t(b);
        const float f = half::from_bits(bits);
        const double expected = reference_value(bits);
        if (is_nan_bits(bits)) {
            REQUIRE(std::isnan(f));
            REQUIRE(is_nan_bits(half(f).bits)); // NaN stays NaN
            REQUIRE((half(f).bits & 0x3ffu) == ((bits & 0x3ffu) | 0x200u)); // quiet bit set, payload kept
            REQUIRE((half(f).bits & 0x8000u) == (bits & 0x8000u));
            continue;
        }
        REQUIRE(double(f) == expected);
        REQUIRE(std::signbit(f) == bool(bits >> 15));
        REQUIRE(half(f).bits == bits);          // float -> half exact for representable values
        REQUIRE(half(double(f)).bits == bits);  // and from double
        ++checked;
    }
    CHECK(checked == 65536 - 2 * 1023);
}

TEST_CASE("half: midpoints round to the even neighbour, points beside them to the nearer", "[half]") {
    // Every pair of adjacent non-negative finite halves a < b (and the pair 65504, 2^16 which
    // is where overflow starts). The midpoint is exact in float and double.
    for (std::uint32_t b = 0; b < 0x7c00u; ++b) {
        const auto lo = std::uint16_t(b), hi = std::uint16_t(b + 1);
        const double a = reference_value(lo);
        const double c = hi == 0x7c00u ? 65536.0 : reference_value(hi);
        const double mid = (a + c) / 2;
        const std::uint16_t even = (lo & 1u) ? hi : lo;
        REQUIRE(half(mid).bits == even);
        REQUIRE(half(float(mid)).bits == even);
        REQUIRE(half(-mid).bits == (even | 0x8000u));
        // one float ulp either side of the tie rounds to the nearer neighbour
        REQUIRE(half(std::nextafter(float(mid), 0.f)).bits == lo);
        REQUIRE(half(std::nextafter(float(mid), 1e9f)).bits == hi);
        REQUIRE(half(std::nextafter(mid, 0.0)).bits == lo);
        REQUIRE(half(std::nextafter(mid, 1e9)).bits == hi);
    }
}

TEST_CASE("half: limits, overflow to Inf, underflow to signed zero", "[half]") {
    CHECK(float(half::max()) == 65504.f);
    CHECK(float(half::min_normal()) == std::ldexp(1.f, -14));
    CHECK(float(half::denorm_min()) == std::ldexp(1.f, -24));
    CHECK(std::isinf(float(half::infinity())));
    CHECK(half(65519.996f).bits == 0x7bffu); // below the tie 65520: 65504
    CHECK(half(65520.f).bits == 0x7c00u);    // the tie with 2^16 rounds to "even" = Inf
    CHECK(half(1e30f).bits == 0x7c00u);
    CHECK(half(-1e300).bits == 0xfc00u);
    CHECK(half(std::numeric_limits<float>::infinity()).bits == 0x7c00u);
    CHECK(half(-std::numeric_limits<double>::infinity()).bits == 0xfc00u);
    CHECK(half(std::ldexp(1.0, -25)).bits == 0x0000u); // tie between 0 and 2^-24: to even (0)
    CHECK(half(std::nextafter(std::ldexp(1.0, -25), 1.0)).bits == 0x0001u);
    CHECK(half(std::ldexp(1.f, -26)).bits == 0x0000u);
    CHECK(half(-std::ldexp(1.f, -26)).bits == 0x8000u); // sign of zero kept
    CHECK(half(std::numeric_limits<float>::denorm_min()).bits == 0x0000u);
    CHECK(half(-0.f).bits == 0x8000u);
    CHECK(half(0).bits == 0x0000u);
    CHECK(half(2049).bits == half(2048.f).bits); // integers: 2049 ties between 2048 and 2050, to even
    CHECK(half(70000).bits == 0x7c00u);
    // the carry out of the fraction moves to the next binade
    CHECK(half(std::nextafter(2.f - std::ldexp(1.f, -11), 2.f)).bits == 0x4000u); // -> 2.0
    CHECK(half(std::ldexp(1.f, -14) - std::ldexp(1.f, -26)).bits == 0x0400u);      // subnormal carries to min normal
}

TEST_CASE("half: a double is rounded once, not through float", "[half]") {
    // x = 1 + 2^-11 + 2^-40 lies just above the tie between 1 and 1 + 2^-10. Rounded to float
    // first it would become the tie 1 + 2^-11 and then go to even (1.0); correctly rounded it is
    // 1 + 2^-10.
    const double x = 1.0 + std::ldexp(1.0, -11) + std::ldexp(1.0, -40);
    CHECK(float(x) == float(1.0 + std::ldexp(1.0, -11)));
    CHECK(half(float(x)).bits == 0x3c00u);
    CHECK(half(x).bits == 0x3c01u);
}

TEST_CASE("half: relative rounding error of random normal values is at most 2^-11", "[half]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> exponent(-14, 15.99), mantissa(1, 2);
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
        const double x = std::ldexp(mantissa(rng), int(std::floor(exponent(rng))));
        if (x >= 65504) continue;
        const double e = std::abs(double(float(half(x))) - x) / x;
        worst = std::max(worst, e);
    }
    CHECK(worst <= std::ldexp(1.0, -11));
    CHECK(worst > std::ldexp(1.0, -12)); // the bound is reached, not loose
}

#if defined(__FLT16_MANT_DIG__) && !defined(__clang__)
TEST_CASE("half: agrees with the compiler's _Float16 conversions", "[half]") {
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::uint32_t> any_bits;
    for (int i = 0; i < 1000000; ++i) {
        const float x = std::bit_cast<float>(any_bits(rng)) * (i % 2 ? 1.f : 0x1p-100f);
        if (std::isnan(x)) continue;
        const _Float16 r = static_cast<_Float16>(x);
        REQUIRE(half(x).bits == std::bit_cast<std::uint16_t>(r));
    }
}
#endif

TEST_CASE("half: rgb<half> stores colours at 6 bytes, arithmetic rounds each channel", "[half]") {
    STATIC_REQUIRE(illum::Colour<illum::rgb_h>);
    STATIC_REQUIRE(!illum::Scalar<half>);
    STATIC_REQUIRE(sizeof(illum::rgb_h) == 6);
    const illum::rgb_f c{{0.1f, 1.5f, 3000.7f}};
    const illum::rgb_h stored = illum::color_cast<half>(c);
    const illum::rgb_f back = illum::color_cast<float>(stored);
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(back[k] == float(half(c[k])));
        CHECK(std::abs(back[k] - c[k]) <= std::ldexp(std::abs(c[k]), -11));
    }
    CHECK(back[2] == 3000.f); // spacing 2 in [2048, 4096): 3000.7 -> 3000
    const illum::rgb_h sum = stored + stored;
    CHECK(float(sum[1]) == 3.f);
    CHECK(illum::rgb_h::zero()[0].bits == 0);
    CHECK(float(illum::rgba_h::gray_level(half(0.5f))[3]) == 1.f);
}

TEST_CASE("half: numeric_limits describes binary16, so materials and lights of rgb<half> are checked by value",
          "[half][limits]") {
    using namespace illum;
    using L = std::numeric_limits<half>;
    STATIC_REQUIRE(L::is_specialized);
    CHECK(float(L::max()) == 65504.0f);
    CHECK(float(L::lowest()) == -65504.0f);
    CHECK(float(L::min()) == std::ldexp(1.0f, -14));
    CHECK(float(L::denorm_min()) == std::ldexp(1.0f, -24));
    CHECK(float(L::epsilon()) == std::ldexp(1.0f, -10));
    CHECK(float(half(1.0f + std::ldexp(1.0f, -10))) - 1.0f == float(L::epsilon())); // 1 + eps is the next half
    CHECK(float(L::round_error()) == 0.5f);
    CHECK(std::isinf(float(L::infinity())));
    CHECK(std::isnan(float(L::quiet_NaN())));
    CHECK(std::isnan(float(L::signaling_NaN())));
    CHECK(L::digits == 11);
    CHECK(std::ldexp(1.0f, L::max_exponent - 1) * (2 - float(L::epsilon())) == 65504.0f);
    CHECK(std::ldexp(1.0f, L::min_exponent - 1) == float(L::min()));
    // before the specialisation max() was half(): 0.2 was "not finite"
    CHECK_NOTHROW(material<rgb_h>(rgb_h::gray_level(0.2f), rgb_h::gray_level(0.8f), rgb_h::gray_level(0), half(0.0f)));
    CHECK_NOTHROW(ambient_light<rgb_h>{rgb_h::gray_level(0.5f)});
    CHECK_THROWS_AS(ambient_light<rgb_h>{rgb_h::gray_level(L::infinity())}, invalid_parameter);
    CHECK_THROWS_AS(material<rgb_h>(rgb_h::gray_level(-0.5f), rgb_h::gray_level(0.8f), rgb_h::gray_level(0), half(0.0f)),
                    invalid_parameter);
}
