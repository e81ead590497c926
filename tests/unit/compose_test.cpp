#include "quadface/compose.hpp"
#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using quadface::ImageRGBA8;

namespace {

// Pixels in [x0,x1)x[y0,y1) that differ from `bg`.
int changed(const ImageRGBA8& image, int x0, int y0, int x1, int y1, quadface::Rgba bg) {
    int n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const auto* p = image.pixel(x, y);
            n += (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]) ? 1 : 0;
        }
    }
    return n;
}

} // namespace

TEST(Compose, TextExtentGrowsWithTextAndSize) {
    quadface::TextStyle small;
    small.size = 16;
    quadface::TextStyle big = small;
    big.size = 32;
    const auto a = quadface::text_extent("joy", small);
    const auto b = quadface::text_extent("joy joy", small);
    const auto c = quadface::text_extent("joy", big);
    EXPECT_GT(a[0], 0);
    EXPECT_GT(b[0], a[0]);
    EXPECT_GT(c[0], a[0]);
    EXPECT_GT(c[1], a[1]);
}

TEST(Compose, DrawTextMarksOnlyItsBox) {
    ImageRGBA8 image(200, 60, {0, 0, 0, 255});
    quadface::TextStyle style;
    style.size = 24;
    quadface::draw_text(image, 10, 10, "Anger", style);
    const auto extent = quadface::text_extent("Anger", style);
    EXPECT_GT(changed(image, 0, 0, 200, 60, {0, 0, 0, 255}), 50);
    // Nothing right of the text box (with a small margin for antialiasing).
    EXPECT_EQ(changed(image, 10 + extent[0] + 3, 0, 200, 60, {0, 0, 0, 255}), 0);
}

TEST(Compose, SheetSizeAndLabels) {
    const quadface::Rgba bg{32, 32, 36, 255};
    const int rows = 3;
    const int cols = 5;
    std::vector<ImageRGBA8> tiles(static_cast<std::size_t>(rows * cols),
                                  ImageRGBA8(40, 30, {200, 100, 50, 255}));
    quadface::SheetLayout layout;
    layout.pad = 10;
    layout.background = bg;
    const std::vector<std::string> row_labels{"neutral", "joy", "sadness"};
    const std::vector<std::string> col_labels{"0.25", "0.5", "0.75", "1", "1.25"};
    const ImageRGBA8 sheet = quadface::compose_sheet(tiles, rows, cols, row_labels, col_labels,
                                                     layout);
    const int label_w = quadface::text_extent("sadness", layout.label)[0];
    const int line_h = quadface::text_extent("Hgjy", layout.label)[1];
    const int left = 10 + label_w + 10;
    const int top = 10 + line_h + 5;
    EXPECT_EQ(sheet.width, left + 5 * 40 + 4 * 10 + 10);
    EXPECT_EQ(sheet.height, top + 3 * 30 + 2 * 10 + 10);
    // Row-label band and column-label band carry text; the corner above the row labels is empty.
    EXPECT_GT(changed(sheet, 0, top, left, sheet.height, bg), 40);
    EXPECT_GT(changed(sheet, left, 0, sheet.width, top, bg), 40);
    EXPECT_EQ(changed(sheet, 0, 0, left - 10, top - 2, bg), 0);
    // First tile sits at (left, top).
    const auto* p = sheet.pixel(left, top);
    EXPECT_EQ(p[0], 200);
    EXPECT_EQ(sheet.pixel(left - 1, top)[0], bg[0]);
    if (const char* dump = std::getenv("QUADFACE_DUMP_DIR")) {
        quadface::write_image(std::string(dump) + "/compose_sheet.png", sheet);
    }
}

TEST(Compose, SheetRejectsMismatches) {
    std::vector<ImageRGBA8> tiles(4, ImageRGBA8(8, 8));
    EXPECT_THROW(quadface::compose_sheet(tiles, 2, 3, {}, {}), quadface::Error);
    EXPECT_THROW(quadface::compose_sheet(tiles, 2, 2, {"a"}, {}), quadface::Error);
    tiles[3] = ImageRGBA8(9, 8);
    EXPECT_THROW(quadface::compose_sheet(tiles, 2, 2, {}, {}), quadface::Error);
    quadface::TextStyle style;
    style.font = "/nonexistent/font.ttf";
    try {
        quadface::text_extent("x", style);
        FAIL();
    } catch (const quadface::Error& e) {
        EXPECT_NE(std::string(e.what()).find("fonts-dejavu-core"), std::string::npos);
    }
}

TEST(Compose, TileImagesFillsRowsAndPadsTheLast) {
    std::vector<ImageRGBA8> tiles;
    for (int i = 0; i < 5; ++i) {
        tiles.emplace_back(4, 3, quadface::Rgba{static_cast<std::uint8_t>(i * 10), 0, 0, 255});
    }
    const ImageRGBA8 out = quadface::tile_images(tiles, 2, {9, 9, 9, 255});
    EXPECT_EQ(out.width, 8);
    EXPECT_EQ(out.height, 9);
    EXPECT_EQ(out.pixel(4, 3)[0], 30); // tile 3: row 1, column 1
    EXPECT_EQ(out.pixel(0, 6)[0], 40); // tile 4
    EXPECT_EQ(out.pixel(5, 7)[0], 9);  // empty slot
}

TEST(Compose, BlitClipsAndCropCutsExactPixels) {
    ImageRGBA8 src(4, 3);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 4; ++x) {
            src.pixel(x, y)[0] = static_cast<std::uint8_t>(10 * x + y);
            src.pixel(x, y)[3] = 255;
        }
    }
    ImageRGBA8 dst(5, 5, {1, 2, 3, 4});
    quadface::blit(dst, src, 3, -1); // only src columns 0-1 and rows 1-2 land, at (3..4, 0..1)
    EXPECT_EQ(dst.pixel(3, 0)[0], 1);  // src (0, 1)
    EXPECT_EQ(dst.pixel(4, 1)[0], 12); // src (1, 2)
    EXPECT_EQ(dst.pixel(2, 0)[0], 1);  // untouched: the background
    EXPECT_EQ(dst.pixel(2, 0)[3], 4);
    EXPECT_EQ(dst.pixel(3, 2)[3], 4);
    quadface::blit(dst, src, 9, 9); // entirely outside: nothing happens
    EXPECT_EQ(dst.pixel(4, 4)[0], 1);

    const ImageRGBA8 cut = quadface::crop(src, 1, 1, 2, 2);
    ASSERT_EQ(cut.width, 2);
    ASSERT_EQ(cut.height, 2);
    EXPECT_EQ(cut.pixel(0, 0)[0], 11);
    EXPECT_EQ(cut.pixel(1, 1)[0], 22);
    EXPECT_THROW((void)quadface::crop(src, 3, 0, 2, 1), quadface::Error);
}
