// libFuzzer target: byte-decoded meshes, matrices, materials, lights, options and target sizes drawn by illum::renderer (float and double, every interpolator and overflow policy, every depth test with Phong, sequential, tiled and SIMD fragments), aborting on a guard-pixel write, a NaN/Inf or out-of-range pixel, or a tiled or SIMD image that differs from the sequential scalar one.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <tuple>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <illum/execution.hpp>
#include <illum/interpolate.hpp>
#include <illum/mesh.hpp>
#include <illum/overflow.hpp>
#include <illum/raster.hpp>
#include <illum/reflection.hpp>
#include <illum/renderer.hpp>
#include <illum/simd_raster.hpp>

#include "scene_from_bytes.hpp"

namespace {

using namespace illum;

/// Byte-decoded draw parameters independent of the colour type.
struct draw_input {
    int width = 0, height = 0, guard = 1;
    bool depth = false;
    raster_options options{};
    mesh geometry;
    glm::mat4 model_view{1.f}, projection{1.f};
    int tile = 8;
    float clear_depth = 1.f; // the depth buffer's initial value, so EQUAL/GREATER/... tests see both outcomes
};

glm::mat4 read_matrix(fuzz::byte_source& in, bool projection) {
    switch (in.byte() % 4u) {
    case 0: { // any 16 numbers
        glm::mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = in.number();
        return m;
    }
    case 1: {
        if (projection) {
            const float fovy = in.number(), aspect = in.number(), n = in.number(), f = in.number();
            // glm divides by aspect * tan(fovy / 2) and by f - n: zero divisors are the harness's
            // problem (a float division by zero), not the library's, so those inputs stay identity.
            // glm also asserts |aspect - epsilon| > 0 (false for NaN); raw matrices cover NaN.
            const float tan_half = std::tan(fovy / 2);
            if (!(std::abs(aspect - std::numeric_limits<float>::epsilon()) > 0) || tan_half == 0 ||
                aspect * tan_half == 0 || f - n == 0)
                return glm::mat4(1.f);
            return glm::perspective(fovy, aspect, n, f);
        }
        const glm::vec3 t = in.vector(), axis = in.vector(), s = in.vector();
        const float angle = in.number();
        glm::mat4 m = glm::translate(glm::mat4(1.f), t);
        if (glm::dot(axis, axis) > 0) m = glm::rotate(m, angle, axis); // glm::normalize divides by |axis|
        return glm::scale(m, s);
    }
    case 2: {
        if (projection) {
            const float l = in.number(), r = in.number(), b = in.number(), t = in.number(), n = in.number(),
                        f = in.number();
            if (r - l == 0 || t - b == 0 || f - n == 0) return glm::mat4(1.f); // glm divides by these
            return glm::ortho(l, r, b, t, n, f);
        }
        return glm::translate(glm::mat4(1.f), glm::vec3(0, 0, -3.f));
    }
    default:
        if (projection) return glm::perspective(0.9f, 1.f, 0.5f, 10.f);
        return glm::mat4(1.f);
    }
}

draw_input read_draw(fuzz::byte_source& in) {
    draw_input d;
    const std::uint8_t size_mode = in.byte();
    switch (size_mode % 4u) {
    case 0: d.width = d.height = 0; break;
    case 1: d.width = d.height = 1; break;
    default: d.width = in.byte() % 65; d.height = in.byte() % 65; break;
    }
    d.guard = 1 + (size_mode >> 2) % 3;
    d.depth = (size_mode & 0x20u) != 0;
    d.tile = 1 + in.byte() % 64;
    {
        const std::uint8_t z = in.byte();
        d.clear_depth = z < 200 ? 1.f : float(z - 200) / 55.f; // mostly 1 (GL's default), else a value in [0, 1]
    }

    raster_options& o = d.options;
    const std::uint8_t view_mode = in.byte();
    if (view_mode % 3u == 0) {
        o.view = {0, 0, d.width, d.height};
    } else if (view_mode % 3u == 1) {
        o.view.x = static_cast<std::int8_t>(in.byte());
        o.view.y = static_cast<std::int8_t>(in.byte());
        o.view.width = in.byte();
        o.view.height = in.byte();
    } else {
        o.view.x = in.raw<int>();
        o.view.y = in.raw<int>();
        o.view.width = in.raw<int>();
        o.view.height = in.raw<int>();
    }
    if (view_mode & 0x10u) {
        o.view.depth_near = in.number();
        o.view.depth_far = in.number();
    }
    const std::uint8_t flags = in.byte();
    o.cull = static_cast<cull_mode>(flags % 4u);
    o.front_face = (flags & 4u) ? winding::cw : winding::ccw;
    o.rule = (flags & 8u) ? edge_rule::bottom_left : edge_rule::top_left;
    o.subpixel_bits = (flags & 0x10u) ? int(in.byte() % 10u) : 8;

    mesh& m = d.geometry;
    const std::uint8_t counts = in.byte();
    const std::size_t vertices = counts % 17u;
    const bool normals = (counts & 0x20u) == 0;
    const bool ragged = (counts & 0x40u) != 0 && (counts & 0x80u) != 0;
    for (std::size_t i = 0; i < vertices; ++i) m.positions.push_back(in.vector());
    if (normals)
        for (std::size_t i = 0; i < vertices; ++i) m.normals.push_back(in.vector());
    const std::size_t index_count = 3 * (in.byte() % 17u) + (ragged ? 1 : 0);
    for (std::size_t i = 0; i < index_count; ++i) m.indices.push_back(in.byte() % std::uint32_t(vertices + 2));

    d.model_view = read_matrix(in, false);
    d.projection = read_matrix(in, true);
    return d;
}

/// A colour and a depth buffer of (w + 2g) x (h + 2g) with the target a strided view inside
/// it; everything outside the view holds a sentinel.
template <Colour C>
struct guarded_target {
    int width, height, guard, stride;
    std::vector<C> colour;
    std::vector<float> depth;
    bool has_depth;

