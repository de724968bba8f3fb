// Tests of image.hpp: image_view strides and bounds, fill, for_each, image ownership, at()
// errors, and the 8-bit RGBA conversion.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <illum/image.hpp>

using namespace illum;

TEST_CASE("image_view addresses rows by stride and leaves the padding alone", "[image][view]") {
    // 4 x 3 pixels in rows of 6: columns 4 and 5 are padding.
    std::vector<int> buffer(18, -1);
    const image_view<int> view(buffer.data(), 4, 3, 6);
    CHECK(view.width() == 4);
    CHECK(view.height() == 3);
    CHECK(view.stride() == 6);
    CHECK_FALSE(view.empty());
    view(3, 2) = 7;
    CHECK(buffer[2 * 6 + 3] == 7);
    CHECK(view.row(1) == buffer.data() + 6);
    view.fill(5);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 6; ++x) {
            INFO("x " << x << " y " << y);
            CHECK(buffer[std::size_t(y * 6 + x)] == (x < 4 ? 5 : -1));
        }
    int visited = 0;
    view.for_each([&](int& p) {
        p += visited;
        ++visited;
    });
    CHECK(visited == 12);
    CHECK(buffer[6 + 0] == 5 + 4); // row 1 starts after the 4 pixels of row 0
    CHECK(buffer[4] == -1);
    // The default stride is the width.
    const image_view<int> packed(buffer.data(), 3, 2);
    CHECK(packed.stride() == 3);
    CHECK(&packed(0, 1) == buffer.data() + 3);
}

TEST_CASE("image_view: invalid geometry and out-of-range at() throw", "[image][view][errors]") {
    std::vector<float> buffer(12);
    auto message_of = [](auto&& f) -> std::string {
        try {
            f();
        } catch (const invalid_parameter& e) {
            return e.what();
        }
        return "no exception";
    };
    CHECK_THAT(message_of([&] { image_view<float>(buffer.data(), -1, 2); }), Catch::Contains("width and height"));
    CHECK_THAT(message_of([&] { image_view<float>(buffer.data(), 2, -3); }), Catch::Contains("width and height"));
    CHECK_THAT(message_of([&] { image_view<float>(buffer.data(), 4, 2, 3); }), Catch::Contains("stride"));
    CHECK_THAT(message_of([&] { image_view<float>(nullptr, 4, 2); }), Catch::Contains("null data"));
    CHECK_NOTHROW(image_view<float>(nullptr, 0, 5));
    // a stride whose rows' extent overflows ptrdiff_t (row(y) would overflow computing it)
    const std::ptrdiff_t limit = PTRDIFF_MAX / std::ptrdiff_t(sizeof(float));
    CHECK_THAT(message_of([&] { image_view<float>(buffer.data(), 1, 3, PTRDIFF_MAX); }), Catch::Contains("extent"));
    CHECK_THAT(message_of([&] { image_view<float>(buffer.data(), 1, 3, (limit - 1) / 2 + 1); }), Catch::Contains("extent"));
    CHECK_NOTHROW(image_view<float>(buffer.data(), 1, 3, (limit - 1) / 2)); // the last offset is exactly limit - 1
    CHECK_NOTHROW(image_view<float>(buffer.data(), 1, 1, PTRDIFF_MAX)); // one row: the stride is never applied
    CHECK(image_view<float>(nullptr, 0, 5).empty());
    const image_view<float> view(buffer.data(), 4, 3);
    CHECK_NOTHROW(view.at(3, 2));
    for (const auto& [x, y] : {std::pair{-1, 0}, std::pair{4, 0}, std::pair{0, -1}, std::pair{0, 3}, std::pair{100000, 100000}}) {
        INFO("at(" << x << ", " << y << ")");
        CHECK_THAT(message_of([&, x = x, y = y] { (void)view.at(x, y); }), Catch::Contains("image_view::at") && Catch::Contains("out of range"));
    }
    view.at(1, 2) = 3.5f;
    CHECK(buffer[9] == 3.5f);
}

TEST_CASE("image owns contiguous pixels initialised to a value", "[image]") {
    image<rgb_f> img(5, 4, rgb_f::gray_level(0.25f));
    CHECK(img.width() == 5);
    CHECK(img.height() == 4);
    CHECK(img(4, 3) == rgb_f::gray_level(0.25f));
    img(2, 1) = rgb_f{{1, 0, 0}};
    CHECK(img.data()[1 * 5 + 2] == rgb_f{{1, 0, 0}});
    const image_view<rgb_f> v = img;
    CHECK(v.stride() == 5);
    CHECK(v(2, 1)[0] == 1.f);
    const image<rgb_f>& constant = img;
    CHECK(constant.view()(2, 1)[0] == 1.f);
    CHECK(image<float>().width() == 0);
    CHECK_THROWS_WITH(image<float>(-2, 3), Catch::Contains("width and height"));
    CHECK_THROWS_WITH(image<std::uint8_t>(1 << 16, (1 << 15) + 1), Catch::Contains("at most 2^31 pixels"));
}

