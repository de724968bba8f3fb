// Errors raised where parameters enter the library (constructors, factories, the GL facade).
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace illum {

/// Thrown when a parameter violates a rule at the library's door. The message names the
/// parameter and the rule, e.g. "spot_light: direction must have non-zero length".
class invalid_parameter : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

namespace detail {

[[noreturn]] inline void fail(const char* where, const char* what) {
    throw invalid_parameter(std::string(where) + ": " + what);
}

constexpr void require(bool ok, const char* where, const char* what) {
    if (!ok) fail(where, what);
}

/// Finite (not NaN, not +-Inf), usable in constant expressions.
template <class T>
constexpr bool is_finite(T value) noexcept {
    return value == value && value <= std::numeric_limits<T>::max() && value >= std::numeric_limits<T>::lowest();
}

template <class T>
constexpr void require_finite(T value, const char* where, const char* what) {
    if (!is_finite(value)) fail(where, what);
}

template <class T>
constexpr void require_non_negative(T value, const char* where, const char* what) {
    if (!(value >= T(0)) || !is_finite(value)) fail(where, what);
}

} // namespace detail
} // namespace illum
