// illum::gl: an OpenGL 1.x fixed-function facade (lighting, transforms, immediate mode and vertex arrays) over illum's lights, materials, shader and rasterizer.
#pragma once

#include <algorithm>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "color.hpp"
#include "error.hpp"
#include "illumination.hpp"
#include "image.hpp"
#include "light.hpp"
#include "material.hpp"
#include "overflow.hpp"
#include "raster.hpp"

namespace illum::gl {

/// GLenum: OpenGL's enumerants, with the numeric values of <GL/gl.h> (the names drop the
/// `GL_` prefix, so they never clash with the macros of a real <GL/gl.h>).
using enum_type = unsigned int;
/// GLbitfield (clear masks).
using bitfield_type = unsigned int;

// ---- errors (glGetError)
inline constexpr enum_type NO_ERROR = 0;
inline constexpr enum_type INVALID_ENUM = 0x0500;
inline constexpr enum_type INVALID_VALUE = 0x0501;
inline constexpr enum_type INVALID_OPERATION = 0x0502;
inline constexpr enum_type STACK_OVERFLOW = 0x0503;
inline constexpr enum_type STACK_UNDERFLOW = 0x0504;

// ---- primitives (glBegin, glDrawArrays, glDrawElements)
inline constexpr enum_type POINTS = 0x0000;
inline constexpr enum_type LINES = 0x0001;
inline constexpr enum_type LINE_LOOP = 0x0002;
inline constexpr enum_type LINE_STRIP = 0x0003;
inline constexpr enum_type TRIANGLES = 0x0004;
inline constexpr enum_type TRIANGLE_STRIP = 0x0005;
inline constexpr enum_type TRIANGLE_FAN = 0x0006;
inline constexpr enum_type QUADS = 0x0007;
inline constexpr enum_type QUAD_STRIP = 0x0008;
inline constexpr enum_type POLYGON = 0x0009;

// ---- capabilities (glEnable)
inline constexpr enum_type CULL_FACE = 0x0B44;
inline constexpr enum_type LIGHTING = 0x0B50;
inline constexpr enum_type DEPTH_TEST = 0x0B71;
inline constexpr enum_type NORMALIZE = 0x0BA1;
inline constexpr enum_type RESCALE_NORMAL = 0x803A;
inline constexpr enum_type COLOR_MATERIAL = 0x0B57;
inline constexpr enum_type LIGHT0 = 0x4000;
inline constexpr enum_type LIGHT1 = 0x4001;
inline constexpr enum_type LIGHT2 = 0x4002;
inline constexpr enum_type LIGHT3 = 0x4003;
inline constexpr enum_type LIGHT4 = 0x4004;
inline constexpr enum_type LIGHT5 = 0x4005;
inline constexpr enum_type LIGHT6 = 0x4006;
inline constexpr enum_type LIGHT7 = 0x4007;

// ---- light and material parameters
inline constexpr enum_type AMBIENT = 0x1200;
inline constexpr enum_type DIFFUSE = 0x1201;
inline constexpr enum_type SPECULAR = 0x1202;
inline constexpr enum_type POSITION = 0x1203;
inline constexpr enum_type SPOT_DIRECTION = 0x1204;
inline constexpr enum_type SPOT_EXPONENT = 0x1205;
inline constexpr enum_type SPOT_CUTOFF = 0x1206;
inline constexpr enum_type CONSTANT_ATTENUATION = 0x1207;
inline constexpr enum_type LINEAR_ATTENUATION = 0x1208;
inline constexpr enum_type QUADRATIC_ATTENUATION = 0x1209;
inline constexpr enum_type EMISSION = 0x1600;
inline constexpr enum_type SHININESS = 0x1601;
inline constexpr enum_type AMBIENT_AND_DIFFUSE = 0x1602;

// ---- light model
inline constexpr enum_type LIGHT_MODEL_LOCAL_VIEWER = 0x0B51;
inline constexpr enum_type LIGHT_MODEL_TWO_SIDE = 0x0B52;
inline constexpr enum_type LIGHT_MODEL_AMBIENT = 0x0B53;
inline constexpr enum_type LIGHT_MODEL_COLOR_CONTROL = 0x81F8;
inline constexpr enum_type SINGLE_COLOR = 0x81F9;
inline constexpr enum_type SEPARATE_SPECULAR_COLOR = 0x81FA;

// ---- faces, shading, provoking vertex, depth functions, matrices
inline constexpr enum_type FRONT = 0x0404;
inline constexpr enum_type BACK = 0x0405;
inline constexpr enum_type FRONT_AND_BACK = 0x0408;
inline constexpr enum_type CW = 0x0900;
inline constexpr enum_type CCW = 0x0901;
inline constexpr enum_type FLAT = 0x1D00;
inline constexpr enum_type SMOOTH = 0x1D01;
inline constexpr enum_type QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION = 0x8E4C;
inline constexpr enum_type FIRST_VERTEX_CONVENTION = 0x8E4D;
inline constexpr enum_type LAST_VERTEX_CONVENTION = 0x8E4E;
inline constexpr enum_type PROVOKING_VERTEX = 0x8E4F;
inline constexpr enum_type NEVER = 0x0200;
inline constexpr enum_type LESS = 0x0201;
inline constexpr enum_type EQUAL = 0x0202;
inline constexpr enum_type LEQUAL = 0x0203;
inline constexpr enum_type GREATER = 0x0204;
inline constexpr enum_type NOTEQUAL = 0x0205;
inline constexpr enum_type GEQUAL = 0x0206;
inline constexpr enum_type ALWAYS = 0x0207;
inline constexpr enum_type MODELVIEW = 0x1700;
inline constexpr enum_type PROJECTION = 0x1701;

// ---- buffers, arrays, pixel formats
inline constexpr bitfield_type DEPTH_BUFFER_BIT = 0x00000100;
inline constexpr bitfield_type COLOR_BUFFER_BIT = 0x00004000;
inline constexpr enum_type VERTEX_ARRAY = 0x8074;
inline constexpr enum_type NORMAL_ARRAY = 0x8075;
inline constexpr enum_type COLOR_ARRAY = 0x8076;
inline constexpr enum_type UNSIGNED_BYTE = 0x1401;
inline constexpr enum_type UNSIGNED_SHORT = 0x1403;
inline constexpr enum_type UNSIGNED_INT = 0x1405;
inline constexpr enum_type FLOAT = 0x1406;
inline constexpr enum_type RGBA = 0x1908;

// ---- queries (glGet*)
inline constexpr enum_type CURRENT_COLOR = 0x0B00;
inline constexpr enum_type CURRENT_NORMAL = 0x0B02;
inline constexpr enum_type CULL_FACE_MODE = 0x0B45;
inline constexpr enum_type FRONT_FACE = 0x0B46;
inline constexpr enum_type SHADE_MODEL = 0x0B54;
inline constexpr enum_type COLOR_MATERIAL_FACE = 0x0B55;
inline constexpr enum_type COLOR_MATERIAL_PARAMETER = 0x0B56;
inline constexpr enum_type DEPTH_CLEAR_VALUE = 0x0B73;
inline constexpr enum_type DEPTH_FUNC = 0x0B74;
inline constexpr enum_type MATRIX_MODE = 0x0BA0;
inline constexpr enum_type VIEWPORT = 0x0BA2;
inline constexpr enum_type MODELVIEW_STACK_DEPTH = 0x0BA3;
inline constexpr enum_type PROJECTION_STACK_DEPTH = 0x0BA4;
inline constexpr enum_type MODELVIEW_MATRIX = 0x0BA6;
inline constexpr enum_type PROJECTION_MATRIX = 0x0BA7;
inline constexpr enum_type COLOR_CLEAR_VALUE = 0x0C22;
inline constexpr enum_type MAX_LIGHTS = 0x0D31;
inline constexpr enum_type MAX_MODELVIEW_STACK_DEPTH = 0x0D36;
inline constexpr enum_type MAX_PROJECTION_STACK_DEPTH = 0x0D38;

/// Depth of each matrix stack (Mesa's value; GL's minimum is 32 for MODELVIEW, 2 for PROJECTION).
inline constexpr int matrix_stack_depth = 32;

/// GL's float -> 8-bit unorm conversion as Mesa's llvmpipe performs it (measured): clamp to
/// [0, 1] (NaN -> 0), then the low 8 mantissa bits of fl(fl(x * 255/256) + 2^15), i.e.
/// round(255 x) with ties to even, computed with the same two float roundings.
inline std::uint8_t unorm8_like_mesa(float x) noexcept {
    if (!(x > 0.f)) return 0;
    if (!(x < 1.f)) return 255;
    const float scaled = x * (255.f / 256.f);
    const float biased = scaled + 32768.f;
    std::uint32_t bits = 0;
    std::memcpy(&bits, &biased, sizeof bits);
    return static_cast<std::uint8_t>(bits & 0xffu);
}

} // namespace illum::gl

namespace illum::detail {

/// One vertex's lit colours: c[0] for the front face, c[1] for the back (equal to c[0]
/// unless two-sided lighting is on). Interpolated by the rasterizer.
struct gl_varying {
    rgba_f c[2];
    friend constexpr gl_varying operator+(const gl_varying& a, const gl_varying& b) noexcept {
        return {{a.c[0] + b.c[0], a.c[1] + b.c[1]}};
    }
    friend constexpr gl_varying operator*(const gl_varying& a, float s) noexcept { return {{a.c[0] * s, a.c[1] * s}}; }
};

/// Both faces' colours kept within their corners' range, as a colour varying (raster.hpp).
template <>
struct varying_range<gl_varying> {
    static constexpr bool applies = true;
    static constexpr std::array<gl_varying, 2> of(const gl_varying& a, const gl_varying& b, const gl_varying& c) noexcept {
        std::array<gl_varying, 2> r;
        for (int face = 0; face < 2; ++face) {
            const auto range = varying_range<rgba_f>::of(a.c[face], b.c[face], c.c[face]);
            r[0].c[face] = range[0];
            r[1].c[face] = range[1];
        }
        return r;
    }
    static constexpr void bound(gl_varying& v, const std::array<gl_varying, 2>& r) noexcept {
        for (int face = 0; face < 2; ++face) varying_range<rgba_f>::bound(v.c[face], {r[0].c[face], r[1].c[face]});
    }
};

/// The facade's raster program. Per triangle (setup): the face is chosen from the polygon's
/// facing (two-sided lighting) and, when Flat, the colour of the provoking vertex is taken.
/// Per fragment: the interpolated colour of that face, or the flat colour.
template <bool Flat>
struct gl_raster_program {
    using varying = gl_varying;
    using colour_type = rgba_f;
    static constexpr bool flat = Flat;
    struct triangle_state {
        rgba_f flat;
        int face;
    };
    bool two_side = false;

