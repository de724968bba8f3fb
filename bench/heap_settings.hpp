// The glibc heap settings every timed benchmark process makes (peer_bench for llvmpipe,
// speed_bench and scripts/ab.sh's driver for illum), written once so that both sides of a
// comparison run under the same allocator behaviour.
#pragma once

#include <malloc.h>

namespace bench_heap {

/// What keep_freed_memory() sets, for benchmark context strings.
inline constexpr const char* description = "mallopt trim=1GiB mmap=32MiB";

/// Keeps freed scratch in the process: no trimming of the heap top, and large blocks from the
/// heap instead of mmap/munmap per frame (setting one threshold disables glibc's dynamic
/// adjustment, so both are set; 32 MiB is the largest mmap threshold allowed).
inline void keep_freed_memory() {
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

} // namespace bench_heap
