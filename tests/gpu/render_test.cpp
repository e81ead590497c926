// The raster pass: a synthetic head renders, changes where it is deformed and nowhere else, tiles
// hold one head each, and the CPU deformation backend draws the same picture.
#include "gpu_support.hpp"

#include "quadface/image_io.hpp"
#include "quadface/jobs.hpp" // render_in_bands (issue 16)

#include <cstdlib>
#include <cstring>
#include <random>
#include <filesystem>

namespace qf = quadface;
using qf::testing::make_synthetic_head;

namespace {


// Writes the image when QUADFACE_TEST_IMAGES names a folder, so a person can look at it.
void keep(const qf::ImageRGBA8& image, const std::string& name) {
    if (const char* dir = std::getenv("QUADFACE_TEST_IMAGES"))
        qf::write_image(std::filesystem::path(dir) / (name + ".png"), image);
}

bool same_pixel(const qf::ImageRGBA8& a, const qf::ImageRGBA8& b, int x, int y, int tol = 0) {
    for (int c = 0; c < 4; ++c)
        if (std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c])) > tol) return false;
    return true;
}

// Fraction of pixels in [x0, x1) × [y0, y1) that differ from the corner pixel of that region.
double covered(const qf::ImageRGBA8& im, int x0, int y0, int x1, int y1) {
    const std::uint8_t* bg = im.pixel(x0, y0);
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            if (std::memcmp(im.pixel(x, y), bg, 4) != 0) ++count;
    return double(count) / double((x1 - x0) * (y1 - y0));
}

int differing(const qf::ImageRGBA8& a, const qf::ImageRGBA8& b, int x0, int y0, int x1, int y1,
              int tol) {
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            if (!same_pixel(a, b, x, y, tol)) ++count;
    return count;
}

} // namespace

