// Exact reference images: true spheres and planes ray-cast per pixel and shaded with the
// illumination equation at the exact point and normal (no tessellation, no interpolation).
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "color.hpp"
#include "error.hpp"
#include "image.hpp"
#include "overflow.hpp"

namespace illum {

/// A pinhole camera at the eye-space origin looking down -z, as glm::perspective(fovy,
/// aspect, ...) sets up: pixel centre (px + 0.5, py + 0.5) of a W x H target (row 0 on top)
/// maps to the ray through ((2 (px + 0.5) / W - 1) tan(fovy/2) aspect, (1 - 2 (py + 0.5) / H) tan(fovy/2), -1).
struct pinhole_camera {
    double fovy_radians = 0.7853981633974483; // 45 degrees
    glm::dvec3 ray_direction(int px, int py, int width, int height) const noexcept {
        const double t = std::tan(fovy_radians / 2);
        const double aspect = double(width) / double(height);
        const double x = (2.0 * (px + 0.5) / width - 1.0) * t * aspect;
        const double y = (1.0 - 2.0 * (py + 0.5) / height) * t;
        return glm::normalize(glm::dvec3(x, y, -1.0));
    }
};

/// A true sphere in eye space.
struct sphere {
    glm::dvec3 centre{0, 0, -5};
    double radius = 1;

    /// Distance along the unit ray from `origin` to the nearest hit in front, if any.
    std::optional<double> hit(const glm::dvec3& origin, const glm::dvec3& dir) const noexcept {
        const glm::dvec3 oc = origin - centre;
        const double b = glm::dot(oc, dir);
        const double c = glm::dot(oc, oc) - radius * radius;
        const double disc = b * b - c;
        if (!(disc >= 0)) return std::nullopt;
        const double root = std::sqrt(disc);
        const double t = (-b - root > 0) ? -b - root : -b + root;
        if (!(t > 0)) return std::nullopt;
        return t;
    }
    glm::dvec3 normal_at(const glm::dvec3& p) const noexcept { return (p - centre) / radius; }
};

/// An infinite plane through `point` with unit `normal` (front side where the normal points).
struct plane {
    glm::dvec3 point{0, -1, 0};
    glm::dvec3 normal{0, 1, 0};
    std::optional<double> hit(const glm::dvec3& origin, const glm::dvec3& dir) const noexcept {
        const double denom = glm::dot(dir, normal);
        if (!(std::abs(denom) > 1e-12)) return std::nullopt;
        const double t = glm::dot(point - origin, normal) / denom;
        if (!(t > 0)) return std::nullopt;
        return t;
    }
    glm::dvec3 normal_at(const glm::dvec3&) const noexcept { return normal; }
};

/// A surface together with the shader (from make_shader) that lights it.
template <class Surface, class Shader>
struct shaded {
    Surface surface;
    Shader shader;
};
template <class Surface, class Shader>
shaded(Surface, Shader) -> shaded<Surface, Shader>;

/// Ray-casts every pixel of `target` from the eye-space origin; the nearest surface hit is
/// shaded by its shader at the exact point and normal (double precision geometry), the
/// result passed through `overflow.map`; pixels that hit nothing get `background`. The
/// overflow policy's frame pass (resolve) runs at the end.
template <Colour C, class Overflow, class... Objects>
    requires OverflowPolicy<Overflow, C>
void ray_cast(image_view<C> target, const pinhole_camera& camera, const C& background, const Overflow& overflow,
              const Objects&... objects) {
    using T = typename C::value_type;
    const glm::dvec3 origin(0);
    for (int y = 0; y < target.height(); ++y)
        for (int x = 0; x < target.width(); ++x) {
            const glm::dvec3 dir = camera.ray_direction(x, y, target.width(), target.height());
            double nearest = std::numeric_limits<double>::infinity();
            C colour = background;
            auto visit = [&](const auto& object) {
                const auto t = object.surface.hit(origin, dir);
                if (!t || !(*t < nearest)) return;
                nearest = *t;
                const glm::dvec3 p = origin + *t * dir;
                const glm::dvec3 n = object.surface.normal_at(p);
                using U = typename std::remove_cvref_t<decltype(object.shader)>::value_type;
                colour = overflow.map(color_cast<T>(object.shader(glm::vec<3, U>(p), glm::vec<3, U>(n))));
            };
            (visit(objects), ...);
            target(x, y) = colour;
        }
    overflow.resolve(target);
}

} // namespace illum
