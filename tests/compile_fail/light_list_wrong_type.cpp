// A light list containing something that is not a light must not compile, and the compiler
// must say which requirement failed.
// expect: (satisfaction of [^ ]*LightSet<Lights>|does not satisfy 'LightSet')
#include <illum/illum.hpp>

int main() {
    using namespace illum;
    const directional_light<rgb_f> sun({0, 0, 1}, rgb_f::gray_level(1));
#ifdef ILLUM_COMPILE_FAIL_CONTROL
    const auto lights = std::tuple{sun, ambient_light<rgb_f>{rgb_f::gray_level(1)}};
#else
    const auto lights = std::tuple{sun, 42};
#endif
    auto shade = make_shader(material<rgb_f>{}, lights, blinn_phong{});
    return shade(glm::vec3(0), glm::vec3(0, 0, 1))[0] > 0 ? 0 : 1;
}
