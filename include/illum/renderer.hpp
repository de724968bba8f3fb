// renderer<...>: one class template over every policy (colour, shading model, reflection model, lights, overflow, viewer, math, interpolation, depth test) that draws meshes into render targets.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "color.hpp"
#include "error.hpp"
#include "execution.hpp"
#include "illumination.hpp"
#include "interpolate.hpp"
#include "light.hpp"
#include "material.hpp"
#include "math.hpp"
#include "mesh.hpp"
#include "overflow.hpp"
#include "raster.hpp"
#include "reflection.hpp"

namespace illum {

/// The shader type make_shader() returns for these policies.
template <Colour C, class Lights, class Model, class ViewerT, class Math>
using shader_for_t = decltype(make_shader(std::declval<const material<C>&>(), std::declval<const Lights&>(),
                                          std::declval<Model>(), std::declval<ViewerT>(), std::declval<Math>()));

namespace detail {
/// Lazily names the shader type only once the light set, model, viewer and math are known to
/// be valid, so a bad policy fails on its own concept rather than inside make_shader.
template <class I, class C, class Lights, class Model, class ViewerT, class Math>
concept interpolator_for_policies = Interpolator<I, shader_for_t<C, Lights, Model, ViewerT, Math>>;

/// Whether fragment policy F lights interpolator I's vertices in batches (F::vertex_lighting,
/// e.g. simd_fragments) for shader S: I lights its vertices (lights_vertices_v) and the batch
/// type accepts S's scalar.
template <class F, class I, class S>
concept batches_vertex_lighting = lights_vertices_v<I> && requires { typename F::vertex_lighting; } &&
                                  std::is_same_v<interpolator_varying_t<I, S>, typename S::colour_type> &&
                                  F::vertex_lighting::template accepts<S>;

/// The renderer's per-vertex transform, written once for floats and SIMD batches (lanes run
/// the float operations, so both give the same bits): eye = model_view (p, 1), clip =
/// projection eye, normal = safe_normalize(normal_matrix n) (the zero vector for a mesh without
/// normals). Each product is associated as GLM 0.9.9.8's operators compute it: mat4 * vec4 as
/// (m0 x + m1 y) + (m2 z + m3 w), mat3 * vec3 as (m0 x + m1 y) + m2 z, component by component
/// (tests/renderer_test.cpp checks the float instance against glm's operators bit for bit).
/// With w = 1, m3 w is m3 itself.
struct vertex_transform {
    glm::mat4 model_view, projection;
    glm::mat3 normal_matrix;

    template <class S>
    struct result {
        vec3<S> eye;
        S clip[4];
        vec3<S> normal;
    };

    template <class S>
    ILLUM_ALWAYS_INLINE result<S> transform(const vec3<S>& p, const vec3<S>* n) const noexcept {
        using E = element_t<S>;
        const glm::mat4& m = model_view;
        const auto at = [](float v) { return S(E(v)); };
        S eye[4];
        for (int r = 0; r < 4; ++r)
            eye[r] = (at(m[0][r]) * p.x + at(m[1][r]) * p.y) + (at(m[2][r]) * p.z + at(m[3][r]));
        result<S> out;
        out.eye = vec3<S>(eye[0], eye[1], eye[2]);
        const glm::mat4& q = projection;
        for (int r = 0; r < 4; ++r)
            out.clip[r] = (at(q[0][r]) * eye[0] + at(q[1][r]) * eye[1]) + (at(q[2][r]) * eye[2] + at(q[3][r]) * eye[3]);
        if (n) {
            const glm::mat3& k = normal_matrix;
            S c[3];
            for (int r = 0; r < 3; ++r) c[r] = at(k[0][r]) * n->x + at(k[1][r]) * n->y + at(k[2][r]) * n->z;
            out.normal = safe_normalize(vec3<S>(c[0], c[1], c[2]), exact_math{});
        } else {
            out.normal = vec3<S>(S(E(0)), S(E(0)), S(E(0)));
        }
        return out;
    }
};

inline bool finite_matrix(const glm::mat4& m) noexcept {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!is_finite(m[c][r])) return false;
    return true;
}
} // namespace detail

