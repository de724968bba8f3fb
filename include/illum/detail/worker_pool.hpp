// The process-wide pool of helper threads behind detail::run_workers (execution.hpp): threads
// are started once and reused by every parallel phase of every tiled draw.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__unix__)
#include <unistd.h>
#endif

namespace illum::detail {

/// One spin-wait step: the x86 pause instruction (yields the core's pipeline to a sibling
/// thread and saves power), nothing elsewhere.
inline void spin_pause() noexcept {
#if defined(__SSE2__)
    _mm_pause();
#endif
}

/// Waits until `value` differs from `old` and returns the new value: spins for `spins`
/// checks first (a draw's phases follow each other within microseconds), then sleeps in
/// std::atomic::wait (a futex on Linux) until a notify.
template <class T>
T wait_for_change(const std::atomic<T>& value, T old, int spins) noexcept {
    for (int i = 0; i < spins; ++i) {
        const T now = value.load(std::memory_order_acquire);
        if (now != old) return now;
        spin_pause();
    }
    for (;;) {
        value.wait(old, std::memory_order_acquire);
        const T now = value.load(std::memory_order_acquire);
        if (now != old) return now;
    }
}

/// Helper threads that run the parts 1 .. n-1 of a job while the calling thread runs part 0.
/// Threads are started on first use and when a job needs more of them than exist, and are
/// then kept (the pool lives until the process ends; see shared()). One job at a time:
/// try_run returns false, without running anything, when the pool is already running a job
/// (a draw on another thread, or run_workers called from inside a job's body), and in the
/// child of a fork() (which has none of the parent's helper threads); the caller then starts
/// its own threads. A job's body must not throw (run_workers wraps it).
class worker_pool {
public:
    /// The process's pool, created on first use and never destroyed (its threads sleep in
    /// a futex wait when idle, and a pool destroyed at exit could be used afterwards by
    /// another static object's destructor).
    static worker_pool& shared() {
        static worker_pool* const pool = new worker_pool;
        return *pool;
    }

    worker_pool(const worker_pool&) = delete;
    worker_pool& operator=(const worker_pool&) = delete;

    /// Runs body(w) for w = 0 .. parts - 1, part 0 on the calling thread, and returns when all
    /// parts have finished; false (nothing run) when the pool is busy or cannot start the
    /// threads it needs.
    template <class F>
    bool try_run(unsigned parts, const F& body) noexcept {
        if (process_id() != owner_) return false; // a forked child: the helpers were not copied
        bool idle = false;
        if (!busy_.compare_exchange_strong(idle, true, std::memory_order_acquire)) return false;
        const unsigned helpers = parts - 1;
        if (!grow(helpers)) {
            busy_.store(false, std::memory_order_release);
            return false;
        }
        body_ = &body;
        invoke_ = [](const void* b, unsigned w) { (*static_cast<const F*>(b))(w); };
        pending_.store(helpers, std::memory_order_relaxed);
        for (unsigned h = 0; h < helpers; ++h) {
            slot& s = *slots_[h];
            s.ticket.fetch_add(1, std::memory_order_release); // publishes body_ and invoke_
            s.ticket.notify_one();
        }
        body(0u);
        for (unsigned left = pending_.load(std::memory_order_acquire); left != 0;)
            left = wait_for_change(pending_, left, spin_checks);
        busy_.store(false, std::memory_order_release);
        return true;
    }

    /// Helper threads started so far (for tests).
    unsigned size() const noexcept { return unsigned(slots_.size()); }

private:
    /// Checks of a changed value before a waiting thread sleeps: some tens of microseconds.
    static constexpr int spin_checks = 1 << 12;

    struct slot {
        std::atomic<std::uint64_t> ticket{0}; // incremented once per job this helper takes part in
    };

    worker_pool() = default;

    /// The calling process's id (getpid on POSIX systems, 0 elsewhere).
    static long process_id() noexcept {
#if defined(__unix__)
        return long(::getpid());
#else
        return 0;
#endif
    }

    /// Starts helper threads until there are `helpers` of them; false if one cannot be started.
    bool grow(unsigned helpers) noexcept {
        try {
            slots_.reserve(helpers);
            while (slots_.size() < helpers) {
                auto s = std::make_unique<slot>();
                const unsigned part = unsigned(slots_.size()) + 1;
                std::thread t([this, raw = s.get(), part] { serve(*raw, part); });
                t.detach(); // the pool is never destroyed; the thread lives as long as the process
                slots_.push_back(std::move(s));
            }
        } catch (...) {
            return false;
        }
        return true;
    }

    /// A helper: waits for its ticket to move, runs part `part` of the job, reports completion.
    void serve(const slot& s, unsigned part) noexcept {
        std::uint64_t seen = 0;
        for (;;) {
            seen = wait_for_change(s.ticket, seen, spin_checks);
            invoke_(body_, part);
            if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
        }
    }

    const long owner_ = process_id(); // the process whose threads these are
    std::atomic<bool> busy_{false};
    std::atomic<unsigned> pending_{0};
    const void* body_ = nullptr;
    void (*invoke_)(const void*, unsigned) = nullptr;
    std::vector<std::unique_ptr<slot>> slots_; // touched only by the thread holding busy_
};

} // namespace illum::detail
