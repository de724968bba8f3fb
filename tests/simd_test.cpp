// Tests of simd.hpp: std::experimental::simd batches as Scalars. The lane-wise helpers, the
// fast math policies and whole shaders (every model, light kind, viewer and math policy)
// give, lane by lane, the scalar results within 2 ulp (exact in practice: the target is built
// with -ffp-contract=off so both paths execute the same IEEE operations).
#include <illum/fast_math.hpp>
#include <illum/illum.hpp>
#include <illum/simd.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

using namespace illum;
namespace stdx = std::experimental;

namespace {

/// Distance in units in the last place between two floats (0 for equal values, including
/// +0 and -0; "infinite" when exactly one is NaN).
std::uint64_t ulp_distance(float a, float b) {
    if (a == b) return 0;
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : ~std::uint64_t(0);
    auto ordered = [](float v) {
        const auto bits = std::int64_t(std::bit_cast<std::int32_t>(v));
        return bits < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - bits : bits;
    };
    const std::int64_t d = ordered(a) - ordered(b);
    return std::uint64_t(d < 0 ? -d : d);
}

constexpr std::uint64_t max_ulps = 2;

struct lane_report {
    std::size_t compared = 0, mismatches = 0;
    std::string first;
    void compare(float batch_value, float scalar_value, const std::string& where) {
        ++compared;
        if (ulp_distance(batch_value, scalar_value) > max_ulps) {
            if (mismatches++ == 0) {
                std::ostringstream os;
                os.precision(9);
                os << where << ": batch " << batch_value << " scalar " << scalar_value;
                first = os.str();
            }
        }
    }
};

/// Random positions in [-2, 2]^3 and unit normals, plus the degenerate cases the library
/// defines: a zero normal, a point at the point/spot light's position, a point at the eye.
struct scene_points {
    std::vector<glm::vec3> positions, normals;
};

scene_points make_points(std::size_t count) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> coord(-2.f, 2.f);
    std::normal_distribution<float> gauss(0.f, 1.f);
    scene_points s;
    for (std::size_t i = 0; i < count; ++i) {
        s.positions.push_back({coord(rng), coord(rng), coord(rng)});
        glm::vec3 n{gauss(rng), gauss(rng), gauss(rng)};
        s.normals.push_back(glm::normalize(n));
    }
    s.normals[3] = glm::vec3(0);               // degenerate normal: no diffuse, no specular
    s.positions[5] = glm::vec3(1.f, 2.f, 3.f); // at the point light
    s.positions[6] = glm::vec3(0.f, 0.f, 5.f); // at the spot light
    s.positions[7] = glm::vec3(0.5f, 0.5f, 4.f); // at the local viewer's eye
    s.normals[8] = glm::vec3(0, 0, 1);
    s.positions[8] = glm::vec3(0, 0, 0);       // straight under the spot: inside its cone
    return s;
}

/// Shades every point with the batch path (tails padded by load_lanes) and with the scalar
/// path and compares every lit channel of the primary and secondary colours and the sum.
template <class B, class Shader>
void compare_shader(const Shader& shade, const scene_points& pts, lane_report& report, const std::string& label) {
    constexpr std::size_t lanes = lanes_v<B>;
    const std::span<const glm::vec3> ps(pts.positions), ns(pts.normals);
    for (std::size_t first = 0; first < ps.size(); first += lanes) {
        const auto pb = load_lanes<B>(ps, first);
        const auto nb = load_lanes<B>(ns, first);
        const auto sum = shade(pb, nb);
        const auto parts = shade.shade_parts(pb, nb);
        for (std::size_t i = 0; i < lanes && first + i < ps.size(); ++i) {
            const auto s = shade(ps[first + i], ns[first + i]);
            const auto sp = shade.shade_parts(ps[first + i], ns[first + i]);
            const auto l = lane(sum, i), lp = lane(parts.primary, i), ls = lane(parts.secondary, i);
            for (std::size_t c = 0; c < decltype(s)::channels; ++c) {
                const std::string where = label + " point " + std::to_string(first + i) + " channel " + std::to_string(c);
                report.compare(l[c], s[c], where);
                report.compare(lp[c], sp.primary[c], where + " primary");
                report.compare(ls[c], sp.secondary[c], where + " secondary");
            }
        }
    }
}