/// Draws meshes with the seed's illumination equation under a chosen set of policies:
/// colour C, shading model Interp (flat / Gouraud / Phong / user Interpolator), reflection
/// Model, light set Lights (in EYE space), Overflow policy, viewer, math policy, screen
/// interpolation (perspective_correct / screen_linear) and depth test. `renderer<>` is a
/// Gouraud, Blinn-Phong, one ambient + one directional light, clamping renderer of rgb_f.
/// Exec (execution.hpp): sequential_execution (default, the reference) or tiled_execution
/// (threads over screen tiles; images bit-identical to sequential). Fragments (execution.hpp,
/// simd_raster.hpp): scalar_fragments (default, the reference) or simd_fragments<B> (Phong
/// fragments shaded a SIMD batch at a time).
/// Example:
///   renderer<> r(std::tuple{ambient_light<rgb_f>{rgb_f::gray_level(0.2f)},
///                           directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}});
///   r.options().view = {0, 0, 640, 480};
///   r.draw({img.view(), depth.view()}, sphere, material<rgb_f>{}, view_matrix, projection);
template <Colour C = rgb_f, class Interp = gouraud_shading, class Model = blinn_phong,
          class Lights = std::tuple<ambient_light<C>, directional_light<C>>, class Overflow = clamp_overflow,
          class ViewerT = infinite_viewer, class Math = exact_math, class ScreenInterpolation = perspective_correct,
          class Depth = depth_less, class Exec = sequential_execution, class Fragments = scalar_fragments>
    requires ExecutionPolicy<Exec> && FragmentPolicy<Fragments> && LightSet<Lights> && ReflectionModel<Model> && Viewer<ViewerT> && MathPolicy<Math> &&
             OverflowPolicy<Overflow, C> && Interpolation<ScreenInterpolation> && DepthTest<Depth> &&
             detail::interpolator_for_policies<Interp, C, Lights, Model, ViewerT, Math>
class renderer {
public:
    using colour_type = C;
    using interpolator_type = Interp;
    using lights_type = Lights;
    using shader_type = shader_for_t<C, Lights, Model, ViewerT, Math>;
    using varying_type = interpolator_varying_t<Interp, shader_type>;

    /// `lights_in_eye_space`: positions and directions already transformed by the view matrix.
    explicit renderer(Lights lights_in_eye_space, Model model = {}, ViewerT viewer = {}, Math math = {},
                      Overflow overflow = {}, Interp interpolator = {}, Exec execution = {})
        : lights_(std::move(lights_in_eye_space)), model_(model), viewer_(viewer), math_(math), overflow_(overflow),
          interpolator_(interpolator), execution_(execution) {}

    /// Viewport, depth range, culling, front face, fill rule and subpixel precision used by
    /// draw() (validated there). Default: an empty viewport; set `options().view` first.
    raster_options& options() noexcept { return options_; }
    const raster_options& options() const noexcept { return options_; }
    /// The eye-space lights; changes apply to the next draw() (which binds them to the material).
    const Lights& lights() const noexcept { return lights_; }
    Lights& lights() noexcept { return lights_; }
    /// The execution policy (e.g. tiled_execution's threads and tile size), validated by draw().
    Exec& execution() noexcept { return execution_; }
    const Exec& execution() const noexcept { return execution_; }

    /// Draws mesh `m` with material `mat`: positions go to eye space by `model_view`, normals
    /// by the inverse transpose of its upper 3x3 (then renormalised), clip space by
    /// `projection`; the interpolator shades, the rasterizer fills `target`, colours pass
    /// through the overflow policy's map(). Throws invalid_parameter (before any pixel is
    /// written) when the mesh fails mesh::validate(), the interpolator needs normals the mesh
    /// lacks, a matrix is not finite or model_view's 3x3 is singular, or the options are bad.
    void draw(render_target<C> target, const mesh& m, const material<C>& mat, const glm::mat4& model_view,
              const glm::mat4& projection) const {
        draw_impl(target, m, mat, model_view, projection, nullptr);
    }

