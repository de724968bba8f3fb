// A draw into 8-bit RGBA pixels shades each tile in the colour type in a worker's tile store:
// a renderer with sequential_execution has none and is rejected, naming Exec::tiled.
// expect: tiled.* evaluated to .*false
#include <illum/renderer.hpp>

#ifdef ILLUM_COMPILE_FAIL_CONTROL
using exec = illum::tiled_execution;
#else
using exec = illum::sequential_execution;
#endif

int main() {
    using namespace illum;
    using lights = std::tuple<ambient_light<rgb_f>, directional_light<rgb_f>>;
    renderer<rgb_f, gouraud_shading, blinn_phong, lights, clamp_overflow, infinite_viewer, exact_math,
             perspective_correct, depth_less, exec>
        r(lights{ambient_light<rgb_f>{}, directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}});
    image<rgba8> colour(4, 4);
    r.draw({colour.view(), {}}, mesh{}, material<rgb_f>{}, glm::mat4(1), glm::mat4(1), clear_values<rgb_f>{});
    return 0;
}