template <class Model>
const char* model_name() {
    if constexpr (std::is_same_v<Model, lambert>) return "lambert";
    else if constexpr (std::is_same_v<Model, phong>) return "phong";
    else if constexpr (std::is_same_v<Model, blinn_phong>) return "blinn_phong";
    else return "emissive";
}

const material<rgb_f> shiny_material{rgb_f{{0.2f, 0.25f, 0.3f}}, rgb_f{{0.6f, 0.5f, 0.4f}}, rgb_f{{0.5f, 0.5f, 0.7f}}, 24.f,
                                     rgb_f{{0.01f, 0.02f, 0.03f}}};

const std::vector<spot_light<rgb_f>> runtime_spots{
    spot_light<rgb_f>{{0, 0, 5}, {0, 0, -1}, 40.f, 8.f, rgb_f::gray_level(0.1f), rgb_f::gray_level(0.8f),
                      rgb_f::gray_level(0.9f), attenuation{1, 0.05f, 0.01f}},
    spot_light<rgb_f>{{-3, 1, 2}, {1, 0, -0.5f}, 180.f, 0.f, rgb_f::gray_level(0.3f)}};
const std::vector<point_light<rgb_f>> no_points{};

/// The light sets: one per light kind, and a mixed one with runtime spans (one empty).
auto light_sets() {
    return std::tuple{
        std::tuple{ambient_light<rgb_f>{rgb_f{{0.1f, 0.2f, 0.3f}}},
                   directional_light<rgb_f>{{0.3f, 0.5f, 0.8f}, rgb_f::gray_level(0.1f), rgb_f{{1.f, 0.9f, 0.8f}},
                                            rgb_f::gray_level(1.f)}},
        std::tuple{point_light<rgb_f>{{1, 2, 3}, rgb_f::gray_level(0.2f), rgb_f::gray_level(0.8f), rgb_f::gray_level(1.f),
                                      attenuation{1, 0.1f, 0.02f}},
                   point_light<rgb_f>{{-2, -1, 1}, rgb_f{{0.5f, 0.6f, 0.7f}}}},
        std::tuple{spot_light<rgb_f>{{0, 0, 5}, {0, 0, -1}, 30.f, 16.f, rgb_f::gray_level(0.1f), rgb_f::gray_level(0.9f),
                                     rgb_f::gray_level(0.9f), attenuation{0.5f, 0.1f, 0.f}},
                   spot_light<rgb_f>{{2, 2, 2}, {-1, -1, -1}, 90.f, 0.f, rgb_f::gray_level(0.6f)}},
        std::tuple{ambient_light<rgb_f>{rgb_f::gray_level(0.05f)},
                   directional_light<rgb_f>{{0, 0, 1}, rgb_f::gray_level(0.4f)},
                   std::span<const spot_light<rgb_f>>(runtime_spots), std::span<const point_light<rgb_f>>(no_points)}};
}
constexpr const char* light_set_names[] = {"ambient+directional", "point", "spot", "mixed+spans"};

/// Every math policy, the table one built for the material's shininess.
auto math_policies() {
    return std::tuple{exact_math{}, fast_pow_math{}, schlick_math{}, table_pow_math<>{24.0},
                      rsqrt_newton_math{}, rsqrt_estimate_math{}, no_renormalize_math{}};
}
template <class Math>
const char* math_name() {
    if constexpr (std::is_same_v<Math, exact_math>) return "exact";
    else if constexpr (std::is_same_v<Math, fast_pow_math>) return "fast_pow";
    else if constexpr (std::is_same_v<Math, schlick_math>) return "schlick";
    else if constexpr (std::is_same_v<Math, table_pow_math<>>) return "table_pow";
    else if constexpr (std::is_same_v<Math, rsqrt_newton_math>) return "rsqrt_newton";
    else if constexpr (std::is_same_v<Math, rsqrt_estimate_math>) return "rsqrt_estimate";
    else return "no_renormalize";
}

/// The grid's rows are every (model, math policy) pair; the light set and the viewer rotate
/// with the row, so that every pair of values of any two of the four factors meets in some
/// row (a pairwise covering, checked by covers_every_pair below). The full product of 4
/// light sets, 4 models, 2 viewers and 7 math policies would compile 224 shaders, each for
/// the scalar and the batch path (4 minutes of g++ -O3 per build of this file); the covering
/// compiles 28.
constexpr std::size_t light_set_of(std::size_t model, std::size_t math, std::size_t sets) { return (model + math) % sets; }
constexpr std::size_t viewer_of(std::size_t model, std::size_t math, std::size_t viewers) {
    return (math + model / 2) % viewers;
}