    /// A clearing draw, as glClear of colour and depth followed by the draw: the same pixels as
    /// setting every pixel of `target` to `clear` (its depth where the target has a depth
    /// view) and then draw(target, m, mat, model_view, projection). With tiled_execution each
    /// worker clears, draws and finishes a tile in its own cache-sized buffer and streams it to
    /// the target, so the target is written once and never read (llvmpipe bins glClear into
    /// its tiles likewise); with target.depth_after = depth_store::discard the depth stays in
    /// those buffers and the target's depth view is not written. Throws what draw() throws,
    /// and invalid_parameter when a clear colour channel is not finite or the clear depth is
    /// outside [0, 1], before any pixel is written.
    void draw(render_target<C> target, const mesh& m, const material<C>& mat, const glm::mat4& model_view,
              const glm::mat4& projection, const clear_values<C>& clear) const {
        detail::validate_clear(clear, "renderer::draw");
        draw_impl(target, m, mat, model_view, projection, &clear);
    }

    /// A clearing draw into 8-bit RGBA pixels (GL_RGBA / GL_UNSIGNED_BYTE, as OSMesa's buffer
    /// and glReadPixels hold them), with tiled_execution: every tile is cleared, drawn and
    /// finished in a worker's rgba8 tile store, each fragment shaded in colour type C and
    /// quantised by encode_rgba8 as it is stored, then streamed to the target (4 bytes a pixel
    /// written instead of sizeof(C)). The same pixels as to_rgba8 of the clearing draw into a
    /// render_target<C>, and the same depths. Needs a per-pixel overflow policy (a frame pass
    /// would come after quantising); throws what the clearing draw into render_target<C> throws.
    void draw(render_target<rgba8> target, const mesh& m, const material<C>& mat, const glm::mat4& model_view,
              const glm::mat4& projection, const clear_values<C>& clear) const
        requires Exec::tiled && PerPixelOverflow<Overflow, C> && requires(const C& c) { encode_rgba8(c); }
    {
        detail::validate_clear(clear, "renderer::draw");
        draw_impl(target, m, mat, model_view, projection, &clear);
    }

    /// The overflow policy's frame pass (e.g. divide_by_peak), after the frame's draws.
    void resolve(render_target<C> target) const { overflow_.resolve(target.colour); }

private:
    /// draw(); a clearing draw when `clear` is not null (its values already checked). P = rgba8
    /// only with tiled_execution and `clear`.
    template <TargetPixel P>
    void draw_impl(render_target<P> target, const mesh& m, const material<C>& mat, const glm::mat4& model_view,
                   const glm::mat4& projection, const clear_values<C>* clear) const {
        m.validate();
        detail::require(!uses_vertex_normals_v<Interp> || m.normals.size() == m.positions.size(), "renderer::draw",
                        "this shading model needs one normal per position (mesh.normals is empty)");
        detail::require(detail::finite_matrix(model_view) && detail::finite_matrix(projection), "renderer::draw",
                        "model_view and projection must be finite");
        // normals use the inverse transpose of model_view's upper 3x3, of which only the direction
        // counts (they are normalised): computed in double and scaled by a power of two to a
        // largest entry in [0.5, 1), so a scale of 1e-13 (determinant 1e-39 in float, its float
        // inverse infinite) or 1e13 (determinant +Inf in float) shades as a scale of 1
        const glm::dmat3 upper{glm::mat3(model_view)};
        const double det = glm::determinant(upper);
        detail::require(det != 0 && std::isfinite(det), "renderer::draw",
                        "model_view's upper 3x3 must be invertible (normals use its inverse transpose)");
        glm::dmat3 inverse_transpose = glm::transpose(glm::inverse(upper));
        double largest = 0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) largest = std::max(largest, std::abs(inverse_transpose[i][j]));
        detail::require(largest > 0 && std::isfinite(largest), "renderer::draw",
                        "model_view's upper 3x3 must be invertible (normals use its inverse transpose)");
        int exponent = 0;
        (void)std::frexp(largest, &exponent);
        inverse_transpose *= std::ldexp(1.0, -exponent);
        detail::validate_options(options_, target.colour.width(), target.colour.height(), "renderer::draw");
        detail::validate_target(target, "renderer::draw");
        detail::validate_execution(execution_, "renderer::draw");
        if (target.colour.empty()) return;
        if (m.indices.empty()) { // nothing to draw: at most the clear (no depth when discarded)
            if (clear) clear_target(detail::kept_after_draw(target), *clear);
            return;
        }

