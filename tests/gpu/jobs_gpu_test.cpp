// The user jobs on a real Vulkan device (lavapipe in CI) with the synthetic test head.
#include "gpu/gpu_support.hpp"
#include "quadface/jobs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

namespace qf = quadface;

namespace {

qf::FdtLibrary test_library() {
    std::mt19937 rng(5);
    qf::FdtLibrary library;
    for (const char* name : {"joy", "anger"}) {
        qf::Fdt fdt = qf::testing::random_fdt(rng, 0.08);
        fdt.expression = name;
        library.add(fdt);
    }
    return library;
}

// Pixels of a tile that differ from the renderer's clear colour (i.e. show the head).
int covered(const qf::ImageRGBA8& image, int x0, int y0, int w, int h) {
    const auto* bg = image.pixel(0, 0);
    int n = 0;
    for (int y = y0; y < y0 + h; ++y) {
        for (int x = x0; x < x0 + w; ++x) {
            const auto* p = image.pixel(x, y);
            n += (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 12);
        }
    }
    return n;
}

void dump(const qf::ImageRGBA8& image, const std::string& name) {
    if (const char* dir = std::getenv("QUADFACE_DUMP_DIR")) {
        qf::write_image(std::string(dir) + "/" + name, image);
    }
}

} // namespace

TEST(JobsGpu, SheetHasTheGridSizeLabelsAndAHeadInEveryTile) {
    const auto head = qf::testing::make_synthetic_head();
    QF_RENDERER(renderer, head, qf::RendererOptions{});
    const auto library = test_library();
    qf::SheetSpec spec = qf::sheet_by_intensity({"neutral", "joy", "anger"}, {0.5, 1.0});
    spec.tile = 64;
    spec.layout.pad = 8;
    const qf::ImageRGBA8 sheet = qf::render_sheet(*renderer, library, spec);
    const int label_w = qf::text_extent("neutral", spec.layout.label)[0];
    const int line_h = qf::text_extent("Hgjy", spec.layout.label)[1];
    const int left = 8 + label_w + 8;
    const int top = 8 + line_h + 4;
    EXPECT_EQ(sheet.width, left + 2 * 64 + 8 + 8);
    EXPECT_EQ(sheet.height, top + 3 * 64 + 2 * 8 + 8);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 2; ++c) {
            EXPECT_GT(covered(sheet, left + c * 72, top + r * 72, 64, 64), 400) << r << "," << c;
        }
    }
    // Labels: the row-label band carries text.
    const auto bg = spec.layout.background;
    int text = 0;
    for (int y = top; y < sheet.height; ++y) {
        for (int x = 0; x < left - 8; ++x) {
            text += sheet.pixel(x, y)[0] != bg[0];
        }
    }
    EXPECT_GT(text, 50);
    dump(sheet, "jobs_sheet.png");
    qf::SheetSpec bad = spec;
    bad.cells[0] = {{"nonsense", 1.0}};
    EXPECT_THROW(qf::render_sheet(*renderer, library, bad), qf::Error);
}

TEST(JobsGpu, TurntableFramesFollowTheOrbit) {
    const auto head = qf::testing::make_synthetic_head();
    QF_RENDERER(renderer, head, qf::RendererOptions{});
    const auto library = test_library();
    qf::TurntableSpec spec;
    spec.frame_count = 8;
    const auto& joy = qf::expression_fdt(library, "joy");
    const auto f0 = qf::render_turntable_frame(*renderer, joy, spec, 0, 96, 80);
    const auto f2 = qf::render_turntable_frame(*renderer, joy, spec, 2, 96, 80);
    EXPECT_EQ(f0.width, 96);
    EXPECT_EQ(f0.height, 80);
    EXPECT_NE(f0.pixels, f2.pixels);
    EXPECT_GT(covered(f2, 0, 0, 96, 80), 500);
    dump(f2, "jobs_turntable_2.png");
}

// Rendering ahead (several frames in flight) must give every frame exactly the picture it gets
// alone, in order, for a frame selection with gaps.
TEST(JobsGpu, TurntableFramesRenderedAheadMatchFramesRenderedAlone) {
    const auto head = qf::testing::make_synthetic_head();
    QF_RENDERER(renderer, head, qf::RendererOptions{});
    const auto library = test_library();
    qf::TurntableSpec spec;
    spec.frame_count = 12;
    const auto& joy = qf::expression_fdt(library, "joy");
    const std::vector<long long> frames{1, 2, 3, 5, 8, 9, 12};
    std::vector<qf::ImageRGBA8> alone;
    for (long long f : frames)
        alone.push_back(qf::render_turntable_frame(*renderer, joy, spec, f - 1, 64, 48));
    {
        qf::TurntableFrames ahead(*renderer, joy, spec, frames, 1, 64, 48);
        for (std::size_t i = 0; i < frames.size(); ++i) {
            const auto image = ahead.image(i);
            EXPECT_EQ(image.pixels, alone[i].pixels) << "frame " << frames[i];
        }
        EXPECT_THROW((void)ahead.image(0), qf::Error); // out of order
    }
    {
        // Abandoned with frames in flight: the renderer is usable afterwards.
        qf::TurntableFrames ahead(*renderer, joy, spec, frames, 1, 64, 48);
        (void)ahead.image(0);
    }
    EXPECT_EQ(qf::render_turntable_frame(*renderer, joy, spec, 4, 64, 48).pixels,
              alone[3].pixels);
    EXPECT_THROW(qf::TurntableFrames(*renderer, joy, spec, {13}, 1, 64, 48), qf::Error);
}

TEST(JobsGpu, CrowdIsOneTiledImage) {
    const auto head = qf::testing::make_synthetic_head({.rings = 12, .segments = 16});
    QF_RENDERER(renderer, head, qf::RendererOptions{});
    const auto library = test_library();
    qf::CrowdSpec spec;
    spec.count = 64;
    spec.expressions = {"neutral", "joy", "anger"};
    const auto crowd = qf::render_crowd(*renderer, library, spec, 32);
    EXPECT_EQ(crowd.width, 8 * 32);
    EXPECT_EQ(crowd.height, 8 * 32);
    int heads_seen = 0;
    for (int i = 0; i < 64; ++i) {
        heads_seen += covered(crowd, (i % 8) * 32, (i / 8) * 32, 32, 32) > 100;
    }
    EXPECT_EQ(heads_seen, 64);
    dump(crowd, "jobs_crowd.png");
}
