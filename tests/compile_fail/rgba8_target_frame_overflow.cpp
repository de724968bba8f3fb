// A clearing draw into 8-bit RGBA pixels needs a per-pixel overflow policy (divide_by_peak's
// frame pass would come after the pixels are quantised): rejected, naming PerPixelOverflow.
// expect: (satisfaction of [^ ]*PerPixelOverflow<Overflow, C>|'PerPixelOverflow<illum::divide_by_peak, [^']*' evaluated to false)
#include <illum/renderer.hpp>

#ifdef ILLUM_COMPILE_FAIL_CONTROL
using overflow = illum::clamp_overflow;
#else
using overflow = illum::divide_by_peak;
#endif

int main() {
    using namespace illum;
    using lights = std::tuple<ambient_light<rgb_f>, directional_light<rgb_f>>;
    renderer<rgb_f, gouraud_shading, blinn_phong, lights, overflow, infinite_viewer, exact_math, perspective_correct,
             depth_less, tiled_execution>
        r(lights{ambient_light<rgb_f>{}, directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}});
    image<rgba8> colour(4, 4);
    r.draw({colour.view(), {}}, mesh{}, material<rgb_f>{}, glm::mat4(1), glm::mat4(1), clear_values<rgb_f>{});
    return 0;
}