        const shader_type shader = make_shader(mat, lights_, model_, viewer_, math_);
        const glm::mat3 normal_matrix(inverse_transpose);

        const std::size_t n = m.positions.size();
        // every element is written by the vertex stage below, so not value-initialised: zeroing
        // them was serial work of the calling thread (5 MB for a 200k-triangle sphere's Phong
        // varyings; 2 threads, that frame 1.05x faster without it)
        // eye positions are kept only for the face normals that read them (for Phong varyings
        // they were 1.2 MB more written a 200k-triangle sphere, a cold-cache stream)
        constexpr bool keeps_eye = uses_face_normal_v<Interp>;
        const std::unique_ptr<glm::vec3[]> eye_positions(keeps_eye ? new glm::vec3[n] : nullptr);
        const std::unique_ptr<clip_vertex<varying_type>[]> vertices(new clip_vertex<varying_type>[n]);
        const detail::vertex_transform xf{model_view, projection, normal_matrix};
        const bool has_normals = !m.normals.empty();
        // eye and clip positions of vertex i: the clip position stored, the unit eye-space
        // normal (0 without normals) and the eye position returned
        const auto transform = [&](std::size_t i) {
            const auto t = xf.transform<float>(m.positions[i], has_normals ? &m.normals[i] : nullptr);
            if constexpr (keeps_eye) eye_positions[i] = t.eye;
            vertices[i].position = glm::vec4(t.clip[0], t.clip[1], t.clip[2], t.clip[3]);
            return eye_vertex{t.eye, t.normal};
        };
        // f(first, count) for each run of `lanes` consecutive vertices (the last one shorter),
        // on the execution's threads when tiled
        const auto each_run = [&](std::size_t lanes, const auto& f) {
            const std::size_t runs = (n + lanes - 1) / lanes;
            const auto one = [&](std::size_t k) {
                const std::size_t first = k * lanes;
                f(first, n - first < lanes ? n - first : lanes);
            };
            if constexpr (Exec::tiled)
                detail::parallel_for(execution_.thread_count(), runs, one);
            else
                for (std::size_t k = 0; k < runs; ++k) one(k);
        };
        // tiled with batched vertex lighting: vertices are transformed below and lit by
        // late_lighting once the triangles are binned (draw_tiled's late-vertex hook), only the
        // batches holding a corner of a binned triangle: culled and off-screen triangles'
        // vertices are never lit
        constexpr bool lights_late = detail::batches_vertex_lighting<Fragments, Interp, shader_type> && Exec::tiled;
        [[maybe_unused]] const auto late_lighting = [&] {
            if constexpr (lights_late) {
                return [&](std::span<const std::uint8_t> used) {
                    using lighting = typename Fragments::vertex_lighting;
                    each_run(lighting::lanes, [&](std::size_t first, std::size_t count) {
                        bool any = false;
                        for (std::size_t i = 0; i < count; ++i) any = any || used[first + i] != 0;
                        if (!any) return;
                        lighting::light(shader, xf, &m.positions[first], has_normals ? &m.normals[first] : nullptr,
                                        count,
                                        [&](std::size_t i, const C& colour) { vertices[first + i].varying = colour; });
                    });
                };
            } else {
                return detail::no_late_vertices{};
            }
        }();
        if constexpr (lights_late) {
            using lighting = typename Fragments::vertex_lighting;
            each_run(lighting::lanes, [&](std::size_t first, std::size_t count) {
                lighting::transform_only(xf, &m.positions[first], count,
                                         [&](std::size_t i, const glm::vec3& eye, const glm::vec4& clip) {
                                             if constexpr (keeps_eye) eye_positions[first + i] = eye;
                                             vertices[first + i].position = clip;
                                         });
            });
        } else if constexpr (detail::batches_vertex_lighting<Fragments, Interp, shader_type>) {
            // sequential: transformed and lit vertices, a batch of L per shader call
            using lighting = typename Fragments::vertex_lighting;
            each_run(lighting::lanes, [&](std::size_t first, std::size_t count) {
                const auto store = [&](std::size_t i, const glm::vec3& eye, const glm::vec4& clip, const C& colour) {
                    if constexpr (keeps_eye) eye_positions[first + i] = eye;
                    vertices[first + i].position = clip;
                    vertices[first + i].varying = colour;
                };
                lighting::transform_and_light(shader, xf, &m.positions[first],
                                              has_normals ? &m.normals[first] : nullptr, count, store);
            });
        } else {
            each_run(1, [&](std::size_t i, std::size_t) {
                vertices[i].varying = interpolator_.vertex(shader, transform(i));
            });
        }