    static C sentinel() noexcept { return C::gray_level(typename C::value_type(-7.25)); }
    static constexpr float depth_sentinel = -3.5f;

    guarded_target(const draw_input& d)
        : width(d.width), height(d.height), guard(d.guard), stride(d.width + 2 * d.guard),
          colour(std::size_t(stride) * std::size_t(d.height + 2 * d.guard), sentinel()),
          depth(colour.size(), depth_sentinel), has_depth(d.depth) {
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                colour[index(x, y)] = C::zero();
                depth[index(x, y)] = d.clear_depth;
            }
    }
    std::size_t index(int x, int y) const noexcept { return std::size_t(y + guard) * std::size_t(stride) + std::size_t(x + guard); }
    bool inside(std::size_t i) const noexcept {
        const int x = int(i % std::size_t(stride)) - guard, y = int(i / std::size_t(stride)) - guard;
        return x >= 0 && x < width && y >= 0 && y < height;
    }
    render_target<C> target() noexcept {
        C* c = colour.data() + index(0, 0);
        float* z = depth.data() + index(0, 0);
        return {image_view<C>(width > 0 && height > 0 ? c : nullptr, width, height, stride),
                has_depth ? image_view<float>(width > 0 && height > 0 ? z : nullptr, width, height, stride)
                          : image_view<float>()};
    }
};

enum class range_rule { clamp01, hdr, peak01 };

template <Colour C>
void check_target(const guarded_target<C>& t, range_rule rule, const char* where) {
    using T = typename C::value_type;
    const C s = guarded_target<C>::sentinel();
    for (std::size_t i = 0; i < t.colour.size(); ++i) {
        const C& c = t.colour[i];
        if (!t.inside(i)) {
            if (std::memcmp(&c, &s, sizeof(C)) != 0) fuzz::violation("guard colour pixel written", where, i, double(c[0]), 0);
            if (t.depth[i] != guarded_target<C>::depth_sentinel)
                fuzz::violation("guard depth pixel written", where, i, double(t.depth[i]), 0);
            continue;
        }
        if (!(t.depth[i] >= 0.f && t.depth[i] <= 1.f)) fuzz::violation("depth outside [0,1]", where, i, double(t.depth[i]), 1);
        for (std::size_t k = 0; k < C::channels; ++k) {
            const T v = c[k];
            if (std::isnan(v)) fuzz::violation("NaN pixel", where, i, double(v), 0);
            switch (rule) {
            case range_rule::clamp01:
            case range_rule::peak01:
                if (!(v >= T(0) && v <= T(1))) fuzz::violation("pixel outside [0,1]", where, i, double(v), 1);
                break;
            case range_rule::hdr:
                // keep_hdr passes the equation through: >= 0, Inf only when the bound overflows.
                if (!(v >= T(0))) fuzz::violation("negative HDR pixel", where, i, double(v), 0);
                break;
            }
        }
    }
}

