// material<C>: the surface coefficients of the illumination equation (emission e, ambient
// k_a, diffuse k_d, specular k_s, shininess n), checked where they are set.
#pragma once

#include <limits>

#include "color.hpp"
#include "error.hpp"

namespace illum {

/// Surface reflection coefficients, one colour each, plus the specular exponent n.
/// Invariants (checked by every constructor and setter, std::invalid_argument otherwise):
/// every channel finite and >= 0, n finite and >= 0. With RGBA colours the result's alpha is
/// diffuse().alpha() (OpenGL). Defaults are OpenGL's (Table 2.10): k_a 0.2, k_d 0.8, k_s 0,
/// e 0, n 0.
template <Colour C>
class material {
public:
    using colour_type = C;
    using value_type = typename C::value_type;

    /// OpenGL's default material: ambient (0.2,0.2,0.2,1), diffuse (0.8,0.8,0.8,1),
    /// specular (0,0,0,1), emission (0,0,0,1), shininess 0.
    constexpr material() noexcept
        : emission_(C::gray_level(0)), ambient_(C::gray_level(value_type(0.2))),
          diffuse_(C::gray_level(value_type(0.8))), specular_(C::gray_level(0)), shininess_(0) {}

    /// All four colours and n given. Example: `material<rgb_f>{ka, kd, ks, 32.f}`.
    constexpr material(const C& ambient, const C& diffuse, const C& specular, value_type shininess,
                       const C& emission = C::gray_level(0))
        : material() {
        set_ambient(ambient);
        set_diffuse(diffuse);
        set_specular(specular);
        set_shininess(shininess);
        set_emission(emission);
    }

    static constexpr material gl_default() noexcept { return material(); }

    /// The seed's scalar coefficients: k_a, k_d, k_s applied to every lit channel, e.g.
    /// `material<gray_f>::coefficients(0.2f, 0.2f, 0.6f, 4.f)`.
    static constexpr material coefficients(value_type k_a, value_type k_d, value_type k_s, value_type n) {
        return material(C::gray_level(k_a), C::gray_level(k_d), C::gray_level(k_s), n);
    }

    constexpr const C& emission() const noexcept { return emission_; }
    constexpr const C& ambient() const noexcept { return ambient_; }
    constexpr const C& diffuse() const noexcept { return diffuse_; }
    constexpr const C& specular() const noexcept { return specular_; }
    constexpr value_type shininess() const noexcept { return shininess_; }

    constexpr material& set_emission(const C& e) { check(e, "emission"); emission_ = e; return *this; }
    constexpr material& set_ambient(const C& k) { check(k, "ambient (k_a)"); ambient_ = k; return *this; }
    constexpr material& set_diffuse(const C& k) { check(k, "diffuse (k_d)"); diffuse_ = k; return *this; }
    constexpr material& set_specular(const C& k) { check(k, "specular (k_s)"); specular_ = k; return *this; }
    constexpr material& set_shininess(value_type n) {
        detail::require_non_negative(n, "material", "shininess (n) must be finite and >= 0");
        shininess_ = n;
        return *this;
    }

    friend constexpr bool operator==(const material&, const material&) = default;

private:
    static constexpr void check(const C& col, const char* which) {
        for (std::size_t i = 0; i < C::channels; ++i)
            if (!(col[i] >= value_type(0)) || !(col[i] <= std::numeric_limits<value_type>::max()))
                detail::fail("material", (std::string(which) + " channels must be finite and >= 0").c_str());
    }

    C emission_, ambient_, diffuse_, specular_;
    value_type shininess_;
};

} // namespace illum