TEST(Render, SyntheticHeadCoversItsTileAndIsShaded) {
    const auto head = make_synthetic_head();
    QF_RENDERER(r, head, qf::RendererOptions{});
    const std::vector<qf::HeadInstance> heads(1);
    const auto image = r->render(heads, {160, 160, 1});
    keep(image, "neutral");
    ASSERT_EQ(image.width, 160);
    ASSERT_EQ(image.height, 160);
    const double c = covered(image, 0, 0, 160, 160);
    EXPECT_GT(c, 0.45); // a sphere filling the tile covers ~pi/4 of it
    EXPECT_LT(c, 0.95);
    // Lit from the upper left (key light): the upper-left of the sphere is brighter than the
    // lower right.
    // The key light is at the upper left: the left of the sphere is brighter than its right and
    // its top brighter than its bottom (samples away from the eyes).
    auto luma = [&](int x, int y) {
        const auto* p = image.pixel(x, y);
        return int(p[0]) + p[1] + p[2];
    };
    EXPECT_GT(luma(25, 80), luma(135, 80));
    EXPECT_GT(luma(80, 25), luma(80, 135));
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(Render, JawOpeningChangesTheLowerFaceOnly) {
    const auto head = make_synthetic_head();
    QF_RENDERER(r, head, qf::RendererOptions{});
    std::vector<qf::HeadInstance> heads(1);
    const auto neutral = r->render(heads, {128, 128, 1});
    heads[0].faps.value[2] = 700.0; // FAP 3 open_jaw
    heads[0].faps.mask.set(2);
    const auto open = r->render(heads, {128, 128, 1});
    keep(open, "jaw");
    // The jaw weights start below y = -0.3 (about row 88 of 128); everything above row 64 (the
    // eyes and forehead) is pixel-identical, and the chin region changes.
    EXPECT_EQ(differing(neutral, open, 0, 0, 128, 64, 0), 0);
    EXPECT_GT(differing(neutral, open, 0, 80, 128, 128, 8), 50);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(Render, TilesHoldOneHeadEachAndBatchesShareTheImage) {
    const auto head = make_synthetic_head({.rings = 12, .segments = 16});
    qf::RendererOptions o;
    o.max_batch_bytes = head.mesh.vertex_count() * 16 * 2; // 2 heads per batch: 3 batches
    QF_RENDERER(r, head, o);
    std::vector<qf::HeadInstance> heads(5);
    for (std::size_t i = 0; i < heads.size(); ++i) heads[i].yaw_deg = 30.0 * double(i);
    qf::FrameStats stats;
    const auto image = r->render(heads, {64, 48, 3}, &stats);
    keep(image, "tiles");
    EXPECT_EQ(stats.batches, 3u);
    EXPECT_GT(stats.gpu_ms, 0.0);
    ASSERT_EQ(image.width, 192);
    ASSERT_EQ(image.height, 96);
    for (int t = 0; t < 5; ++t) {
        const int x0 = (t % 3) * 64, y0 = (t / 3) * 48;
        EXPECT_GT(covered(image, x0, y0, x0 + 64, y0 + 48), 0.3) << "tile " << t;
    }
    EXPECT_EQ(covered(image, 128, 48, 192, 96), 0.0); // the sixth tile has no head
    // Different camera yaw, different picture.
    int diff = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            if (std::memcmp(image.pixel(x, y), image.pixel(x + 64, y), 4) != 0) ++diff;
    EXPECT_GT(diff, 100);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(Render, CpuBackendDrawsTheSamePicture) {
    const auto head = make_synthetic_head();
    std::mt19937 rng(3);
    std::vector<qf::HeadInstance> heads(2);
    heads[0].fdt = qf::testing::random_fdt(rng, 0.05);
    heads[1].fdt = qf::testing::random_fdt(rng, 0.05);
    qf::ImageRGBA8 gpu, cpu;
    {
        QF_RENDERER(r, head, qf::RendererOptions{});
        gpu = r->render(heads, {96, 96, 2});
        EXPECT_EQ(r->validation_messages(), 0u);
    }
    {
        qf::RendererOptions o;
        o.backend = qf::DeformBackend::Cpu;
        QF_RENDERER(r, head, o);
        cpu = r->render(heads, {96, 96, 2});
        EXPECT_EQ(r->validation_messages(), 0u);
    }
    // Rounding differences between the kernels may move an edge sample; allow 0.5 % of pixels.
    EXPECT_LE(differing(gpu, cpu, 0, 0, 192, 96, 4), 192 * 96 / 200);
}

// Antialiasing off, 2x (1x on lavapipe) or the edge filter draw the same picture as 4x but for
// edge pixels, also across batches (the single-sampled pass loads the colour image back from its
// transfer layout; the edge filter reads the whole frame after the last batch).
TEST(Render, FewerSamplesChangeOnlyEdgePixels) {
    const auto head = make_synthetic_head();
    std::mt19937 rng(4);
    std::vector<qf::HeadInstance> heads(3);
    for (auto& h : heads) h.fdt = qf::testing::random_fdt(rng, 0.05);
    qf::ImageRGBA8 four;
    {
        qf::RendererOptions o;
        o.samples = 4;
        QF_RENDERER(r, head, o);
        four = r->render(heads, {96, 96, 3});
    }
    struct Setting {
        unsigned samples;
        bool edge_aa;
    };
    for (const Setting setting : {Setting{1, false}, Setting{2, false}, Setting{1, true}}) {
        qf::RendererOptions o;
        o.samples = setting.samples;
        o.edge_aa = setting.edge_aa;
        o.max_batch_bytes = std::uint64_t{head.mesh.vertex_count()} * 16; // one head per batch
        QF_RENDERER(r, head, o);
        ASSERT_EQ(r->heads_per_batch(), 1u);
        const auto image = r->render(heads, {96, 96, 3});
        const std::string name = "samples_" + std::to_string(setting.samples) +
                                 (setting.edge_aa ? "_edge_aa" : "");
        keep(image, name);
        EXPECT_EQ(r->validation_messages(), 0u);
        // Every tile is drawn (later batches did not clear earlier ones)...
        for (int t = 0; t < 3; ++t) EXPECT_GT(covered(image, t * 96, 0, t * 96 + 96, 96), 0.45);
        // ...and only silhouette and feature edges differ noticeably (a few % of pixels).
        EXPECT_LE(differing(four, image, 0, 0, 288, 96, 24), 288 * 96 / 20) << name;
        EXPECT_GT(differing(four, image, 0, 0, 288, 96, 0), 0) << name; // really not 4x
    }
    qf::RendererOptions bad;
    bad.samples = 3;
    EXPECT_THROW(qf::Renderer(head, bad), qf::Error);
}

TEST(Render, RingKeepsSeveralFramesInFlight) {
    const auto head = make_synthetic_head({.rings = 10, .segments = 12});
    QF_RENDERER(r, head, qf::RendererOptions{});
    std::vector<qf::HeadInstance> a(1), b(1);
    b[0].yaw_deg = 60.0;
    const auto ta = r->submit(a, {64, 64, 1});
    const auto tb = r->submit(b, {64, 64, 1});
    const auto ia = r->collect(ta);
    const auto ib = r->collect(tb);
    EXPECT_GT(differing(ia, ib, 0, 0, 64, 64, 0), 50);
    EXPECT_EQ(differing(ia, r->render(a, {64, 64, 1}), 0, 0, 64, 64, 0), 0); // deterministic
    EXPECT_THROW((void)r->render(a, {4, 64, 1}), qf::Error);
    EXPECT_EQ(r->validation_messages(), 0u);
}

// Issue 16: a crowd streamed in bands of rows, one batch each, is the frame render() draws in one
// go: same size, every head in its tile (a lone partial last row joins the band above).
TEST(Render, BandsOfRowsDrawTheFrameRenderWould) {
    const auto head = make_synthetic_head({.rings = 12, .segments = 16});
    qf::RendererOptions o;
    o.max_batch_bytes = head.mesh.vertex_count() * 16 * 4; // 4 heads per batch: one row per band
    QF_RENDERER(r, head, o);
    for (const std::size_t count : {std::size_t{9}, std::size_t{10}}) {
        std::vector<qf::HeadInstance> heads(count);
        for (std::size_t i = 0; i < heads.size(); ++i) heads[i].yaw_deg = 25.0 * double(i) - 100.0;
        const qf::FrameLayout layout{64, 48, 3};
        const auto whole = r->render(heads, layout);
        const auto banded = qf::render_in_bands(*r, heads, layout);
        keep(banded, "bands_" + std::to_string(count));
        ASSERT_EQ(banded.width, whole.width);
        ASSERT_EQ(banded.height, whole.height);
        // lavapipe may round a head 1/255 differently where its tile sits in the frame.
        EXPECT_LE(differing(whole, banded, 0, 0, whole.width, whole.height, 2),
                  whole.width * whole.height / 1000)
            << count << " heads";
        for (std::size_t t = 0; t < count; ++t) {
            const int x0 = int(t % 3) * 64, y0 = int(t / 3) * 48;
            EXPECT_GT(covered(banded, x0, y0, x0 + 64, y0 + 48), 0.2) << "tile " << t;
        }
    }
    EXPECT_EQ(r->validation_messages(), 0u);
}
