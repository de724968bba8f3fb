// A renderer given an execution policy without tile_size() and `tiled` must be rejected,
// naming the ExecutionPolicy concept.
// expect: (satisfaction of [^ ]*ExecutionPolicy<Exec>[^ ]* .with Exec = thread_count_only|thread_count_only. does not satisfy .ExecutionPolicy)
#include <illum/renderer.hpp>

struct thread_count_only {
    unsigned thread_count() const noexcept { return 2; }
};

#ifdef ILLUM_COMPILE_FAIL_CONTROL
using exec = illum::tiled_execution;
#else
using exec = thread_count_only;
#endif

int main() {
    using namespace illum;
    using lights = std::tuple<ambient_light<rgb_f>, directional_light<rgb_f>>;
    renderer<rgb_f, gouraud_shading, blinn_phong, lights, clamp_overflow, infinite_viewer, exact_math,
             perspective_correct, depth_less, exec>
        r(lights{ambient_light<rgb_f>{}, directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}});
    return r.options().subpixel_bits == 8 ? 0 : 1;
}