template <class Lights, class Interp, class Overflow, class Depth, class Fragments, class Exec, Colour C>
bool draw_once(const Lights& lights, const draw_input& d, const material<C>& mat, Exec exec,
               guarded_target<C>& t, const clear_values<C>* clear = nullptr) {
    renderer<C, Interp, blinn_phong, Lights, Overflow, infinite_viewer, exact_math, perspective_correct, Depth,
             Exec, Fragments>
        r(lights, blinn_phong{}, infinite_viewer{}, exact_math{}, Overflow{}, Interp{}, exec);
    r.options() = d.options;
    try {
        if (clear)
            r.draw(t.target(), d.geometry, mat, d.model_view, d.projection, *clear);
        else
            r.draw(t.target(), d.geometry, mat, d.model_view, d.projection);
    } catch (const invalid_parameter&) {
        return false; // rejected before any pixel was written (checked by the guards + compare)
    }
    r.resolve(t.target());
    return true;
}

/// Aborts unless two targets hold the same bits everywhere (guards included).
template <Colour C>
void compare_bits(const guarded_target<C>& reference, const guarded_target<C>& other, const char* what,
                  const char* where) {
    for (std::size_t i = 0; i < reference.colour.size(); ++i) {
        if (std::memcmp(&reference.colour[i], &other.colour[i], sizeof(C)) != 0)
            fuzz::violation(what, where, i, double(other.colour[i][0]), double(reference.colour[i][0]));
        if (std::memcmp(&reference.depth[i], &other.depth[i], sizeof(float)) != 0)
            fuzz::violation(what, where, i, double(other.depth[i]), double(reference.depth[i]));
    }
}

/// The harness compares simd_fragments with the scalar path for Phong of a float shader (its
/// queue holds several fragments of one pixel, where the depth tests below matter most); the
/// colour-varying batches (Gouraud, flat) are compared in simd_raster_test, which keeps the
/// renderer instantiations of this file, its compile time, bounded.
template <Colour C, class Interp>
inline constexpr bool simd_batches = std::is_same_v<Interp, phong_shading> && std::is_same_v<typename C::value_type, float>;

/// The harness draws rgb_f scenes under the per-pixel policies with depth LESS into rgba8
/// targets too (a bounded number of renderer instantiations).
template <Colour C, class Overflow, class Depth>
inline constexpr bool rgba8_checked =
    std::is_same_v<C, rgb_f> && PerPixelOverflow<Overflow, C> && std::is_same_v<Depth, depth_less>;

