// Tests of overflow.hpp: clamp, keep_hdr, divide_by_peak (with and without overflow), and the
// material adjustment with max_intensity bounds that the shader really reaches.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <illum/overflow.hpp>
#include <illum/simd.hpp>

#include "require_invalid.hpp"

using namespace illum;

static_assert(OverflowPolicy<clamp_overflow, rgb<double>> && OverflowPolicy<divide_by_peak, gray<float>> &&
              OverflowPolicy<keep_hdr, spectrum<float, 8>>);

TEMPLATE_TEST_CASE("clamp_overflow: each channel to [0, maximum], NaN to 0", "[overflow][clamp]", float, double) {
    using T = TestType;
    using C = rgba<T>;
    const C c{{T(-1), T(0.5), T(2), T(1.5)}};
    CHECK(clamp_overflow{}.map(c) == C{{T(0), T(0.5), T(1), T(1)}});
    CHECK(clamp_overflow{0.8f}.map(c) == C{{T(0), T(0.5), T(0.8f), T(1)}}); // alpha: [0, 1], not [0, maximum]
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    CHECK(clamp_overflow{}.map(C{{nan, inf, -inf, T(1)}}) == C{{T(0), T(1), T(0), T(1)}});
    // a value inside the range is untouched, bit for bit
    CHECK(clamp_overflow{}.map(C{{T(0.123), T(0), T(1), T(0.999)}}) == C{{T(0.123), T(0), T(1), T(0.999)}});
}

TEST_CASE("clamp_overflow and divide_by_peak reject a maximum that is not finite and > 0", "[overflow][validation]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (const float bad : {0.0f, -0.0f, -1.0f, nan, inf, -inf}) {
        INFO("maximum = " << bad);
        require_invalid([&] { (void)clamp_overflow{bad}; }, {"clamp_overflow", "maximum", "finite and > 0"});
        require_invalid([&] { (void)divide_by_peak{bad}; }, {"divide_by_peak", "maximum", "finite and > 0"});
        require_invalid([&] { (void)divide_by_peak{bad, true}; }, {"divide_by_peak", "maximum"});
    }
    // the defaults and any finite positive bound, the smallest denormal included
    CHECK(clamp_overflow{}.maximum() == 1.0f);
    CHECK(divide_by_peak{}.maximum() == 1.0f);
    CHECK_FALSE(divide_by_peak{}.always());
    CHECK(divide_by_peak{2.0f, true}.always());
    CHECK(clamp_overflow{std::numeric_limits<float>::denorm_min()}.maximum() == std::numeric_limits<float>::denorm_min());
    CHECK(clamp_overflow{std::numeric_limits<float>::max()}.maximum() == std::numeric_limits<float>::max());
    static_assert(clamp_overflow{0.5f}.maximum() == 0.5f); // usable in constant expressions
}

TEMPLATE_TEST_CASE("keep_hdr keeps values above 1", "[overflow][hdr]", float, double) {
    using T = TestType;
    const rgb<T> c{{T(5), T(0.25), T(1e10)}};
    CHECK(keep_hdr{}.map(c) == c);
    std::vector<rgb<T>> pixels{c, c};
    keep_hdr{}.resolve(image_view<rgb<T>>(pixels.data(), 2, 1));
    CHECK(pixels[1] == c);
}

