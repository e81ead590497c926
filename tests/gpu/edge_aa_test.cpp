// Issue 16: the edge antialiasing pass (shaders/edge_aa.comp) against its CPU twin
// (render/edge_aa.hpp) on rendered heads: the GPU frame with the filter equals the CPU filter of
// the same frame drawn without it, on tiles whose width is a multiple of 4 (the shader's 4-pixel
// path) and on one that is not (pixel by pixel).
#include "gpu_support.hpp"

#include "render/edge_aa.hpp"

#include <cstring>
#include <random>

namespace qf = quadface;

namespace {

std::vector<std::uint32_t> words(const qf::ImageRGBA8& image) {
    std::vector<std::uint32_t> out(image.pixels.size() / 4);
    std::memcpy(out.data(), image.pixels.data(), image.pixels.size());
    return out;
}

void expect_twin(std::uint32_t tile) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    std::vector<qf::HeadInstance> heads(4);
    std::mt19937 rng(16);
    for (std::size_t i = 0; i < heads.size(); ++i) {
        heads[i].fdt = qf::testing::random_fdt(rng, 0.05);
        heads[i].yaw_deg = 25.0 * static_cast<double>(i) - 30.0;
    }
    const qf::FrameLayout layout{tile, tile, 2};
    qf::RendererOptions plain;
    plain.edge_aa = false;
    QF_RENDERER(off, head, plain);
    QF_RENDERER(on, head, qf::RendererOptions{}); // the default: the edge filter
    const auto drawn = words(off->render(heads, layout));
    qf::FrameStats stats;
    const auto filtered = words(on->render(heads, layout, &stats));
    EXPECT_GT(stats.aa_ms, 0.0);
    EXPECT_EQ(off->validation_messages(), 0u);
    EXPECT_EQ(on->validation_messages(), 0u);
    ASSERT_EQ(drawn.size(), filtered.size());
    std::vector<std::uint32_t> cpu(drawn.size());
    qf::render::edge_aa_cpu(drawn, {2 * tile, 2 * tile, tile, tile}, cpu);
    std::size_t changed = 0, unequal = 0;
    int worst = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        changed += cpu[i] != drawn[i] ? 1 : 0;
        unequal += cpu[i] != filtered[i] ? 1 : 0;
        for (int c = 0; c < 32; c += 8)
            worst = std::max(worst,
                             std::abs(int((cpu[i] >> c) & 255u) - int((filtered[i] >> c) & 255u)));
    }
    // The filter did something, on a few % of the pixels (the edges)...
    EXPECT_GT(changed, cpu.size() / 200) << tile;
    EXPECT_LT(changed, cpu.size() / 5) << tile;
    // ...and the GPU did the same (fused multiply-adds may move a rounding by one step).
    EXPECT_LE(worst, 1) << tile;
    EXPECT_LE(unequal, cpu.size() / 1000) << tile;
}

} // namespace

TEST(EdgeAa, TheShaderMatchesItsCpuTwinOnFourPixelGroups) {
    expect_twin(96);
}

TEST(EdgeAa, TheShaderMatchesItsCpuTwinPixelByPixel) {
    expect_twin(90); // not a multiple of 4
}
