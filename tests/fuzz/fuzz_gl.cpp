// libFuzzer target: byte-decoded sequences of OpenGL facade calls (caps, signed lights and materials, glMaterial inside begin/end, COLOR_MATERIAL, matrices, viewport, immediate mode, vertex/normal/colour arrays raw and span-checked with out-of-range indices, clear, read_pixels) on illum::gl::context, aborting on a non-finite or out-of-range colour/depth buffer value, a read_pixels write outside the requested rectangle, an invalid get_error code, or a checked draw that was not refused.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include <illum/gl.hpp>

#include "scene_from_bytes.hpp"

namespace {

using namespace illum;
namespace g = illum::gl;

[[noreturn]] void fail(const char* rule, long long a, double b) {
    std::fprintf(stderr, "illum fuzz_gl: %s (%lld, %.17g)\n", rule, a, b);
    std::abort();
}

/// An enum the fuzzer picks: usually one the facade knows (valid or for the wrong call),
/// sometimes any 32-bit value.
g::enum_type any_enum(fuzz::byte_source& in) {
    static constexpr g::enum_type known[] = {
        g::POINTS, g::LINES, g::LINE_LOOP, g::LINE_STRIP, g::TRIANGLES, g::TRIANGLE_STRIP, g::TRIANGLE_FAN,
        g::QUADS, g::QUAD_STRIP, g::POLYGON, g::CULL_FACE, g::LIGHTING, g::DEPTH_TEST, g::NORMALIZE,
        g::RESCALE_NORMAL, g::LIGHT0, g::LIGHT1, g::LIGHT2, g::LIGHT7, g::LIGHT7 + 1, g::AMBIENT, g::DIFFUSE,
        g::SPECULAR, g::POSITION, g::SPOT_DIRECTION, g::SPOT_EXPONENT, g::SPOT_CUTOFF, g::CONSTANT_ATTENUATION,
        g::LINEAR_ATTENUATION, g::QUADRATIC_ATTENUATION, g::EMISSION, g::SHININESS, g::AMBIENT_AND_DIFFUSE,
        g::LIGHT_MODEL_LOCAL_VIEWER, g::LIGHT_MODEL_TWO_SIDE, g::LIGHT_MODEL_AMBIENT,
        g::LIGHT_MODEL_COLOR_CONTROL, g::SINGLE_COLOR, g::SEPARATE_SPECULAR_COLOR, g::FRONT, g::BACK,
        g::FRONT_AND_BACK, g::CW, g::CCW, g::FLAT, g::SMOOTH, g::FIRST_VERTEX_CONVENTION,
        g::LAST_VERTEX_CONVENTION, g::NEVER, g::LESS, g::EQUAL, g::LEQUAL, g::GREATER, g::NOTEQUAL, g::GEQUAL,
        g::ALWAYS, g::MODELVIEW, g::PROJECTION, g::VERTEX_ARRAY, g::NORMAL_ARRAY, g::UNSIGNED_BYTE,
        g::UNSIGNED_SHORT, g::UNSIGNED_INT, g::FLOAT, g::RGBA,
        // appended (the seeds index the list above): COLOR_MATERIAL and colour arrays
        g::COLOR_MATERIAL, g::COLOR_ARRAY, g::COLOR_MATERIAL_FACE, g::COLOR_MATERIAL_PARAMETER};
    const std::uint8_t b = in.byte();
    if (b == 0xFFu) return in.raw<g::enum_type>();
    return known[b % (sizeof(known) / sizeof(known[0]))];
}

/// A light enum: LIGHT0 + 0..9 (8 and 9 beyond MaxLights = 8).
g::enum_type any_light(fuzz::byte_source& in) { return g::LIGHT0 + in.byte() % 10u; }

bool valid_error(g::enum_type e) {
    return e == g::NO_ERROR || e == g::INVALID_ENUM || e == g::INVALID_VALUE || e == g::INVALID_OPERATION ||
           e == g::STACK_OVERFLOW || e == g::STACK_UNDERFLOW;
}

void check_buffers(const g::context<>& ctx) {
    const image<rgba_f>& colour = ctx.colour_buffer();
    const image<float>& depth = ctx.depth_buffer();
    for (int y = 0; y < ctx.height(); ++y)
        for (int x = 0; x < ctx.width(); ++x) {
            const rgba_f& c = colour(x, y);
            for (std::size_t k = 0; k < 4; ++k)
                if (!(c[k] >= 0.f && c[k] <= 1.f)) fail("colour buffer value outside [0,1] or NaN", y * ctx.width() + x, c[k]);
            const float z = depth(x, y);
            if (!(z >= 0.f && z <= 1.f)) fail("depth buffer value outside [0,1] or NaN", y * ctx.width() + x, z);
        }
}

constexpr int array_vertices = 8;
constexpr std::size_t guard_bytes = 16;
constexpr std::uint8_t guard_value = 0xA5;

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::byte_source in(data, size);
    const int width = 1 + in.byte() % 24, height = 1 + in.byte() % 24;
    g::context<> ctx(width, height);

