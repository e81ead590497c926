#include "support/scratch.hpp"
#include "quadface/error.hpp"
#include "quadface/image_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;
using quadface::Error;
using quadface::ErrorKind;
using quadface::ImageRGBA8;

namespace {

using quadface::testing::fresh_dir;

ImageRGBA8 gradient(int w, int h) {
    ImageRGBA8 image(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            auto* p = image.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(x * 255 / std::max(1, w - 1));
            p[1] = static_cast<std::uint8_t>(y * 255 / std::max(1, h - 1));
            p[2] = 77;
            p[3] = 255;
        }
    }
    return image;
}

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        out.push_back(e.path().filename());
    }
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

TEST(ImageIo, PngRoundTripIsExact) {
    const auto dir = fresh_dir("png");
    const ImageRGBA8 image = gradient(37, 21);
    quadface::write_image(dir / "a.png", image);
    const ImageRGBA8 back = quadface::read_image(dir / "a.png");
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 21);
    EXPECT_EQ(back.pixels, image.pixels);
    EXPECT_EQ(files_in(dir), std::vector<fs::path>{"a.png"}); // no temp file left
    fs::remove_all(dir);
}

// Pixels are held premultiplied by alpha (OpenImageIO's convention, which read_image keeps); a PNG
// stores straight alpha, so the writer divides alpha out and the reader multiplies it back. A
// translucent pixel (the head overlay's text shadows) must come back as it was, not darkened.
TEST(ImageIo, TranslucentPngReadsBackAsWritten) {
    const auto dir = fresh_dir("png_alpha");
    ImageRGBA8 image(5, 2);
    const std::uint8_t alphas[5] = {255, 200, 118, 30, 0};
    for (int x = 0; x < 5; ++x) {
        const std::uint8_t a = alphas[x];
        for (int y = 0; y < 2; ++y) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = a;
            p[1] = static_cast<std::uint8_t>(a / 2);
            p[2] = static_cast<std::uint8_t>(a / 7);
            p[3] = a;
        }
    }
    quadface::write_image(dir / "t.png", image);
    const ImageRGBA8 back = quadface::read_image(dir / "t.png");
    ASSERT_EQ(back.pixels.size(), image.pixels.size());
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        EXPECT_NEAR(back.pixels[i], image.pixels[i], 2) << "byte " << i;
    }
    fs::remove_all(dir);
}

TEST(ImageIo, OtherFormatsByExtension) {
    const auto dir = fresh_dir("formats");
    const ImageRGBA8 image = gradient(16, 8);
    for (const char* name : {"a.tif", "a.exr", "a.jpg", "a.TIFF"}) {
        quadface::write_image(dir / name, image);
        const ImageRGBA8 back = quadface::read_image(dir / name);
        ASSERT_EQ(back.width, 16) << name;
        // EXR stores linear light and reads back linear, so compare only lossless 8-bit TIFF.
        if (std::string(name) == "a.tif") {
            EXPECT_EQ(back.pixels, image.pixels);
        }
    }
    EXPECT_EQ(files_in(dir).size(), 4u);
    fs::remove_all(dir);
}

TEST(ImageIo, BadExtensionAndUnwritableDirectory) {
    const auto dir = fresh_dir("bad");
    const ImageRGBA8 image = gradient(4, 4);
    try {
        quadface::write_image(dir / "a.gifx", image);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_NE(std::string(e.what()).find("a.gifx"), std::string::npos);
    }
    try {
        // A missing folder is made (issue 13); a regular file in the way cannot be.
        std::ofstream(dir / "in-the-way") << "x";
        quadface::write_image(dir / "in-the-way" / "a.png", image);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Output);
    }
    ImageRGBA8 broken = image;
    broken.pixels.pop_back();
    EXPECT_THROW(quadface::write_image(dir / "b.png", broken), Error);
    fs::remove(dir / "in-the-way");
    EXPECT_TRUE(files_in(dir).empty());
    fs::remove_all(dir);
}

TEST(ImageWritePool, WritesEverySubmittedImage) {
    const auto dir = fresh_dir("pool");
    quadface::ImageWritePool pool(2, 3);
    for (int i = 0; i < 12; ++i) {
        pool.submit(dir / ("f" + std::to_string(i) + ".png"), gradient(64 + i, 32));
    }
    pool.finish();
    EXPECT_EQ(pool.written(), 12u);
    const auto files = files_in(dir);
    ASSERT_EQ(files.size(), 12u);
    EXPECT_EQ(quadface::read_image(dir / "f11.png").width, 75);
    fs::remove_all(dir);
}

TEST(ImageWritePool, FirstErrorReachesTheCaller) {
    const auto dir = fresh_dir("poolerr");
    quadface::ImageWritePool pool(1, 2);
    pool.submit(dir / "ok.png", gradient(8, 8));
    std::ofstream(dir / "a-file") << "x"; // a missing folder would be made (issue 13)
    pool.submit(dir / "a-file" / "bad.png", gradient(8, 8));
    bool thrown = false;
    try {
        for (int i = 0; i < 50; ++i) {
            pool.submit(dir / ("later" + std::to_string(i) + ".png"), gradient(8, 8));
        }
        pool.finish();
    } catch (const Error& e) {
        thrown = true;
        EXPECT_EQ(e.kind(), ErrorKind::Output);
        EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
    }
    EXPECT_TRUE(thrown);
    pool.cancel();
    for (const auto& f : files_in(dir)) {
        EXPECT_EQ(f.string().find(".tmp"), std::string::npos) << f;
    }
    fs::remove_all(dir);
}
