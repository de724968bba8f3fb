// Execution policies (sequential, or threads over screen tiles that give bit-identical images) and the tiled triangle driver the renderer uses.
#pragma once

#include <algorithm>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <span>
#include <thread>
#include <type_traits>
#include <vector>

#include "error.hpp"
#include "interpolate.hpp"
#include "raster.hpp"

namespace illum {

/// How the renderer spreads a draw over threads. Requires:
/// - `static constexpr bool tiled`: false = one thread, the triangles in submission order
///   (the reference); true = the tiled pipeline (see tiled_execution);
/// - `thread_count() -> unsigned` and `tile_size() -> int` (only read when tiled);
/// - trivially copyable (it is stored by value and copied into draws).
template <class E>
concept ExecutionPolicy = std::is_trivially_copyable_v<E> && requires(const E& e) {
    requires std::same_as<std::remove_cv_t<decltype(E::tiled)>, bool>;
    typename std::bool_constant<E::tiled>; // a constant expression
    { e.thread_count() } -> std::same_as<unsigned>;
    { e.tile_size() } -> std::same_as<int>;
};

namespace detail {
/// std::thread::hardware_concurrency(), or 1 when the platform cannot tell (it returns 0).
inline unsigned default_thread_count() noexcept {
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? n : 1;
}
} // namespace detail

/// Today's behaviour and the default: one thread, triangles drawn in submission order.
struct sequential_execution {
    static constexpr bool tiled = false;
    unsigned thread_count() const noexcept { return 1; }
    int tile_size() const noexcept { return 0; }
};

/// Threads over screen tiles. A draw runs in three phases: (1) the vertex stage split into
/// `threads` contiguous ranges; (2) every triangle's screen bounding box found (clip
/// rejection, snapping and face culling exactly as the rasterizer does them) and the triangle
/// binned into the `tile` x `tile`-pixel tiles the box touches, in submission order;
/// (3) threads take tiles from a shared counter and draw each tile's triangles in submission
/// order with the tile as scissor rectangle. Every pixel sees the same triangles in the same
/// order with the same arithmetic as sequential_execution, so images are BIT-IDENTICAL.
/// Rules (checked by the draw, invalid_parameter otherwise): 1 <= threads <= 1024,
/// 1 <= tile <= 2^16. A tile grid over 2^16 tiles is coarsened (larger tiles; the image is
/// unaffected). Per-triangle setup (e.g. flat shading's evaluation) runs once per tile the
/// triangle touches.
struct tiled_execution {
    static constexpr bool tiled = true;
    unsigned threads = detail::default_thread_count();
    int tile = 64;
    unsigned thread_count() const noexcept { return threads; }
    int tile_size() const noexcept { return tile; }
};

static_assert(ExecutionPolicy<sequential_execution> && ExecutionPolicy<tiled_execution>);

/// How the renderer evaluates fragments: `F::lanes` (fragments shaded per shader call) and
/// `F::program<I, Shader>`, the raster program it runs for interpolator I and shader Shader
/// (interpolator_program's members `interpolator`, `shader`, `face_normal`; optionally
/// `finish(overflow)`, called after the last triangle of a draw or of a thread).
template <class F>
concept FragmentPolicy = std::is_empty_v<F> && std::is_trivially_copyable_v<F> && requires {
    { F::lanes } -> std::convertible_to<std::size_t>;
    requires F::lanes >= 1;
};

/// One fragment per shader call: the reference (and the default).
struct scalar_fragments {
    static constexpr std::size_t lanes = 1;
    template <class I, class Shader>
    using program = interpolator_program<I, Shader>;
};

static_assert(FragmentPolicy<scalar_fragments>);

namespace detail {

inline constexpr unsigned max_execution_threads = 1024;
inline constexpr int max_tile_size = 1 << 16;
inline constexpr std::size_t max_tiles = std::size_t(1) << 16;
/// Bound on binners x tiles per-tile counters of the parallel binning (16 MB of them).
inline constexpr std::size_t max_bin_counters = std::size_t(1) << 21;

/// Throws invalid_parameter for a tiled policy with threads outside [1, 1024] or tile
/// outside [1, 2^16]; nothing to check for sequential policies.
template <ExecutionPolicy E>
void validate_execution(const E& e, const char* where) {
    if constexpr (E::tiled) {
        require(e.thread_count() >= 1 && e.thread_count() <= max_execution_threads, where,
                "execution policy threads must be in [1, 1024]");
        require(e.tile_size() >= 1 && e.tile_size() <= max_tile_size, where,
                "execution policy tile must be in [1, 65536] pixels");
    }
}

/// [begin, end) of part `w` of `parts` contiguous, nearly equal parts of [0, n).
inline std::pair<std::size_t, std::size_t> chunk(std::size_t n, unsigned parts, unsigned w) noexcept {
    // n * k stays below 2^64: n counts vertices or triangles (< 2^53) and k <= 1024
    const auto at = [&](unsigned k) { return n / parts * k + n % parts * k / parts; };
    return {at(w), at(w + 1)};
}

/// Runs body(worker) for worker = 0 .. workers - 1, worker 0 on the calling thread, the rest
/// on new threads, and joins them all. The first exception thrown by a body is rethrown
/// after every worker has finished.
template <class F>
void run_workers(unsigned workers, const F& body) {
    if (workers <= 1) {
        body(0u);
        return;
    }
    std::vector<std::exception_ptr> errors(workers);
    {
        std::vector<std::jthread> pool;
        pool.reserve(workers - 1);
        const auto guarded = [&](unsigned w) {
            try {
                body(w);
            } catch (...) {
                errors[w] = std::current_exception();
            }
        };
        for (unsigned w = 1; w < workers; ++w) pool.emplace_back(guarded, w);
        guarded(0u);
    } // joins
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

/// Runs body(i) for every i in [0, n) split into `workers` contiguous ranges.
template <class F>
void parallel_for(unsigned workers, std::size_t n, const F& body) {
    if (n == 0) return;
    const unsigned used = unsigned(std::min<std::size_t>(workers, n));
    run_workers(used, [&](unsigned w) {
        const auto [begin, end] = chunk(n, used, w);
        for (std::size_t i = begin; i < end; ++i) body(i);
    });
}

/// The pixel rectangle [column_begin, column_end) x [row_begin, row_end) a triangle can write
/// within ctx's scissor: false when raster_one certainly writes nothing (non-finite corner,
/// all corners outside one view-volume plane, zero snapped area, no pixel centre in its box,
/// culled): raster_one's own classification (classify_prepared, from the corners'
/// prepare_vertex results); triangles that need clipping get the whole scissor rectangle. The
/// box is widened by one pixel on each side as a margin.
inline bool triangle_pixel_box(const raster_context& ctx, const prepared_vertex* const corners[3], int box[4]) noexcept {
    direct_triangle direct;
    const triangle_path path = classify_prepared(ctx, corners, direct);
    if (path == triangle_path::rejected) return false;
    if (path == triangle_path::clipped) {
        box[0] = ctx.column_begin;
        box[1] = ctx.column_end;
        box[2] = ctx.row_begin;
        box[3] = ctx.row_end;
        return true;
    }
    const fixed_triangle& tri = direct.tri;
    box[0] = std::max(tri.column_begin - 1, ctx.column_begin);
    box[1] = std::min(tri.column_end + 1, ctx.column_end);
    box[2] = std::max(tri.row_begin - 1, ctx.row_begin);
    box[3] = std::min(tri.row_end + 1, ctx.row_end);
    return true;
}

/// The tile grid over ctx's scissor rectangle: `size`-pixel square tiles from its top-left
/// corner (the last column / row of tiles may be narrower).
struct tile_grid {
    int size, columns, rows, x0, y0, x1, y1;
    int shift; // log2(size) when size is a power of two, else -1
    std::size_t count() const noexcept { return std::size_t(columns) * std::size_t(rows); }
    /// The tile column (row) holding pixel offset `d` >= 0 from x0 (y0): d / size, a shift for
    /// power-of-two tiles (the default 64) instead of an integer division per triangle corner.
    int tile_of(int d) const noexcept { return shift >= 0 ? d >> shift : d / size; }
};

inline tile_grid make_tile_grid(const raster_context& ctx, int tile) noexcept {
    const int w = ctx.column_end - ctx.column_begin, h = ctx.row_end - ctx.row_begin;
    long long size = tile;
    const auto tiles = [&](long long s) {
        return ((w + s - 1) / s) * ((h + s - 1) / s);
    };
    while (tiles(size) > (long long)max_tiles) size *= 2; // coarsen huge grids
    const int s = int(size);
    int shift = -1;
    if ((s & (s - 1)) == 0)
        for (shift = 0; (1 << shift) < s;) ++shift;
    return {s, int((w + s - 1) / s), int((h + s - 1) / s), ctx.column_begin, ctx.row_begin, ctx.column_end,
            ctx.row_end, shift};
}

/// Calls program.finish(overflow) when the program has one (queued fragments), else nothing.
template <class Program, class Overflow>
void finish_program(const Program& program, const Overflow& overflow) noexcept {
    if constexpr (requires { program.finish(overflow); }) program.finish(overflow);
}

/// Draws indexed triangles with the tiled pipeline (phases 2 and 3 of tiled_execution;
/// the classification's per-vertex part, prepare_vertex, is computed once per vertex).
/// `prepare(program, t)` sets per-triangle state of a worker's copy of `program` before
/// triangle t (0-based) is drawn, e.g. the renderer's face normal. Same result as calling
/// raster_one for every triangle in order with the full scissor.
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Prepare, class Overflow>
void draw_tiled(unsigned threads, int tile, const Program& program, const Prepare& prepare,
                const raster_context& ctx, std::span<const clip_vertex<typename Program::varying>> vertices,
                std::span<const std::uint32_t> indices, int provoking_slot,
                const render_target<typename Program::colour_type>& target, const Overflow& overflow) {
    if (ctx.column_begin >= ctx.column_end || ctx.row_begin >= ctx.row_end) return;
    const tile_grid grid = make_tile_grid(ctx, tile);
    const std::size_t triangles = indices.size() / 3;
    if (triangles == 0) return;
    // phase 2a: every vertex's part of the classification, once (a vertex is shared by
    // several triangles and their tiles); buffers that are fully written are not zeroed first
    const std::unique_ptr<prepared_vertex[]> prepared(new prepared_vertex[vertices.size()]);
    parallel_for(threads, vertices.size(),
                 [&](std::size_t i) { prepared[i] = prepare_vertex(ctx, vertices[i].position); });
    const auto corners_of = [&](std::size_t t, const prepared_vertex* (&corners)[3]) {
        for (int k = 0; k < 3; ++k) corners[k] = &prepared[indices[3 * t + std::size_t(k)]];
    };
    // phase 2b: the tile range of every triangle (columns, rows; empty when it draws nothing),
    // each binner counting its contiguous share of the triangles per tile
    struct tile_range {
        std::int32_t c0, c1, r0, r1;
    };
    const std::unique_ptr<tile_range[]> ranges(new tile_range[triangles]);
    const std::size_t tiles = grid.count();
    const unsigned binners = unsigned(
        std::max<std::size_t>(1, std::min<std::size_t>({threads, triangles, max_bin_counters / tiles})));
    std::vector<std::size_t> slot(std::size_t(binners) * tiles, 0); // [binner][tile]
    const auto each_tile = [&](const tile_range& r, const auto& f) {
        for (int y = r.r0; y < r.r1; ++y)
            for (int x = r.c0; x < r.c1; ++x) f(std::size_t(y) * std::size_t(grid.columns) + std::size_t(x));
    };
    run_workers(binners, [&](unsigned w) {
        const auto [begin, end] = chunk(triangles, binners, w);
        std::size_t* count = &slot[std::size_t(w) * tiles];
        for (std::size_t t = begin; t < end; ++t) {
            int box[4];
            const prepared_vertex* corners[3];
            corners_of(t, corners);
            if (!triangle_pixel_box(ctx, corners, box) || box[0] >= box[1] || box[2] >= box[3]) {
                ranges[t] = {0, 0, 0, 0};
                continue;
            }
            ranges[t] = {grid.tile_of(box[0] - grid.x0), grid.tile_of(box[1] - 1 - grid.x0) + 1,
                         grid.tile_of(box[2] - grid.y0), grid.tile_of(box[3] - 1 - grid.y0) + 1};
            each_tile(ranges[t], [&](std::size_t k) { ++count[k]; });
        }
    });
    // phase 2c: tile k's list is binner 0's triangles of k, then binner 1's, ...: submission
    // order; each binner then writes its triangles from its own first slot in every list
    std::vector<std::size_t> start(tiles + 1);
    std::size_t total = 0;
    for (std::size_t k = 0; k < tiles; ++k) {
        start[k] = total;
        for (unsigned w = 0; w < binners; ++w) {
            const std::size_t n = slot[std::size_t(w) * tiles + k];
            slot[std::size_t(w) * tiles + k] = total;
            total += n;
        }
    }
    start[tiles] = total;
    const std::unique_ptr<std::uint32_t[]> binned(new std::uint32_t[total]);
    run_workers(binners, [&](unsigned w) {
        const auto [begin, end] = chunk(triangles, binners, w);
        std::size_t* fill = &slot[std::size_t(w) * tiles];
        for (std::size_t t = begin; t < end; ++t)
            each_tile(ranges[t], [&](std::size_t k) { binned[fill[k]++] = std::uint32_t(t); });
    });
    // phase 3: workers take tiles
    std::atomic<std::size_t> next{0};
    const unsigned workers = unsigned(std::min<std::size_t>(threads, tiles));
    run_workers(workers, [&](unsigned) {
        Program local = program;
        for (;;) {
            const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= tiles) break;
            if (start[k] == start[k + 1]) continue;
            const int tx = int(k % std::size_t(grid.columns)), ty = int(k / std::size_t(grid.columns));
            raster_context scissored = ctx;
            scissored.column_begin = grid.x0 + tx * grid.size;
            scissored.column_end = std::min(scissored.column_begin + grid.size, grid.x1);
            scissored.row_begin = grid.y0 + ty * grid.size;
            scissored.row_end = std::min(scissored.row_begin + grid.size, grid.y1);
            for (std::size_t i = start[k]; i < start[k + 1]; ++i) {
                const std::size_t t = binned[i];
                prepare(local, t);
                const prepared_vertex* corners[3];
                corners_of(t, corners);
                raster_prepared<Depth, Interp, HasDepth>(local, scissored, vertices[indices[3 * t]],
                                                         vertices[indices[3 * t + 1]], vertices[indices[3 * t + 2]],
                                                         corners, provoking_slot, target, overflow);
            }
        }
        finish_program(local, overflow);
    });
}

} // namespace detail

/// Rasterizes indexed triangles like draw_triangles() (same semantics, same validation), with
/// execution policy `exec`: sequential_execution is draw_triangles itself; tiled_execution
/// bins the triangles into tiles drawn by `exec.threads` threads, bit-identical to it.
template <DepthTest Depth = depth_less, Interpolation Interp = perspective_correct, class Overflow = clamp_overflow,
          RasterProgram Program, ExecutionPolicy Exec>
    requires OverflowPolicy<Overflow, typename Program::colour_type>
void draw_triangles(const Exec& exec, const Program& program, const raster_options& options,
                    std::span<const clip_vertex<typename Program::varying>> vertices,
                    std::span<const std::uint32_t> indices, int provoking_slot,
                    render_target<typename Program::colour_type> target, const Overflow& overflow = {}) {
    if constexpr (!Exec::tiled) {
        draw_triangles<Depth, Interp>(program, options, vertices, indices, provoking_slot, target, overflow);
    } else {
        detail::validate_execution(exec, "draw_triangles");
        detail::validate_options(options, target.colour.width(), target.colour.height(), "draw_triangles");
        detail::validate_target(target, "draw_triangles");
        detail::require(provoking_slot >= 0 && provoking_slot <= 2, "draw_triangles",
                        "provoking_slot must be 0, 1 or 2");
        detail::require(indices.size() % 3 == 0, "draw_triangles", "indices.size() must be a multiple of 3");
        for (std::uint32_t i : indices)
            detail::require(i < vertices.size(), "draw_triangles", "every index must be < vertices.size()");
        if (target.colour.empty()) return;
        const detail::raster_context ctx =
            detail::make_context(options, target.colour.width(), target.colour.height());
        const auto nothing = [](Program&, std::size_t) noexcept {};
        if (target.depth.empty())
            detail::draw_tiled<Depth, Interp, false>(exec.thread_count(), exec.tile_size(), program, nothing, ctx,
                                                     vertices, indices, provoking_slot, target, overflow);
        else
            detail::draw_tiled<Depth, Interp, true>(exec.thread_count(), exec.tile_size(), program, nothing, ctx,
                                                    vertices, indices, provoking_slot, target, overflow);
    }
}

} // namespace illum
