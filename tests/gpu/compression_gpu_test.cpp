// The wrinkles' compression field (issue 15): the normals pass's GPU measure against its CPU twin
// on the same deformed positions, on both backends; exactly zero at neutral; and on the default
// head, anger squeezes the glabella across (vertical furrows) where the wrinkle sites put it.
#include "gpu_support.hpp"

#include "head/wrinkle_sites.hpp"
#include "quadface/compression.hpp"
#include "quadface/deform.hpp"
#include "render/fan_adjacency.hpp"

#include <array>
#include <cmath>
#include <random>

namespace qf = quadface;

namespace {

std::vector<float> cpu_compression(const qf::HeadAsset& head, std::size_t heads,
                                   const std::vector<float>& positions) {
    const std::size_t n = head.mesh.vertex_count();
    const auto fans = qf::render::build_fans(qf::build_adjacency(head.mesh.indices, n), n);
    std::vector<float> rest(n * 4);
    for (std::size_t v = 0; v < n; ++v)
        for (int c = 0; c < 3; ++c)
            rest[v * 4 + std::size_t(c)] = head.mesh.positions[v][c];
    const auto data = qf::build_compression_rest(fans.offsets, fans.entries, rest);
    std::vector<float> out(positions.size());
    qf::compute_compression_cpu(fans.offsets, fans.entries, data, heads, positions, out);
    return out;
}

// |c| within 1e-5, and c·d within 1e-5 up to d's sign where the two principal strains differ
// enough for the direction to be defined (it is ill-conditioned where they nearly agree).
void expect_twins(const std::vector<float>& gpu, const std::vector<float>& cpu,
                  std::size_t* compressed) {
    ASSERT_EQ(gpu.size(), cpu.size());
    double worst_c = 0.0;
    std::size_t count = 0, off_direction = 0;
    for (std::size_t i = 0; i < gpu.size(); i += 4) {
        worst_c = std::max(worst_c, double(std::abs(gpu[i + 3] - cpu[i + 3])));
        if (cpu[i + 3] > 0.0f) {
            ++count;
            const double dot = gpu[i] * cpu[i] + gpu[i + 1] * cpu[i + 1] + gpu[i + 2] * cpu[i + 2];
            if (1.0 - std::abs(dot) > 1e-3 && cpu[i + 3] > 0.02f)
                ++off_direction;
        }
    }
    EXPECT_LE(worst_c, 1e-5);
    // Directions agree except where the strain is nearly isotropic (a handful of vertices).
    EXPECT_LE(off_direction, count / 100 + 2);
    *compressed = count;
}

qf::HeadInstance random_squeeze(std::mt19937& rng) {
    qf::HeadInstance h;
    h.fdt = qf::testing::random_fdt(rng, 0.12);
    return h;
}

} // namespace

TEST(CompressionGpu, NormalsPassMatchesTheCpuTwinOnBothBackends) {
    const auto head =
        qf::testing::make_synthetic_head({.rings = 20, .segments = 28, .seed = 5, .jitter = 0.2f});
    std::mt19937 rng(41);
    std::vector<qf::HeadInstance> heads(1);
    for (int i = 0; i < 5; ++i)
        heads.push_back(random_squeeze(rng));
    for (const auto backend : {qf::DeformBackend::Gpu, qf::DeformBackend::Cpu}) {
        qf::RendererOptions o;
        o.backend = backend;
        QF_RENDERER(r, head, o);
        const auto got = r->deform(heads);
        const auto cpu = cpu_compression(head, heads.size(), got.positions);
        std::size_t compressed = 0;
        expect_twins(got.compression, cpu, &compressed);
        EXPECT_GT(compressed, 50u); // the random tables did squeeze the surface somewhere
        // Head 0 is neutral: exactly zero everywhere.
        for (std::size_t i = 0; i < head.mesh.vertex_count() * 4; ++i)
            ASSERT_EQ(got.compression[i], 0.0f) << i;
        EXPECT_EQ(r->validation_messages(), 0u);
    }
}

