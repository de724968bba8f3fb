// Execution policies (sequential, or threads over screen tiles that give bit-identical images) and the tiled triangle driver the renderer uses.
#pragma once

#include <algorithm>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <span>
#include <thread>
#include <type_traits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "detail/worker_pool.hpp"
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
/// (3) threads take tiles (each its own band of tile rows first, then what is left of the
/// others') and draw each tile's triangles in submission
/// order with the tile as scissor rectangle. Every pixel sees the same triangles in the same
/// order with the same arithmetic as sequential_execution, so images are BIT-IDENTICAL.
/// Rules (checked by the draw, invalid_parameter otherwise): 1 <= threads <= 1024,
/// 1 <= tile <= 2^16. A tile grid over 2^16 tiles is coarsened (larger tiles; the image is
/// unaffected). Per-triangle setup (e.g. flat shading's evaluation) runs once per tile the
/// triangle touches. The threads are the calling one and `threads` - 1 helpers of a
/// process-wide pool (detail::worker_pool), started by the first draw that needs them and
/// reused by every later phase and draw; concurrent draws from several threads are allowed
/// (one at a time uses the pool, the others start threads of their own). The default tile,
/// 96 pixels, ran 0.97x-1.06x (mostly 1.01x-1.05x) as fast as 64 and as fast as 120 on issue
/// 7's 1080p spheres on a Zen 3 core (docs/speed.md); 32 ran at 0.84x-0.96x the speed of 64,
/// 256 at 0.91x-0.99x that of 128.
struct tiled_execution {
    static constexpr bool tiled = true;
    unsigned threads = detail::default_thread_count();
    int tile = 96;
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

/// Hands out the indices [0, n) to `parts` workers, each exactly once: worker w first takes
/// its own contiguous share (chunk(n, parts, w)) front to
/// back, then, when that is used up, single indices from the back of the other workers'
/// shares. A worker so keeps to one region while there is work in it (for a draw's tiles in
/// row-major order: a band of rows, whose triangles and vertices the same thread binned and
/// transformed when the mesh is stored in screen order, as a sphere's rows are), and the
/// last indices still go to whichever worker is free. Each share is one 64-bit atomic (front
/// in the low half, back in the high half), taken from by compare-exchange; n < 2^32.
class index_distributor {
public:
    index_distributor(std::uint32_t n, unsigned parts) : parts_(parts == 0 ? 1 : parts), shares_(new share[parts_]) {
        for (unsigned w = 0; w < parts_; ++w) {
            const auto [begin, end] = chunk(n, parts_, w);
            shares_[w].range.store(std::uint64_t(begin) | std::uint64_t(end) << 32, std::memory_order_relaxed);
        }
    }

    /// The next index for worker `w` (< parts): from its own share while it lasts, else from
    /// another's back; false when every index has been handed out.
    bool next(unsigned w, std::uint32_t& index) noexcept {
        if (take(shares_[w].range, true, index)) return true;
        for (unsigned v = 1; v < parts_; ++v)
            if (take(shares_[(w + v) % parts_].range, false, index)) return true;
        return false;
    }

private:
    struct alignas(64) share { // one cache line each: owners' updates do not contend
        std::atomic<std::uint64_t> range{0};
    };

    static bool take(std::atomic<std::uint64_t>& range, bool front_end, std::uint32_t& index) noexcept {
        std::uint64_t now = range.load(std::memory_order_relaxed);
        for (;;) {
            const std::uint32_t front = std::uint32_t(now), back = std::uint32_t(now >> 32);
            if (front >= back) return false;
            const std::uint64_t taken = front_end ? now + 1 : now - (std::uint64_t(1) << 32);
            if (range.compare_exchange_weak(now, taken, std::memory_order_relaxed)) {
                index = front_end ? front : back - 1;
                return true;
            }
        }
    }