    triangle_state setup(const primitive<varying>& p) const noexcept {
        const int face = (two_side && !p.front_facing) ? 1 : 0;
        return {p.vertices[p.provoking]->c[face], face};
    }
    rgba_f fragment(const triangle_state& t, const varying& v) const noexcept {
        if constexpr (Flat) return t.flat;
        else return v.c[t.face];
    }
};

/// Lighting state of one GL light, in eye coordinates (Table 2.10 defaults for lights 1..).
struct gl_light_state {
    glm::vec4 ambient{0, 0, 0, 1}, diffuse{0, 0, 0, 1}, specular{0, 0, 0, 1};
    glm::vec4 position{0, 0, 1, 0};
    glm::vec3 spot_direction{0, 0, -1};
    float spot_exponent = 0, spot_cutoff = 180;
    float constant_attenuation = 1, linear_attenuation = 0, quadratic_attenuation = 0;
};

/// One face's material (Table 2.10 defaults). Colours are signed (GL does not clamp them).
struct gl_material_state {
    glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1}, diffuse{0.8f, 0.8f, 0.8f, 1}, specular{0, 0, 0, 1}, emission{0, 0, 0, 1};
    float shininess = 0;
    friend bool operator==(const gl_material_state& a, const gl_material_state& b) noexcept {
        return a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular &&
               a.emission == b.emission && a.shininess == b.shininess;
    }
};
/// The front (0) and back (1) materials, as snapshotted per vertex.
using gl_material_pair = std::array<gl_material_state, 2>;

/// Componentwise positive part max(c, 0) and negative part max(-c, 0) of a signed colour:
/// c = positive - negative, both non-negative (so valid for the core's lights and materials).
/// Saturated to FLT_MAX, NaN -> 0: the colours materialfv / lightfv store are finite, but
/// glColor accepts any value and COLOR_MATERIAL copies it into the material.
inline float gl_positive_part(float x) noexcept {
    return x > 0.f ? (x < std::numeric_limits<float>::max() ? x : std::numeric_limits<float>::max()) : 0.f;
}
inline rgba_f gl_positive_part(const glm::vec4& v) noexcept {
    return rgba_f{{gl_positive_part(v.x), gl_positive_part(v.y), gl_positive_part(v.z), gl_positive_part(v.w)}};
}
inline rgba_f gl_negative_part(const glm::vec4& v) noexcept { return gl_positive_part(-v); }
/// True when a lit channel (r, g, b) is negative; alpha never enters the lit sums.
inline bool gl_has_negative_rgb(const glm::vec4& v) noexcept { return v.x < 0.f || v.y < 0.f || v.z < 0.f; }
inline bool gl_has_negative_rgb(const gl_material_state& m) noexcept {
    return gl_has_negative_rgb(m.ambient) || gl_has_negative_rgb(m.diffuse) || gl_has_negative_rgb(m.specular) ||
           gl_has_negative_rgb(m.emission);
}

/// OpenGL's specular factor (n (.) h)^s, h = normalize(VP + V), with n as given: without
/// NORMALIZE a scaled modelview leaves |n| != 1 and GL (and Mesa) let n.h exceed 1, unlike
/// illum::blinn_phong, which clamps the base to [0, 1]. The power is capped at the largest
/// finite float so that a zero specular colour times it stays 0, never NaN.
struct gl_blinn_phong {
    static constexpr bool reflects_ambient = true;
    static constexpr bool reflects_diffuse = true;
    static constexpr bool reflects_specular = true;

    /// h = normalize(VP + V); split from the power (SplitsHalfVector) so that directional
    /// lights under the infinite viewer compute it once per draw, as GL implementations do.
    template <class V, class Math>
    V half_vector(const V& light_vector, const V& view_vector, const Math& math) const noexcept {
        return safe_normalize(light_vector + view_vector, math);
    }
    template <class V, class Math>
    scalar_of<V> specular_from_half(const V& normal, const V& half, scalar_of<V> shininess,
                                    const Math& math) const noexcept {
        using S = scalar_of<V>;
        const S power = S(math.pow(positive_part(dot3(normal, half)), shininess));
        return min(power, S(std::numeric_limits<element_t<S>>::max()));
    }
    template <class V, class Math>
    scalar_of<V> specular_term(const V& normal, const V& light_vector, const V& view_vector, scalar_of<V> shininess,
                               const Math& math) const noexcept {
        return specular_from_half(normal, half_vector(light_vector, view_vector, math), shininess, math);
    }
};
static_assert(ReflectionModel<gl_blinn_phong> && SplitsHalfVector<gl_blinn_phong, float>);

inline rgba_f gl_colour(const glm::vec4& v) noexcept { return rgba_f{{v.x, v.y, v.z, v.w}}; }

/// Clamp every channel to [0, 1]; NaN -> 0.
inline rgba_f gl_clamp01(rgba_f c) noexcept {
    for (float& x : c.c) x = x > 0.f ? (x < 1.f ? x : 1.f) : 0.f;
    return c;
}

/// The lights a draw call evaluates, as the library's light types: the scene ambient, the
/// directional lights (P.w = 0) and every positional light as a spot_light (cutoff 180 for
/// point lights, which makes spot = 1).
using gl_light_set = std::tuple<ambient_light<rgba_f>, std::vector<directional_light<rgba_f>>,
                                std::vector<spot_light<rgba_f>>>;

inline bool gl_finite4(const float* v, int n) noexcept {
    for (int i = 0; i < n; ++i)
        if (!is_finite(v[i])) return false;
    return true;
}

template <class T>
constexpr T gl_clamp_min(T v, T lo) noexcept { return v < lo ? lo : v; }

/// Inverse of the modelview's upper 3x3 for normals; a singular matrix (determinant exactly 0,
/// e.g. after glScalef(0, 1, 1)) has none, and like Mesa (which falls back to the identity
/// when inversion fails) the identity is used instead of dividing by zero.
inline glm::mat3 gl_inverse_or_identity(const glm::mat3& m) noexcept {
    if (glm::determinant(m) == 0.f) return glm::mat3(1.f);
    return glm::inverse(m);
}

} // namespace illum::detail

namespace illum::gl {

/// An OpenGL 1.x fixed-function context that renders into its own RGBA float colour buffer
/// and float depth buffer (width x height, fixed at construction). Member functions mirror
/// the GL calls one to one (`glLightfv` -> `lightfv`). Semantics follow the OpenGL 2.1
/// specification: lighting per vertex in eye space (2.14.1, Blinn-Phong half vectors,
/// 0^0 = 1, att * spot on every term including the light's ambient), Table 2.10 defaults,
/// positions and spot directions transformed by the modelview current at the call, normals by
/// its inverse transpose, two-sided lighting chosen per polygon, SEPARATE_SPECULAR_COLOR,
/// provoking vertices per Table 2.12 / ARB_provoking_vertex, the first error sticking until
/// `get_error` reads it, and a bad call changing no state.
/// Rasterization: illum's rasterizer with Mesa llvmpipe's conventions (pixel centres at +0.5,
/// 8 subpixel bits, bottom-left fill rule in image orientation, perspective-correct colours).
/// Colours are signed as in GL (negative lights subtract; only the lit result is clamped):
/// the core lights and materials hold non-negative intensities, so each draw lights with
/// their positive and negative parts and combines the products (see light_group), one
/// shader when nothing is negative. (Exact, since the sum is bilinear per term; it keeps the
/// core's non-negative invariant and one copy of the equation, where a signed colour path
/// would duplicate it.) materialfv / materialf are allowed between begin and end (each vertex
/// keeps the material current when it was issued); COLOR_MATERIAL (2.14.3) and colour arrays
/// are supported.
/// Departures (documented, deliberate):
/// - non-finite colours (NaN, Inf) and positions are INVALID_VALUE, so no NaN reaches a pixel;
/// - a zero spot direction with a cutoff below 180 makes the light contribute nothing;
/// - lines and points are not rasterized (begin(LINES) etc. draw nothing, no error);
/// - for lighting the eye-space vertex is taken as (x, y, z) of M v (w assumed 1, as Mesa);
/// - array types are FLOAT only (vertex, normal, colour pointers; others INVALID_ENUM).
/// Extension (safe, not in GL): arrays given as std::span<const float> are bounds-checked at
/// draw time (an element outside is INVALID_VALUE and nothing is drawn), and draw_elements
/// takes a span of indices; the raw-pointer forms stay unchecked, as in GL.
/// Implementation-dependent choices: QUADS follow the provoking-vertex convention (4i-3 under
/// FIRST_VERTEX_CONVENTION; QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION reads 1, Mesa says 0);
/// quad split diagonals as llvmpipe (see assemble()); matrix stacks 32 deep; materialfv on a
/// parameter that COLOR_MATERIAL tracks is ignored while it is enabled (as Mesa); after a draw
/// with NORMAL_ARRAY / COLOR_ARRAY the current normal, colour and material are left unchanged
/// (GL: undefined).
/// Verified pixel by pixel against Mesa llvmpipe in tests/gl_conformance_test.cpp.
/// `MaxLights` is the number of lights (GL requires >= 8).
template <std::size_t MaxLights = 8>
class context {
    static_assert(MaxLights >= 1, "a GL context has at least one light");

public:
    using colour_type = rgba_f;
    static constexpr std::size_t max_lights = MaxLights;

    /// A context whose framebuffer is `width` x `height` pixels (each in [1, 16384]),
    /// cleared to colour (0,0,0,0) and depth 1, viewport the whole buffer.
    context(int width, int height) {
        illum::detail::require(width >= 1 && width <= 16384 && height >= 1 && height <= 16384, "gl::context",
                               "width and height must be in [1, 16384]");
        colour_ = image<rgba_f>(width, height, rgba_f::zero());
        depth_ = image<float>(width, height, 1.f);
        viewport_ = {0, 0, width, height};
        lights_[0].diffuse = glm::vec4(1);
        lights_[0].specular = glm::vec4(1);
        modelview_.push_back(glm::mat4(1));
        projection_.push_back(glm::mat4(1));
    }

    int width() const noexcept { return colour_.width(); }
    int height() const noexcept { return colour_.height(); }
    /// The colour buffer (row 0 is the top, i.e. window row height-1).
    const image<rgba_f>& colour_buffer() const noexcept { return colour_; }
    /// The depth buffer, window depth in [0, 1] (row 0 is the top).
    const image<float>& depth_buffer() const noexcept { return depth_; }

    // ------------------------------------------------------------ errors

