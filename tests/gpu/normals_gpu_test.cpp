// normals.comp (issue 16): the still-fan path and the fan loop against the CPU twin on the
// default head, and zero-area triangles, which must leave every normal as it was.
#include "gpu_support.hpp"

#include "quadface/compression.hpp"
#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/head.hpp"
#include "render/fan_adjacency.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace qf = quadface;

namespace {

using qf::testing::max_diff;

// How many vertices carry the still-fan flag `flag` (fan_adjacency.hpp still_fan_normals).
std::size_t still_count(const qf::HeadAsset& head, float flag) {
    const std::size_t n = head.mesh.vertex_count();
    const auto adjacency = qf::build_adjacency(head.mesh.indices, n);
    const auto still = qf::render::still_fan_normals(qf::make_deform_mesh(head), adjacency,
                                                     qf::render::build_fans(adjacency, n));
    std::size_t count = 0;
    for (std::size_t v = 0; v < n; ++v)
        count += still[v * 4 + 3] == flag ? 1u : 0u;
    return count;
}

std::vector<float> cpu_normals(const qf::HeadAsset& head, std::size_t heads,
                               const std::vector<float>& positions) {
    const std::size_t n = head.mesh.vertex_count();
    std::vector<float> out(positions.size());
    qf::compute_normals_cpu(qf::build_adjacency(head.mesh.indices, n), n, heads, positions, out);
    return out;
}

} // namespace

// An FDT-only batch takes the still-fan path (the neutral normal stored, the fan skipped) on the
// vertices away from every region, the fan loop elsewhere: both must be the CPU twin's normals
// of the GPU's own positions, and the expressions must have turned normals (the test can fail).
TEST(NormalsGpu, StillAndMovingFansAreTheCpuTwinsNormalsOnTheDefaultHead) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    std::vector<qf::HeadInstance> heads(1); // neutral first
    for (const char* e : {"anger", "smile", "surprise"})
        heads.emplace_back().fdt = qf::interpolate(qf::testing::default_fdt(e), 1.25);
    const auto got = r->deform(heads);
    const auto cpu = cpu_normals(head, heads.size(), got.positions);
    EXPECT_LE(max_diff(got.normals, cpu), 2e-5);
    // Still vertices exist (the path ran) and the expressions turned other normals.
    const std::size_t n = head.mesh.vertex_count();
    EXPECT_GT(still_count(head, qf::render::still_in_fdt) +
                  still_count(head, qf::render::still_without_head_turn),
              n / 5);
    double turned = 0.0;
    for (std::size_t h = 1; h < heads.size(); ++h)
        for (std::size_t i = 0; i < n * 4; ++i)
            turned =
                std::max(turned, double(std::abs(got.normals[h * n * 4 + i] - got.normals[i])));
    EXPECT_GT(turned, 0.2);
    EXPECT_EQ(r->validation_messages(), 0u);
}

// A FAP batch without a head turn takes the still path on fans without region, FAP, jaw or
// eyeball weights (the scalp, neck, ears); one with a head turn gathers every fan. Both must be
// the CPU twin's normals and compression.
TEST(NormalsGpu, FapBatchesWithAndWithoutAHeadTurnAreTheCpuTwinsNormals) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    qf::RendererOptions o;
    o.fap_axes = qf::standard_fap_axes(head.fapu);
    QF_RENDERER(r, head, o);
    const auto neutral = qf::make_neutral_face(head);
    std::vector<qf::HeadInstance> heads(1);
    for (const char* e : {"smile", "surprise", "anger"})
        heads.emplace_back().faps =
            qf::fdt_to_fap(qf::interpolate(qf::testing::default_fdt(e), 1.0), neutral);
    const std::size_t n = head.mesh.vertex_count();
    EXPECT_GT(still_count(head, qf::render::still_without_head_turn), n / 10); // the path runs
    for (const double turn : {0.0, 12.0}) {
        for (auto& h : heads)
            h.faps.value[48] = turn * 1e5 * 3.14159265358979 / 180.0; // FAP 49, 1e-5 rad units
        for (auto& h : heads)
            h.faps.mask.set(48, turn != 0.0);
        const auto got = r->deform(heads);
        EXPECT_LE(max_diff(got.normals, cpu_normals(head, heads.size(), got.positions)), 2e-5)
            << "turn " << turn;
        // The expressions (and the turn) did turn normals: the comparison can fail.
        double turned = 0.0;
        for (std::size_t i = 0; i < n * 4; ++i)
            turned = std::max(turned, double(std::abs(got.normals[n * 4 + i] - got.normals[i])));
        EXPECT_GT(turned, 0.2) << "turn " << turn;
    }
    EXPECT_EQ(r->validation_messages(), 0u);
}

// Zero-area triangles (a repeated corner, a point) add nothing to the area-weighted sum: the
// fans chained through them must give every vertex the normal and compression it has without
// them, on the GPU as on the CPU.
TEST(NormalsGpu, AZeroAreaTriangleChangesNoNormal) {
    const auto head =
        qf::testing::make_synthetic_head({.rings = 16, .segments = 24, .seed = 3, .jitter = 0.15f});
    qf::HeadAsset degenerate = head;
    auto& idx = degenerate.mesh.indices;
    std::vector<std::uint32_t> touched;
    for (std::size_t t = 0; t < 12; ++t) {
        const std::uint32_t a = head.mesh.indices[t * 37 * 3],
                            b = head.mesh.indices[t * 37 * 3 + 1];
        idx.insert(idx.end(), {a, a, b}); // b is a's neighbour: the ring's neighbours stay the same
        touched.push_back(a);
    }
    const std::uint32_t point = head.mesh.indices[5 * 3 + 2];
    idx.insert(idx.end(), {point, point, point});
    touched.push_back(point);

    std::mt19937 rng(23);
    std::vector<qf::HeadInstance> heads(4);
    for (auto& h : heads)
        h.fdt = qf::testing::random_fdt(rng, 0.1);
    QF_RENDERER(plain, head, qf::RendererOptions{});
    QF_RENDERER(with_degenerate, degenerate, qf::RendererOptions{});
    const auto want = plain->deform(heads);
    const auto got = with_degenerate->deform(heads);
    ASSERT_EQ(max_diff(got.positions, want.positions), 0.0);
    EXPECT_LE(max_diff(got.normals, want.normals), 2e-6);
    EXPECT_LE(max_diff(got.normals, cpu_normals(degenerate, heads.size(), got.positions)), 2e-5);
    EXPECT_LE(max_diff(got.compression, want.compression), 1e-5);
    // The touched vertices have real normals (unit length), not the fallback of an empty sum.
    const std::size_t n = head.mesh.vertex_count();
    for (const std::uint32_t v : touched) {
        const float* nv = &got.normals[(n + v) * 4];
        EXPECT_NEAR(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2], 1.0, 1e-5) << v;
    }
    EXPECT_EQ(plain->validation_messages(), 0u);
    EXPECT_EQ(with_degenerate->validation_messages(), 0u);
}