    // Client arrays: 8 vertices (xyz) and normals, read at draw time; indices always in range.
    float positions[array_vertices * 3], normals[array_vertices * 3];
    for (float& p : positions) p = in.number();
    for (float& n : normals) n = in.number();
    ctx.vertex_pointer(3, g::FLOAT, 0, positions);
    ctx.normal_pointer(g::FLOAT, 0, normals);
    // colours (rgba) for the colour array, filled by op 26; the raw pointers always cover
    // array_vertices elements, so raw draws use indices below it. Span arrays (op 27) are
    // checked: which of the three are spans is tracked here, and only draws whose every
    // enabled array is checked may use indices beyond array_vertices.
    float colours[array_vertices * 4] = {};
    ctx.color_pointer(4, g::FLOAT, 0, colours);
    bool checked[3] = {false, false, false}; // vertex, normal, colour
    struct span_shape {
        int size = 0, stride = 0; // stride in bytes as given (0 = packed)
        std::size_t floats = 0;
        /// Element k lies inside the span (the facade's rule, restated).
        bool holds(std::uint64_t k) const {
            const std::uint64_t step = stride == 0 ? std::uint64_t(size) * 4 : std::uint64_t(stride);
            return k * step + std::uint64_t(size) * 4 <= std::uint64_t(floats) * 4;
        }
    } shape[3];

