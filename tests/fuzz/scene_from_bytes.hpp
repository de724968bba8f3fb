// Fuzzing hooks: turns arbitrary input bytes into illum scenes (material, lights, shaded points) and
// states the oracle every shaded colour must satisfy; shared by the fuzz targets.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include <glm/vec3.hpp>

#include <illum/color.hpp>
#include <illum/error.hpp>
#include <illum/light.hpp>
#include <illum/material.hpp>
#include <illum/math.hpp>

namespace illum::fuzz {

/// Reads the fuzzer's bytes front to back; past the end every read yields 0, so any input
/// (including the empty one) decodes to some scene.
class byte_source {
public:
    byte_source(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

    std::uint8_t byte() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t(0); }
    bool exhausted() const noexcept { return pos_ >= size_; }

    /// A value of T made of the next sizeof(T) bytes: any bit pattern, NaN and Inf included.
    template <class T>
    T raw() noexcept {
        unsigned char bytes[sizeof(T)];
        for (auto& b : bytes) b = byte();
        T value;
        std::memcpy(&value, bytes, sizeof(T));
        return value;
    }

    /// A number for a scene parameter. A leading mode byte picks: any float bit pattern, a
    /// value from a table of edge cases (0, 1, denormals, 1e-7 steps, huge, negative, NaN, Inf),
    /// byte/255 in [0, 1], or a signed byte / 16. Mixing the forms lets the fuzzer reach valid
    /// constructors often while still trying every bit pattern.
    float number() noexcept {
        static constexpr float table[] = {
            0.f, 1.f, 0.5f, 2.f, -1.f, -0.f, 1e-7f, -1e-7f, 1.f - 1e-7f, 1.f + 1e-7f,
            1e-20f, 1e20f, 1e-30f, 1e30f, 1e-38f, 1e-45f, 3.4e38f, -3.4e38f, 4.f, 16.f,
            64.f, 90.f, 91.f, 128.f, 180.f, 179.9f, 1e4f, 1e6f, 1e-6f, 0.2f, 0.8f,
            std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
            -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min(),
            std::numeric_limits<float>::min(), std::numeric_limits<float>::max()};
        switch (byte() & 3u) {
        case 0: return raw<float>();
        case 1: return table[byte() % (sizeof(table) / sizeof(table[0]))];
        case 2: return float(byte()) / 255.f;
        default: return float(static_cast<std::int8_t>(byte())) / 16.f;
        }
    }
    glm::vec3 vector() noexcept {
        const float x = number(), y = number(), z = number();
        return {x, y, z};
    }
    template <Colour C>
    C colour() noexcept {
        C c = C::zero();
        for (std::size_t i = 0; i < C::channels; ++i) c[i] = typename C::value_type(number());
        return c;
    }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

/// A scene decoded from bytes: whatever parameters the library's constructors accepted
/// (rejected ones are counted, not kept), plus points and normals to shade.
template <Colour C>
struct fuzz_scene {
    using value_type = typename C::value_type;
    material<C> surface{};
    std::vector<ambient_light<C>> ambient_lights;
    std::vector<directional_light<C>> directional_lights;
    std::vector<point_light<C>> point_lights;
    std::vector<spot_light<C>> spot_lights;
    std::vector<glm::vec<3, value_type>> positions;
    std::vector<glm::vec<3, value_type>> normals; ///< unit length or zero
    glm::vec3 eye{0, 0, 0};
    glm::vec3 view_direction{0, 0, 1}; ///< unit length
    std::size_t rejected = 0;          ///< parameters a constructor refused (invalid_parameter)
};

namespace detail {
template <class F>
bool accepted(F&& make, std::size_t& rejected) {
    try {
        make();
        return true;
    } catch (const invalid_parameter&) {
        ++rejected;
        return false;
    }
}
} // namespace detail

/// Decodes a scene: a material, up to 3 lights of each kind (any parameters, the constructors
/// decide), up to 8 points with normals, a local eye and an infinite view direction. Normals
/// are made unit (or zero) with safe_normalize, since the shader's contract is a unit normal;
/// points are arbitrary.
template <Colour C>
fuzz_scene<C> scene_from_bytes(byte_source& in) {
    using T = typename C::value_type;
    fuzz_scene<C> scene;
    const C ka = in.colour<C>(), kd = in.colour<C>(), ks = in.colour<C>(), e = in.colour<C>();
    const T n = T(in.number());
    detail::accepted([&] { scene.surface = material<C>(ka, kd, ks, n, e); }, scene.rejected);

    const std::uint8_t counts = in.byte();
    const int ambient_count = counts & 1u, directional_count = (counts >> 1) & 3u, point_count = (counts >> 3) & 3u,
              spot_count = (counts >> 5) & 3u;
    for (int i = 0; i < ambient_count; ++i) {
        const C ia = in.colour<C>();
        detail::accepted([&] { scene.ambient_lights.emplace_back(ia); }, scene.rejected);
    }
    for (int i = 0; i < directional_count; ++i) {
        const glm::vec3 d = in.vector();
        const C ia = in.colour<C>(), id = in.colour<C>(), is = in.colour<C>();
        detail::accepted([&] { scene.directional_lights.emplace_back(d, ia, id, is); }, scene.rejected);
    }
    auto read_attenuation = [&](attenuation& att) {
        const std::uint8_t kind = in.byte();
        if ((kind & 1u) == 0) return true;
        const float k0 = in.number(), k1 = in.number(), k2 = in.number();
        return detail::accepted([&] { att = attenuation(k0, k1, k2); }, scene.rejected);
    };
    for (int i = 0; i < point_count; ++i) {
        const glm::vec3 p = in.vector();
        const C ia = in.colour<C>(), id = in.colour<C>(), is = in.colour<C>();
        attenuation att;
        if (!read_attenuation(att)) continue;
        detail::accepted([&] { scene.point_lights.emplace_back(p, ia, id, is, att); }, scene.rejected);
    }
    for (int i = 0; i < spot_count; ++i) {
        const glm::vec3 p = in.vector(), d = in.vector();
        const float cutoff = in.number(), exponent = in.number();
        const C ia = in.colour<C>(), id = in.colour<C>(), is = in.colour<C>();
        attenuation att;
        if (!read_attenuation(att)) continue;
        detail::accepted([&] { scene.spot_lights.emplace_back(p, d, cutoff, exponent, ia, id, is, att); },
                         scene.rejected);
    }
    // a local viewer's eye must be finite (local_viewer checks it): otherwise the origin
    const glm::vec3 eye = in.vector();
    detail::accepted([&] { scene.eye = local_viewer(eye).eye(); }, scene.rejected);
    const glm::vec3 vd = safe_normalize(in.vector(), exact_math{});
    if (vd.x != 0 || vd.y != 0 || vd.z != 0) scene.view_direction = vd;

    const int point_total = 1 + (in.byte() & 7u);
    for (int i = 0; i < point_total; ++i) {
        const glm::vec<3, T> p(in.vector());
        const glm::vec<3, T> normal = safe_normalize(glm::vec<3, T>(in.vector()), exact_math{});
        scene.positions.push_back(p);
        scene.normals.push_back(normal);
    }
    return scene;
}

/// An upper bound of every lit channel the equation can produce for this scene with a unit
/// normal, in long double: e + sum I_a k_a + sum_i att_max,i (I_ai k_a + I_di k_d + I_si k_s),
/// where att_max = min(1/k0, 1e30) (the attenuation denominator is floored at 1e-30), and
/// N.L, the specular power and the spot factor are at most 1; plus the absolute rounding error
/// of subnormal products.
template <Colour C>
std::vector<long double> intensity_bound(const fuzz_scene<C>& scene) {
    std::vector<long double> bound(C::lit_channels, 0.0L);
    const material<C>& m = scene.surface;
    auto term = [&](const auto& light, long double att_max) {
        for (std::size_t i = 0; i < C::lit_channels; ++i) {
            long double t = (long double)light.ambient()[i] * m.ambient()[i];
            if constexpr (std::remove_cvref_t<decltype(light)>::directional)
                t += (long double)light.diffuse()[i] * m.diffuse()[i] + (long double)light.specular()[i] * m.specular()[i];
            // + the rounding of the products k * I in T, which is absolute (not relative) when
            // they are subnormal: up to half the smallest subnormal each, then scaled by att.
            bound[i] += att_max * (t + 4 * (long double)std::numeric_limits<typename C::value_type>::denorm_min());
        }
    };
    auto att_max = [](const attenuation& a) {
        const long double floor_inverse = 1.0L / (long double)float(1e-30);
        return a.constant() > 0 ? std::min(1.0L / (long double)a.constant(), floor_inverse) : floor_inverse;
    };
    for (std::size_t i = 0; i < C::lit_channels; ++i) bound[i] = m.emission()[i];
    for (const auto& l : scene.ambient_lights) term(l, 1.0L);
    for (const auto& l : scene.directional_lights) term(l, 1.0L);
    for (const auto& l : scene.point_lights) term(l, att_max(l.falloff()));
    for (const auto& l : scene.spot_lights) term(l, att_max(l.falloff()));
    return bound;
}

/// Aborts (so libFuzzer records the input) with a message naming the broken rule.
[[noreturn]] inline void violation(const char* rule, const char* where, std::size_t channel, double value,
                                   double limit) {
    std::fprintf(stderr, "illum fuzz: %s in %s: channel %zu = %.17g (limit %.17g)\n", rule, where, channel, value,
                 limit);
    std::abort();
}

/// The oracle for one shaded HDR colour with a unit normal: every lit channel finite unless
/// the bound itself overflows T (then Inf is the right answer), >= 0, <= bound (relative slack
/// `slack` for rounding), alpha
/// equal to the material's diffuse alpha; and the clamped colour in [0, 1].
template <Colour C, class CS>
void check_shaded(const CS& hdr, const CS& clamped, const std::vector<long double>& bound,
                  const material<C>& m, const char* where, long double slack = 1e-3L) {
    using T = typename CS::value_type;
    const long double limit = (long double)std::numeric_limits<T>::max();
    for (std::size_t i = 0; i < CS::channels; ++i) {
        const T v = hdr[i];
        if (std::isnan(v)) violation("NaN output", where, i, double(v), 0);
        if (!(clamped[i] >= T(0) && clamped[i] <= T(1))) violation("clamped output outside [0,1]", where, i, double(clamped[i]), 1);
        if (i >= C::lit_channels) {
            if (!(v == T(m.diffuse()[i]))) violation("alpha differs from diffuse alpha", where, i, double(v), double(m.diffuse()[i]));
            continue;
        }
        if (v < T(0)) violation("negative output", where, i, double(v), 0);
        const long double b = bound[i] * (1.0L + slack) + 1e-30L;
        if (b * 2 < limit && !std::isfinite(v)) violation("Inf output with a finite bound", where, i, double(v), double(b));
        if (std::isfinite(v) && (long double)v > b) violation("output above the analytic bound", where, i, double(v), double(b));
    }
}

} // namespace illum::fuzz