    /// Whether a begin() is open (not a GL query: GL has none, and its queries are errors
    /// between Begin and End, so code that must know, as the fuzzer does, asks here).
    bool inside_begin_end() const noexcept { return in_begin_; }

    /// glGetError: the first error recorded since the last call (then cleared), or NO_ERROR.
    enum_type get_error() noexcept {
        if (!outside_begin()) return NO_ERROR; // as Mesa: the error recorded, 0 returned
        const enum_type e = error_;
        error_ = NO_ERROR;
        return e;
    }

    // ------------------------------------------------------------ capabilities

    /// glEnable / glDisable: LIGHTING, LIGHTi, DEPTH_TEST, CULL_FACE, NORMALIZE,
    /// RESCALE_NORMAL, COLOR_MATERIAL (enabling it copies the current colour into the selected
    /// material parameters). Other caps, and the client arrays: INVALID_ENUM.
    void enable(enum_type cap) { set_cap(cap, true); }
    void disable(enum_type cap) { set_cap(cap, false); }
    /// glIsEnabled: the caps above, COLOR_MATERIAL and the client arrays VERTEX_ARRAY,
    /// NORMAL_ARRAY, COLOR_ARRAY (INVALID_ENUM and false for unknown caps).
    bool is_enabled(enum_type cap) {
        if (!outside_begin()) return false;
        if (bool* flag = cap_flag(cap)) return *flag;
        record(INVALID_ENUM);
        return false;
    }
    /// glEnableClientState / glDisableClientState: VERTEX_ARRAY, NORMAL_ARRAY, COLOR_ARRAY.
    void enable_client_state(enum_type array) { set_client_state(array, true); }
    void disable_client_state(enum_type array) { set_client_state(array, false); }

    // ------------------------------------------------------------ lights

    /// glLightfv(light, pname, params). AMBIENT/DIFFUSE/SPECULAR: 4 components, any finite
    /// values (negative ones subtract light; NaN/Inf: INVALID_VALUE); POSITION: 4 components, transformed by the current modelview; SPOT_DIRECTION:
    /// 3 components, transformed by its upper-left 3x3; the scalar pnames as lightf.
    void lightfv(enum_type light, enum_type pname, const float* params) {
        if (!outside_begin()) return;
        detail::gl_light_state* l = light_at(light);
        if (!l) return record(INVALID_ENUM);
        if (!params) return record(INVALID_VALUE);
        switch (pname) {
        case AMBIENT: case DIFFUSE: case SPECULAR: {
            if (!colour_ok(params)) return record(INVALID_VALUE);
            const glm::vec4 c(params[0], params[1], params[2], params[3]);
            (pname == AMBIENT ? l->ambient : pname == DIFFUSE ? l->diffuse : l->specular) = c;
            return;
        }
        case POSITION: {
            if (!illum::detail::gl_finite4(params, 4)) return record(INVALID_VALUE);
            const glm::vec4 eye = modelview_.back() * glm::vec4(params[0], params[1], params[2], params[3]);
            if (!illum::detail::gl_finite4(&eye.x, 4)) return record(INVALID_VALUE);
            l->position = eye;
            return;
        }
        case SPOT_DIRECTION: {
            if (!illum::detail::gl_finite4(params, 3)) return record(INVALID_VALUE);
            const glm::vec3 eye = glm::mat3(modelview_.back()) * glm::vec3(params[0], params[1], params[2]);
            if (!illum::detail::gl_finite4(&eye.x, 3)) return record(INVALID_VALUE);
            l->spot_direction = eye;
            return;
        }
        default: return lightf(light, pname, params[0]);
        }
    }
    /// glLightf: SPOT_EXPONENT in [0, 128], SPOT_CUTOFF in [0, 90] or 180, the three
    /// attenuation factors >= 0 (else INVALID_VALUE); vector pnames are INVALID_ENUM.
    void lightf(enum_type light, enum_type pname, float value) {
        if (!outside_begin()) return;
        detail::gl_light_state* l = light_at(light);
        if (!l) return record(INVALID_ENUM);
        switch (pname) {
        case SPOT_EXPONENT:
            if (!(value >= 0.f && value <= 128.f)) return record(INVALID_VALUE);
            l->spot_exponent = value;
            return;
        case SPOT_CUTOFF:
            if (!((value >= 0.f && value <= 90.f) || value == 180.f)) return record(INVALID_VALUE);
            l->spot_cutoff = value;
            return;
        case CONSTANT_ATTENUATION: case LINEAR_ATTENUATION: case QUADRATIC_ATTENUATION:
            if (!(value >= 0.f) || !illum::detail::is_finite(value)) return record(INVALID_VALUE);
            (pname == CONSTANT_ATTENUATION ? l->constant_attenuation
             : pname == LINEAR_ATTENUATION ? l->linear_attenuation
                                           : l->quadratic_attenuation) = value;
            return;
        default: return record(INVALID_ENUM);
        }
    }
    /// glGetLightfv: the stored (eye-space) values; 4, 3 or 1 floats written.
    void get_lightfv(enum_type light, enum_type pname, float* out) {
        if (!outside_begin()) return;
        const detail::gl_light_state* l = light_at(light);
        if (!l) return record(INVALID_ENUM);
        auto put = [&](const float* v, int n) { for (int i = 0; i < n; ++i) out[i] = v[i]; };
        switch (pname) {
        case AMBIENT: return put(&l->ambient.x, 4);
        case DIFFUSE: return put(&l->diffuse.x, 4);
        case SPECULAR: return put(&l->specular.x, 4);
        case POSITION: return put(&l->position.x, 4);
        case SPOT_DIRECTION: return put(&l->spot_direction.x, 3);
        case SPOT_EXPONENT: return put(&l->spot_exponent, 1);
        case SPOT_CUTOFF: return put(&l->spot_cutoff, 1);
        case CONSTANT_ATTENUATION: return put(&l->constant_attenuation, 1);
        case LINEAR_ATTENUATION: return put(&l->linear_attenuation, 1);
        case QUADRATIC_ATTENUATION: return put(&l->quadratic_attenuation, 1);
        default: return record(INVALID_ENUM);
        }
    }

    /// glLightModelfv: LIGHT_MODEL_AMBIENT (4 floats, any finite values), or the scalar
    /// pnames as light_modelf.
    void light_modelfv(enum_type pname, const float* params) {
        if (!outside_begin()) return;
        if (!params) return record(INVALID_VALUE);
        if (pname == LIGHT_MODEL_AMBIENT) {
            if (!colour_ok(params)) return record(INVALID_VALUE);
            scene_ambient_ = glm::vec4(params[0], params[1], params[2], params[3]);
            return;
        }
        light_modelf(pname, params[0]);
    }
    /// glLightModelf: LOCAL_VIEWER and TWO_SIDE (non-zero = true), COLOR_CONTROL
    /// (SINGLE_COLOR or SEPARATE_SPECULAR_COLOR, else INVALID_ENUM).
    void light_modelf(enum_type pname, float value) {
        if (!outside_begin()) return;
        switch (pname) {
        case LIGHT_MODEL_LOCAL_VIEWER: local_viewer_ = value != 0.f; return;
        case LIGHT_MODEL_TWO_SIDE: two_side_ = value != 0.f; return;
        case LIGHT_MODEL_COLOR_CONTROL:
            if (value == float(SINGLE_COLOR)) color_control_ = SINGLE_COLOR;
            else if (value == float(SEPARATE_SPECULAR_COLOR)) color_control_ = SEPARATE_SPECULAR_COLOR;
            else record(INVALID_ENUM);
            return;
        default: return record(INVALID_ENUM);
        }
    }
    /// glLightModeli (as light_modelf; COLOR_CONTROL takes the enum value exactly).
    void light_modeli(enum_type pname, int value) {
        if (pname == LIGHT_MODEL_COLOR_CONTROL) {
            if (!outside_begin()) return;
            if (value != int(SINGLE_COLOR) && value != int(SEPARATE_SPECULAR_COLOR)) return record(INVALID_ENUM);
            color_control_ = static_cast<enum_type>(value);
            return;
        }
        if (pname == LIGHT_MODEL_AMBIENT) {
            if (!outside_begin()) return;
            return record(INVALID_ENUM); // needs four values
        }
        light_modelf(pname, float(value));
    }

    // ------------------------------------------------------------ materials

    /// glMaterialfv(face, pname, params): face FRONT, BACK or FRONT_AND_BACK; pname AMBIENT,
    /// DIFFUSE, SPECULAR, EMISSION, AMBIENT_AND_DIFFUSE (4 floats, any finite values, signed
    /// as in GL) or SHININESS (1 float in [0, 128]). Allowed between begin and end (GL 2.1
    /// 2.6.3): the vertices issued after it use the new material. While COLOR_MATERIAL is
    /// enabled, the parameters it selects follow the current colour and this call leaves them
    /// unchanged (as Mesa; they "always take the current colour").
    void materialfv(enum_type face, enum_type pname, const float* params) {
        if (face != FRONT && face != BACK && face != FRONT_AND_BACK) return record(INVALID_ENUM);
        if (!params) return record(INVALID_VALUE);
        if (pname == SHININESS) return materialf(face, pname, params[0]);
        if (pname != AMBIENT && pname != DIFFUSE && pname != SPECULAR && pname != EMISSION &&
            pname != AMBIENT_AND_DIFFUSE)
            return record(INVALID_ENUM);
        if (!colour_ok(params)) return record(INVALID_VALUE);
        const glm::vec4 c(params[0], params[1], params[2], params[3]);
        for (int f = 0; f < 2; ++f) {
            if ((f == 0 && face == BACK) || (f == 1 && face == FRONT)) continue;
            detail::gl_material_state& m = materials_[f];
            if ((pname == AMBIENT || pname == AMBIENT_AND_DIFFUSE) && !tracks(f, AMBIENT)) m.ambient = c;
            if ((pname == DIFFUSE || pname == AMBIENT_AND_DIFFUSE) && !tracks(f, DIFFUSE)) m.diffuse = c;
            if (pname == SPECULAR && !tracks(f, SPECULAR)) m.specular = c;
            if (pname == EMISSION && !tracks(f, EMISSION)) m.emission = c;
        }
        material_dirty_ = true;
    }
    /// glMaterialf: only SHININESS (in [0, 128], else INVALID_VALUE); other pnames INVALID_ENUM.
    /// Allowed between begin and end, like materialfv.
    void materialf(enum_type face, enum_type pname, float value) {
        if (face != FRONT && face != BACK && face != FRONT_AND_BACK) return record(INVALID_ENUM);
        if (pname != SHININESS) return record(INVALID_ENUM);
        if (!(value >= 0.f && value <= 128.f)) return record(INVALID_VALUE);
        if (face != BACK) materials_[0].shininess = value;
        if (face != FRONT) materials_[1].shininess = value;
        material_dirty_ = true;
    }