template <std::size_t Sets, std::size_t Models, std::size_t Viewers, std::size_t Maths>
constexpr bool covers_every_pair() {
    bool sm[Sets][Models]{}, sv[Sets][Viewers]{}, sk[Sets][Maths]{}, mv[Models][Viewers]{}, vk[Viewers][Maths]{};
    for (std::size_t m = 0; m < Models; ++m)
        for (std::size_t k = 0; k < Maths; ++k) { // (model, math) is every row
            const std::size_t l = light_set_of(m, k, Sets), v = viewer_of(m, k, Viewers);
            sm[l][m] = sv[l][v] = sk[l][k] = mv[m][v] = vk[v][k] = true;
        }
    bool all = true;
    for (std::size_t l = 0; l < Sets; ++l) {
        for (std::size_t m = 0; m < Models; ++m) all = all && sm[l][m];
        for (std::size_t v = 0; v < Viewers; ++v) all = all && sv[l][v];
        for (std::size_t k = 0; k < Maths; ++k) all = all && sk[l][k];
    }
    for (std::size_t v = 0; v < Viewers; ++v) {
        for (std::size_t m = 0; m < Models; ++m) all = all && mv[m][v];
        for (std::size_t k = 0; k < Maths; ++k) all = all && vk[v][k];
    }
    return all;
}

template <std::size_t N, class F>
void static_for(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f(std::integral_constant<std::size_t, I>{}), ...); }(
        std::make_index_sequence<N>{});
}

/// Compares batch and scalar shaders over the grid's rows; returns the report and counts
/// the rows in `rows`.
template <class B, class Models, class Viewers, class Maths>
lane_report run_grid(const Models& models, const Viewers& viewers, const Maths& maths, std::size_t& rows) {
    const scene_points pts = make_points(3 * lanes_v<B> + 3); // the last batch is a padded tail
    lane_report report;
    const auto sets = light_sets();
    constexpr std::size_t n_sets = std::tuple_size_v<decltype(sets)>, n_viewers = std::tuple_size_v<Viewers>;
    rows = 0;
    static_for<std::tuple_size_v<Models>>([&](auto m) {
        static_for<std::tuple_size_v<Maths>>([&](auto k) {
            constexpr std::size_t l = light_set_of(decltype(m)::value, decltype(k)::value, n_sets);
            constexpr std::size_t v = viewer_of(decltype(m)::value, decltype(k)::value, n_viewers);
            const auto& model = std::get<decltype(m)::value>(models);
            const auto& viewer = std::get<v>(viewers);
            const auto& math = std::get<decltype(k)::value>(maths);
            const auto shade = make_shader(shiny_material, std::get<l>(sets), model, viewer, math);
            const std::string label =
                std::string(model_name<std::remove_cvref_t<decltype(model)>>()) + " / " + light_set_names[l] + " / " +
                (std::is_same_v<std::remove_cvref_t<decltype(viewer)>, infinite_viewer> ? "infinite viewer"
                                                                                         : "local viewer") +
                " / " + math_name<std::remove_cvref_t<decltype(math)>>();
            compare_shader<B>(shade, pts, report, label);
            ++rows;
        });
    });
    return report;
}

} // namespace

TEMPLATE_TEST_CASE("batch types are Scalars with the right traits", "[simd]", batch_f, (stdx::fixed_size_simd<float, 8>)) {
    using B = TestType;
    STATIC_REQUIRE(Scalar<B>);
    STATIC_REQUIRE(BatchScalar<B>);
    STATIC_REQUIRE(std::is_same_v<element_t<B>, float>);
    STATIC_REQUIRE(std::is_same_v<mask_t<B>, typename B::mask_type>);
    STATIC_REQUIRE(lanes_v<B> == B::size());
    STATIC_REQUIRE(std::is_same_v<vec3<B>, detail::batch_vec3<B>>);
    STATIC_REQUIRE(std::is_same_v<scalar_of<vec3<B>>, B>);
    STATIC_REQUIRE(Scalar<batch_d> && std::is_same_v<element_t<batch_d>, double>);
}

