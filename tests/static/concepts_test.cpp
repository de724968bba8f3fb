// Compile-time checks of every policy concept, positive and negative. Built as part of the
// test suite: a failing static_assert fails the build.
#include <illum/illum.hpp>

#include <span>
#include <tuple>
#include <vector>

namespace {
using namespace illum;

struct not_a_model {};
struct specular_without_term {
    static constexpr bool reflects_ambient = true, reflects_diffuse = true, reflects_specular = true;
};
struct diffuse_only_user_model { // a user-written model: no specular, so no function needed
    static constexpr bool reflects_ambient = true, reflects_diffuse = true, reflects_specular = false;
};
struct user_specular { // a user-written specular model (constant highlight)
    static constexpr bool reflects_ambient = true, reflects_diffuse = true, reflects_specular = true;
    template <class V, class M>
    scalar_of<V> specular_term(const V&, const V&, const V&, scalar_of<V>, const M&) const { return 1; }
};

// Colour
static_assert(Colour<gray<float>> && Colour<rgb<double>> && Colour<rgba<float>> && Colour<spectrum<float, 8>>);
static_assert(!Colour<float> && !Colour<glm::vec3>);
static_assert(rgba<float>::lit_channels == 3 && rgb<float>::lit_channels == 3 && spectrum<float, 4>::lit_channels == 4);

// Scalar
static_assert(Scalar<float> && Scalar<double> && !Scalar<int> && !Scalar<rgb<float>>);

// ReflectionModel
static_assert(ReflectionModel<lambert> && ReflectionModel<phong> && ReflectionModel<blinn_phong> && ReflectionModel<emissive>);
static_assert(ReflectionModel<diffuse_only_user_model> && ReflectionModel<user_specular, double>);
static_assert(!ReflectionModel<int> && !ReflectionModel<not_a_model> && !ReflectionModel<specular_without_term>);
static_assert(!ReflectionModel<rgb<float>>);

// Light
static_assert(Light<ambient_light<rgb_f>> && Light<directional_light<rgb_f>> && Light<point_light<rgb_f>> &&
              Light<spot_light<rgb_f>> && Light<spot_light<spectrum<double, 8>>, double>);
static_assert(!Light<int> && !Light<rgb_f> && !Light<material<rgb_f>>);
// Intensities are validated at construction and cannot be overwritten afterwards.
static_assert(!std::is_assignable_v<decltype(std::declval<directional_light<rgb_f>&>().diffuse()), rgb_f>);
static_assert(!std::is_assignable_v<decltype(std::declval<spot_light<rgb_f>&>().ambient()), rgb_f>);

// LightSet: tuples of lights and of ranges of lights, or a range of one light type
static_assert(LightSet<std::tuple<ambient_light<rgb_f>, directional_light<rgb_f>, spot_light<rgb_f>>>);
static_assert(LightSet<std::tuple<directional_light<rgb_f>, std::span<const point_light<rgb_f>>>>);
static_assert(LightSet<std::span<const point_light<rgb_f>>> && LightSet<std::vector<spot_light<rgb_f>>>);
static_assert(LightSet<std::tuple<>>);
static_assert(!LightSet<std::tuple<directional_light<rgb_f>, int>> && !LightSet<std::vector<int>> && !LightSet<int>);

// Viewer and MathPolicy
static_assert(Viewer<infinite_viewer> && Viewer<local_viewer> && Viewer<local_viewer, double> && !Viewer<int>);
static_assert(MathPolicy<exact_math> && MathPolicy<exact_math, double> && !MathPolicy<int>);

// OverflowPolicy
static_assert(OverflowPolicy<clamp_overflow, rgb_f> && OverflowPolicy<keep_hdr, gray<double>> &&
              OverflowPolicy<divide_by_peak, rgba_f>);
static_assert(!OverflowPolicy<int, rgb_f> && !OverflowPolicy<clamp_overflow, float>);

// A renderer configured without specular contains no power: the Lambert shader type has no
// specular path (checked by behaviour in illumination_test; here: it is a distinct type).
static_assert(!std::is_same_v<decltype(make_shader(material<rgb_f>{}, std::tuple<>{}, lambert{})),
                              decltype(make_shader(material<rgb_f>{}, std::tuple<>{}, phong{}))>);
} // namespace
