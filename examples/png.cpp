// The one translation unit that compiles stb_image_write for the examples.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include "png.hpp"

namespace examples {
void write_png(const std::filesystem::path& path, const illum::image<illum::rgba8>& img) {
    if (!stbi_write_png(path.string().c_str(), img.width(), img.height(), 4, img.data(), img.width() * 4))
        throw std::runtime_error("cannot write " + path.string());
}
} // namespace examples