/// Draws sequentially (the reference), checks the target, then redraws tiled (and with SIMD
/// fragments where they batch) and demands the same bits. This harness is built without
/// -march flags, so without FMA contraction, where simd_fragments is bit-identical.
template <Colour C, class Interp, class Overflow, class Depth = depth_less>
void render(const fuzz::fuzz_scene<C>& scene, const draw_input& d, range_rule rule, const char* where) {
    const auto lights = std::tuple{std::span(scene.ambient_lights), std::span(scene.directional_lights),
                                   std::span(scene.point_lights), std::span(scene.spot_lights)};
    using lights_type = std::remove_const_t<decltype(lights)>;
    guarded_target<C> sequential(d);
    const bool drawn = draw_once<lights_type, Interp, Overflow, Depth, scalar_fragments>(
        lights, d, scene.surface, sequential_execution{}, sequential);
    check_target(sequential, rule, where);
    if (!drawn) {
        // A rejected draw leaves the target untouched.
        const guarded_target<C> fresh(d);
        if (std::memcmp(fresh.colour.data(), sequential.colour.data(), fresh.colour.size() * sizeof(C)) != 0)
            fuzz::violation("rejected draw wrote pixels", where, 0, 0, 0);
        return;
    }
    guarded_target<C> tiled(d);
    if (!draw_once<lights_type, Interp, Overflow, Depth, scalar_fragments>(lights, d, scene.surface,
                                                                            tiled_execution{2, d.tile}, tiled))
        fuzz::violation("tiled draw rejected what sequential accepted", where, 0, 0, 0);
    compare_bits(sequential, tiled, "tiled image differs from sequential", where);
    // the clearing draw (tiles cleared, drawn and streamed out by the workers) over stale
    // pixels, clearing to the values the other targets start from
    guarded_target<C> cleared(d);
    for (int y = 0; y < cleared.height; ++y)
        for (int x = 0; x < cleared.width; ++x) {
            cleared.colour[cleared.index(x, y)] = C::gray_level(typename C::value_type(3));
            if (d.depth) cleared.depth[cleared.index(x, y)] = 0.125f;
        }
    const clear_values<C> clear_to{C::zero(), d.clear_depth};
    if (!draw_once<lights_type, Interp, Overflow, Depth, scalar_fragments>(lights, d, scene.surface,
                                                                            tiled_execution{2, d.tile}, cleared, &clear_to))
        fuzz::violation("tiled clearing draw rejected what sequential accepted", where, 0, 0, 0);
    compare_bits(sequential, cleared, "tiled clearing draw differs from sequential", where);
    if constexpr (rgba8_checked<C, Overflow, Depth>) {
        // the clearing draw into 8-bit RGBA pixels: encode_rgba8 of the sequential image, the
        // same depths, guards untouched
        const rgba8 guard_pixel{7, 7, 7, 7}, stale{1, 2, 3, 4};
        std::vector<rgba8> pixels(sequential.colour.size(), guard_pixel);
        guarded_target<C> depth_of_pixels(d); // its depth buffer; its colours are not drawn
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                pixels[cleared.index(x, y)] = stale;
                if (d.depth) depth_of_pixels.depth[cleared.index(x, y)] = 0.125f;
            }
        const render_target<C> geometry = depth_of_pixels.target();
        const render_target<rgba8> target{
            image_view<rgba8>(geometry.colour.empty() ? nullptr : pixels.data() + cleared.index(0, 0), d.width,
                              d.height, cleared.stride),
            geometry.depth};
        renderer<C, Interp, blinn_phong, lights_type, Overflow, infinite_viewer, exact_math, perspective_correct,
                 Depth, tiled_execution>
            r(lights, blinn_phong{}, infinite_viewer{}, exact_math{}, Overflow{}, Interp{}, tiled_execution{2, d.tile});
        r.options() = d.options;
        // draws into `t` (its depth view: depth_of_pixels'), then demands encode_rgba8 of the
        // sequential image, guards untouched, and `want_depth` in the depth buffer
        const auto draw_rgba8 = [&](const render_target<rgba8>& t, const std::vector<float>& want_depth) {
            const bool discarded = t.depth_after == depth_store::discard;
            try {
                r.draw(t, d.geometry, scene.surface, d.model_view, d.projection, clear_to);
            } catch (const invalid_parameter&) {
                fuzz::violation("rgba8 clearing draw rejected what sequential accepted", where, 0, 0, discarded);
            }
            for (std::size_t i = 0; i < pixels.size(); ++i) {
                const rgba8 want = sequential.inside(i) ? encode_rgba8(sequential.colour[i]) : guard_pixel;
                if (!(pixels[i] == want))
                    fuzz::violation(discarded ? "rgba8 clearing draw with discarded depth differs"
                                              : "rgba8 clearing draw differs from encode_rgba8",
                                    where, i, pixels[i].r, want.r);
                if (std::memcmp(&want_depth[i], &depth_of_pixels.depth[i], sizeof(float)) != 0)
                    fuzz::violation(discarded ? "discarded depth was written" : "rgba8 clearing draw's depth differs",
                                    where, i, double(depth_of_pixels.depth[i]), double(want_depth[i]));
            }
        };
        draw_rgba8(target, sequential.depth);
        // again with depth_store::discard: the same pixels, and (rgba8 tiles are always drawn
        // in stores) the depth view not written at all
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                pixels[cleared.index(x, y)] = stale;
                if (d.depth) depth_of_pixels.depth[cleared.index(x, y)] = 0.375f; // a write would show
            }
        const std::vector<float> depth_before = depth_of_pixels.depth;
        render_target<rgba8> discarding = target;
        discarding.depth_after = depth_store::discard;
        draw_rgba8(discarding, depth_before);
    }
    if constexpr (simd_batches<C, Interp>) {
        guarded_target<C> batched(d);
        if (!draw_once<lights_type, Interp, Overflow, Depth, simd_fragments<>>(lights, d, scene.surface,
                                                                                sequential_execution{}, batched))
            fuzz::violation("simd draw rejected what scalar accepted", where, 0, 0, 0);
        compare_bits(sequential, batched, "simd_fragments image differs from scalar", where);
        guarded_target<C> batched_tiled(d);
        if (!draw_once<lights_type, Interp, Overflow, Depth, simd_fragments<>>(lights, d, scene.surface,
                                                                                tiled_execution{2, d.tile}, batched_tiled))
            fuzz::violation("tiled simd draw rejected what scalar accepted", where, 0, 0, 0);
        compare_bits(sequential, batched_tiled, "tiled simd_fragments image differs from scalar", where);
    }
}

