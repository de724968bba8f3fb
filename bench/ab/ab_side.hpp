// The entry points of one side of the in-process A/B (bench/ab/ab_side.cpp), declared in the
// namespace ILLUM_AB_SIDE names: ab_side.cpp defines them, ab_main.cpp includes this header
// once for side_a and once for side_b. No include guard, on purpose.
#include <cstdint>

namespace ILLUM_AB_SIDE {
/// The scene's frame source with one frame drawn (untimed), or nullptr for an unknown name.
void* open(const char* name);
/// The median wall-clock ms of `frames` frames.
double median_ms(void* f, int frames);
/// FNV-1a over the colour and depth bytes of the last frame.
std::uint64_t image_hash(void* f);
void close(void* f);
} // namespace ILLUM_AB_SIDE