        const detail::raster_context ctx =
            detail::make_context(options_, target.colour.width(), target.colour.height());
        using program_type = typename Fragments::template program<Interp, shader_type>;
        program_type program{};
        program.interpolator = &interpolator_;
        program.shader = &shader;
        program.face_normal = glm::vec3(0, 0, 1);
        const auto run = [&]<bool HasDepth>() {
            if constexpr (Exec::tiled) {
                const auto prepare = [&](program_type& p, std::size_t t) {
                    if constexpr (uses_face_normal_v<Interp>) {
                        const std::uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
                        p.face_normal = safe_normalize(
                            glm::cross(eye_positions[i1] - eye_positions[i0], eye_positions[i2] - eye_positions[i0]),
                            exact_math{});
                    }
                };
                detail::draw_tiled<Depth, ScreenInterpolation, HasDepth>(
                    execution_.thread_count(), execution_.tile_size(), program, prepare, ctx,
                    std::span<const clip_vertex<varying_type>>(vertices.get(), n), std::span<const std::uint32_t>(m.indices),
                    provoking_slot_v<Interp>, target, overflow_, clear, late_lighting);
            } else {
                if (clear) clear_target(target, *clear);
                for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
                    const std::uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
                    if constexpr (uses_face_normal_v<Interp>)
                        program.face_normal = safe_normalize(
                            glm::cross(eye_positions[i1] - eye_positions[i0], eye_positions[i2] - eye_positions[i0]),
                            exact_math{});
                    detail::raster_one<Depth, ScreenInterpolation, HasDepth>(program, ctx, vertices[i0], vertices[i1],
                                                                             vertices[i2], provoking_slot_v<Interp>,
                                                                             target, overflow_);
                }
                detail::finish_program<P>(program, overflow_);
            }
        };
        if (target.depth.empty())
            run.template operator()<false>();
        else
            run.template operator()<true>();
    }

    /// Every pixel of `target` set to `clear` (checked), rows split over the threads.
    template <TargetPixel P>
    void clear_target(const render_target<P>& target, const clear_values<C>& clear) const {
        detail::parallel_for(Exec::tiled ? execution_.thread_count() : 1u, std::size_t(target.colour.height()),
                             [&](std::size_t y) {
                                 detail::clear_rectangle(target, clear, 0, target.colour.width(), int(y), int(y) + 1);
                             });
    }

    Lights lights_;
    [[no_unique_address]] Model model_;
    [[no_unique_address]] ViewerT viewer_;
    [[no_unique_address]] Math math_;
    [[no_unique_address]] Overflow overflow_;
    [[no_unique_address]] Interp interpolator_;
    [[no_unique_address]] Exec execution_;
    raster_options options_{};
};

} // namespace illum
