// The default MakeHuman head (imported into the build tree at build time): a neutral render
// matches the stored golden image, and a mouth expression changes the mouth and not the forehead.
#include "gpu_support.hpp"

#include "quadface/image_io.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace qf = quadface;

namespace {

constexpr int size = 192;
const std::filesystem::path golden =
    std::filesystem::path(QUADFACE_SOURCE_DIR) / "tests/golden/makehuman_neutral_192.png";

int differing(const qf::ImageRGBA8& a, const qf::ImageRGBA8& b, int y0, int y1, int tol) {
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 4; ++c)
                if (std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c])) > tol) {
                    ++count;
                    break;
                }
    return count;
}

// A mouth-only table: the mouth corners move out and up (face units); every other region is the
// identity.
qf::Fdt mouth_fdt() {
    qf::Fdt fdt = qf::Fdt::neutral();
    fdt.expression = "mouth test";
    fdt.map(qf::Region::MouthCornerLeft).a[5] = 0.05;
    fdt.map(qf::Region::MouthCornerLeft).b[5] = 0.07;
    fdt.map(qf::Region::MouthCornerRight).a[5] = -0.05;
    fdt.map(qf::Region::MouthCornerRight).b[5] = 0.07;
    return fdt;
}

// The golden image is 4x MSAA (issue 16 made the edge filter the default; the golden stays the
// multisampled picture, which other drivers' rasterisation rules reproduce best).
qf::RendererOptions msaa_options() {
    qf::RendererOptions o;
    o.samples = 4;
    o.edge_aa = false;
    return o;
}

} // namespace

TEST(HeadRender, NeutralMakeHumanMatchesTheGoldenImage) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, msaa_options());
    const std::vector<qf::HeadInstance> heads(1);
    const auto image = r->render(heads, {size, size, 1});
    EXPECT_EQ(r->validation_messages(), 0u);
    if (const char* update = std::getenv("QUADFACE_UPDATE_GOLDEN"); update && *update == '1') {
        qf::write_image(golden, image);
        GTEST_SKIP() << "wrote " << golden;
    }
    const auto expected = qf::read_image(golden);
    ASSERT_EQ(expected.width, size);
    ASSERT_EQ(expected.height, size);
    // Filament-style tolerance (reference/style.md §2.9): at most 0.1 % of the pixels may differ
    // by more than 5/255 in any channel, so other drivers' rasterisation rules still pass.
    EXPECT_LE(differing(image, expected, 0, size, 5), size * size / 1000);
}

// Issue 16: the default edge filter draws the golden picture but for edge pixels, and nearer
// it there than no antialiasing does (on the pixels where 1x and 4x differ by > 8/255).
TEST(HeadRender, DefaultEdgeFilterStaysNearTheGoldenImage) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    const auto expected = qf::read_image(golden);
    const std::vector<qf::HeadInstance> heads(1);
    qf::ImageRGBA8 images[2];
    for (int k = 0; k < 2; ++k) {
        qf::RendererOptions o; // the defaults: 1 sample, the edge filter
        ASSERT_EQ(o.samples, 1u);
        ASSERT_TRUE(o.edge_aa);
        o.edge_aa = k == 0;
        QF_RENDERER(r, head, o);
        images[k] = r->render(heads, {size, size, 1});
        EXPECT_EQ(r->validation_messages(), 0u);
    }
    auto diff = [&](const qf::ImageRGBA8& a, int x, int y) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(a.pixel(x, y)[c]) - int(expected.pixel(x, y)[c])));
        return d;
    };
    long on_edges[2] = {0, 0};
    int edges = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            if (diff(images[1], x, y) <= 8)
                continue;
            ++edges;
            for (int k = 0; k < 2; ++k)
                on_edges[k] += diff(images[k], x, y);
        }
    const int far[2] = {differing(images[0], expected, 0, size, 24),
                        differing(images[1], expected, 0, size, 24)};
    std::printf("on the %d edge pixels, distance from the 4x golden: edge filter %ld, 1x %ld; "
                "pixels > 24/255 off: %d, %d\n",
                edges, on_edges[0], on_edges[1], far[0], far[1]);
    EXPECT_GT(edges, 100);
    EXPECT_LT(far[0], size * size / 100);          // only edge pixels differ noticeably
    EXPECT_LT(on_edges[0], on_edges[1] * 4 / 5);  // the filter brings the edges towards 4x
    EXPECT_LT(far[0], far[1] * 4 / 5);
}

TEST(HeadRender, MouthExpressionChangesTheMouthNotTheForehead) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    std::vector<qf::HeadInstance> heads(1);
    const auto neutral = r->render(heads, {size, size, 1});
    heads[0].fdt = mouth_fdt();
    const auto mouth = r->render(heads, {size, size, 1});
    if (const char* dir = std::getenv("QUADFACE_TEST_IMAGES"))
        qf::write_image(std::filesystem::path(dir) / "makehuman_mouth.png", mouth);
    // The head fills the tile: the forehead is in the top third, the mouth near 70 % height.
    EXPECT_EQ(differing(neutral, mouth, 0, size * 35 / 100, 0), 0);
    EXPECT_GT(differing(neutral, mouth, size * 60 / 100, size * 80 / 100, 8), 40);
    EXPECT_EQ(r->validation_messages(), 0u);
}