TEMPLATE_TEST_CASE("select, max, min, abs, sqrt, positive_part act lane by lane like the scalar ones", "[simd]", batch_f,
                   (stdx::fixed_size_simd<float, 8>)) {
    using B = TestType;
    constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<float> values{0.f, -0.f, 1.f, -1.f, 0.5f, -2.5f, 1e-40f, -1e-40f, 3e38f, inf, -inf, nan, 7.f, 0.25f, -0.125f, 2.f};
    auto pick = [&](std::size_t offset) { return B([&](auto k) { return values[(k + offset) % values.size()]; }); };
    const std::size_t n = values.size();
    for (std::size_t pair = 0; pair < n * (n - 1); ++pair) { // every ordered pair of values
        const std::size_t offset = pair / (n - 1), apart = 1 + pair % (n - 1);
        const B a = pick(offset), b = pick(offset + apart);
        const auto m = a < b;
        const B sel = illum::select(m, a, b), mx = illum::max(a, b), mn = illum::min(a, b), ab = illum::abs(a),
                pp = illum::positive_part(a);
        const B sq = illum::sqrt(illum::abs(a));
        for (std::size_t i = 0; i < lanes_v<B>; ++i) {
            const float x = a[i], y = b[i];
            INFO("a = " << x << " b = " << y);
            CHECK(ulp_distance(sel[i], illum::select(x < y, x, y)) == 0);
            CHECK(ulp_distance(ab[i], std::fabs(x)) == 0);
            CHECK(ulp_distance(pp[i], illum::positive_part(x)) == 0);
            CHECK(ulp_distance(sq[i], std::sqrt(std::fabs(x))) == 0);
            // the scalar rule bit for bit (a > b ? a : b, a < b ? a : b): a NaN in either
            // operand, and equal zeros of either sign, give b (x86's max and min instructions
            // for native batches, simd.hpp)
            CHECK(std::bit_cast<std::uint32_t>(float(mx[i])) == std::bit_cast<std::uint32_t>(illum::max(x, y)));
            CHECK(std::bit_cast<std::uint32_t>(float(mn[i])) == std::bit_cast<std::uint32_t>(illum::min(x, y)));
            CHECK(std::bit_cast<std::uint32_t>(float(pp[i])) == std::bit_cast<std::uint32_t>(illum::positive_part(x)));
        }
    }
    // NaN lanes never leak through positive_part
    CHECK(illum::positive_part(B(nan))[0] == 0.f);
}

TEMPLATE_TEST_CASE("double batches: max, min, positive_part give the scalar rule's bits for every pair", "[simd]", batch_d,
                   (stdx::fixed_size_simd<double, 4>)) {
    using B = TestType;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const std::vector<double> values{0.0, -0.0, 1.0, -1.0, 1e-310, -1e-310, 1e308, inf, -inf, nan, 0.5, -3.0};
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    for (std::size_t offset = 0; offset < values.size(); ++offset)
        for (std::size_t apart = 1; apart < values.size(); ++apart) {
            const B a([&](auto k) { return values[(k + offset) % values.size()]; });
            const B b([&](auto k) { return values[(k + offset + apart) % values.size()]; });
            const B mx = illum::max(a, b), mn = illum::min(a, b), pp = illum::positive_part(a);
            for (std::size_t i = 0; i < lanes_v<B>; ++i) {
                const double x = a[i], y = b[i];
                INFO("a = " << x << " b = " << y);
                CHECK(bits(mx[i]) == bits(illum::max(x, y)));
                CHECK(bits(mn[i]) == bits(illum::min(x, y)));
                CHECK(bits(pp[i]) == bits(illum::positive_part(x)));
            }
        }
}