TEMPLATE_TEST_CASE("divide_by_peak: divides by the frame's peak only when it overflows", "[overflow][peak]", float, double) {
    using T = TestType;
    using C = rgba<T>;
    auto frame = [] {
        return std::vector<C>{C{{T(4), T(1), T(0), T(0.5)}}, C{{T(2), T(3), T(0.5), T(0.25)}}, C{{T(0), T(0), T(0), T(1)}}};
    };
    // Peak 4 > 1: every lit channel / 4; alpha untouched.
    auto over = frame();
    divide_by_peak{}.resolve(image_view<C>(over.data(), 3, 1));
    CHECK(over[0] == C{{T(1), T(0.25), T(0), T(0.5)}});
    CHECK(over[1] == C{{T(0.5), T(0.75), T(0.125), T(0.25)}});
    CHECK(over[2] == C{{T(0), T(0), T(0), T(1)}});
    // Peak 0.8 <= 1: left alone by default; normalised to 1 with `always`.
    std::vector<C> dim{C{{T(0.8), T(0.4), T(0.2), T(1)}}, C{{T(0.1), T(0), T(0), T(1)}}};
    auto dim_copy = dim;
    divide_by_peak{}.resolve(image_view<C>(dim.data(), 2, 1));
    CHECK(dim == dim_copy);
    divide_by_peak{1, true}.resolve(image_view<C>(dim.data(), 2, 1));
    CHECK(dim[0][0] == T(1));
    CHECK(double(dim[0][1]) == Approx(0.5).epsilon(1e-7));
    CHECK(double(dim[1][0]) == Approx(0.125).epsilon(1e-7));
    CHECK(dim[1][3] == T(1));
    // Another maximum: the peak maps to it.
    auto half = frame();
    divide_by_peak{0.5f}.resolve(image_view<C>(half.data(), 3, 1));
    CHECK(half[0][0] == T(0.5));
    CHECK(half[1][1] == T(0.375));
    // An all-black frame stays black (no 0/0).
    std::vector<C> black(4, C::zero());
    divide_by_peak{1, true}.resolve(image_view<C>(black.data(), 2, 2));
    CHECK(black[3] == C::zero());
    // map() turns NaN, Inf and negative values into 0 before the peak is taken.
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    CHECK(divide_by_peak{}.map(C{{nan, inf, T(-2), T(0.5)}}) == C{{T(0), T(0), T(0), T(0.5)}});
    CHECK(divide_by_peak{}.map(C{{T(7), T(0), T(0), T(0)}})[0] == T(7));
}

/// Overflow::map_lit on a batch of channel values gives, lane by lane, the bits map() gives each
/// value: the rule the SIMD rasterizer applies to Gouraud and flat pixels in lanes.
template <class Overflow>
void check_lanes_match_map(const Overflow& overflow) {
    namespace stdx = std::experimental;
    using B = stdx::fixed_size_simd<float, 16>;
    constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float values[16] = {-1.0f, -0.0f, 0.0f, 1e-40f, 0.25f, 0.8f, 0.8000001f, 1.0f,
                              1.5f,  3e38f, std::numeric_limits<float>::max(), inf, -inf, nan, -nan, 2.0f};
    B lanes;
    lanes.copy_from(values, stdx::element_aligned);
    const B mapped = overflow.map_lit(lanes);
    for (std::size_t i = 0; i < 16; ++i) {
        INFO("lane " << i << " value " << values[i]);
        const float expected = overflow.map(gray<float>{{values[i]}})[0];
        CHECK(std::bit_cast<std::uint32_t>(float(mapped[i])) == std::bit_cast<std::uint32_t>(expected));
        CHECK(std::bit_cast<std::uint32_t>(overflow.map_lit(values[i])) == std::bit_cast<std::uint32_t>(expected));
    }
}