    /// glColorMaterial(face, mode): which material parameter(s) track the current colour while
    /// COLOR_MATERIAL is enabled (GL 2.1 2.14.3). face FRONT, BACK or FRONT_AND_BACK; mode
    /// EMISSION, AMBIENT, DIFFUSE, SPECULAR or AMBIENT_AND_DIFFUSE (defaults FRONT_AND_BACK,
    /// AMBIENT_AND_DIFFUSE); INVALID_ENUM otherwise, INVALID_OPERATION between begin and end.
    /// While enabled, the newly selected parameters take the current colour at once.
    void color_material(enum_type face, enum_type mode) {
        if (!outside_begin()) return;
        if (face != FRONT && face != BACK && face != FRONT_AND_BACK) return record(INVALID_ENUM);
        if (mode != EMISSION && mode != AMBIENT && mode != DIFFUSE && mode != SPECULAR && mode != AMBIENT_AND_DIFFUSE)
            return record(INVALID_ENUM);
        color_material_face_ = face;
        color_material_mode_ = mode;
        if (color_material_) track_colour(materials_, current_colour_);
    }
    /// glGetMaterialfv: face FRONT or BACK.
    void get_materialfv(enum_type face, enum_type pname, float* out) {
        if (!outside_begin()) return;
        if (face != FRONT && face != BACK) return record(INVALID_ENUM);
        const detail::gl_material_state& m = materials_[face == FRONT ? 0 : 1];
        auto put = [&](const float* v, int n) { for (int i = 0; i < n; ++i) out[i] = v[i]; };
        switch (pname) {
        case AMBIENT: return put(&m.ambient.x, 4);
        case DIFFUSE: return put(&m.diffuse.x, 4);
        case SPECULAR: return put(&m.specular.x, 4);
        case EMISSION: return put(&m.emission.x, 4);
        case SHININESS: return put(&m.shininess, 1);
        default: return record(INVALID_ENUM);
        }
    }

    // ------------------------------------------------------------ rasterization state

    /// glShadeModel: FLAT or SMOOTH.
    void shade_model(enum_type mode) {
        if (!outside_begin()) return;
        if (mode != FLAT && mode != SMOOTH) return record(INVALID_ENUM);
        shade_model_ = mode;
    }
    /// glProvokingVertex: FIRST_VERTEX_CONVENTION or LAST_VERTEX_CONVENTION.
    void provoking_vertex(enum_type mode) {
        if (!outside_begin()) return;
        if (mode != FIRST_VERTEX_CONVENTION && mode != LAST_VERTEX_CONVENTION) return record(INVALID_ENUM);
        provoking_ = mode;
    }
    /// glFrontFace: CW or CCW (window-space winding of front faces).
    void front_face(enum_type mode) {
        if (!outside_begin()) return;
        if (mode != CW && mode != CCW) return record(INVALID_ENUM);
        front_face_ = mode;
    }
    /// glCullFace: FRONT, BACK or FRONT_AND_BACK (used while CULL_FACE is enabled).
    void cull_face(enum_type mode) {
        if (!outside_begin()) return;
        if (mode != FRONT && mode != BACK && mode != FRONT_AND_BACK) return record(INVALID_ENUM);
        cull_face_ = mode;
    }
    /// glDepthFunc: NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS.
    void depth_func(enum_type func) {
        if (!outside_begin()) return;
        if (func < NEVER || func > ALWAYS) return record(INVALID_ENUM);
        depth_func_ = func;
    }
    /// glViewport: width, height >= 0 (else INVALID_VALUE); width and height are silently
    /// clamped to MAX_VIEWPORT_DIMS = 16384 as GL does, x and y to [-2^18, 2^18].
    void viewport(int x, int y, int w, int h) {
        if (!outside_begin()) return;
        if (w < 0 || h < 0) return record(INVALID_VALUE);
        constexpr int max_dim = 16384, max_origin = 1 << 18;
        const auto clamp = [](int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); };
        viewport_ = {clamp(x, -max_origin, max_origin), clamp(y, -max_origin, max_origin), clamp(w, 0, max_dim),
                     clamp(h, 0, max_dim)};
    }
    /// glClearColor (each value clamped to [0, 1], as GL 2.1).
    void clear_color(float r, float g, float b, float a) {
        if (!outside_begin()) return;
        clear_colour_ = detail::gl_clamp01(rgba_f{{r, g, b, a}});
    }
    /// glClearDepth (clamped to [0, 1]).
    void clear_depth(double d) {
        if (!outside_begin()) return;
        clear_depth_ = d > 0 ? (d < 1 ? float(d) : 1.f) : 0.f;
    }
    /// glClear: COLOR_BUFFER_BIT and/or DEPTH_BUFFER_BIT (other bits INVALID_VALUE). Clears
    /// the whole buffer (no scissor).
    void clear(bitfield_type mask) {
        if (!outside_begin()) return;
        if (mask & ~(COLOR_BUFFER_BIT | DEPTH_BUFFER_BIT)) return record(INVALID_VALUE);
        if (mask & COLOR_BUFFER_BIT) colour_.view().fill(clear_colour_);
        if (mask & DEPTH_BUFFER_BIT) depth_.view().fill(clear_depth_);
    }

    // ------------------------------------------------------------ matrices