TEMPLATE_TEST_CASE("load_lanes pads the tail with the last point; lane() reads one lane", "[simd]", batch_f,
                   (stdx::fixed_size_simd<float, 8>)) {
    using B = TestType;
    const std::vector<glm::vec3> pts{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    const auto v = load_lanes<B>(std::span<const glm::vec3>(pts), 1);
    CHECK(lane(v, 0) == glm::vec3(4, 5, 6));
    for (std::size_t i = 1; i < lanes_v<B>; ++i) CHECK(lane(v, i) == glm::vec3(7, 8, 9));
    const auto past = load_lanes<B>(std::span<const glm::vec3>(pts), 100);
    CHECK(lane(past, 0) == glm::vec3(7, 8, 9));
    const auto none = load_lanes<B>(std::span<const glm::vec3>(), 0);
    CHECK(lane(none, 0) == glm::vec3(0));
}

// The deduce_t batches are the 512-, 256- and 128-bit ABIs the target has (ieee_access' fma calls
// the FMA instruction for each with __FMA__), fixed-size where it has none of that width.
TEMPLATE_TEST_CASE("fast_pow_math's polynomial step on a batch rounds as the scalar one, lane by lane, bit for bit",
                   "[simd][fast_math]", batch_f, batch_d, (stdx::fixed_size_simd<float, 8>),
                   (stdx::simd<float, stdx::simd_abi::deduce_t<float, 8>>),
                   (stdx::simd<double, stdx::simd_abi::deduce_t<double, 4>>),
                   (stdx::simd<float, stdx::simd_abi::deduce_t<float, 4>>),
                   (stdx::simd<double, stdx::simd_abi::deduce_t<double, 2>>)) {
    using B = TestType;
    using E = element_t<B>;
    // a * b + c with a cancelling product: a fused step keeps the low bits of a * b, a
    // multiply-add loses them, so a mixed-up operand order or rounding shows in every lane
    const B a([](auto k) { return E(1) + E(int(k) + 1) * std::numeric_limits<E>::epsilon(); });
    const B b([](auto k) { return E(1) - E(int(k) + 1) * std::numeric_limits<E>::epsilon(); });
    const B c(E(-1));
    const B r = detail::poly_step(a, b, c);
    for (std::size_t i = 0; i < lanes_v<B>; ++i) {
        const E expected = detail::poly_step(E(a[i]), E(b[i]), E(-1));
        CHECK(std::bit_cast<std::conditional_t<sizeof(E) == 4, std::uint32_t, std::uint64_t>>(E(r[i])) ==
              std::bit_cast<std::conditional_t<sizeof(E) == 4, std::uint32_t, std::uint64_t>>(expected));
#if defined(__FMA__)
        CHECK(expected == -E(int(i) + 1) * E(int(i) + 1) * std::numeric_limits<E>::epsilon() *
                              std::numeric_limits<E>::epsilon()); // fused: exactly -(k eps)^2
#endif
    }
}

TEMPLATE_TEST_CASE("fast math policies on a batch equal the scalar policies lane by lane", "[simd][fast_math]", batch_f,
                   (stdx::fixed_size_simd<float, 8>), batch_pair<batch_f>) {
    using B = TestType;
    constexpr std::size_t lanes = lanes_v<B>;
    lane_report report;
    std::vector<float> xs;
    for (int i = 0; i <= 4096; ++i) xs.push_back(float(i) / 4096.f);
    for (float x : {0.f, 1e-30f, 1e-40f, 1.f - 1e-7f, 1.f, 1.0001f, std::numeric_limits<float>::quiet_NaN()}) xs.push_back(x);
    const table_pow_math<> table{16.0};
    auto check_pow = [&](const auto& policy, const char* name) {
        for (float n : {0.f, 1e-6f, 1.f, 4.f, 16.f, 64.f, 128.f, 1e4f, 0.37f}) {
            for (std::size_t first = 0; first < xs.size(); first += lanes) {
                const B xb([&](auto k) { return xs[std::min<std::size_t>(first + k, xs.size() - 1)]; });
                const B pb = policy.pow(xb, B(n));
                for (std::size_t i = 0; i < lanes; ++i)
                    report.compare(pb[i], policy.pow(float(xb[i]), n), std::string(name) + " pow n=" + std::to_string(n));
            }
        }
    };
    check_pow(fast_pow_math{}, "fast_pow");
    check_pow(schlick_math{}, "schlick");
    check_pow(table, "table_pow");
    check_pow(exact_math{}, "exact");
    auto check_rsqrt = [&](const auto& policy, const char* name) {
        for (float x = std::numeric_limits<float>::min(); x < 1e37f; x *= 1.37f) {
            const B xb([&](auto k) { return x * (1.f + 0.01f * float(k)); });
            const B rb = policy.rsqrt(xb);
            for (std::size_t i = 0; i < lanes; ++i)
                report.compare(rb[i], policy.rsqrt(float(xb[i])), std::string(name) + " rsqrt");
        }
    };
    check_rsqrt(rsqrt_newton_math{}, "rsqrt_newton");
    check_rsqrt(rsqrt_estimate_math{}, "rsqrt_estimate");
    check_rsqrt(exact_math{}, "exact");
    INFO(report.first);
    CHECK(report.compared > 100000);
    CHECK(report.mismatches == 0);
}

TEMPLATE_TEST_CASE("safe_normalize on a batch equals the scalar one lane by lane, bit for bit, when some lanes are tiny, "
                   "huge, zero or NaN", "[simd][math]", batch_f, batch_d, (stdx::fixed_size_simd<float, 8>)) {
    using B = TestType;
    using T = element_t<B>;
    constexpr std::size_t lanes = lanes_v<B>;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    const T tiny = std::numeric_limits<T>::denorm_min() * 5, huge = std::numeric_limits<T>::max() / 4;
    // ordinary vectors in every lane but one, which holds each of the cases in turn (all lanes
    // ordinary is the unscaled path, one odd lane sends the whole batch down the scaled one)
    const std::vector<glm::vec<3, T>> odd{{tiny, 0, tiny}, {huge, -huge, 0}, {0, 0, 0}, {nan, 1, 0},
                                          {inf, 0, 0},     {T(1e-20), 0, 0}, {T(3e19), 1, 0}, {1, 2, 3}};
    std::size_t compared = 0, mismatches = 0;
    for (const auto& o : odd)
        for (std::size_t at = 0; at < lanes; ++at) {
            std::vector<glm::vec<3, T>> v(lanes);
            for (std::size_t i = 0; i < lanes; ++i) v[i] = i == at ? o : glm::vec<3, T>(T(i) + 1, -T(0.5), T(0.25) * T(i));
            const vec3<B> b{B([&](auto k) { return v[k].x; }), B([&](auto k) { return v[k].y; }),
                            B([&](auto k) { return v[k].z; })};
            const auto run = [&](const auto& math) {
                const vec3<B> r = safe_normalize(b, math);
                for (std::size_t i = 0; i < lanes; ++i) {
                    const glm::vec<3, T> s = safe_normalize(v[i], math);
                    ++compared;
                    const bool same = std::bit_cast<typename detail::ieee_access<T>::bits>(T(r.x[i])) ==
                                          std::bit_cast<typename detail::ieee_access<T>::bits>(s.x) &&
                                      std::bit_cast<typename detail::ieee_access<T>::bits>(T(r.y[i])) ==
                                          std::bit_cast<typename detail::ieee_access<T>::bits>(s.y) &&
                                      std::bit_cast<typename detail::ieee_access<T>::bits>(T(r.z[i])) ==
                                          std::bit_cast<typename detail::ieee_access<T>::bits>(s.z);
                    if (!same) {
                        ++mismatches;
                        UNSCOPED_INFO("odd lane " << at << " (" << o.x << ", " << o.y << ", " << o.z << "), lane " << i
                                                  << ": batch " << T(r.x[i]) << " " << T(r.y[i]) << " " << T(r.z[i])
                                                  << " scalar " << s.x << " " << s.y << " " << s.z);
                    }
                }
            };
            run(exact_math{});
            run(rsqrt_newton_math{});
        }
    CHECK(compared == 2 * odd.size() * lanes * lanes);
    CHECK(mismatches == 0);
}

TEST_CASE("a batch shader equals the scalar shader lane by lane: every model, light kind, viewer, math policy", "[simd][shader]") {
    STATIC_REQUIRE(covers_every_pair<4, 4, 2, 7>());
    STATIC_REQUIRE(!covers_every_pair<4, 4, 2, 3>()); // the check can fail: 3 math rows miss light sets
    std::size_t rows = 0;
    const lane_report report =
        run_grid<batch_f>(std::tuple{lambert{}, phong{}, blinn_phong{}, emissive{}},
                          std::tuple{infinite_viewer{}, local_viewer{{0.5f, 0.5f, 4.f}}}, math_policies(), rows);
    INFO(report.first);
    CHECK(rows == 4 * 7);
    CHECK(report.compared == rows * (3 * lanes_v<batch_f> + 3) * 3 * 3);
    CHECK(report.mismatches == 0);
}

TEST_CASE("a fixed_size_simd<float, 8> shader equals the scalar shader lane by lane", "[simd][shader]") {
    // 2 models x 3 math policies: the six rows use every light set
    std::size_t rows = 0;
    const lane_report report = run_grid<stdx::fixed_size_simd<float, 8>>(
        std::tuple{phong{}, blinn_phong{}}, std::tuple{local_viewer{{0.5f, 0.5f, 4.f}}},
        std::tuple{exact_math{}, fast_pow_math{}, rsqrt_newton_math{}}, rows);
    INFO(report.first);
    CHECK(rows == 2 * 3);
    CHECK(report.compared == rows * (3 * 8 + 3) * 3 * 3);
    CHECK(report.mismatches == 0);
}

TEST_CASE("a batch_pair shader (two native batches a call) equals the scalar shader lane by lane", "[simd][shader]") {
    // simd_fragments<batch_f, 2>'s Phong shading: 2 models x 3 math policies, every light set
    using P = batch_pair<batch_f>;
    STATIC_REQUIRE(BatchScalar<P> && lanes_v<P> == 2 * lanes_v<batch_f>);
    std::size_t rows = 0;
    const lane_report report =
        run_grid<P>(std::tuple{phong{}, blinn_phong{}}, std::tuple{infinite_viewer{}},
                    std::tuple{exact_math{}, fast_pow_math{}, rsqrt_newton_math{}}, rows);
    INFO(report.first);
    CHECK(rows == 2 * 3);
    CHECK(report.compared == rows * (3 * lanes_v<P> + 3) * 3 * 3);
    CHECK(report.mismatches == 0);
}

TEST_CASE("batch shading of gray, RGBA and 8-band colours: alpha is carried, bands are lit", "[simd][shader]") {
    using B = batch_f;
    const scene_points pts = make_points(2 * lanes_v<B> + 1);
    lane_report report;
    {
        using C = rgba_f;
        const material<C> m{C{{0.2f, 0.2f, 0.2f, 1.f}}, C{{0.8f, 0.6f, 0.4f, 0.5f}}, C{{0.5f, 0.5f, 0.5f, 1.f}}, 10.f};
        const auto lights = std::tuple{point_light<C>{{1, 2, 3}, C::gray_level(1.f), attenuation{1, 0.1f, 0}}};
        const auto shade = make_shader(m, lights, blinn_phong{}, local_viewer{}, exact_math{});
        compare_shader<B>(shade, pts, report, "rgba");
        const auto c = shade(load_lanes<B>(std::span<const glm::vec3>(pts.positions), 0),
                             load_lanes<B>(std::span<const glm::vec3>(pts.normals), 0));
        CHECK(float(c[3][0]) == 0.5f); // alpha = material diffuse alpha (OpenGL)
    }
    {
        using C = spectrum<float, 8>;
        C kd{};
        for (std::size_t i = 0; i < 8; ++i) kd[i] = 0.1f * float(i + 1);
        const material<C> m{C::gray_level(0.1f), kd, C::gray_level(0.3f), 32.f};
        const auto lights = std::tuple{spot_light<C>{{0, 0, 5}, {0, 0, -1}, 45.f, 4.f, C::gray_level(1.f)}};
        compare_shader<B>(make_shader(m, lights, phong{}, infinite_viewer{}, fast_pow_math{}), pts, report, "spectrum8");
    }
    {
        using C = gray_f;
        const material<C> m = material<C>::coefficients(0.2f, 0.5f, 0.3f, 8.f);
        const auto lights = std::tuple{directional_light<C>{{0, 1, 1}, C::gray_level(1.f)}};
        compare_shader<B>(make_shader(m, lights, blinn_phong{}, infinite_viewer{}, schlick_math{}), pts, report, "gray");
    }
    INFO(report.first);
    CHECK(report.compared > 0);
    CHECK(report.mismatches == 0);
}

TEST_CASE("batch shading with no NaN: degenerate normals and lights at the point give finite colours", "[simd][shader]") {
    using B = batch_f;
    const std::vector<glm::vec3> ps(lanes_v<B>, glm::vec3(1, 2, 3)); // exactly at the point light
    const std::vector<glm::vec3> ns(lanes_v<B>, glm::vec3(0));       // and no normal
    const auto lights = std::tuple{point_light<rgb_f>{{1, 2, 3}, rgb_f::gray_level(1.f), attenuation{0, 0, 1}}};
    const auto shade = make_shader(shiny_material, lights, blinn_phong{}, local_viewer{{1, 2, 3}}, fast_pow_math{});
    const auto c = shade(load_lanes<B>(std::span<const glm::vec3>(ps), 0), load_lanes<B>(std::span<const glm::vec3>(ns), 0));
    for (std::size_t i = 0; i < lanes_v<B>; ++i)
        for (std::size_t ch = 0; ch < 3; ++ch) CHECK(std::isfinite(float(c[ch][i])));
}
