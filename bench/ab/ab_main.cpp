// scripts/ab.sh's driver: times the frames of two builds of the library (bench/ab/ab_side.cpp
// compiled as side_a and side_b) alternately in one process and prints, per scene, each side's
// median ms, the median of the rounds' A/B ratios (> 1: B faster) with the smallest and largest
// round, and whether the two sides' images (colour and depth bytes) are identical.
// Usage: ab <rounds> <frames per side and round> <scene>...   (scene names: ab_side.cpp)
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "heap_settings.hpp"

#define ILLUM_AB_SIDE side_a
#include "ab_side.hpp"
#undef ILLUM_AB_SIDE
#define ILLUM_AB_SIDE side_b
#include "ab_side.hpp"
#undef ILLUM_AB_SIDE

namespace {
double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
} // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s <rounds> <frames> <scene>...\n", argv[0]);
        return 2;
    }
    // speed_bench's and peer_bench's glibc settings: per-frame buffers stay in the process
    bench_heap::keep_freed_memory();
    const int rounds = std::max(1, std::atoi(argv[1])), frames = std::max(1, std::atoi(argv[2]));
    int status = 0;
    for (int k = 3; k < argc; ++k) {
        void* a = side_a::open(argv[k]);
        void* b = side_b::open(argv[k]);
        if (!a || !b) {
            std::fprintf(stderr, "unknown scene %s\n", argv[k]);
            status = 2;
            side_a::close(a);
            side_b::close(b);
            continue;
        }
        const bool identical = side_a::image_hash(a) == side_b::image_hash(b);
        // an untimed round first: each side's scene data back in the cache after the other's set-up
        side_a::median_ms(a, frames);
        side_b::median_ms(b, frames);
        std::vector<double> ta, tb, ratio;
        for (int r = 0; r < rounds; ++r) {
            // alternate which side runs first: on these VMs the second of two back-to-back runs
            // tends to be the slower one
            double x, y;
            if (r % 2 == 0) {
                x = side_a::median_ms(a, frames);
                y = side_b::median_ms(b, frames);
            } else {
                y = side_b::median_ms(b, frames);
                x = side_a::median_ms(a, frames);
            }
            ta.push_back(x);
            tb.push_back(y);
            ratio.push_back(x / y);
        }
        const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
        std::printf("%-40s A %8.3f ms  B %8.3f ms  A/B %.3fx (rounds %.3f-%.3f)  images %s\n", argv[k], median(ta),
                    median(tb), median(ratio), *lo, *hi, identical ? "identical" : "differ");
        std::fflush(stdout);
        side_a::close(a);
        side_b::close(b);
    }
    return status;
}