TEST_CASE("image pixels start on a 64-byte boundary (cache line), copies too", "[image]") {
    for (int w : {1, 3, 17, 1920})
        for (int h : {1, 2, 7}) {
            image<rgb_f> a(w, h);
            image<rgba8> b(w, h);
            image<float> c(w, h);
            image<std::uint8_t> d(w, h);
            CHECK(reinterpret_cast<std::uintptr_t>(a.data()) % 64 == 0);
            CHECK(reinterpret_cast<std::uintptr_t>(b.data()) % 64 == 0);
            CHECK(reinterpret_cast<std::uintptr_t>(c.data()) % 64 == 0);
            CHECK(reinterpret_cast<std::uintptr_t>(d.data()) % 64 == 0);
            const image<rgb_f> copy = a;
            CHECK(reinterpret_cast<std::uintptr_t>(copy.data()) % 64 == 0);
        }
}

TEST_CASE("encode_rgba8 saturates, rounds to nearest and maps NaN to 0, as to_unorm8", "[image][rgba8]") {
    CHECK(encode_rgba8(rgb_f{{0.0f, 1.0f, 0.5f}}) == rgba8{0, 255, 128, 255});
    CHECK(encode_rgba8(rgb_f{{std::nanf(""), -2.0f, 7.0f}}) == rgba8{0, 0, 255, 255});
    CHECK(encode_rgba8(rgb_f{{1.51f / 255.0f, 1.49f / 255.0f, 254.6f / 255.0f}}) == rgba8{2, 1, 255, 255});
    CHECK(encode_rgba8(rgba_f{{0.2f, 0.4f, 0.6f, 0.8f}}) == rgba8{51, 102, 153, 204});
    CHECK(encode_rgba8(gray_f{{0.2f}}) == rgba8{51, 51, 51, 255});
    CHECK(encode_rgba8(basic_color<float, 2, alpha_channel::last>{{0.2f, 0.6f}}) == rgba8{51, 51, 51, 153});
    CHECK(encode_rgba8(spectrum<float, 8>::gray_level(1.0f)) == rgba8{255, 255, 255, 255});
    CHECK(encode_rgba8(rgb<double>{{0.2, 0.4, 0.6}}) == rgba8{51, 102, 153, 255});
}

TEST_CASE("to_rgba8: round to nearest, saturate; gray replicated, RGB opaque, spectra take 3 bands", "[image][rgba8]") {
    image<gray_f> g(2, 1);
    g(0, 0) = gray_f{{0.5f}};
    g(1, 0) = gray_f{{2.f}};
    const image<rgba8> g8 = to_rgba8(g);
    CHECK(g8(0, 0) == rgba8{128, 128, 128, 255});
    CHECK(g8(1, 0) == rgba8{255, 255, 255, 255});

    image<rgb_f> c(1, 1, rgb_f{{-1.f, 0.2f, 1.f}});
    CHECK(to_rgba8(c)(0, 0) == rgba8{0, 51, 255, 255});

    image<rgba_f> a(1, 1, rgba_f{{0.f, 1.f, 0.5f / 255.f * 0.99f, 0.25f}});
    CHECK(to_rgba8(a)(0, 0) == rgba8{0, 255, 0, 64}); // 0.25 * 255 = 63.75 -> 64

    image<spectrum<float, 8>> s(1, 1, spectrum<float, 8>::splat(0.f));
    s(0, 0)[0] = 1.f;
    s(0, 0)[2] = 0.6f;
    s(0, 0)[7] = 1.f;
    CHECK(to_rgba8(s)(0, 0) == rgba8{255, 0, 153, 255});

    image<basic_color<double, 2, alpha_channel::last>> ga(1, 1, basic_color<double, 2, alpha_channel::last>{{0.2, 0.6}});
    CHECK(to_rgba8(ga)(0, 0) == rgba8{51, 51, 51, 153});

    // A strided view converts only its own pixels.
    std::vector<gray_f> padded{gray_f{{1.f}}, gray_f{{0.f}}, gray_f{{9.f}}, gray_f{{0.f}}, gray_f{{1.f}}, gray_f{{9.f}}};
    const image<rgba8> p8 = to_rgba8(image_view<const gray_f>(padded.data(), 2, 2, 3));
    CHECK(p8.width() == 2);
    CHECK(p8(0, 0).r == 255);
    CHECK(p8(1, 1).r == 255);
    CHECK(p8(1, 0).r == 0);
    CHECK(p8(0, 1).r == 0);
}
