// Lights and material must use the same colour type (an RGB light cannot light a gray
// material); the error says so.
// expect: colour type must match
#include <illum/illum.hpp>

int main() {
    using namespace illum;
#ifdef ILLUM_COMPILE_FAIL_CONTROL
    const auto lights = std::tuple{directional_light<gray_f>({0, 0, 1}, gray_f::gray_level(1))};
#else
    const auto lights = std::tuple{directional_light<rgb_f>({0, 0, 1}, rgb_f::gray_level(1))};
#endif
    auto shade = make_shader(material<gray_f>{}, lights, lambert{});
    return shade(glm::vec3(0), glm::vec3(0, 0, 1))[0] > 0 ? 0 : 1;
}
