// Render targets: image<C> (owning) and image_view<C> (non-owning, strided) so users can
// render into their own buffers.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "color.hpp"
#include "error.hpp"

namespace illum {

/// A non-owning width x height view of pixels of type P; `stride` is in pixels between the
/// starts of consecutive rows (>= width). Row 0 is the top row (y grows downwards).
template <class P>
class image_view {
public:
    using pixel_type = P;

    constexpr image_view() = default;
    constexpr image_view(P* data, int width, int height, std::ptrdiff_t stride)
        : data_(data), width_(width), height_(height), stride_(stride) {
        detail::require(width >= 0 && height >= 0, "image_view", "width and height must be >= 0");
        detail::require(stride >= width, "image_view", "stride must be >= width");
        // the last pixel's offset (height - 1) * stride + width - 1, in bytes, must be a ptrdiff_t
        constexpr std::ptrdiff_t limit = PTRDIFF_MAX / std::ptrdiff_t(sizeof(P));
        detail::require(height <= 1 || stride <= (limit - width) / (height - 1), "image_view",
                        "the rows' extent (height - 1) * stride + width overflows the address range");
        detail::require(data != nullptr || width == 0 || height == 0, "image_view", "null data for a non-empty view");
    }
    constexpr image_view(P* data, int width, int height) : image_view(data, width, height, width) {}

    constexpr int width() const noexcept { return width_; }
    constexpr int height() const noexcept { return height_; }
    constexpr std::ptrdiff_t stride() const noexcept { return stride_; }
    constexpr bool empty() const noexcept { return width_ == 0 || height_ == 0; }
    constexpr P* row(int y) const noexcept { return data_ + std::ptrdiff_t(y) * stride_; }
    constexpr P& operator()(int x, int y) const noexcept {
        assert(x >= 0 && x < width_ && y >= 0 && y < height_);
        return row(y)[x];
    }
    constexpr P& at(int x, int y) const {
        detail::require(x >= 0 && x < width_ && y >= 0 && y < height_, "image_view::at", "pixel out of range");
        return row(y)[x];
    }
    /// Sets every pixel to `value`.
    constexpr void fill(const P& value) const noexcept {
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) row(y)[x] = value;
    }
    template <class F>
    constexpr void for_each(F&& f) const {
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) f(row(y)[x]);
    }

private:
    P* data_ = nullptr;
    int width_ = 0, height_ = 0;
    std::ptrdiff_t stride_ = 0;
};

namespace detail {
/// Storage aligned to a cache line (64 bytes). An image's rows then start on cache lines
/// whenever a row is a whole number of lines (1920 rgb_f or rgba8 pixels are): a tiled
/// clearing draw's streaming stores write whole lines, where a row start in mid-line leaves
/// partial lines at every tile edge (a Gouraud 20k frame 1.14-1.24x slower in an A/B,
/// docs/speed.md).
template <class T>
struct cache_line_allocator {
    using value_type = T;
    static constexpr std::size_t alignment = 64;
    cache_line_allocator() = default;
    template <class U>
    constexpr cache_line_allocator(const cache_line_allocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(alignment)));
    }
    void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(alignment)); }
    friend constexpr bool operator==(const cache_line_allocator&, const cache_line_allocator&) noexcept { return true; }
};
} // namespace detail

/// An owning, contiguous image of pixels P, initialised to `init`; its pixels start on a
/// 64-byte boundary (a cache line).
template <class P>
class image {
public:
    using pixel_type = P;

    image() = default;
    image(int width, int height, const P& init = P{}) : width_(width), height_(height) {
        detail::require(width >= 0 && height >= 0, "image", "width and height must be >= 0");
        detail::require(std::size_t(width) * std::size_t(height) <= (std::size_t(1) << 31), "image",
                        "at most 2^31 pixels");
        pixels_.assign(std::size_t(width) * std::size_t(height), init);
    }

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    P* data() noexcept { return pixels_.data(); }
    const P* data() const noexcept { return pixels_.data(); }
    P& operator()(int x, int y) noexcept { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    const P& operator()(int x, int y) const noexcept { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    image_view<P> view() noexcept { return {pixels_.data(), width_, height_, width_}; }
    image_view<const P> view() const noexcept { return {pixels_.data(), width_, height_, width_}; }
    operator image_view<P>() noexcept { return view(); }

private:
    int width_ = 0, height_ = 0;
    std::vector<P, detail::cache_line_allocator<P>> pixels_;
};

/// 8-bit RGBA pixel, as glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE) returns.
struct rgba8 {
    std::uint8_t r, g, b, a;
    friend constexpr bool operator==(const rgba8&, const rgba8&) = default;
};
static_assert(sizeof(rgba8) == 4);

/// One colour as 8-bit RGBA (to_unorm8 on each channel: saturate to [0, 1], round to
/// nearest, NaN -> 0). Gray is replicated, RGB gets alpha 255, spectra take their first
/// three bands; alpha comes from the colour's alpha channel where it has one.
template <class T, std::size_t N, alpha_channel A>
constexpr rgba8 encode_rgba8(const basic_color<T, N, A>& c) noexcept {
    rgba8 p{};
    if constexpr (N == 1) {
        p.r = p.g = p.b = to_unorm8(c[0]);
        p.a = 255;
    } else if constexpr (N == 2) {
        p.r = p.g = p.b = to_unorm8(c[0]);
        p.a = A == alpha_channel::last ? to_unorm8(c[1]) : 255;
    } else {
        p.r = to_unorm8(c[0]);
        p.g = to_unorm8(c[1]);
        p.b = to_unorm8(c[2]);
        p.a = (A == alpha_channel::last && N == 4) ? to_unorm8(c[3]) : 255;
    }
    return p;
}

/// Converts a float colour image to 8-bit RGBA, pixel by pixel with encode_rgba8.
template <class T, std::size_t N, alpha_channel A>
image<rgba8> to_rgba8(image_view<const basic_color<T, N, A>> src) {
    image<rgba8> out(src.width(), src.height());
    for (int y = 0; y < src.height(); ++y)
        for (int x = 0; x < src.width(); ++x) out(x, y) = encode_rgba8(src(x, y));
    return out;
}

template <class T, std::size_t N, alpha_channel A>
image<rgba8> to_rgba8(const image<basic_color<T, N, A>>& src) {
    return to_rgba8(src.view());
}

} // namespace illum