    /// glMatrixMode: MODELVIEW or PROJECTION.
    void matrix_mode(enum_type mode) {
        if (!outside_begin()) return;
        if (mode != MODELVIEW && mode != PROJECTION) return record(INVALID_ENUM);
        matrix_mode_ = mode;
    }
    /// glLoadIdentity.
    void load_identity() { if (outside_begin()) current() = glm::mat4(1); }
    /// glLoadMatrixf: 16 floats, column-major (m[12..14] is the translation).
    void load_matrixf(const float* m) {
        if (!outside_begin()) return;
        if (!m) return record(INVALID_VALUE);
        current() = from_column_major(m);
    }
    /// glMultMatrixf: current = current * M.
    void mult_matrixf(const float* m) {
        if (!outside_begin()) return;
        if (!m) return record(INVALID_VALUE);
        current() = current() * from_column_major(m);
    }
    /// glPushMatrix: STACK_OVERFLOW beyond `matrix_stack_depth`.
    void push_matrix() {
        if (!outside_begin()) return;
        auto& s = stack();
        if (s.size() >= std::size_t(matrix_stack_depth)) return record(STACK_OVERFLOW);
        s.push_back(s.back());
    }
    /// glPopMatrix: STACK_UNDERFLOW at depth 1.
    void pop_matrix() {
        if (!outside_begin()) return;
        auto& s = stack();
        if (s.size() <= 1) return record(STACK_UNDERFLOW);
        s.pop_back();
    }
    /// glTranslatef: current = current * T(x, y, z).
    void translatef(float x, float y, float z) {
        if (!outside_begin()) return;
        glm::mat4 t(1);
        t[3] = glm::vec4(x, y, z, 1);
        current() = current() * t;
    }
    /// glScalef: current = current * S(x, y, z).
    void scalef(float x, float y, float z) {
        if (!outside_begin()) return;
        glm::mat4 s(1);
        s[0][0] = x;
        s[1][1] = y;
        s[2][2] = z;
        current() = current() * s;
    }
    /// glRotatef: rotation by `angle` degrees about the axis (x, y, z), counter-clockwise
    /// looking down the axis: R = u u^T + cos a (I - u u^T) + sin a [u]x with u the unit axis.
    /// A zero axis leaves the matrix unchanged (as Mesa).
    void rotatef(float angle, float x, float y, float z) {
        if (!outside_begin()) return;
        const double len = std::sqrt(double(x) * x + double(y) * y + double(z) * z);
        if (!(len > 0) || !illum::detail::is_finite(len)) return;
        const double ux = x / len, uy = y / len, uz = z / len;
        const double a = double(angle) * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a), k = 1 - c;
        glm::mat4 r(1); // r[column][row]
        r[0][0] = float(ux * ux * k + c);
        r[1][0] = float(ux * uy * k - uz * s);
        r[2][0] = float(ux * uz * k + uy * s);
        r[0][1] = float(uy * ux * k + uz * s);
        r[1][1] = float(uy * uy * k + c);
        r[2][1] = float(uy * uz * k - ux * s);
        r[0][2] = float(uz * ux * k - uy * s);
        r[1][2] = float(uz * uy * k + ux * s);
        r[2][2] = float(uz * uz * k + c);
        current() = current() * r;
    }
    /// glFrustum: perspective projection; INVALID_VALUE unless near, far > 0, left != right,
    /// bottom != top, near != far.
    void frustum(double l, double r, double b, double t, double n, double f) {
        if (!outside_begin()) return;
        if (!(n > 0) || !(f > 0) || l == r || b == t || n == f) return record(INVALID_VALUE);
        glm::mat4 m(0);
        m[0][0] = float(2 * n / (r - l));
        m[1][1] = float(2 * n / (t - b));
        m[2][0] = float((r + l) / (r - l));
        m[2][1] = float((t + b) / (t - b));
        m[2][2] = float(-(f + n) / (f - n));
        m[2][3] = -1;
        m[3][2] = float(-2 * f * n / (f - n));
        current() = current() * m;
    }
    /// glOrtho: parallel projection; INVALID_VALUE if left == right, bottom == top or near == far.
    void ortho(double l, double r, double b, double t, double n, double f) {
        if (!outside_begin()) return;
        if (l == r || b == t || n == f) return record(INVALID_VALUE);
        glm::mat4 m(1);
        m[0][0] = float(2 / (r - l));
        m[1][1] = float(2 / (t - b));
        m[2][2] = float(-2 / (f - n));
        m[3][0] = float(-(r + l) / (r - l));
        m[3][1] = float(-(t + b) / (t - b));
        m[3][2] = float(-(f + n) / (f - n));
        current() = current() * m;
    }

    // ------------------------------------------------------------ vertices

    /// glColor4f / glColor3f (alpha 1): the current colour (any values; clamped to [0, 1]
    /// only when it colours an unlit vertex). While COLOR_MATERIAL is enabled the selected
    /// material parameters take it too, also between begin and end (per-vertex materials).
    void color4f(float r, float g, float b, float a) {
        current_colour_ = {r, g, b, a};
        if (color_material_) track_colour(materials_, current_colour_);
    }
    void color3f(float r, float g, float b) { color4f(r, g, b, 1); }
    /// glNormal3f: the current normal (object space).
    void normal3f(float x, float y, float z) noexcept { current_normal_ = {x, y, z}; }
    /// glVertex2f/3f/4f: a vertex of the primitive being built, with the current normal,
    /// colour and material. Outside begin/end GL leaves the effect undefined; here it is ignored.
    void vertex4f(float x, float y, float z, float w) {
        if (!in_begin_) return;
        if (material_dirty_) { // a new snapshot, or a rewrite of the last one if no vertex uses it yet
            const bool used = !batch_.empty() && batch_.back().material == batch_materials_.size() - 1;
            if (!used) batch_materials_.back() = materials_;
            else if (batch_materials_.back() != materials_) batch_materials_.push_back(materials_);
            material_dirty_ = false;
        }
        batch_.push_back({glm::vec4(x, y, z, w), current_normal_, current_colour_,
                          std::uint32_t(batch_materials_.size() - 1)});
    }
    void vertex3f(float x, float y, float z) { vertex4f(x, y, z, 1); }
    void vertex2f(float x, float y) { vertex4f(x, y, 0, 1); }

    /// glBegin: TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN, QUADS, QUAD_STRIP, POLYGON (and
    /// POINTS / LINES*, which draw nothing). INVALID_ENUM for others; INVALID_OPERATION inside begin.
    void begin(enum_type mode) {
        if (in_begin_) return record(INVALID_OPERATION);
        if (mode > POLYGON) return record(INVALID_ENUM);
        in_begin_ = true;
        begin_mode_ = mode;
        batch_.clear();
        batch_materials_.assign(1, materials_);
        material_dirty_ = false;
    }
    /// glEnd: draws the primitive(s) built since begin (INVALID_OPERATION without begin). The
    /// material last set inside stays the current material.
    void end() {
        if (!in_begin_) return record(INVALID_OPERATION);
        in_begin_ = false;
        std::vector<std::uint32_t> order(batch_.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
        draw(begin_mode_, batch_, order, batch_materials_);
    }

    /// glVertexPointer: size 2, 3 or 4 (INVALID_VALUE), type FLOAT (INVALID_ENUM), stride >= 0
    /// bytes (0 = tightly packed). The pointer is read at draw time, unchecked as in GL: every
    /// referenced element must lie inside the caller's array (use the span overload to check).
    void vertex_pointer(int size, enum_type type, int stride, const void* pointer) {
        if (!outside_begin()) return;
        if (size < 2 || size > 4 || stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        vertex_array_ = make_source(size, stride, pointer);
    }
    /// glNormalPointer: type FLOAT, stride >= 0 bytes; unchecked as in GL.
    void normal_pointer(enum_type type, int stride, const void* pointer) {
        if (!outside_begin()) return;
        if (stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        normal_array_ = make_source(3, stride, pointer);
    }
    /// glColorPointer: size 3 or 4 (INVALID_VALUE; size 3 reads alpha 1), type FLOAT
    /// (INVALID_ENUM; GL's integer types are not supported), stride >= 0 bytes; unchecked as in
    /// GL. With COLOR_ARRAY enabled each vertex's colour is its array element: the unlit colour,
    /// and under COLOR_MATERIAL the value of the tracked material parameter(s) at that vertex.
    void color_pointer(int size, enum_type type, int stride, const void* pointer) {
        if (!outside_begin()) return;
        if (size < 3 || size > 4 || stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        color_array_ = make_source(size, stride, pointer);
    }
    /// Checked arrays (a safe extension, not in GL): as the pointer forms, but the array is
    /// `data`; draw_arrays / draw_elements then verify that every referenced element (stride
    /// bytes apart, `size` floats each) lies inside it, and otherwise record INVALID_VALUE and
    /// draw nothing. The span must outlive the draws that read it, as a GL pointer must.
    void vertex_pointer(int size, enum_type type, int stride, std::span<const float> data) {
        if (!outside_begin()) return;
        if (size < 2 || size > 4 || stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        vertex_array_ = make_source(size, stride, data.data(), data.size());
    }
    void normal_pointer(enum_type type, int stride, std::span<const float> data) {
        if (!outside_begin()) return;
        if (stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        normal_array_ = make_source(3, stride, data.data(), data.size());
    }
    void color_pointer(int size, enum_type type, int stride, std::span<const float> data) {
        if (!outside_begin()) return;
        if (size < 3 || size > 4 || stride < 0) return record(INVALID_VALUE);
        if (type != FLOAT) return record(INVALID_ENUM);
        color_array_ = make_source(size, stride, data.data(), data.size());
    }
    /// glDrawArrays: vertices first .. first+count-1 of the enabled arrays. INVALID_VALUE for
    /// count < 0 or first < 0 (or an element outside a checked array), INVALID_ENUM for a bad
    /// mode. Nothing is drawn without VERTEX_ARRAY.
    void draw_arrays(enum_type mode, int first, int count) {
        if (!outside_begin()) return;
        if (mode > POLYGON) return record(INVALID_ENUM);
        if (count < 0 || first < 0) return record(INVALID_VALUE);
        if (!vertex_array_enabled_ || count == 0) return;
        std::vector<std::uint32_t> order(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) order[std::size_t(i)] = std::uint32_t(first) + std::uint32_t(i);
        draw_indexed(mode, order);
    }
    /// glDrawElements: `count` indices of `type` UNSIGNED_INT or UNSIGNED_SHORT (UNSIGNED_BYTE
    /// too) read from `indices` (unchecked, as GL). INVALID_ENUM for a bad mode or type,
    /// INVALID_VALUE for count < 0 or an index outside a checked array.
    void draw_elements(enum_type mode, int count, enum_type type, const void* indices) {
        if (!outside_begin()) return;
        if (mode > POLYGON) return record(INVALID_ENUM);
        if (type != UNSIGNED_INT && type != UNSIGNED_SHORT && type != UNSIGNED_BYTE) return record(INVALID_ENUM);
        if (count < 0) return record(INVALID_VALUE);
        if (!vertex_array_enabled_ || count == 0 || !indices) return;
        std::vector<std::uint32_t> order(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) {
            if (type == UNSIGNED_INT) order[std::size_t(i)] = static_cast<const std::uint32_t*>(indices)[i];
            else if (type == UNSIGNED_SHORT) order[std::size_t(i)] = static_cast<const std::uint16_t*>(indices)[i];
            else order[std::size_t(i)] = static_cast<const std::uint8_t*>(indices)[i];
        }
        draw_indexed(mode, order);
    }
    /// draw_elements over a span of indices (extension): count and type from the span; the
    /// indices are checked against checked arrays as above.
    void draw_elements(enum_type mode, std::span<const std::uint32_t> indices) { draw_span(mode, indices); }
    void draw_elements(enum_type mode, std::span<const std::uint16_t> indices) { draw_span(mode, indices); }
    void draw_elements(enum_type mode, std::span<const std::uint8_t> indices) { draw_span(mode, indices); }

    // ------------------------------------------------------------ read back and queries

    /// glReadPixels(x, y, w, h, RGBA, UNSIGNED_BYTE, data): rows bottom-up from window row y,
    /// 4 bytes per pixel, converted like Mesa (`unorm8_like_mesa`). Pixels outside the buffer
    /// are not written. INVALID_VALUE for negative sizes, INVALID_ENUM for other formats.
    void read_pixels(int x, int y, int w, int h, enum_type format, enum_type type, void* data) {
        if (!outside_begin()) return;
        if (w < 0 || h < 0) return record(INVALID_VALUE);
        if (format != RGBA || type != UNSIGNED_BYTE) return record(INVALID_ENUM);
        if (!data) return;
        auto* out = static_cast<std::uint8_t*>(data);
        for (int j = 0; j < h; ++j) {
            const long long wy = (long long)y + j;
            if (wy < 0 || wy >= height()) continue;
            const int row = height() - 1 - int(wy);
            for (int i = 0; i < w; ++i) {
                const long long wx = (long long)x + i;
                if (wx < 0 || wx >= width()) continue;
                const rgba_f& c = colour_(int(wx), row);
                std::uint8_t* p = out + (std::size_t(j) * std::size_t(w) + std::size_t(i)) * 4;
                for (int k = 0; k < 4; ++k) p[k] = unorm8_like_mesa(c[std::size_t(k)]);
            }
        }
    }
    /// The whole colour buffer as RGBA8, bottom-up rows (what read_pixels(0, 0, w, h) gives).
    std::vector<std::uint8_t> read_pixels() {
        std::vector<std::uint8_t> out(std::size_t(width()) * std::size_t(height()) * 4);
        read_pixels(0, 0, width(), height(), RGBA, UNSIGNED_BYTE, out.data());
        return out;
    }

    /// glGetIntegerv for the integer state above (VIEWPORT writes 4 values).
    void get_integerv(enum_type pname, int* out) {
        if (!outside_begin()) return;
        switch (pname) {
        case MAX_LIGHTS: *out = int(MaxLights); return;
        case SHADE_MODEL: *out = int(shade_model_); return;
        case PROVOKING_VERTEX: *out = int(provoking_); return;
        case QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION: *out = 1; return;
        case FRONT_FACE: *out = int(front_face_); return;
        case CULL_FACE_MODE: *out = int(cull_face_); return;
        case DEPTH_FUNC: *out = int(depth_func_); return;
        case MATRIX_MODE: *out = int(matrix_mode_); return;
        case MODELVIEW_STACK_DEPTH: *out = int(modelview_.size()); return;
        case PROJECTION_STACK_DEPTH: *out = int(projection_.size()); return;
        case MAX_MODELVIEW_STACK_DEPTH: case MAX_PROJECTION_STACK_DEPTH: *out = matrix_stack_depth; return;
        case LIGHT_MODEL_LOCAL_VIEWER: *out = local_viewer_; return;
        case LIGHT_MODEL_TWO_SIDE: *out = two_side_; return;
        case LIGHT_MODEL_COLOR_CONTROL: *out = int(color_control_); return;
        case COLOR_MATERIAL_FACE: *out = int(color_material_face_); return;
        case COLOR_MATERIAL_PARAMETER: *out = int(color_material_mode_); return;
        case VIEWPORT:
            out[0] = viewport_[0]; out[1] = viewport_[1]; out[2] = viewport_[2]; out[3] = viewport_[3];
            return;
        default: return record(INVALID_ENUM);
        }
    }
    /// glGetFloatv: MODELVIEW_MATRIX / PROJECTION_MATRIX (16, column-major), CURRENT_COLOR,
    /// COLOR_CLEAR_VALUE, LIGHT_MODEL_AMBIENT (4), CURRENT_NORMAL (3), DEPTH_CLEAR_VALUE (1).
    void get_floatv(enum_type pname, float* out) {
        if (!outside_begin()) return;
        auto put = [&](const float* v, int n) { for (int i = 0; i < n; ++i) out[i] = v[i]; };
        switch (pname) {
        case MODELVIEW_MATRIX: return put(&modelview_.back()[0][0], 16);
        case PROJECTION_MATRIX: return put(&projection_.back()[0][0], 16);
        case CURRENT_COLOR: return put(&current_colour_.x, 4);
        case CURRENT_NORMAL: return put(&current_normal_.x, 3);
        case COLOR_CLEAR_VALUE: return put(clear_colour_.c, 4);
        case LIGHT_MODEL_AMBIENT: return put(&scene_ambient_.x, 4);
        case DEPTH_CLEAR_VALUE: return put(&clear_depth_, 1);
        default: return record(INVALID_ENUM);
        }
    }

private:
    struct vertex_in {
        glm::vec4 position;
        glm::vec3 normal;
        glm::vec4 colour;
        std::uint32_t material = 0; // index into the draw's material snapshots
    };
    /// A client array: `size` floats per element, `stride` bytes apart. `checked` arrays were
    /// given as a span of `floats` floats and are bounds-checked at draw time.
    struct array_source {
        int size = 0, stride = 0;
        const unsigned char* data = nullptr;
        bool checked = false;
        std::size_t floats = 0;

        /// True when element `index` lies inside the array (always for unchecked arrays).
        bool holds(std::uint32_t index) const noexcept {
            if (!checked) return true;
            const std::uint64_t end = std::uint64_t(index) * std::uint64_t(stride) + std::uint64_t(size) * sizeof(float);
            return end <= std::uint64_t(floats) * sizeof(float);
        }
        /// Element `index` (memcpy: a stride need not keep floats aligned).
        void read(std::uint32_t index, float* out) const noexcept {
            const unsigned char* p = data + std::size_t(index) * std::size_t(stride);
            for (int k = 0; k < size; ++k) std::memcpy(out + k, p + std::size_t(k) * sizeof(float), sizeof(float));
        }
    };
    static array_source make_source(int size, int stride, const void* pointer) noexcept {
        return {size, stride == 0 ? int(std::size_t(size) * sizeof(float)) : stride, static_cast<const unsigned char*>(pointer),
                false, 0};
    }
    static array_source make_source(int size, int stride, const float* data, std::size_t floats) noexcept {
        array_source a = make_source(size, stride, data);
        a.checked = true;
        a.floats = floats;
        return a;
    }

    /// True when COLOR_MATERIAL is enabled and makes face f's parameter `which` (AMBIENT,
    /// DIFFUSE, SPECULAR or EMISSION) track the current colour.
    bool tracks(int f, enum_type which) const noexcept {
        if (!color_material_) return false;
        if ((f == 0 && color_material_face_ == BACK) || (f == 1 && color_material_face_ == FRONT)) return false;
        return color_material_mode_ == which ||
               (color_material_mode_ == AMBIENT_AND_DIFFUSE && (which == AMBIENT || which == DIFFUSE));
    }
    /// Sets the parameters selected by color_material to `c` in `m` (GL 2.1 2.14.3).
    void track_colour(detail::gl_material_pair& m, const glm::vec4& c) noexcept {
        for (int f = 0; f < 2; ++f) {
            if ((f == 0 && color_material_face_ == BACK) || (f == 1 && color_material_face_ == FRONT)) continue;
            switch (color_material_mode_) {
            case EMISSION: m[std::size_t(f)].emission = c; break;
            case AMBIENT: m[std::size_t(f)].ambient = c; break;
            case DIFFUSE: m[std::size_t(f)].diffuse = c; break;
            case SPECULAR: m[std::size_t(f)].specular = c; break;
            default: m[std::size_t(f)].ambient = c; m[std::size_t(f)].diffuse = c; break;
            }
        }
        if (&m == &materials_) material_dirty_ = true;
    }
    template <class Index>
    void draw_span(enum_type mode, std::span<const Index> indices) {
        if (!outside_begin()) return;
        if (mode > POLYGON) return record(INVALID_ENUM);
        if (!vertex_array_enabled_ || indices.empty()) return;
        draw_indexed(mode, std::vector<std::uint32_t>(indices.begin(), indices.end()));
    }

    void record(enum_type e) noexcept {
        if (error_ == NO_ERROR) error_ = e;
    }
    /// True outside begin/end; inside, records INVALID_OPERATION.
    bool outside_begin() noexcept {
        if (in_begin_) record(INVALID_OPERATION);
        return !in_begin_;
    }
    /// Colours are signed in GL; only non-finite values are refused (a departure, so that no
    /// NaN can reach a pixel).
    static bool colour_ok(const float* v) noexcept { return illum::detail::gl_finite4(v, 4); }
    detail::gl_light_state* light_at(enum_type light) noexcept {
        if (light < LIGHT0 || light - LIGHT0 >= MaxLights) return nullptr;
        return &lights_[light - LIGHT0];
    }
    bool* cap_flag(enum_type cap) noexcept {
        switch (cap) {
        case LIGHTING: return &lighting_;
        case DEPTH_TEST: return &depth_test_;
        case CULL_FACE: return &cull_enabled_;
        case NORMALIZE: return &normalize_;
        case RESCALE_NORMAL: return &rescale_normal_;
        case COLOR_MATERIAL: return &color_material_;
        case VERTEX_ARRAY: return &vertex_array_enabled_;
        case NORMAL_ARRAY: return &normal_array_enabled_;
        case COLOR_ARRAY: return &color_array_enabled_;
        default:
            if (cap >= LIGHT0 && cap - LIGHT0 < MaxLights) return &light_enabled_[cap - LIGHT0];
            return nullptr;
        }
    }
    void set_cap(enum_type cap, bool on) {
        if (!outside_begin()) return;
        const bool client = cap == VERTEX_ARRAY || cap == NORMAL_ARRAY || cap == COLOR_ARRAY;
        bool* flag = client ? nullptr : cap_flag(cap);
        if (!flag) return record(INVALID_ENUM);
        *flag = on;
        // enabling COLOR_MATERIAL makes the selected parameters take the current colour now
        if (cap == COLOR_MATERIAL && on) track_colour(materials_, current_colour_);
    }
    void set_client_state(enum_type array, bool on) {
        if (array == VERTEX_ARRAY) vertex_array_enabled_ = on;
        else if (array == NORMAL_ARRAY) normal_array_enabled_ = on;
        else if (array == COLOR_ARRAY) color_array_enabled_ = on;
        else record(INVALID_ENUM);
    }
    std::vector<glm::mat4>& stack() noexcept { return matrix_mode_ == MODELVIEW ? modelview_ : projection_; }
    glm::mat4& current() noexcept { return stack().back(); }
    static glm::mat4 from_column_major(const float* m) noexcept {
        glm::mat4 r;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k) r[c][k] = m[c * 4 + k];
        return r;
    }

    void draw_indexed(enum_type mode, const std::vector<std::uint32_t>& order) {
        // gather each referenced vertex once (an indexed mesh references most vertices ~6
        // times), so every array element is transformed and lit once per draw
        std::vector<std::uint32_t> unique(order);
        std::sort(unique.begin(), unique.end());
        unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
        const bool normals = normal_array_enabled_, colours = color_array_enabled_;
        // checked (span) arrays: the largest referenced element must lie inside each array read
        const std::uint32_t last = unique.back();
        if (!vertex_array_.holds(last) || (normals && !normal_array_.holds(last)) || (colours && !color_array_.holds(last)))
            return record(INVALID_VALUE);
        if (!vertex_array_.data) return;
        const bool read_normals = normals && normal_array_.data, read_colours = colours && color_array_.data;
        std::vector<vertex_in> verts;
        verts.reserve(unique.size());
        std::vector<detail::gl_material_pair> mats(1, materials_);
        for (std::size_t i = 0; i < unique.size(); ++i) {
            float p[4] = {0, 0, 0, 1};
            vertex_array_.read(unique[i], p);
            glm::vec3 n = current_normal_;
            if (read_normals) normal_array_.read(unique[i], &n.x);
            glm::vec4 c = current_colour_;
            if (read_colours) {
                c.w = 1;
                color_array_.read(unique[i], &c.x);
            }
            std::uint32_t m = 0;
            if (read_colours && color_material_) {
                // the tracked parameters take this vertex's colour (consecutive equal ones shared)
                detail::gl_material_pair pair = materials_;
                track_colour(pair, c);
                if (pair != mats.back()) mats.push_back(pair);
                m = std::uint32_t(mats.size() - 1);
            }
            verts.push_back({glm::vec4(p[0], p[1], p[2], p[3]), n, c, m});
        }
        std::vector<std::uint32_t> seq(order.size());
        for (std::size_t i = 0; i < seq.size(); ++i)
            seq[i] = std::uint32_t(std::lower_bound(unique.begin(), unique.end(), order[i]) - unique.begin());
        draw(mode, verts, seq, mats);
        // GL: after a draw with the normal or colour array enabled, the current normal / colour
        // (and the colour-tracked material) are undefined; left unchanged here.
    }

    /// True when the scene ambient or an enabled light has a negative colour channel, i.e.
    /// when the negative light set L- of light_vertices is not empty.
    bool lights_have_negative() const noexcept {
        if (detail::gl_has_negative_rgb(scene_ambient_)) return true;
        for (std::size_t i = 0; i < MaxLights; ++i)
            if (light_enabled_[i] && (detail::gl_has_negative_rgb(lights_[i].ambient) ||
                                      detail::gl_has_negative_rgb(lights_[i].diffuse) ||
                                      detail::gl_has_negative_rgb(lights_[i].specular)))
                return true;
        return false;
    }

    /// Builds the library's light set for this draw, in eye space, from the positive parts of
    /// the signed GL colours (`negative` false: L+) or their negative parts (true: L-), so
    /// every intensity is >= 0 as the core lights require and L = L+ - L-. A directional
    /// light with a cutoff below 180 gets its spot factor (constant over the scene: VP is the
    /// same everywhere) folded into its intensities; the specification, and Mesa, apply spot
    /// to every light.
    detail::gl_light_set build_lights(bool negative) const {
        const auto part = [negative](const glm::vec4& c) {
            return negative ? detail::gl_negative_part(c) : detail::gl_positive_part(c);
        };
        detail::gl_light_set set{ambient_light<rgba_f>(part(scene_ambient_)), {}, {}};
        for (std::size_t i = 0; i < MaxLights; ++i) {
            if (!light_enabled_[i]) continue;
            const detail::gl_light_state& l = lights_[i];
            if (negative && !detail::gl_has_negative_rgb(l.ambient) && !detail::gl_has_negative_rgb(l.diffuse) &&
                !detail::gl_has_negative_rgb(l.specular))
                continue; // nothing to subtract: L- = 0 for this light
            const rgba_f a = part(l.ambient), d = part(l.diffuse), s = part(l.specular);
            const glm::vec3 dir = l.spot_direction;
            const bool has_dir = glm::dot(dir, dir) > 0.f;
            if (l.spot_cutoff != 180.f && !has_dir) continue; // undefined normalization: contributes nothing
            const glm::vec3 point = glm::vec3(l.position) / (l.position.w != 0.f ? l.position.w : 1.f);
            const bool at_infinity = l.position.w == 0.f || !illum::detail::gl_finite4(&point.x, 3);
            if (at_infinity) { // w = 0, or so small that P / w overflows: the directional limit
                const glm::dvec3 toward = glm::dvec3(glm::vec3(l.position)) * (l.position.w < 0.f ? -1.0 : 1.0);
                if (!(glm::dot(toward, toward) > 0.0)) continue; // no direction: VP undefined
                // the limit of att: 1 for w = 0 (GL), else 1/k0 when k1 = k2 = 0 and 0 otherwise
                double factor = 1;
                if (l.position.w != 0.f)
                    factor = (l.linear_attenuation > 0.f || l.quadratic_attenuation > 0.f) ? 0.0
                             : l.constant_attenuation > 0.f                                ? 1.0 / l.constant_attenuation
                                                                                           : 1e30;
                if (l.spot_cutoff != 180.f) {
                    const double cosang = -glm::dot(glm::normalize(toward), glm::normalize(glm::dvec3(dir)));
                    const double cosc = double(float(std::cos(double(l.spot_cutoff) * std::numbers::pi / 180.0)));
                    factor *= cosang >= cosc ? std::pow(cosang > 0.0 ? cosang : 0.0, double(l.spot_exponent)) : 0.0;
                }
                // factor >= 0; the product saturates at +-FLT_MAX (the parts are >= 0, but the
                // clamp is symmetric so a signed colour would be handled as well)
                const auto scaled = [factor](rgba_f c) {
                    constexpr double big = double(std::numeric_limits<float>::max());
                    for (std::size_t k = 0; k + 1 < 4; ++k) {
                        const double v = double(c[k]) * factor;
                        c[k] = float(v < big ? (v > -big ? v : -big) : big);
                    }
                    return c;
                };
                std::get<1>(set).emplace_back(glm::vec3(glm::normalize(toward)), scaled(a), scaled(d), scaled(s));
            } else {
                // lightf checked each k (finite, >= 0); GL allows all three zero
                const attenuation att = attenuation::allowing_all_zero(l.constant_attenuation, l.linear_attenuation,
                                                                       l.quadratic_attenuation);
                std::get<2>(set).emplace_back(point, has_dir ? dir : glm::vec3(0, 0, -1), l.spot_cutoff, l.spot_exponent,
                                              a, d, s, att);
            }
        }
        return set;
    }

    /// The core material of one part of a signed GL material: positive parts (m+) or negative
    /// parts (m-), with or without the emission (emission is counted in the L+ products only).
    static material<rgba_f> part_material(const detail::gl_material_state& m, bool negative, bool with_emission) {
        const auto part = [negative](const glm::vec4& c) {
            return negative ? detail::gl_negative_part(c) : detail::gl_positive_part(c);
        };
        return material<rgba_f>(part(m.ambient), part(m.diffuse), part(m.specular), m.shininess,
                                with_emission ? part(m.emission) : rgba_f::zero());
    }

    /// GL's lit colour from the two sums: SINGLE_COLOR clamps c_pri + c_sec; SEPARATE
    /// clamps each and leaves their sum (<= 2) for the fragment's colour sum clamp.
    static rgba_f combine(const lit_color<rgba_f>& parts, bool separate) noexcept {
        if (separate) {
            rgba_f c = detail::gl_clamp01(parts.primary) + detail::gl_clamp01(parts.secondary);
            c[3] = detail::gl_clamp01(parts.primary)[3];
            return c;
        }
        rgba_f c = parts.primary + parts.secondary;
        c[3] = parts.primary[3];
        return detail::gl_clamp01(c);
    }

    /// The light sets of one draw: L+ always, L- only when some light colour is negative.
    struct signed_lights {
        detail::gl_light_set positive;
        detail::gl_light_set negative;
        bool has_negative = false;
    };

    /// Lights the vertices `ids` (all sharing material `m`, one face) with normals `sign` * n
    /// into out[id].c[face]. GL's sum is linear in e and bilinear in (material colour, light
    /// colour) per term, so with m = m+ - m- and L = L+ - L- (componentwise parts, each >= 0):
    ///   shade(m, L) = S(m+, L+) - S(m-, L+) + S(m-, L-) - S(m+, L-),
    /// each S a core shader over non-negative objects. Emission is e+ in S(m+, L+) and e- in
    /// S(m-, L+) (so e counts once) and absent from the L- products; the scene ambient is a
    /// light of the sets, split likewise. A product whose parts are zero is not evaluated, so
    /// a non-negative scene costs one shader. The primary alpha is m's diffuse alpha, set
    /// after the sums; the SINGLE / SEPARATE clamps act on the signed sums (combine).
    /// `ids` null means every vertex 0 .. count-1 (a draw with one material).
    template <class ViewerT>
    void light_group(const signed_lights& lights, const detail::gl_material_state& m, const std::uint32_t* ids,
                     std::size_t count, const std::vector<glm::vec3>& eye, const std::vector<glm::vec3>& normals,
                     float sign, int face, std::vector<detail::gl_varying>& out) const {
        using shader_type = decltype(make_shader(std::declval<material<rgba_f>>(), lights.positive,
                                                 detail::gl_blinn_phong{}, ViewerT{}));
        const bool material_negative = detail::gl_has_negative_rgb(m);
        const shader_type pp = make_shader(part_material(m, false, true), lights.positive, detail::gl_blinn_phong{}, ViewerT{});
        std::optional<shader_type> np, pn, nn;
        if (material_negative)
            np.emplace(make_shader(part_material(m, true, true), lights.positive, detail::gl_blinn_phong{}, ViewerT{}));
        if (lights.has_negative) {
            pn.emplace(make_shader(part_material(m, false, false), lights.negative, detail::gl_blinn_phong{}, ViewerT{}));
            if (material_negative)
                nn.emplace(make_shader(part_material(m, true, false), lights.negative, detail::gl_blinn_phong{}, ViewerT{}));
        }
        const bool separate = color_control_ == SEPARATE_SPECULAR_COLOR;
        const float alpha = m.diffuse.w;
        for (std::size_t k = 0; k < count; ++k) {
            const std::size_t i = ids ? ids[k] : k;
            const glm::vec3 n = normals[i] * sign;
            lit_color<rgba_f> parts = pp.shade_parts(eye[i], n);
            const auto subtract = [&](const shader_type& sh, float s) {
                const lit_color<rgba_f> q = sh.shade_parts(eye[i], n);
                parts.primary += q.primary * s;
                parts.secondary += q.secondary * s;
            };
            if (np) subtract(*np, -1.f);
            if (pn) subtract(*pn, -1.f);
            if (nn) subtract(*nn, 1.f);
            parts.primary[3] = alpha;
            parts.secondary[3] = 0.f;
            out[i].c[face] = combine(parts, separate);
        }
    }

    /// Lights every vertex with the material it carries (`mats[v.material]`): vertices are
    /// grouped by material, one set of shaders per distinct material of the draw.
    template <class ViewerT>
    void light_vertices(const std::vector<vertex_in>& verts, const std::vector<detail::gl_material_pair>& mats,
                        const std::vector<glm::vec3>& eye, const std::vector<glm::vec3>& normals,
                        std::vector<detail::gl_varying>& out) const {
        signed_lights lights{build_lights(false), {}, lights_have_negative()};
        if (lights.has_negative) lights.negative = build_lights(true);
        if (mats.size() == 1) {
            light_group<ViewerT>(lights, mats[0][0], nullptr, verts.size(), eye, normals, 1.f, 0, out);
            if (two_side_) light_group<ViewerT>(lights, mats[0][1], nullptr, verts.size(), eye, normals, -1.f, 1, out);
            else
                for (detail::gl_varying& v : out) v.c[1] = v.c[0];
            return;
        }
        // vertex ids ordered by material (counting sort), so each material is bound once
        std::vector<std::uint32_t> start(mats.size() + 1, 0), ids(verts.size());
        for (const vertex_in& v : verts) ++start[v.material + 1];
        for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < verts.size(); ++i) ids[fill[verts[i].material]++] = std::uint32_t(i);
        for (std::size_t k = 0; k < mats.size(); ++k) {
            if (start[k] == start[k + 1]) continue;
            const std::uint32_t* group = ids.data() + start[k];
            const std::size_t count = start[k + 1] - start[k];
            light_group<ViewerT>(lights, mats[k][0], group, count, eye, normals, 1.f, 0, out);
            if (two_side_) light_group<ViewerT>(lights, mats[k][1], group, count, eye, normals, -1.f, 1, out);
            else
                for (std::size_t j = 0; j < count; ++j) out[group[j]].c[1] = out[group[j]].c[0];
        }
    }

    template <class Program>
    void emit(const Program& program, const raster_options& options, const std::vector<clip_vertex<detail::gl_varying>>& v,
              std::uint32_t a, std::uint32_t b, std::uint32_t c, int slot) {
        for (std::uint32_t k : {a, b, c}) {
            const glm::vec4& p = v[k].position;
            if (!illum::detail::gl_finite4(&p.x, 4)) return;
        }
        const render_target<rgba_f> target{colour_.view(), depth_.view()};
        dispatch_depth(program, options, v[a], v[b], v[c], slot, target);
    }

    template <class Program>
    void dispatch_depth(const Program& program, const raster_options& options, const clip_vertex<detail::gl_varying>& a,
                        const clip_vertex<detail::gl_varying>& b, const clip_vertex<detail::gl_varying>& c, int slot,
                        const render_target<rgba_f>& target) {
        const clamp_overflow clamp{};
        if (!depth_test_) {
            // GL: no depth test and no depth write
            const render_target<rgba_f> colour_only{target.colour, image_view<float>{}};
            return draw_triangle<depth_always, perspective_correct>(program, options, a, b, c, slot, colour_only, clamp);
        }
        switch (depth_func_) {
        case NEVER: return draw_triangle<depth_never, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case LESS: return draw_triangle<depth_less, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case EQUAL: return draw_triangle<depth_equal, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case LEQUAL: return draw_triangle<depth_lequal, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case GREATER: return draw_triangle<depth_greater, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case NOTEQUAL: return draw_triangle<depth_notequal, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        case GEQUAL: return draw_triangle<depth_gequal, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        default: return draw_triangle<depth_always, perspective_correct>(program, options, a, b, c, slot, target, clamp);
        }
    }

    /// Transforms and lights `verts`, then assembles triangles from `order` per `mode`.
    void draw(enum_type mode, const std::vector<vertex_in>& verts, const std::vector<std::uint32_t>& order,
              const std::vector<detail::gl_material_pair>& mats) {
        if (mode < TRIANGLES || verts.empty() || order.size() < 3) return;
        const std::size_t n = verts.size();
        const glm::mat4& mv = modelview_.back();
        const glm::mat4 mvp = projection_.back() * mv;
        const glm::mat3 normal_matrix = glm::transpose(detail::gl_inverse_or_identity(glm::mat3(mv)));
        float rescale = 1.f;
        if (rescale_normal_ && !normalize_) {
            // f = 1 / sqrt(m31^2 + m32^2 + m33^2), the third row of the inverse of the upper 3x3
            const glm::mat3 inv = detail::gl_inverse_or_identity(glm::mat3(mv));
            const float len2 = inv[0][2] * inv[0][2] + inv[1][2] * inv[1][2] + inv[2][2] * inv[2][2];
            rescale = len2 > 0.f ? 1.f / std::sqrt(len2) : 1.f;
        }
        std::vector<clip_vertex<detail::gl_varying>> v(n);
        std::vector<glm::vec3> eye(n), normals(n);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec4 p = verts[i].position;
            eye[i] = glm::vec3(mv * p);
            v[i].position = mvp * p;
            normals[i] = normal_matrix * verts[i].normal;
        }
        if (normalize_)
            for (glm::vec3& nrm : normals) nrm = safe_normalize(nrm, exact_math{});
        else if (rescale != 1.f)
            for (glm::vec3& nrm : normals) nrm *= rescale;
        std::vector<detail::gl_varying> colours(n);
        if (lighting_) {
            if (local_viewer_) light_vertices<local_viewer>(verts, mats, eye, normals, colours);
            else light_vertices<infinite_viewer>(verts, mats, eye, normals, colours);
        } else {
            for (std::size_t i = 0; i < n; ++i) {
                const rgba_f c = detail::gl_clamp01(detail::gl_colour(verts[i].colour));
                colours[i].c[0] = c;
                colours[i].c[1] = c;
            }
        }
        for (std::size_t i = 0; i < n; ++i) v[i].varying = colours[i];

        raster_options options;
        options.view.x = viewport_[0];
        options.view.y = viewport_[1];
        options.view.width = viewport_[2];
        options.view.height = viewport_[3];
        options.rule = edge_rule::bottom_left;
        options.front_face = front_face_ == CCW ? winding::ccw : winding::cw;
        options.cull = !cull_enabled_ ? cull_mode::none
                       : cull_face_ == BACK ? cull_mode::back
                       : cull_face_ == FRONT ? cull_mode::front
                                             : cull_mode::front_and_back;
        if (shade_model_ == FLAT) {
            detail::gl_raster_program<true> program;
            program.two_side = lighting_ && two_side_;
            assemble(program, options, mode, v, order);
        } else {
            detail::gl_raster_program<false> program;
            program.two_side = lighting_ && two_side_;
            assemble(program, options, mode, v, order);
        }
    }

    /// Primitive assembly with the provoking vertex of Table 2.12 / ARB_provoking_vertex
    /// (1-based i: independent triangles 3i (last) / 3i-2 (first), strips i+2 / i, fans
    /// i+2 / i+1, quads 4i / 4i-3, quad strips 2i+2 / 2i-1, polygons vertex 1). A quad's split
    /// diagonal is left to the implementation (GL 2.1 3.5.5 asks only for a convex combination);
    /// as measured on Mesa llvmpipe, a draw call whose vertices all lie inside the view volume
    /// splits along v0-v2 ((v0,v1,v2), (v0,v2,v3): its direct path) and one with any vertex
    /// outside along v1-v3 ((v0,v1,v3), (v1,v2,v3): its clipping pipeline). Mesa decides per
    /// chunk of vertices, this facade per draw call. Strip triangles with odd
    /// index are emitted as (i+1, i, i+2) so all keep the strip's orientation.
    template <class Program>
    void assemble(const Program& program, const raster_options& options, enum_type mode,
                  std::vector<clip_vertex<detail::gl_varying>>& v, const std::vector<std::uint32_t>& o) {
        const bool last = provoking_ == LAST_VERTEX_CONVENTION;
        quad_split_13_ = false;
        if (mode == QUADS || mode == QUAD_STRIP)
            for (std::uint32_t k : o) quad_split_13_ = quad_split_13_ || illum::detail::outcode(v[k].position) != 0;
        const std::size_t n = o.size();
        switch (mode) {
        case TRIANGLES:
            for (std::size_t i = 0; i + 2 < n; i += 3) emit(program, options, v, o[i], o[i + 1], o[i + 2], last ? 2 : 0);
            return;
        case TRIANGLE_STRIP:
            for (std::size_t i = 0; i + 2 < n; ++i) {
                if (i % 2 == 0) emit(program, options, v, o[i], o[i + 1], o[i + 2], last ? 2 : 0);
                else emit(program, options, v, o[i + 1], o[i], o[i + 2], last ? 2 : 1);
            }
            return;
        case TRIANGLE_FAN:
            for (std::size_t i = 0; i + 2 < n; ++i) emit(program, options, v, o[0], o[i + 1], o[i + 2], last ? 2 : 1);
            return;
        case POLYGON:
            for (std::size_t i = 2; i < n; ++i) emit(program, options, v, o[0], o[i - 1], o[i], 0);
            return;
        case QUADS:
            for (std::size_t i = 0; i + 3 < n; i += 4) quad(program, options, v, o[i], o[i + 1], o[i + 2], o[i + 3], last);
            return;
        case QUAD_STRIP:
            // quad i: v(2i), v(2i+1), v(2i+3), v(2i+2) in polygon order; provoking 2i+2 (last) / 2i-1 (first), 1-based
            for (std::size_t i = 0; i + 3 < n; i += 2) quad(program, options, v, o[i], o[i + 1], o[i + 3], o[i + 2], last, true);
            return;
        default: return;
        }
    }

    /// One quad (p0, p1, p2, p3 in polygon order) as (p0,p1,p2), (p0,p2,p3), or as (p0,p1,p3),
    /// (p1,p2,p3) when the draw call needs clipping (see assemble).
    template <class Program>
    void quad(const Program& program, const raster_options& options, std::vector<clip_vertex<detail::gl_varying>>& v,
              std::uint32_t p0, std::uint32_t p1, std::uint32_t p2, std::uint32_t p3, bool last, bool strip = false) {
        // For QUADS the provoking vertex is p3 (last) or p0 (first). For QUAD_STRIP (polygon
        // order v(2i), v(2i+1), v(2i+3), v(2i+2)) it is v(2i+3) = p2 (last) or v(2i) = p0 (first).
        const std::uint32_t provoking = last ? (strip ? p2 : p3) : p0;
        // A triangle may not contain the provoking vertex (p3 is not in (p0, p1, p2)): for flat
        // shading its colour is then carried by a copy of a corner (see emit_with_provoking).
        if (quad_split_13_) {
            emit_with_provoking(program, options, v, p0, p1, p3, provoking);
            emit_with_provoking(program, options, v, p1, p2, p3, provoking);
        } else {
            emit_with_provoking(program, options, v, p0, p1, p2, provoking);
            emit_with_provoking(program, options, v, p0, p2, p3, provoking);
        }
    }

    template <class Program>
    void emit_with_provoking(const Program& program, const raster_options& options,
                             std::vector<clip_vertex<detail::gl_varying>>& v, std::uint32_t a, std::uint32_t b,
                             std::uint32_t c, std::uint32_t provoking) {
        if (provoking == a) return emit(program, options, v, a, b, c, 0);
        if (provoking == b) return emit(program, options, v, a, b, c, 1);
        if (provoking == c || !Program::flat) return emit(program, options, v, a, b, c, 2);
        // flat colour from a vertex outside this triangle: only the flat colour matters, so give
        // the rasterizer a copy of c carrying the provoking vertex's colours.
        clip_vertex<detail::gl_varying> copy = v[c];
        copy.varying = v[provoking].varying;
        for (std::uint32_t k : {a, b}) {
            if (!illum::detail::gl_finite4(&v[k].position.x, 4)) return;
        }
        if (!illum::detail::gl_finite4(&copy.position.x, 4)) return;
        const render_target<rgba_f> target{colour_.view(), depth_.view()};
        dispatch_depth(program, options, v[a], v[b], copy, 2, target);
    }

    // ---- state
    enum_type error_ = NO_ERROR;
    bool in_begin_ = false;
    enum_type begin_mode_ = TRIANGLES;
    std::vector<vertex_in> batch_;
    std::vector<detail::gl_material_pair> batch_materials_; // materials of the batch, indexed by vertex_in::material
    bool material_dirty_ = false; // materials_ changed since the last snapshot
    bool quad_split_13_ = false; // per draw call, see assemble()

    bool lighting_ = false, depth_test_ = false, cull_enabled_ = false, normalize_ = false, rescale_normal_ = false;
    bool vertex_array_enabled_ = false, normal_array_enabled_ = false, color_array_enabled_ = false;
    bool color_material_ = false;
    enum_type color_material_face_ = FRONT_AND_BACK, color_material_mode_ = AMBIENT_AND_DIFFUSE;
    std::array<bool, MaxLights> light_enabled_{};
    std::array<detail::gl_light_state, MaxLights> lights_{};
    glm::vec4 scene_ambient_{0.2f, 0.2f, 0.2f, 1};
    bool local_viewer_ = false, two_side_ = false;
    enum_type color_control_ = SINGLE_COLOR;
    detail::gl_material_pair materials_{};

    enum_type shade_model_ = SMOOTH, provoking_ = LAST_VERTEX_CONVENTION, front_face_ = CCW, cull_face_ = BACK;
    enum_type depth_func_ = LESS, matrix_mode_ = MODELVIEW;
    std::vector<glm::mat4> modelview_, projection_;
    std::array<int, 4> viewport_{};
    rgba_f clear_colour_ = rgba_f::zero();
    float clear_depth_ = 1;

    glm::vec4 current_colour_{1, 1, 1, 1};
    glm::vec3 current_normal_{0, 0, 1};
    array_source vertex_array_, normal_array_, color_array_;

    image<rgba_f> colour_;
    image<float> depth_;
};

} // namespace illum::gl