/// The depth tests other than LESS, drawn with the clamping policy (float Phong only, to bound
/// the number of renderer instantiations: the scalar walk's depth test is the same code for
/// every interpolator, and Phong adds the SIMD queue); index 0 is LESS, covered by every other
/// path.
template <Colour C, class Interp>
void by_depth(const fuzz::fuzz_scene<C>& scene, const draw_input& d, unsigned depth, const char* where) {
    switch (depth % 8u) {
    case 1: return render<C, Interp, clamp_overflow, depth_never>(scene, d, range_rule::clamp01, where);
    case 2: return render<C, Interp, clamp_overflow, depth_equal>(scene, d, range_rule::clamp01, where);
    case 3: return render<C, Interp, clamp_overflow, depth_lequal>(scene, d, range_rule::clamp01, where);
    case 4: return render<C, Interp, clamp_overflow, depth_greater>(scene, d, range_rule::clamp01, where);
    case 5: return render<C, Interp, clamp_overflow, depth_notequal>(scene, d, range_rule::clamp01, where);
    case 6: return render<C, Interp, clamp_overflow, depth_gequal>(scene, d, range_rule::clamp01, where);
    case 7: return render<C, Interp, clamp_overflow, depth_always>(scene, d, range_rule::clamp01, where);
    default: return render<C, Interp, clamp_overflow>(scene, d, range_rule::clamp01, where);
    }
}

template <Colour C, class Interp>
void by_overflow(const fuzz::fuzz_scene<C>& scene, const draw_input& d, unsigned policy, unsigned depth,
                 const char* where) {
    if constexpr (std::is_same_v<typename C::value_type, float> && std::is_same_v<Interp, phong_shading>)
        if (depth % 8u != 0) return by_depth<C, Interp>(scene, d, depth, where);
    switch (policy % 3u) {
    case 0: render<C, Interp, clamp_overflow>(scene, d, range_rule::clamp01, where); break;
    case 1: render<C, Interp, keep_hdr>(scene, d, range_rule::hdr, where); break;
    default: render<C, Interp, divide_by_peak>(scene, d, range_rule::peak01, where); break;
    }
}

template <Colour C>
void run(fuzz::byte_source& in, std::uint8_t config) {
    const fuzz::fuzz_scene<C> scene = fuzz::scene_from_bytes<C>(in);
    const draw_input d = read_draw(in);
    const unsigned policy = (config >> 3) & 3u, depth = (config >> 5) & 7u;
    switch ((config >> 1) & 3u) {
    case 0: by_overflow<C, flat_shading<>>(scene, d, policy, depth, "flat"); break;
    case 1: by_overflow<C, phong_shading>(scene, d, policy, depth, "phong"); break;
    default: by_overflow<C, gouraud_shading>(scene, d, policy, depth, "gouraud"); break;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    fuzz::byte_source in(data + 1, size - 1);
    if (data[0] & 1u)
        run<rgb<double>>(in, data[0]);
    else
        run<rgb_f>(in, data[0]);
    return 0;
}
