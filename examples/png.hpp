// PNG output for the examples (stb_image_write), and side-by-side panel composition.
#pragma once

#include <illum/image.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace examples {

/// Writes an RGBA8 image as PNG; throws std::runtime_error on failure.
void write_png(const std::filesystem::path& path, const illum::image<illum::rgba8>& img);

/// Places panels left to right with a `gap`-pixel dark border, all panels the same height.
inline illum::image<illum::rgba8> side_by_side(const std::vector<illum::image<illum::rgba8>>& panels, int gap = 4) {
    int width = gap, height = 0;
    for (const auto& p : panels) {
        width += p.width() + gap;
        height = std::max(height, p.height());
    }
    illum::image<illum::rgba8> out(width, height + 2 * gap, illum::rgba8{24, 24, 24, 255});
    int x0 = gap;
    for (const auto& p : panels) {
        for (int y = 0; y < p.height(); ++y)
            for (int x = 0; x < p.width(); ++x) out(x0 + x, gap + y) = p(x, y);
        x0 += p.width() + gap;
    }
    return out;
}

/// Stacks rows of panels (each row made by side_by_side) top to bottom.
inline illum::image<illum::rgba8> stacked(const std::vector<illum::image<illum::rgba8>>& rows) {
    int width = 0, height = 0;
    for (const auto& r : rows) {
        width = std::max(width, r.width());
        height += r.height();
    }
    illum::image<illum::rgba8> out(width, height, illum::rgba8{24, 24, 24, 255});
    int y0 = 0;
    for (const auto& r : rows) {
        for (int y = 0; y < r.height(); ++y)
            for (int x = 0; x < r.width(); ++x) out(x, y0 + y) = r(x, y);
        y0 += r.height();
    }
    return out;
}

} // namespace examples