    int ops = 0;
    while (!in.exhausted() && ops++ < 256) {
        float v[16];
        switch (in.byte() % 32u) {
        case 0: ctx.enable(any_enum(in)); break;
        case 1: ctx.disable(any_enum(in)); break;
        case 2: {
            const g::enum_type light = any_light(in), pname = any_enum(in);
            for (int i = 0; i < 4; ++i) v[i] = in.number();
            ctx.lightfv(light, pname, v);
            break;
        }
        case 3: {
            const g::enum_type light = any_light(in), pname = any_enum(in);
            ctx.lightf(light, pname, in.number());
            break;
        }
        case 4: {
            const g::enum_type face = any_enum(in), pname = any_enum(in);
            for (int i = 0; i < 4; ++i) v[i] = in.number();
            ctx.materialfv(face, pname, v);
            break;
        }
        case 5: {
            const g::enum_type pname = any_enum(in);
            for (int i = 0; i < 4; ++i) v[i] = in.number();
            ctx.light_modelfv(pname, v);
            break;
        }
        case 6: {
            const g::enum_type pname = any_enum(in);
            ctx.light_modeli(pname, int(any_enum(in)));
            break;
        }
        case 7: ctx.matrix_mode(any_enum(in)); break;
        case 8: {
            for (float& m : v) m = in.number();
            if (in.byte() & 1u) ctx.load_matrixf(v); else ctx.mult_matrixf(v);
            break;
        }
        case 9: {
            const float a = in.number(), x = in.number(), y = in.number(), z = in.number();
            switch (in.byte() % 5u) {
            case 0: ctx.translatef(x, y, z); break;
            case 1: ctx.scalef(x, y, z); break;
            case 2: ctx.rotatef(a, x, y, z); break;
            case 3: ctx.push_matrix(); break;
            default: ctx.pop_matrix(); break;
            }
            break;
        }
        case 10: {
            double p[6];
            for (double& d : p) d = in.number();
            if (in.byte() & 1u) ctx.frustum(p[0], p[1], p[2], p[3], p[4], p[5]);
            else ctx.ortho(p[0], p[1], p[2], p[3], p[4], p[5]);
            break;
        }
        case 11: {
            if (in.byte() & 1u) {
                const int x = in.raw<int>(), y = in.raw<int>(), w = in.raw<int>(), h = in.raw<int>();
                ctx.viewport(x, y, w, h);
            } else {
                const int x = static_cast<std::int8_t>(in.byte()), y = static_cast<std::int8_t>(in.byte());
                ctx.viewport(x, y, in.byte() % 48, in.byte() % 48);
            }
            break;
        }
        case 12: ctx.begin(any_enum(in)); break;
        case 13: {
            const float x = in.number(), y = in.number(), z = in.number();
            ctx.vertex3f(x, y, z);
            break;
        }
        case 14: {
            const float x = in.number(), y = in.number(), z = in.number();
            ctx.normal3f(x, y, z);
            break;
        }
        case 15: ctx.end(); break;
        case 16: { // a whole primitive in immediate mode, vertices from the client array
            ctx.begin(g::TRIANGLES + in.byte() % 6u);
            const int n = in.byte() % 9;
            for (int i = 0; i < n; ++i) {
                const int k = in.byte() % array_vertices;
                ctx.normal3f(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]);
                ctx.vertex3f(positions[3 * k], positions[3 * k + 1], positions[3 * k + 2]);
            }
            ctx.end();
            break;
        }
        case 17: {
            const std::uint8_t b = in.byte();
            if (b & 1u) ctx.enable_client_state(g::VERTEX_ARRAY); else ctx.disable_client_state(g::VERTEX_ARRAY);
            if (b & 2u) ctx.enable_client_state(g::NORMAL_ARRAY); else ctx.disable_client_state(g::NORMAL_ARRAY);
            break;
        }
        case 18: {
            const g::enum_type mode = (in.byte() & 0x80u) ? any_enum(in) : g::enum_type(in.byte() % 10u);
            const int count = in.byte() % 13;
            std::uint32_t i32[12];
            std::uint16_t i16[12];
            std::uint8_t i8[12];
            for (int i = 0; i < 12; ++i) {
                const std::uint8_t k = in.byte() % array_vertices;
                i32[i] = k; i16[i] = k; i8[i] = k;
            }
            switch (in.byte() % 3u) {
            case 0: ctx.draw_elements(mode, count, g::UNSIGNED_INT, i32); break;
            case 1: ctx.draw_elements(mode, count, g::UNSIGNED_SHORT, i16); break;
            default: ctx.draw_elements(mode, count, g::UNSIGNED_BYTE, i8); break;
            }
            break;
        }
        case 19: {
            const g::enum_type mode = g::enum_type(in.byte() % 10u);
            const int first = in.byte() % array_vertices;
            ctx.draw_arrays(mode, first, in.byte() % (array_vertices - first + 1));
            break;
        }
        case 20: {
            const float r = in.number(), gr = in.number(), b = in.number(), a = in.number();
            ctx.clear_color(r, gr, b, a);
            ctx.clear_depth(in.number());
            ctx.clear(in.byte() & 1u ? g::COLOR_BUFFER_BIT | g::DEPTH_BUFFER_BIT : g::bitfield_type(in.raw<std::uint32_t>()));
            break;
        }
        case 21: {
            const std::uint8_t b = in.byte();
            ctx.shade_model(b & 1u ? g::FLAT : any_enum(in));
            ctx.depth_func(b & 2u ? g::LEQUAL : any_enum(in));
            ctx.cull_face(b & 4u ? g::BACK : any_enum(in));
            ctx.front_face(b & 8u ? g::CW : any_enum(in));
            ctx.provoking_vertex(b & 16u ? g::FIRST_VERTEX_CONVENTION : any_enum(in));
            break;
        }
        case 22: {
            const float r = in.number(), gr = in.number(), b = in.number(), a = in.number();
            ctx.color4f(r, gr, b, a);
            break;
        }
        case 24: { // a primitive with glMaterial / glColor changes between its vertices
            ctx.begin(g::TRIANGLES + in.byte() % 6u);
            const int n = in.byte() % 10;
            for (int i = 0; i < n; ++i) {
                const std::uint8_t b = in.byte();
                if (b & 1u) {
                    const g::enum_type face = (b & 2u) ? any_enum(in) : g::FRONT_AND_BACK, pname = any_enum(in);
                    for (int k = 0; k < 4; ++k) v[k] = in.number();
                    ctx.materialfv(face, pname, v);
                }
                if (b & 4u) ctx.materialf(g::FRONT + in.byte() % 5u, g::SHININESS, in.number());
                if (b & 8u) {
                    const float r = in.number(), gr = in.number(), bl = in.number(), a = in.number();
                    ctx.color4f(r, gr, bl, a);
                }
                if (b & 16u) ctx.light_modeli(g::LIGHT_MODEL_TWO_SIDE, 1); // refused inside: INVALID_OPERATION
                const int k = in.byte() % array_vertices;
                ctx.normal3f(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]);
                ctx.vertex3f(positions[3 * k], positions[3 * k + 1], positions[3 * k + 2]);
            }
            if (in.byte() & 1u) ctx.end();
            break;
        }
        case 25: { // COLOR_MATERIAL: face and mode, usually valid
            const std::uint8_t b = in.byte();
            static constexpr g::enum_type faces[] = {g::FRONT, g::BACK, g::FRONT_AND_BACK};
            static constexpr g::enum_type modes[] = {g::EMISSION, g::AMBIENT, g::DIFFUSE, g::SPECULAR,
                                                     g::AMBIENT_AND_DIFFUSE};
            const g::enum_type face = (b & 1u) ? any_enum(in) : faces[in.byte() % 3u];
            const g::enum_type mode = (b & 2u) ? any_enum(in) : modes[in.byte() % 5u];
            ctx.color_material(face, mode);
            if (b & 4u) ctx.enable(g::COLOR_MATERIAL);
            if (b & 8u) ctx.disable(g::COLOR_MATERIAL);
            int q[4] = {};
            ctx.get_integerv(g::COLOR_MATERIAL_FACE, q);
            ctx.get_integerv(g::COLOR_MATERIAL_PARAMETER, q);
            // (a tracked parameter holds the current colour, which glColor lets be anything)
            float m[4] = {};
            static constexpr g::enum_type params[] = {g::AMBIENT, g::DIFFUSE, g::SPECULAR, g::EMISSION};
            ctx.get_materialfv(g::FRONT + in.byte() % 2u, params[in.byte() % 4u], m);
            break;
        }
        case 26: { // the raw colour array: contents, size 3 or 4, client state
            for (float& c : colours) c = in.number();
            const std::uint8_t b = in.byte();
            ctx.color_pointer(3 + (b & 1u), g::FLOAT, 0, colours); // stride 0: 8 elements of either size fit
            checked[2] = false;
            if (b & 2u) ctx.enable_client_state(g::COLOR_ARRAY); else ctx.disable_client_state(g::COLOR_ARRAY);
            break;
        }
        case 27: { // span (checked) arrays over a prefix of the buffers, any stride
            const std::uint8_t b = in.byte();
            const int elem = 2 + in.byte() % 3, stride = (in.byte() & 1u) ? 0 : in.byte() % 40;
            const std::size_t length = in.byte() % (array_vertices * 4 + 1);
            const std::size_t short_length = std::min<std::size_t>(length, 24);
            const std::size_t which = b % 3u;
            span_shape set{};
            switch (which) {
            case 0:
                ctx.vertex_pointer(elem, g::FLOAT, stride, std::span<const float>(positions, short_length));
                set = {elem, stride, short_length};
                break;
            case 1:
                ctx.normal_pointer(g::FLOAT, stride, std::span<const float>(normals, short_length));
                set = {3, stride, short_length};
                break;
            default:
                ctx.color_pointer(3 + elem % 2, g::FLOAT, stride, std::span<const float>(colours, length));
                set = {3 + elem % 2, stride, length};
                break;
            }
            // refused inside begin/end (INVALID_OPERATION): the previous array stays. Asked of
            // inside_begin_end(): glGetError there is itself refused and returns NO_ERROR.
            if (!ctx.inside_begin_end() && ctx.get_error() == g::NO_ERROR) {
                checked[which] = true;
                shape[which] = set;
            }
            if (b & 8u) ctx.enable_client_state(g::COLOR_ARRAY);
            break;
        }
        case 28: { // draws with indices beyond the arrays: allowed only when every array read is checked
            // inside begin/end the draw is refused (and glIsEnabled too, which says false there)
            const bool inside = ctx.inside_begin_end();
            const bool safe = inside || (checked[0] && (checked[1] || !ctx.is_enabled(g::NORMAL_ARRAY)) &&
                                         (checked[2] || !ctx.is_enabled(g::COLOR_ARRAY)));
            const g::enum_type mode = g::enum_type(in.byte() % 10u);
            const std::uint8_t b = in.byte();
            if (!safe) break;
            const std::size_t count = in.byte() % 13;
            std::uint32_t i32[12];
            std::uint16_t i16[12];
            std::uint8_t i8[12];
            for (std::size_t i = 0; i < 12; ++i) {
                const std::uint32_t k = (b & 4u) ? in.raw<std::uint32_t>() : in.byte();
                i32[i] = k; i16[i] = std::uint16_t(k); i8[i] = std::uint8_t(k);
            }
            std::uint64_t largest = 0;
            bool any = count > 0;
            const std::size_t pixels = std::size_t(ctx.width()) * std::size_t(ctx.height());
            const std::vector<rgba_f> before(ctx.colour_buffer().data(), ctx.colour_buffer().data() + pixels);
            switch (b % 4u) {
            case 0:
                ctx.draw_elements(mode, std::span<const std::uint32_t>(i32, count));
                for (std::size_t i = 0; i < count; ++i) largest = std::max<std::uint64_t>(largest, i32[i]);
                break;
            case 1:
                ctx.draw_elements(mode, std::span<const std::uint16_t>(i16, count));
                for (std::size_t i = 0; i < count; ++i) largest = std::max<std::uint64_t>(largest, i16[i]);
                break;
            case 2:
                ctx.draw_elements(mode, int(count), g::UNSIGNED_BYTE, i8);
                for (std::size_t i = 0; i < count; ++i) largest = std::max<std::uint64_t>(largest, i8[i]);
                break;
            default: {
                const int first = in.byte(), n = in.byte();
                ctx.draw_arrays(mode, first, n);
                any = n > 0;
                largest = std::uint64_t(first + n - 1);
                break;
            }
            }
            if (inside) { // refused (INVALID_OPERATION): nothing drawn
                if (!std::equal(before.begin(), before.end(), ctx.colour_buffer().data()))
                    fail("a draw inside begin/end changed pixels", 0, double(largest));
                break;
            }
            // a draw reaching an element outside a checked array is refused and draws nothing
            const bool outside = any && ctx.is_enabled(g::VERTEX_ARRAY) &&
                                 (!shape[0].holds(largest) || (ctx.is_enabled(g::NORMAL_ARRAY) && !shape[1].holds(largest)) ||
                                  (ctx.is_enabled(g::COLOR_ARRAY) && !shape[2].holds(largest)));
            const g::enum_type e = ctx.get_error();
            if (e == g::INVALID_OPERATION) break; // inside begin/end: refused, nothing drawn
            if (outside != (e == g::INVALID_VALUE)) fail("checked draw: INVALID_VALUE iff an element is outside", e, double(largest));
            if (outside && !std::equal(before.begin(), before.end(), ctx.colour_buffer().data()))
                fail("checked draw refused but pixels changed", 0, double(largest));
            break;
        }
        case 29: { // signed scene ambient and light colours in a small range (subtractive lights)
            for (int i = 0; i < 4; ++i) v[i] = float(static_cast<std::int8_t>(in.byte())) / 32.f;
            const std::uint8_t b = in.byte();
            if (b & 1u) ctx.light_modelfv(g::LIGHT_MODEL_AMBIENT, v);
            else ctx.lightfv(any_light(in), g::AMBIENT + in.byte() % 3u, v);
            break;
        }
        case 30: { // client state of all three arrays
            const std::uint8_t b = in.byte();
            if (b & 1u) ctx.enable_client_state(g::VERTEX_ARRAY); else ctx.disable_client_state(g::VERTEX_ARRAY);
            if (b & 2u) ctx.enable_client_state(g::NORMAL_ARRAY); else ctx.disable_client_state(g::NORMAL_ARRAY);
            if (b & 4u) ctx.enable_client_state(g::COLOR_ARRAY); else ctx.disable_client_state(g::COLOR_ARRAY);
            break;
        }
        default: { // read_pixels into a buffer with guard bytes on both sides
            const int x = static_cast<std::int8_t>(in.byte()), y = static_cast<std::int8_t>(in.byte());
            const int w = in.byte() % 33, h = in.byte() % 33;
            const std::size_t payload = std::size_t(w) * std::size_t(h) * 4;
            std::vector<std::uint8_t> buffer(payload + 2 * guard_bytes, guard_value);
            ctx.read_pixels(x, y, w, h, (in.byte() & 7u) ? g::RGBA : any_enum(in), g::UNSIGNED_BYTE,
                            buffer.data() + guard_bytes);
            for (std::size_t i = 0; i < guard_bytes; ++i)
                if (buffer[i] != guard_value || buffer[payload + guard_bytes + i] != guard_value)
                    fail("read_pixels wrote a guard byte", (long long)i, double(payload));
            break;
        }
        }
        const g::enum_type e = ctx.get_error();
        if (!valid_error(e)) fail("get_error returned an invalid code", (long long)e, 0);
    }
    ctx.end(); // close a pending begin (INVALID_OPERATION otherwise)
    const g::enum_type e = ctx.get_error();
    if (!valid_error(e)) fail("get_error returned an invalid code", (long long)e, 0);
    check_buffers(ctx);
    return 0;
}
