// Labels are drawn by FreeType directly so that sheets do not load OpenImageIO (issue 16); they
// must keep the pixels OpenImageIO's render_text drew before. Each case draws the same text both
// ways over the same picture and compares every byte.
#include "io/oiio_module.hpp"
#include "io/text_raster.hpp"

#include "quadface/compose.hpp"

#include <gtest/gtest.h>

namespace qd = quadface::detail;
using quadface::ImageRGBA8;

namespace {

/// A background with structure, so that a wrong blend or offset cannot hide in a flat colour.
ImageRGBA8 gradient(int w, int h) {
    ImageRGBA8 image(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(x * 255 / w);
            p[1] = static_cast<std::uint8_t>(y * 255 / h);
            p[2] = static_cast<std::uint8_t>((x + y) % 256);
            p[3] = static_cast<std::uint8_t>(128 + (x % 128));
        }
    }
    return image;
}

qd::TextRequest request(std::string text, int size, qd::TextAnchorX ax, qd::TextAnchorY ay,
                        int shadow, float alpha) {
    qd::TextRequest r;
    r.text = std::move(text);
    r.font = quadface::default_font_path;
    r.size = size;
    r.colour[0] = 235 / 255.0f;
    r.colour[1] = 0.3f;
    r.colour[2] = 1.0f;
    r.colour[3] = alpha;
    r.anchor_x = ax;
    r.anchor_y = ay;
    r.shadow = shadow;
    return r;
}

int differing_bytes(const ImageRGBA8& a, const ImageRGBA8& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        n += a.pixels[i] != b.pixels[i] ? 1 : 0;
    }
    return n;
}

} // namespace

TEST(TextRaster, DrawsWhatOpenImageIODrew) {
    struct Case {
        qd::TextRequest request;
        int x, y;
    };
    const Case cases[] = {
        {request("Anger", 20, qd::TextAnchorX::Left, qd::TextAnchorY::Top, 0, 1.0f), 10, 10},
        {request("smile 1.25", 28, qd::TextAnchorX::Centre, qd::TextAnchorY::Top, 0, 1.0f), 150,
         40},
        {request("sadness", 16, qd::TextAnchorX::Right, qd::TextAnchorY::Top, 0, 0.6f), 290, 5},
        {request("3.12", 11, qd::TextAnchorX::Left, qd::TextAnchorY::Baseline, 1, 1.0f), 40, 80},
        {request("joy", 18, qd::TextAnchorX::Left, qd::TextAnchorY::Baseline, 0, 0.8f), 200, 70},
        {request("fear", 18, qd::TextAnchorX::Left, qd::TextAnchorY::Baseline, 2, 1.0f), 200, 70},
        {request("a\nfear", 18, qd::TextAnchorX::Left, qd::TextAnchorY::Top, 0, 1.0f), 100, 20},
        // Partly outside the picture on the left and at the bottom: clipped the same way.
        {request("Disgust", 24, qd::TextAnchorX::Left, qd::TextAnchorY::Top, 0, 1.0f), -12, 100},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.request.text);
        ImageRGBA8 ours = gradient(300, 120);
        ImageRGBA8 theirs = ours;
        ASSERT_EQ(qd::freetype_render_text(ours, c.x, c.y, c.request), "");
        ASSERT_EQ(qd::oiio().render_text(theirs, c.x, c.y, c.request), "");
        EXPECT_NE(differing_bytes(ours, gradient(300, 120)), 0) << "nothing was drawn";
        EXPECT_EQ(differing_bytes(ours, theirs), 0);

        int w = 0, h = 0, ow = 0, oh = 0;
        ASSERT_EQ(qd::freetype_text_size(c.request, w, h), "");
        ASSERT_EQ(qd::oiio().text_size(c.request, ow, oh), "");
        EXPECT_EQ(w, ow);
        EXPECT_EQ(h, oh);
    }
}

// OpenImageIO 2.4's UTF-8 decoder starts each byte's code point afresh, so it drew "é" (C3 A9) as
// ')' (A9 & 0x3F); here it is the accented letter. The sheets' own labels are ASCII.
TEST(TextRaster, DecodesUtf8) {
    const auto drawn = [](const std::string& text) {
        ImageRGBA8 image(60, 40);
        const auto r = request(text, 24, qd::TextAnchorX::Left, qd::TextAnchorY::Top, 0, 1.0f);
        EXPECT_EQ(qd::freetype_render_text(image, 5, 5, r), "");
        return image;
    };
    const ImageRGBA8 accented = drawn("\xC3\xA9");
    EXPECT_NE(differing_bytes(accented, drawn(")")), 0);
    EXPECT_NE(differing_bytes(accented, drawn("e")), 0);
    EXPECT_NE(differing_bytes(accented, ImageRGBA8(60, 40)), 0);
}

TEST(TextRaster, AMissingFontIsAMessage) {
    qd::TextRequest r = request("x", 12, qd::TextAnchorX::Left, qd::TextAnchorY::Top, 0, 1.0f);
    r.font = "/nonexistent/font.ttf";
    ImageRGBA8 image(20, 20);
    const ImageRGBA8 before = image;
    EXPECT_NE(qd::freetype_render_text(image, 0, 0, r), "");
    EXPECT_EQ(differing_bytes(image, before), 0);
    int w = 0, h = 0;
    EXPECT_NE(qd::freetype_text_size(r, w, h), "");
}