TEST_CASE("clamp_overflow's rule bit for bit: c > 0 ? (c < maximum ? c : maximum) : +0", "[overflow][clamp]") {
    namespace stdx = std::experimental;
    using B = stdx::native_simd<float>;
    constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<float> values{-1.0f, -0.0f, 0.0f, 1e-45f, 1e-40f, 0.25f, 0.8f, 0.8000001f, 1.0f, 1.5f,
                                    std::numeric_limits<float>::max(), inf, -inf, nan, -nan, -1e-45f};
    for (const float top : {1.0f, 0.8f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()}) {
        const clamp_overflow clamp{top};
        for (std::size_t first = 0; first < values.size(); ++first) {
            const B c([&](auto i) { return values[(first + i) % values.size()]; });
            const B lanes = clamp.map_lit(c);
            for (std::size_t i = 0; i < B::size(); ++i) {
                const float v = values[(first + i) % values.size()];
                const float want = v > 0.0f ? (v < top ? v : top) : 0.0f; // +0 for NaN, -0 and below
                INFO("maximum " << top << " value " << v);
                CHECK(std::bit_cast<std::uint32_t>(float(lanes[i])) == std::bit_cast<std::uint32_t>(want));
                CHECK(std::bit_cast<std::uint32_t>(clamp.map_lit(v)) == std::bit_cast<std::uint32_t>(want));
            }
        }
    }
}

TEST_CASE("map_lit: the per-pixel policies' rule in lanes equals map() bit for bit", "[overflow][lanes]") {
    check_lanes_match_map(clamp_overflow{});
    check_lanes_match_map(clamp_overflow{0.8f});
    check_lanes_match_map(keep_hdr{});
    check_lanes_match_map(divide_by_peak{});
    STATIC_REQUIRE(clamp_overflow{0.5f}.map_lit(2.0f) == 0.5f); // constexpr, as map is
}

TEMPLATE_TEST_CASE("divide_by_peak honours the image_view stride", "[overflow][peak]", float, double) {
    using T = TestType;
    using C = gray<T>;
    // 2 x 2 view with stride 3: the padding column holds a huge value that must be ignored.
    std::vector<C> storage{C{{T(2)}}, C{{T(1)}}, C{{T(100)}}, C{{T(0.5)}}, C{{T(4)}}, C{{T(100)}}};
    divide_by_peak{}.resolve(image_view<C>(storage.data(), 2, 2, 3));
    CHECK(storage[0][0] == T(0.5));
    CHECK(storage[4][0] == T(1));
    CHECK(storage[2][0] == T(100));
    CHECK(storage[5][0] == T(100));
}

TEMPLATE_TEST_CASE("max_intensity is the bound the shader reaches with N = L = V", "[overflow][bound]", float, double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(C::gray_level(T(0.5)), C{{T(0.9), T(0.6), T(0.3)}}, C::gray_level(T(0.8)), T(16), C{{T(0.1), T(0), T(0)}});
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(T(0.4))},
                                   directional_light<C>{{0, 0, 1}, C::gray_level(T(0.2)), C::gray_level(T(1)), C::gray_level(T(2))},
                                   point_light<C>({0, 0, 3}, C::gray_level(T(0.2)), C::gray_level(T(2)), C::gray_level(T(1)),
                                                  attenuation(2, 0, 0))};
    const C bound = max_intensity(m, lights);
    // e + 0.4*0.5 + (0.2*0.5 + 1 k_d + 2*0.8) + (1/2)(0.2*0.5 + 2 k_d + 0.8), channel 0: k_d = 0.9
    const double expected0 = 0.1 + 0.2 + (0.1 + 0.9 + 1.6) + 0.5 * (0.1 + 1.8 + 0.8);
    CHECK(double(bound[0]) == Approx(expected0).epsilon(1e-6));
    CHECK(double(bound[2]) == Approx(0.2 + (0.1 + 0.3 + 1.6) + 0.5 * (0.1 + 0.6 + 0.8)).epsilon(1e-6));
    // Reached: at the origin with N = +z and V = +z every cosine and power is 1, att = 1/2.
    const C lit = make_shader(m, lights, blinn_phong{})(glm::vec<3, T>(0), glm::vec<3, T>(0, 0, 1));
    for (std::size_t i = 0; i < 3; ++i) CHECK(double(lit[i]) == Approx(double(bound[i])).epsilon(1e-6));
    // With k0 = 0 there is no finite bound...
    const auto unbounded = std::tuple{point_light<C>({0, 0, 1}, C::gray_level(1), attenuation(0, 1, 0))};
    CHECK(std::isinf(max_intensity(m, unbounded)[0]));
    // ...except on a channel the light cannot reach at all: 0, not Inf * 0 = NaN.
    const auto red_only = std::tuple{point_light<C>({0, 0, 1}, C{{T(1), T(0), T(0)}}, attenuation(0, 0, 1))};
    const C red_bound = max_intensity(material<C>::coefficients(T(0.2), T(0.5), T(0), T(1)), red_only);
    CHECK(std::isinf(red_bound[0]));
    CHECK(red_bound[1] == T(0));
    CHECK(red_bound[2] == T(0));
}

