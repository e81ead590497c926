// The edge antialiasing filter's CPU twin (render/edge_aa.hpp; the GPU pass is checked against
// it in tests/gpu/edge_aa_test.cpp): it leaves flat and low-contrast pixels exactly alone,
// softens a hard stair-stepped edge only on the edge, and never mixes two tiles.
#include "render/edge_aa.hpp"

#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace qr = quadface::render;

namespace {

constexpr std::uint32_t grey(std::uint32_t v) {
    return v | (v << 8) | (v << 16) | (255u << 24);
}

std::uint32_t channel(std::uint32_t w) {
    return w & 255u;
}

// A white half-plane below the line y = slope * x + offset on black, point-sampled at pixel
// centres: the stair steps a single-sampled raster draws.
std::vector<std::uint32_t> stepped_edge(std::uint32_t w, std::uint32_t h, double slope,
                                        double offset) {
    std::vector<std::uint32_t> img(std::size_t{w} * h);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
            img[std::size_t{y} * w + x] =
                (y + 0.5 > slope * (x + 0.5) + offset) ? grey(255) : grey(0);
    return img;
}

} // namespace

TEST(EdgeAa, FlatAndLowContrastPixelsAreLeftExactlyAlone) {
    const qr::EdgeAaParams p{32, 16, 32, 16};
    std::vector<std::uint32_t> img(32 * 16);
    for (std::size_t i = 0; i < img.size(); ++i)
        img[i] = grey(120 + static_cast<std::uint32_t>(i % 3)) ^
                 static_cast<std::uint32_t>((i % 7) << 8);
    std::vector<std::uint32_t> out(img.size());
    qr::edge_aa_cpu(img, p, out);
    EXPECT_EQ(out, img);
}

TEST(EdgeAa, AShallowSteppedEdgeGetsCoverageLikeValuesOnlyAlongIt) {
    const std::uint32_t w = 64, h = 32;
    const double slope = 0.125, offset = 10.0; // one step every 8 pixels
    const auto img = stepped_edge(w, h, slope, offset);
    std::vector<std::uint32_t> out(img.size());
    qr::edge_aa_cpu(img, {w, h, w, h}, out);
    int softened = 0;
    double err_before = 0.0, err_after = 0.0;
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::size_t i = std::size_t{y} * w + x;
            const double line = slope * (x + 0.5) + offset;
            if (std::fabs(y + 0.5 - line) > 1.5) {
                EXPECT_EQ(out[i], img[i]) << x << "," << y; // away from the edge: unchanged
                continue;
            }
            // The exact coverage of the pixel's row span below the line, as 4x MSAA approximates.
            const double cover = std::clamp(y + 1.0 - line, 0.0, 1.0) * 255.0;
            err_before += std::fabs(double(channel(img[i])) - cover);
            err_after += std::fabs(double(channel(out[i])) - cover);
            softened += channel(out[i]) != channel(img[i]) ? 1 : 0;
        }
    EXPECT_GT(softened, static_cast<int>(w) / 2); // about every column's edge pixel
    EXPECT_LT(err_after, 0.6 * err_before);       // much nearer the true coverage
}

TEST(EdgeAa, NeverMixesTwoTiles) {
    // Two 16-pixel tiles side by side: white and black meet at x = 16, a hard edge the filter
    // would soften inside one tile; across tiles it must stay exactly as drawn.
    const std::uint32_t w = 32, h = 8;
    std::vector<std::uint32_t> img(std::size_t{w} * h);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
            img[std::size_t{y} * w + x] = x < 16 ? grey(255) : grey(0);
    std::vector<std::uint32_t> out(img.size());
    qr::edge_aa_cpu(img, {w, h, 16, 8}, out);
    EXPECT_EQ(out, img);
    // The same image as one tile: the edge is softened (the check above can fail).
    qr::edge_aa_cpu(img, {w, h, w, h}, out);
    EXPECT_NE(out, img);
}

TEST(EdgeAa, BadSizesAreAUsageError) {
    std::vector<std::uint32_t> img(16), out(15);
    EXPECT_THROW(qr::edge_aa_cpu(img, {4, 4, 4, 4}, out), quadface::Error);
    out.resize(16);
    EXPECT_THROW(qr::edge_aa_cpu(img, {4, 4, 0, 4}, out), quadface::Error);
}
