// A consumer of illum: evaluates the seed's diffuse equation once and checks the value.
#include <illum/illum.hpp>

#include <cmath>
#include <cstdio>
#include <tuple>

int main() {
    using namespace illum;
    const auto lights = std::tuple{ambient_light<rgb_f>{rgb_f::gray_level(1)},
                                   directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(1)}};
    const auto mat = material<rgb_f>::coefficients(0.2f, 0.4f, 0.0f, 0.0f);
    const rgb_f i = illuminate(mat, lights, glm::vec3(0), glm::vec3(0, 0, 1), lambert{});
    std::printf("I = %.3f\n", double(i[0]));
    return std::fabs(i[0] - 0.6f) < 1e-6f ? 0 : 1;
}
