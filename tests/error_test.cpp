// Tests of error.hpp: invalid_parameter's message is "<where>: <what>", and the checks behind
// every door of the library (require, is_finite, require_finite, require_non_negative).
#include <illum/error.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>

using namespace illum;

static_assert(std::is_base_of_v<std::invalid_argument, invalid_parameter>);

TEST_CASE("require throws invalid_parameter \"where: what\" when the rule fails", "[error]") {
    CHECK_NOTHROW(detail::require(true, "spot_light", "never"));
    try {
        detail::require(false, "spot_light", "direction must have non-zero length");
        FAIL("no exception");
    } catch (const invalid_parameter& e) {
        CHECK(std::string(e.what()) == "spot_light: direction must have non-zero length");
    }
}

TEMPLATE_TEST_CASE("is_finite, require_finite and require_non_negative", "[error]", float, double) {
    using T = TestType;
    using L = std::numeric_limits<T>;
    static_assert(detail::is_finite(T(1)) && !detail::is_finite(L::infinity())); // usable in constant expressions
    CHECK(detail::is_finite(L::max()));
    CHECK(detail::is_finite(L::lowest()));
    CHECK(detail::is_finite(L::denorm_min()));
    CHECK_FALSE(detail::is_finite(L::infinity()));
    CHECK_FALSE(detail::is_finite(-L::infinity()));
    CHECK_FALSE(detail::is_finite(L::quiet_NaN()));
    CHECK_NOTHROW(detail::require_finite(T(-1), "x", "y"));
    CHECK_THROWS_WITH(detail::require_finite(L::quiet_NaN(), "material", "shininess must be finite"),
                      "material: shininess must be finite");
    CHECK_NOTHROW(detail::require_non_negative(T(0), "x", "y"));
    CHECK_NOTHROW(detail::require_non_negative(-T(0), "x", "y")); // -0 >= 0
    CHECK_THROWS_AS(detail::require_non_negative(T(-1e-30), "x", "y"), invalid_parameter);
    CHECK_THROWS_AS(detail::require_non_negative(L::infinity(), "x", "y"), invalid_parameter);
    CHECK_THROWS_AS(detail::require_non_negative(L::quiet_NaN(), "x", "y"), invalid_parameter);
}