TEST(CompressionGpu, AngerFurrowsTheGlabellaAcrossOnTheDefaultHead) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    std::vector<qf::HeadInstance> heads(2);
    heads[1].fdt = qf::interpolate(qf::testing::default_fdt("anger"), 1.0);
    const auto got = r->deform(heads);
    const std::size_t n = head.mesh.vertex_count();
    const auto site = qf::wrinkle_site_of(head);
    const int glabella = static_cast<int>(qf::WrinkleSite::Glabella);
    double strongest = 0.0, weight = 0.0, across = 0.0;
    std::size_t glabella_vertices = 0;
    for (std::size_t v = 0; v < n; ++v) {
        EXPECT_EQ(got.compression[v * 4 + 3], 0.0f); // neutral
        if (site[v] != glabella)
            continue;
        ++glabella_vertices;
        const float* c = &got.compression[(n + v) * 4];
        strongest = std::max(strongest, double(c[3]));
        weight += c[3];
        across += c[3] * std::abs(glm::dot(glm::dvec3(c[0], c[1], c[2]), head.frame.x_axis));
    }
    EXPECT_GT(glabella_vertices, 5u);
    // The brows drawn together shorten the skin between them by well over the wrinkles' onset
    // (12 %), mostly across the face (the face frame's x): the furrows run up and down.
    EXPECT_GT(strongest, 0.3);
    ASSERT_GT(weight, 0.0);
    EXPECT_GT(across / weight, 0.75);
    EXPECT_EQ(r->validation_messages(), 0u);
}

// Intensity 0 of every expression renders the neutral face byte for byte, in both looks: the
// compression is exactly zero, so no wrinkle shading runs.
TEST(CompressionGpu, ZeroIntensityRendersExactlyTheNeutral) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    for (const auto look : {qf::Look::Painted, qf::Look::Grey}) {
        qf::RendererOptions o;
        o.look = look;
        QF_RENDERER(r, head, o);
        const std::vector<qf::HeadInstance> neutral(1);
        const auto reference = r->render(neutral, {256, 256, 1});
        for (const char* e : {"anger", "disgust", "fear", "sad", "smile", "surprise"}) {
            const qf::Fdt fdt = qf::testing::default_fdt(e);
            std::vector<qf::HeadInstance> heads(1);
            heads[0].fdt = qf::interpolate(fdt, 0.0);
            const auto image = r->render(heads, {256, 256, 1});
            EXPECT_TRUE(image.pixels == reference.pixels) << e;
            // ... and at t = 1 the face does change (the comparison can fail).
            heads[0].fdt = qf::interpolate(fdt, 1.0);
            EXPECT_FALSE(r->render(heads, {256, 256, 1}).pixels == reference.pixels) << e;
        }
        EXPECT_EQ(r->validation_messages(), 0u);
    }
}

// The sites the wrinkles may form on: all five exist on the default head, only on skin, and
// mirror-symmetric in count (the masks are built from left and right FDPs alike).
TEST(CompressionGpu, WrinkleSitesCoverTheFiveSitesOnSkinOnly) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    const auto site = qf::wrinkle_site_of(head);
    const auto data = qf::wrinkle_sites(head);
    ASSERT_EQ(data.size(), head.mesh.vertex_count() * qf::wrinkle_site_floats);
    std::array<std::size_t, qf::wrinkle_site_count> left{}, right{};
    for (std::size_t v = 0; v < site.size(); ++v) {
        const float mask = data[v * qf::wrinkle_site_floats + 8];
        if (site[v] < 0) {
            EXPECT_EQ(mask, 0.0f);
            continue;
        }
        EXPECT_EQ(head.mesh.parts[v], qf::Part::Skin);
        EXPECT_GT(mask, 0.0f);
        EXPECT_LE(mask, 1.0f);
        const double x = head.frame.to_face(glm::dvec3(head.mesh.positions[v])).x;
        (x >= 0.0 ? left : right)[static_cast<std::size_t>(site[v])]++;
    }
    for (std::size_t s = 0; s < qf::wrinkle_site_count; ++s) {
        EXPECT_GT(left[s] + right[s], 4u) << "site " << s;
        const double total = double(left[s] + right[s]);
        EXPECT_LT(std::abs(double(left[s]) - double(right[s])), 0.3 * total + 2.0) << "site " << s;
    }
}