    unsigned parts_;
    std::unique_ptr<share[]> shares_;
};

/// Runs body(worker) for worker = 0 .. workers - 1, worker 0 on the calling thread, the rest
/// on the helper threads of worker_pool::shared() (started once, reused by every phase of every
/// draw), and returns when all have finished. When the pool cannot take the call (busy with a
/// draw on another thread or a call from inside a body, or this is a forked child of the
/// process that started it) the helpers are new threads, joined before returning. The
/// first exception thrown by a body is rethrown after every worker has finished.
template <class F>
void run_workers(unsigned workers, const F& body) {
    if (workers <= 1) {
        body(0u);
        return;
    }
    std::vector<std::exception_ptr> errors(workers);
    const auto guarded = [&](unsigned w) noexcept {
        try {
            body(w);
        } catch (...) {
            errors[w] = std::current_exception();
        }
    };
    if (!worker_pool::shared().try_run(workers, guarded)) {
        std::vector<std::jthread> threads;
        threads.reserve(workers - 1);
        for (unsigned w = 1; w < workers; ++w) threads.emplace_back(guarded, w);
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
    /// power-of-two tiles (e.g. 64) instead of an integer division per triangle corner (the
    /// default 96 divides).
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

/// Copies `bytes` bytes from `source` to `destination` (not overlapping). On x86-64 the
/// destination is written with non-temporal (streaming) stores, which do not read the
/// destination's cache lines first and leave them out of the cache: a clearing draw's tiles
/// reach the target in one pass of writes. The caller issues stream_fence() before other
/// threads may read the destination.
inline void stream_copy(void* destination, const void* source, std::size_t bytes) noexcept {
#if defined(__SSE2__)
    auto* d = static_cast<unsigned char*>(destination);
    const auto* s = static_cast<const unsigned char*>(source);
    const std::size_t head = std::min(bytes, (16 - reinterpret_cast<std::uintptr_t>(d) % 16) % 16);
    std::memcpy(d, s, head);
    std::size_t i = head;
    for (; i + 16 <= bytes; i += 16)
        _mm_stream_si128(reinterpret_cast<__m128i*>(d + i), _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + i)));
    std::memcpy(d + i, s + i, bytes - i);
#else
    std::memcpy(destination, source, bytes);
#endif
}

/// Orders this thread's stream_copy stores before its later stores (its completion signal).
inline void stream_fence() noexcept {
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

/// Upper bound of one worker's tile_store (colour and depth), bytes; larger stores (very
/// large tiles or targets) make a clearing draw clear each tile in the target instead.
inline constexpr std::size_t max_tile_store_bytes = std::size_t(8) << 20;

/// A clearing draw's per-worker tile buffers: a tile is cleared, drawn and finished in them and
/// then copied to the target with streaming stores, so the target's pixels are written once and
/// never read (a clear pass and a draw would write them, read them back and write them again).
/// Layout: `rows` x S pixels (S = the grid's tile size), pixel (x, y) of the target at index
/// y * S + x. The rasterizer addresses a target as row(y) + x, so `target()` is an image_view
/// of stride S over the whole array: a tile's rows [y0, y0 + h) are then the consecutive runs
/// [y * S + x0, y * S + x0 + w), all inside the array (indices below (rows_end - 1) * S +
/// columns_end), and pixel arithmetic never leaves it. Only the current tile's runs are
/// touched, so it stays in the core's cache. `overrun` pixels of padding follow the array, so
/// a batched walk may read and write back whole batches that start in a tile's span and end
/// past it (raster_context::rewritable_overrun): into the tile's next row, pixels of no
/// current tile, or the padding, all of them this worker's alone. Its pixels are those of the
/// target (P): the colour type C, or rgba8 for an rgba8 target, whose tiles are then drawn
/// encoded (as_pixel, raster.hpp) and streamed as they are.
template <Colour C, TargetPixel P = C>
class tile_store {
public:
    static constexpr int overrun = 64;

    /// Pixels of a store for a tile grid (tile size, last column and row end of the scissor).
    static std::size_t pixels_for(const tile_grid& grid) noexcept {
        return std::size_t(grid.y1 - 1) * std::size_t(grid.size) + std::size_t(grid.x1);
    }
    /// Whether a store for `grid` stays within max_tile_store_bytes.
    static bool fits(const tile_grid& grid, bool depth) noexcept {
        const std::size_t per_pixel = sizeof(P) + (depth ? sizeof(float) : 0);
        return pixels_for(grid) + std::size_t(overrun) <= max_tile_store_bytes / per_pixel;
    }

    tile_store(const tile_grid& grid, bool depth)
        : size_(grid.size), rows_(int((pixels_for(grid) + std::size_t(grid.size) - 1) / std::size_t(grid.size))),
          colour_(new P[allocated()]), depth_(depth ? new float[allocated()] : nullptr) {}

    /// The buffers as a render target (see the layout above; only the current tile's pixels
    /// hold values).
    render_target<P> target() const noexcept {
        render_target<P> t{image_view<P>(colour_.get(), size_, rows_, size_), {}};
        if (depth_) t.depth = image_view<float>(depth_.get(), size_, rows_, size_);
        return t;
    }

    /// Sets tile [x0, x1) x [y0, y1) to the clear values (the runs between its rows too, and
    /// the `overrun` pixels after its last row, so every pixel a whole batch reads holds a
    /// value: within the array and its padding, as index(x1, y1 - 1) <= pixels_for(grid)).
    void clear(const clear_values<C>& values, int x0, int x1, int y0, int y1) const noexcept {
        const std::size_t first = index(x0, y0), count = index(x1, y1 - 1) + std::size_t(overrun) - first;
        fill_run(colour_.get() + first, count, as_pixel<P>(values.colour));
        if (depth_) fill_run(depth_.get() + first, count, values.depth);
    }

    /// Copies tile [x0, x1) x [y0, y1) to the same pixels of `destination` (stream_copy): the
    /// colour, and the depth where the store and `destination` both have it.
    void write_back(const render_target<P>& destination, int x0, int x1, int y0, int y1) const noexcept {
        const std::size_t n = std::size_t(x1 - x0);
        const bool depth = depth_ && !destination.depth.empty();
        for (int y = y0; y < y1; ++y) {
            stream_copy(destination.colour.row(y) + x0, colour_.get() + index(x0, y), n * sizeof(P));
            if (depth) stream_copy(destination.depth.row(y) + x0, depth_.get() + index(x0, y), n * sizeof(float));
        }
    }

private:
    std::size_t index(int x, int y) const noexcept { return std::size_t(y) * std::size_t(size_) + std::size_t(x); }
    std::size_t allocated() const noexcept { return std::size_t(rows_) * std::size_t(size_) + std::size_t(overrun); }
    int size_, rows_;
    std::unique_ptr<P[]> colour_;
    std::unique_ptr<float[]> depth_;
};

/// Clears the pixels of `target` outside ctx's scissor rectangle (all of them when it is
/// empty), rows split over `threads`; nothing to do, and no thread started, when the scissor
/// is the whole target.
template <TargetPixel P, Colour C>
void clear_outside_scissor(unsigned threads, const render_target<P>& target, const clear_values<C>& values,
                           const raster_context& ctx) {
    const int width = target.colour.width(), height = target.colour.height();
    const bool empty = ctx.column_begin >= ctx.column_end || ctx.row_begin >= ctx.row_end;
    if (!empty && ctx.column_begin == 0 && ctx.column_end == width && ctx.row_begin == 0 && ctx.row_end == height)
        return;
    parallel_for(threads, std::size_t(height), [&](std::size_t r) {
        const int y = int(r);
        if (empty || y < ctx.row_begin || y >= ctx.row_end) {
            clear_rectangle(target, values, 0, width, y, y + 1);
        } else {
            clear_rectangle(target, values, 0, ctx.column_begin, y, y + 1);
            clear_rectangle(target, values, ctx.column_end, width, y, y + 1);
        }
    });
}

/// Calls program.finish<Pixel>(overflow) when the program has one (queued fragments, filled
/// into pixels of type Pixel), else nothing.
template <class Pixel, class Program, class Overflow>
void finish_program(const Program& program, const Overflow& overflow) noexcept {
    if constexpr (requires { program.template finish<Pixel>(overflow); }) program.template finish<Pixel>(overflow);
}

/// draw_tiled's hook for vertex work deferred until the triangles are binned: none.
struct no_late_vertices {};

/// Draws indexed triangles with the tiled pipeline (phases 2 and 3 of tiled_execution;
/// the classification's per-vertex part, prepare_vertex, is computed once per vertex).
/// `prepare(program, t)` sets per-triangle state of a worker's copy of `program` before
/// triangle t (0-based) is drawn, e.g. the renderer's face normal. Same result as calling
/// raster_one for every triangle in order with the full scissor. With `clear` (not null) it is
/// a clearing draw: the same pixels as clear_rectangle over the whole target and then the draw.
/// Pixels outside the scissor are cleared first (clear_outside_scissor); every tile, with or
/// without triangles, is cleared by the worker that takes it: in that worker's tile_store when
/// the store fits (drawn there, its queued fragments finished, then streamed to the target; a
/// tile without triangles is streamed to the target from one row of clear values instead),
/// else in the target itself, just before its triangles. An rgba8 target (P = rgba8) needs
/// `clear` (not null): its tiles are always drawn in a tile_store and quantised as they are
/// written back (tile_store::write_back). A clearing draw into a target whose depth_after is
/// depth_store::discard writes no depth outside the tile stores (neither outside the scissor
/// nor when a stored tile is streamed out); its depth view is written only by tiles drawn in
/// the target itself (stores too large).
/// `late_vertices`, unless no_late_vertices, is called once after the binning and before any
/// triangle is drawn, with one flag per vertex: nonzero exactly for the corners of binned
/// triangles (those that can draw something), the only vertices whose varyings the draw
/// reads; it completes their varyings (the renderer lights only those vertices there).
template <DepthTest Depth, Interpolation Interp, bool HasDepth, class Program, class Prepare, class Overflow,
          TargetPixel P, class LateVertices = no_late_vertices>
void draw_tiled(unsigned threads, int tile, const Program& program, const Prepare& prepare,
                const raster_context& ctx, std::span<const clip_vertex<typename Program::varying>> vertices,
                std::span<const std::uint32_t> indices, int provoking_slot, const render_target<P>& target,
                const Overflow& overflow, const clear_values<typename Program::colour_type>* clear = nullptr,
                const LateVertices& late_vertices = {}) {
    using C = typename Program::colour_type;
    constexpr bool encoded = !std::is_same_v<P, C>;
    static_assert(!encoded || std::is_same_v<P, rgba8>, "a target's pixels are the colour type or rgba8");
    if constexpr (encoded)
        if (!clear) return; // not reached: the renderer draws into rgba8 targets by clearing draws only
    // `kept`: the pixels the draw must leave in the target; without its depth view for a
    // clearing draw with depth_store::discard (depth outside the scissor is never read, and a
    // tile drawn in a tile store keeps its depth there)
    const render_target<P> kept = clear ? kept_after_draw(target) : target;
    if (clear) clear_outside_scissor(threads, kept, *clear, ctx);
    if (ctx.column_begin >= ctx.column_end || ctx.row_begin >= ctx.row_end) return;
    const tile_grid grid = make_tile_grid(ctx, tile);
    const std::size_t triangles = indices.size() / 3;
    if (triangles == 0 && !clear) return;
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
    constexpr bool marks = !std::is_same_v<LateVertices, no_late_vertices>;
    // binners may mark a shared vertex at once: relaxed atomic byte stores (plain stores on x86)
    const std::unique_ptr<std::uint8_t[]> used(marks ? new std::uint8_t[vertices.size()]() : nullptr);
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
            if constexpr (marks)
                for (std::size_t k = 0; k < 3; ++k)
                    std::atomic_ref<std::uint8_t>(used[indices[3 * t + k]]).store(1, std::memory_order_relaxed);
        }
    });
    if constexpr (marks) late_vertices(std::span<const std::uint8_t>(used.get(), vertices.size()));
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
    // phase 3: workers take tiles, each from its own band of tile rows first. A tile's
    // triangles, corners and varyings were binned, prepared and transformed by the thread
    // that had their part of the mesh; on the Zen 5 benchmark machine the two threads sit on
    // different L3 caches (a shared line's round trip: 340-500 ns), so tiles handed out in
    // turn read half of that across: bands were 1.02x-1.07x faster at 2 threads
    // (docs/speed.md, "Session 23")
    const unsigned workers = unsigned(std::min<std::size_t>(threads, tiles));
    index_distributor next(std::uint32_t(tiles), workers);
    // an rgba8 target is drawn in tile stores however large (its colours exist only there)
    const bool stored = clear && (encoded || tile_store<C, P>::fits(grid, !target.depth.empty()));
    run_workers(workers, [&](unsigned worker) {
        Program local = program;
        const std::unique_ptr<tile_store<C, P>> store(stored ? new tile_store<C, P>(grid, !target.depth.empty())
                                                             : nullptr);
        const render_target<P> drawn = store ? store->target() : target;
        // a tile without triangles in a clearing draw with stores: its rows are streamed from
        // one row of (encoded) clear values, never cleared in the store nor read back
        std::unique_ptr<P[]> clear_row;
        std::unique_ptr<float[]> clear_depth_row;
        if (store) {
            clear_row.reset(new P[std::size_t(grid.size)]);
            clear_rectangle(render_target<P>{image_view<P>(clear_row.get(), grid.size, 1, grid.size), {}}, *clear, 0,
                            grid.size, 0, 1);
            if (!kept.depth.empty()) {
                clear_depth_row.reset(new float[std::size_t(grid.size)]);
                fill_run(clear_depth_row.get(), std::size_t(grid.size), clear->depth);
            }
        }
        for (std::uint32_t k; next.next(worker, k);) {
            const bool empty = start[k] == start[k + 1];
            if (!clear && empty) continue;
            const int tx = int(k % std::size_t(grid.columns)), ty = int(k / std::size_t(grid.columns));
            raster_context scissored = ctx;
            scissored.column_begin = grid.x0 + tx * grid.size;
            scissored.column_end = std::min(scissored.column_begin + grid.size, grid.x1);
            scissored.row_begin = grid.y0 + ty * grid.size;
            scissored.row_end = std::min(scissored.row_begin + grid.size, grid.y1);
            if (store) scissored.rewritable_overrun = tile_store<C, P>::overrun;
            const int x0 = scissored.column_begin, x1 = scissored.column_end;
            const int y0 = scissored.row_begin, y1 = scissored.row_end;
            if (store && empty) {
                const std::size_t n = std::size_t(x1 - x0);
                for (int y = y0; y < y1; ++y) {
                    stream_copy(target.colour.row(y) + x0, clear_row.get(), n * sizeof(P));
                    if (clear_depth_row) stream_copy(target.depth.row(y) + x0, clear_depth_row.get(), n * sizeof(float));
                }
                continue;
            }
            if (store)
                store->clear(*clear, x0, x1, y0, y1);
            else if constexpr (!encoded) {
                if (clear) clear_rectangle(target, *clear, x0, x1, y0, y1);
            }
            for (std::size_t i = start[k]; i < start[k + 1]; ++i) {
                const std::size_t t = binned[i];
                prepare(local, t);
                const prepared_vertex* corners[3];
                corners_of(t, corners);
                raster_prepared<Depth, Interp, HasDepth>(local, scissored, vertices[indices[3 * t]],
                                                         vertices[indices[3 * t + 1]], vertices[indices[3 * t + 2]],
                                                         corners, provoking_slot, drawn, overflow);
            }
            if (store) { // queued fragments point into the store: shade them before it moves on
                finish_program<P>(local, overflow);
                store->write_back(kept, x0, x1, y0, y1);
            }
        }
        finish_program<P>(local, overflow);
        stream_fence(); // the write-backs before the join that publishes them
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