TEMPLATE_TEST_CASE("adjust_material scales e, k_a, k_d, k_s so the reached maximum is 1", "[overflow][adjust]", float,
                   double) {
    using T = TestType;
    using C = rgb<T>;
    const material<C> m(C::gray_level(T(0.5)), C{{T(0.9), T(0.6), T(0.3)}}, C::gray_level(T(0.8)), T(16), C{{T(0.1), T(0), T(0)}});
    const auto lights = std::tuple{ambient_light<C>{C::gray_level(T(0.4))},
                                   directional_light<C>{{0, 0, 1}, C::gray_level(T(1))},
                                   directional_light<C>{{0, 0, 1}, C::gray_level(T(1))}};
    // bound channel 0 = 0.1 + 0.2 + 2 (0.9 + 0.8) = 3.7: every coefficient scaled by 1/3.7.
    const material<C> adjusted = adjust_material(m, lights);
    CHECK(double(adjusted.diffuse()[0]) == Approx(0.9 / 3.7).epsilon(1e-6));
    CHECK(double(adjusted.emission()[0]) == Approx(0.1 / 3.7).epsilon(1e-6));
    CHECK(double(adjusted.ambient()[1]) == Approx(0.5 / 3.7).epsilon(1e-6));
    CHECK(adjusted.shininess() == m.shininess());
    const C bound = max_intensity(adjusted, lights);
    CHECK(peak(bound) <= T(1));
    CHECK(double(peak(bound)) == Approx(1).epsilon(1e-6));
    // The shader reaches it: the brightest point is 1 (up to rounding), never above.
    const C lit = make_shader(adjusted, lights, phong{})(glm::vec<3, T>(0), glm::vec<3, T>(0, 0, 1));
    CHECK(double(lit[0]) == Approx(1).epsilon(1e-6));
    CHECK(double(lit[0]) <= 1 + 1e-6);
    // Another maximum.
    CHECK(double(peak(max_intensity(adjust_material(m, lights, T(0.5)), lights))) == Approx(0.5).epsilon(1e-6));
    // A material that cannot overflow is returned unchanged.
    const auto dim = material<C>::coefficients(T(0.1), T(0.2), T(0.1), T(4));
    CHECK(adjust_material(dim, lights) == dim);
}

TEMPLATE_TEST_CASE("adjust_material rejects unbounded light sets and bad maxima", "[overflow][adjust][errors]", float,
                   double) {
    using T = TestType;
    using C = rgb<T>;
    const auto m = material<C>::coefficients(T(0.2), T(0.8), T(0.5), T(4));
    const auto unbounded = std::tuple{point_light<C>({0, 0, 1}, C::gray_level(1), attenuation(0, 0, 1))};
    CHECK_THROWS_WITH(adjust_material(m, unbounded), Catch::Contains("adjust_material") && Catch::Contains("no finite maximum"));
    const auto bounded = std::tuple{directional_light<C>{{0, 0, 1}, C::gray_level(1)}};
    for (const T bad : {T(0), T(-1), std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
        INFO("maximum " << bad);
        CHECK_THROWS_AS(adjust_material(m, bounded, bad), invalid_parameter);
        CHECK_THROWS_WITH(adjust_material(m, bounded, bad), Catch::Contains("maximum"));
    }
}
