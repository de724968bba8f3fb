// One side of scripts/ab.sh's in-process A/B: speed_bench's frame itself (peer::speed_frame,
// bench/peer.hpp: the 1920x1080 sphere scenes) against one copy of the library's headers.
// Compiled once per side with -Dillum=illum_<side> -Dpeer=peer_<side> -DILLUM_AB_SIDE=side_<side>,
// so two versions of the header-only library live in one binary (bench/ab/ab_main.cpp) and
// their frames can be timed alternately in one process, under the same machine conditions.
#ifndef ILLUM_AB_SIDE
#error "compile with -DILLUM_AB_SIDE=<namespace of this side's entry points>"
#endif

#include "ab_side.hpp"
#include "peer.hpp"

#include <illum/execution.hpp>
#include <illum/fast_math.hpp>
#include <illum/simd_raster.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

struct frame_source {
    virtual ~frame_source() = default;
    virtual double frame_ms() = 0;
    virtual std::uint64_t image_hash() const = 0;
};

/// A timed peer::speed_frame (speed_bench's frame) with fast_pow_math and the depth stored.
template <class Interp, class Fragments, class Pixel>
class sphere_frame final : public frame_source {
public:
    sphere_frame(const peer::tessellation& t, peer::light_setup lights, unsigned threads) : frame_(t, lights, threads) {}

    double frame_ms() override {
        const auto start = std::chrono::steady_clock::now();
        frame_.draw();
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }

    /// FNV-1a over the colour and depth bytes of the last frame.
    std::uint64_t image_hash() const override {
        std::uint64_t h = 14695981039346656037ull;
        const auto add = [&h](const void* data, std::size_t bytes) {
            const auto* p = static_cast<const unsigned char*>(data);
            for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
        };
        const std::size_t pixels = std::size_t(frame_.width) * std::size_t(frame_.height);
        add(frame_.colour().data(), sizeof(Pixel) * pixels);
        add(frame_.depth().data(), sizeof(float) * pixels);
        return h;
    }

private:
    peer::speed_frame<Interp, Fragments, illum::fast_pow_math, Pixel> frame_;
};

template <class Interp>
std::unique_ptr<frame_source> with_variant(std::string_view variant, const peer::tessellation& t,
                                           peer::light_setup lights, unsigned threads) {
    using simd = illum::simd_fragments<>;
    using simd2 = illum::simd_fragments<illum::batch_f, 2>;
    if (variant == "simd_fast_pow") return std::make_unique<sphere_frame<Interp, simd, illum::rgb_f>>(t, lights, threads);
    if (variant == "simd_fast_pow_rgba8")
        return std::make_unique<sphere_frame<Interp, simd, illum::rgba8>>(t, lights, threads);
    if constexpr (std::is_same_v<Interp, illum::phong_shading>) {
        if (variant == "simd2_fast_pow")
            return std::make_unique<sphere_frame<Interp, simd2, illum::rgb_f>>(t, lights, threads);
        if (variant == "simd2_fast_pow_rgba8")
            return std::make_unique<sphere_frame<Interp, simd2, illum::rgba8>>(t, lights, threads);
    }
    return nullptr;
}

/// A scene named as speed_bench's benchmarks after "illum/1920x1080/":
/// <uv20k|uv200k>/<dir1|mix8>/<gl_smooth|gl_flat|glsl_blinn_phong>/t<threads>/<variant>, variant
/// simd_fast_pow or simd_fast_pow_rgba8 (and simd2_* for glsl_blinn_phong).
std::unique_ptr<frame_source> make_frame(std::string_view name) {
    const auto next = [&name]() {
        const auto slash = name.find('/');
        const std::string_view part = name.substr(0, slash);
        name = slash == std::string_view::npos ? std::string_view{} : name.substr(slash + 1);
        return part;
    };
    const std::string_view mesh = next(), lights = next(), mode = next(), threads = next(), variant = next();
    if ((mesh != "uv20k" && mesh != "uv200k") || (lights != "dir1" && lights != "mix8") || threads.size() != 2 ||
        threads[0] != 't' || (threads[1] != '1' && threads[1] != '2') || !name.empty())
        return nullptr;
    const peer::tessellation& tess = mesh == "uv200k" ? peer::tess_200k : peer::tess_20k;
    const auto l = lights == "dir1" ? peer::light_setup::dir1 : peer::light_setup::mix8;
    const unsigned t = unsigned(threads[1] - '0');
    if (mode == "gl_smooth") return with_variant<illum::gouraud_shading>(variant, tess, l, t);
    if (mode == "gl_flat") return with_variant<illum::flat_shading<>>(variant, tess, l, t);
    if (mode == "glsl_blinn_phong") return with_variant<illum::phong_shading>(variant, tess, l, t);
    return nullptr;
}

} // namespace

namespace ILLUM_AB_SIDE {

void* open(const char* name) {
    std::unique_ptr<frame_source> f = make_frame(name);
    if (f) f->frame_ms();
    return f.release();
}
double median_ms(void* f, int frames) {
    std::vector<double> t(std::size_t(frames > 0 ? frames : 1));
    for (double& x : t) x = static_cast<frame_source*>(f)->frame_ms();
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}
std::uint64_t image_hash(void* f) { return static_cast<frame_source*>(f)->image_hash(); }
void close(void* f) { delete static_cast<frame_source*>(f); }

} // namespace ILLUM_AB_SIDE
