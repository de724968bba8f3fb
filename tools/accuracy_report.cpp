// Prints, as JSON, the error of every renderer configuration against the exact reference (the
// true sphere ray-cast and shaded per pixel in double): llvmpipe's GL_FLAT / GL_SMOOTH / GLSL
// Blinn-Phong and illum's renderer configurations, per tessellation and light set, plus the
// extremes (grazing angles, shininess 1 / 128 / 1e4, scene scale 1e-4 .. 1e6, 1e6 offset).
//
// usage: accuracy_report [--width W] [--height H] [--quick] [--dump DIR] > accuracy.json
// --quick: the 20k-triangle sphere only; --dump: binary PPM images of the one-light 20k scene
// (reference and every configuration) into DIR, for looking at.
#include "peer.hpp"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct variant {
    std::string name;
    peer::scene scene;
};

std::vector<variant> extreme_variants() {
    std::vector<variant> v;
    for (double n : {1.0, 128.0, 1e4}) {
        peer::scene s;
        s.shininess = n;
        v.push_back({"shininess=" + peer::format_number(n), s});
    }
    for (double k : {1e-4, 1e-2, 1e2, 1e4, 1e6}) {
        peer::scene s;
        s.scale = k;
        v.push_back({"scale=" + peer::format_number(k), s});
    }
    peer::scene off;
    off.offset = glm::dvec3(1e6, 0, 0);
    v.push_back({"offset=1e6", off});
    return v;
}

void write_ppm(const std::string& path, const illum::image<illum::rgba8>& img) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        std::fprintf(stderr, "accuracy_report: cannot write %s\n", path.c_str());
        return;
    }
    std::fprintf(f, "P6\n%d %d\n255\n", img.width(), img.height());
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const illum::rgba8 p = img(x, y);
            const unsigned char rgb[3] = {p.r, p.g, p.b};
            std::fwrite(rgb, 1, 3, f);
        }
    std::fclose(f);
}

void print_stats(std::FILE* out, const peer::error_stats& e) {
    auto num = [&](const char* key, double x, bool comma = true) {
        if (x == x)
            std::fprintf(out, "\"%s\": %.9g%s", key, x, comma ? ", " : "");
        else
            std::fprintf(out, "\"%s\": null%s", key, comma ? ", " : "");
    };
    std::fprintf(out, "\"compared\": %zu, \"reference_only\": %zu, \"test_only\": %zu, ", e.compared,
                 e.reference_only, e.test_only);
    num("max_abs_8bit", e.max_abs_8bit);
    num("rmse_8bit", e.rmse_8bit);
    num("psnr_8bit", e.psnr_8bit);
    num("differing", e.differing);
    num("max_abs_hdr", e.max_abs_hdr);
    num("rmse_hdr", e.rmse_hdr);
    num("psnr_hdr", e.psnr_hdr, false);
}

} // namespace

int main(int argc, char** argv) {
    int width = 1920, height = 1080;
    bool quick = false;
    std::string dump;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--width") && i + 1 < argc) width = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--height") && i + 1 < argc) height = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--quick")) quick = true;
        else if (!std::strcmp(argv[i], "--dump") && i + 1 < argc) dump = argv[++i];
        else {
            std::fprintf(stderr, "usage: %s [--width W] [--height H] [--quick] [--dump DIR]\n", argv[0]);
            return 2;
        }
    }
    if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
        std::fprintf(stderr, "accuracy_report: width and height must be in [1, 4096]\n");
        return 2;
    }
    std::FILE* out = stdout;
    peer::systems systems(width, height);
    std::fprintf(out, "{\n\"width\": %d, \"height\": %d,\n\"renderers\": [", width, height);
    bool first_system = true;
    for (const auto& n : systems.descriptions()) {
        std::fprintf(out, "%s\"%s\"", first_system ? "" : ", ", n.c_str());
        first_system = false;
    }
    std::fprintf(out, "],\n\"records\": [\n");
    bool first = true;
    auto emit = [&](const std::string& variant_name, const peer::scene& s, const peer::tessellation& t,
                    const peer::config& c, const peer::error_stats& e, const char* region) {
        std::fprintf(out, "%s{\"system\": \"%s\", \"config\": \"%s\", \"interpolator\": \"%s\", \"precision\": \"%s\", "
                          "\"math\": \"%s\", \"tessellation\": \"%s\", \"lights\": \"%s\", \"variant\": \"%s\", "
                          "\"region\": \"%s\", ",
                     first ? "" : ",\n", c.system.c_str(), c.name.c_str(), c.interpolator.c_str(), c.precision.c_str(),
                     c.math.c_str(), t.name, peer::name(s.lights), variant_name.c_str(), region);
        print_stats(out, e);
        std::fprintf(out, "}");
        first = false;
        std::fflush(out);
    };

    // the main grid: every configuration x tessellation x light set
    const std::vector<peer::tessellation> tess = quick ? std::vector<peer::tessellation>{peer::tess_20k}
                                                       : std::vector<peer::tessellation>{peer::tess_2k, peer::tess_20k,
                                                                                         peer::tess_200k};
    for (auto lights : {peer::light_setup::dir1, peer::light_setup::point1, peer::light_setup::mix8}) {
        peer::scene s;
        s.lights = lights;
        illum::image<double> n_dot_l;
        const peer::frame ref = peer::reference(s, width, height, &n_dot_l);
        illum::image<std::uint8_t> grazing(width, height, 0);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) grazing(x, y) = std::abs(n_dot_l(x, y)) < 1e-3 ? 1 : 0;
        const bool dumping = !dump.empty() && lights == peer::light_setup::dir1;
        if (dumping) write_ppm(dump + "/reference.ppm", ref.ldr);
        for (const auto& t : tess)
            systems.for_each(s, t, [&](const peer::config& c, const peer::frame& f) {
                if (dumping && t.stacks == peer::tess_20k.stacks) write_ppm(dump + "/" + c.name + ".ppm", f.ldr);
                emit("base", s, t, c, peer::compare(ref, f), "all");
                if (lights == peer::light_setup::dir1)
                    emit("grazing", s, t, c, peer::compare(ref, f, &grazing), "|N.L|<1e-3");
            });
    }
    // extremes on the 20k sphere, one directional light
    for (const auto& v : extreme_variants()) {
        const peer::frame ref = peer::reference(v.scene, width, height);
        systems.for_each(v.scene, peer::tess_20k, [&](const peer::config& c, const peer::frame& f) {
            emit(v.name, v.scene, peer::tess_20k, c, peer::compare(ref, f), "all");
        });
    }
    std::fprintf(out, "\n]\n}\n");
    return 0;
}
