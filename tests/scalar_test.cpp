// Tests of scalar.hpp: the Scalar concept, the scalar rules of max / min / abs / positive_part /
// select (NaN and signed zeros included: the batch instructions are checked against these in
// simd_test), and any_lane / all_lanes for plain scalars and for a batch type without traits.
#include <illum/scalar.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

using namespace illum;

namespace {
template <class T>
bool same_bits(T a, T b) {
    if constexpr (sizeof(T) == 4)
        return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
    else
        return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// A batch-like type whose scalar_traits give no any() or all().
struct opaque {
    float v;
};
} // namespace

template <>
struct illum::scalar_traits<opaque> {
    using mask = int;
    using element = float;
};

static_assert(Scalar<float> && Scalar<double>);
static_assert(!Scalar<int*>);
static_assert(std::is_same_v<mask_t<float>, bool> && std::is_same_v<element_t<double>, double>);

TEMPLATE_TEST_CASE("max and min are a > b ? a : b and a < b ? a : b, NaN and signed zeros included", "[scalar]", float,
                   double) {
    using T = TestType;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    CHECK(illum::max(T(1), T(2)) == T(2));
    CHECK(illum::min(T(1), T(2)) == T(1));
    CHECK(illum::max(-inf, inf) == inf);
    // a NaN comparison is false: the second operand
    CHECK(same_bits(illum::max(nan, T(3)), T(3)));
    CHECK(std::isnan(illum::max(T(3), nan)));
    CHECK(same_bits(illum::min(nan, T(3)), T(3)));
    CHECK(std::isnan(illum::min(T(3), nan)));
    // +0 and -0 compare equal: the second operand
    CHECK(same_bits(illum::max(T(0), -T(0)), -T(0)));
    CHECK(same_bits(illum::max(-T(0), T(0)), T(0)));
    CHECK(same_bits(illum::min(T(0), -T(0)), -T(0)));
}

TEMPLATE_TEST_CASE("positive_part maps negatives, -0 and NaN to +0; abs and select", "[scalar]", float, double) {
    using T = TestType;
    const T nan = std::numeric_limits<T>::quiet_NaN();
    CHECK(positive_part(T(2.5)) == T(2.5));
    CHECK(same_bits(positive_part(T(-1)), T(0)));
    CHECK(same_bits(positive_part(-T(0)), T(0)));
    CHECK(same_bits(positive_part(nan), T(0)));
    CHECK(illum::abs(T(-3)) == T(3));
    CHECK(illum::abs(T(3)) == T(3));
    CHECK(select(true, T(1), T(2)) == T(1));
    CHECK(select(false, T(1), T(2)) == T(2));
    CHECK(illum::sqrt(T(9)) == T(3));
}

TEST_CASE("any_lane and all_lanes: the mask itself for scalars; conservative for a batch without traits", "[scalar]") {
    CHECK(any_lane<float>(true));
    CHECK_FALSE(any_lane<float>(false));
    CHECK(all_lanes<double>(true));
    CHECK_FALSE(all_lanes<double>(false));
    // no any(): every mask counts as set (work is never skipped); no all(): never all (the
    // general path is always taken)
    CHECK(any_lane<opaque>(0));
    CHECK_FALSE(all_lanes<opaque>(1));
}
