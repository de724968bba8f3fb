// A reflection model that declares a specular term but does not provide specular_term()
// must be rejected, naming the missing requirement.
// expect: SpecularTermIfDeclared
#include <illum/illum.hpp>

struct shiny {
    static constexpr bool reflects_ambient = true, reflects_diffuse = true, reflects_specular = true;
#ifdef ILLUM_COMPILE_FAIL_CONTROL
    template <class V, class M>
    illum::scalar_of<V> specular_term(const V&, const V&, const V&, illum::scalar_of<V>, const M&) const { return 1; }
#endif
};

int main() {
    using namespace illum;
    auto shade = make_shader(material<rgb_f>{}, std::tuple{ambient_light<rgb_f>{}}, shiny{});
    return shade(glm::vec3(0), glm::vec3(0, 0, 1))[0] >= 0 ? 0 : 1;
}
