// deform.comp and normals.comp against the CPU reference deformer.
#include "gpu_support.hpp"

#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "support/synthetic_identity.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace qf = quadface;
using qf::testing::make_synthetic_head;
using qf::testing::max_diff;

namespace {

constexpr double tolerance = 1e-5; // relative to the mesh size (its radius is ~1)

void set_fap(qf::FapFrame& f, int number, double v) {
    f.value[static_cast<std::size_t>(number - 1)] = v;
    f.mask.set(static_cast<std::size_t>(number - 1));
}

std::vector<qf::HeadInstance> random_heads(std::size_t count, std::uint32_t seed, bool fdt,
                                           bool faps) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<qf::HeadInstance> heads(count);
    for (auto& h : heads) {
        if (fdt) h.fdt = qf::testing::random_fdt(rng, 0.08);
        if (faps) {
            for (int i = 1; i <= 68; ++i) set_fap(h.faps, i, 300.0 * u(rng));
            set_fap(h.faps, 3, 500.0 + 400.0 * u(rng));       // jaw
            set_fap(h.faps, 23, 20000.0 * u(rng));            // eyes
            set_fap(h.faps, 26, 15000.0 * u(rng));
            set_fap(h.faps, 48, 1500.0 * u(rng));             // head
            set_fap(h.faps, 49, 1500.0 * u(rng));
            set_fap(h.faps, 50, 1500.0 * u(rng));
        }
    }
    return heads;
}

std::vector<float> cpu_positions(const qf::HeadAsset& head,
                                 const std::vector<qf::HeadInstance>& heads,
                                 std::span<const qf::FapAxis> axes) {
    const auto mesh = qf::make_deform_mesh(head);
    std::vector<float> params(heads.size() * qf::head_param_floats);
    for (std::size_t i = 0; i < heads.size(); ++i)
        qf::pack_head_params(mesh, heads[i].fdt, heads[i].faps, axes,
                             std::span(params).subspan(i * qf::head_param_floats,
                                                       qf::head_param_floats));
    std::vector<float> out(heads.size() * mesh.vertex_count * 4);
    qf::deform_cpu(mesh, params, out);
    return out;
}

void expect_match(const qf::HeadAsset& head, const std::vector<qf::HeadInstance>& heads,
                  const qf::DeformedHeads& gpu, std::span<const qf::FapAxis> axes) {
    const auto cpu = cpu_positions(head, heads, axes);
    EXPECT_LE(max_diff(gpu.positions, cpu), tolerance);
    const auto adj = qf::build_adjacency(head.mesh.indices, head.mesh.vertex_count());
    std::vector<float> normals(cpu.size());
    qf::compute_normals_cpu(adj, head.mesh.vertex_count(), heads.size(), cpu, normals);
    EXPECT_LE(max_diff(gpu.normals, normals), 1e-4); // unit vectors from slightly different inputs
    // The deformation was not trivial: something moved well beyond the tolerance.
    double moved = 0.0;
    for (std::size_t h = 0; h < heads.size(); ++h)
        for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v)
            moved = std::max(moved, double(std::abs(cpu[(h * head.mesh.vertex_count() + v) * 4 + 1] -
                                                    head.mesh.positions[v].y)));
    EXPECT_GT(moved, 0.01);
}

} // namespace

TEST(DeformGpu, FdtPathMatchesCpuReference) {
    const auto head = make_synthetic_head({.rings = 20, .segments = 28, .seed = 5, .jitter = 0.2f});
    QF_RENDERER(r, head, qf::RendererOptions{});
    const auto heads = random_heads(5, 17, true, false);
    const auto gpu = r->deform(heads);
    expect_match(head, heads, gpu, {});
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(DeformGpu, FapAndRigidPathsMatchCpuReference) {
    const auto head = make_synthetic_head({.rings = 18, .segments = 30, .seed = 9, .jitter = 0.1f});
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    qf::RendererOptions o;
    o.fap_axes = axes;
    QF_RENDERER(r, head, o);
    const auto heads = random_heads(11, 23, true, true);
    const auto gpu = r->deform(heads);
    expect_match(head, heads, gpu, axes);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(DeformGpu, BatchesSplitUnderASmallLimitAndStillMatch) {
    const auto head = make_synthetic_head({.rings = 12, .segments = 16, .seed = 2});
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    const std::uint64_t per_head = head.mesh.vertex_count() * 16;
    qf::RendererOptions o;
    o.fap_axes = axes;
    o.max_batch_bytes = per_head * 3 + 5;
    QF_RENDERER(r, head, o);
    EXPECT_EQ(r->heads_per_batch(), 3u);
    const auto heads = random_heads(10, 4, true, true);
    qf::FrameStats stats;
    const auto gpu = r->deform(heads, &stats);
    EXPECT_EQ(stats.batches, 4u); // 3 + 3 + 3 + 1
    expect_match(head, heads, gpu, axes);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(DeformGpu, CpuBackendUploadsTheReferenceResult) {
    const auto head = make_synthetic_head({.rings = 12, .segments = 16, .seed = 3});
    qf::RendererOptions o;
    o.backend = qf::DeformBackend::Cpu;
    QF_RENDERER(r, head, o);
    const auto heads = random_heads(4, 8, true, false);
    const auto got = r->deform(heads);
    // The backend runs the head-vectorised kernel: bit for bit, and within rounding of the
    // scalar reference.
    const auto reference = cpu_positions(head, heads, {});
    const auto mesh = qf::make_deform_mesh(head);
    std::vector<float> params(heads.size() * qf::head_param_floats);
    for (std::size_t i = 0; i < heads.size(); ++i)
        qf::pack_head_params(mesh, heads[i].fdt, heads[i].faps, {},
                             std::span(params).subspan(i * qf::head_param_floats,
                                                       qf::head_param_floats));
    std::vector<float> simd(reference.size());
    qf::deform_cpu_simd(mesh, params, simd);
    EXPECT_EQ(got.positions, simd);
    EXPECT_LE(max_diff(got.positions, reference), tolerance);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(DeformGpu, StandardFapTableIsTheDefault) {
    const auto head = make_synthetic_head({.rings = 12, .segments = 16, .seed = 6});
    QF_RENDERER(r, head, qf::RendererOptions{});
    const auto heads = random_heads(3, 31, false, true);
    const auto gpu = r->deform(heads);
    expect_match(head, heads, gpu, qf::standard_fap_axes(head.fapu));
    EXPECT_EQ(r->validation_messages(), 0u);
}

namespace {

// Heads that use exactly the deform.comp stages in `stages` (1 FDT, 2 FAP displacements,
// 4 rotations), so the renderer picks that pipeline variant for their batch.
std::vector<qf::HeadInstance> heads_with_stages(unsigned stages, std::size_t count,
                                                std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<qf::HeadInstance> heads(count);
    for (auto& h : heads) {
        if (stages & 1u) h.fdt = qf::testing::random_fdt(rng, 0.08);
        if (stages & 2u) {
            for (int i = 1; i <= 68; ++i)
                if (!qf::is_rigid_fap(i)) set_fap(h.faps, i, 300.0 * u(rng));
        }
        if (stages & 4u) {
            set_fap(h.faps, 3, 500.0 + 400.0 * u(rng));
            set_fap(h.faps, 14, 300.0 + 200.0 * u(rng)); // jaw thrust and shift (issue 14)
            set_fap(h.faps, 15, 400.0 * u(rng));
            set_fap(h.faps, 24, 20000.0 * u(rng));
            set_fap(h.faps, 25, 15000.0 * u(rng));
            set_fap(h.faps, 49, 1500.0 * u(rng));
        }
    }
    return heads;
}

} // namespace

TEST(DeformGpu, EveryStageVariantMatchesCpuReference) {
    const auto head = make_synthetic_head({.rings = 16, .segments = 24, .seed = 12, .jitter = 0.1f});
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    qf::RendererOptions o;
    o.fap_axes = axes;
    QF_RENDERER(r, head, o);
    for (unsigned stages = 1; stages <= 7; ++stages) {
        SCOPED_TRACE("stages " + std::to_string(stages));
        const auto heads = heads_with_stages(stages, 9, 40 + stages);
        expect_match(head, heads, r->deform(heads), axes);
    }
    // No stage at all: the rest pose, exactly.
    const auto neutral = heads_with_stages(0, 3, 1);
    const auto got = r->deform(neutral);
    for (std::size_t h = 0; h < 3; ++h)
        for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(got.positions[(h * head.mesh.vertex_count() + v) * 4 + c],
                          head.mesh.positions[v][c]);
    EXPECT_EQ(r->validation_messages(), 0u);
}

TEST(DeformGpu, BatchesWithDifferentStagesEachGetTheirVariant) {
    // Batches of 3: FDT only, FAP only, rotations only, then one mixed batch.
    const auto head = make_synthetic_head({.rings = 12, .segments = 16, .seed = 13});
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    qf::RendererOptions o;
    o.fap_axes = axes;
    o.max_batch_bytes = head.mesh.vertex_count() * 16 * 3;
    QF_RENDERER(r, head, o);
    std::vector<qf::HeadInstance> heads;
    for (const unsigned stages : {1u, 2u, 4u}) {
        const auto part = heads_with_stages(stages, 3, 60 + stages);
        heads.insert(heads.end(), part.begin(), part.end());
    }
    const auto mixed = {heads_with_stages(1, 1, 70)[0], heads_with_stages(6, 1, 71)[0]};
    heads.insert(heads.end(), mixed.begin(), mixed.end());
    qf::FrameStats stats;
    const auto gpu = r->deform(heads, &stats);
    EXPECT_EQ(stats.batches, 4u);
    expect_match(head, heads, gpu, axes);
    EXPECT_EQ(r->validation_messages(), 0u);
}

// Issue 19: the identity stage of deform.comp against its CPU twin, in a batch where people,
// heads without an identity, expressions and FAPs mix (the CPU backend runs deform_cpu for
// people; both backends pack the same per-person blocks).
TEST(DeformGpu, IdentityStageMatchesCpuReference) {
    auto head = make_synthetic_head({.rings = 18, .segments = 26, .seed = 4, .jitter = 0.1f});
    qf::testing::add_synthetic_identity(head, 7);
    auto heads = random_heads(13, 31, true, true);
    for (std::size_t i = 0; i < heads.size(); ++i)
        if (i % 4 != 1) heads[i].identity = head.identity.people[i % head.identity.people.size()];
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    qf::RendererOptions o;
    o.fap_axes = axes;
    QF_RENDERER(gpu, head, o);
    o.backend = qf::DeformBackend::Cpu;
    QF_RENDERER(cpu, head, o);
    const auto a = gpu->deform(heads);
    const auto b = cpu->deform(heads);
    EXPECT_LE(max_diff(a.positions, b.positions), tolerance);
    // The people really differ from the head: the same instance without its identity moves.
    auto plain = heads;
    for (auto& h : plain) h.identity.clear();
    const auto c = gpu->deform(plain);
    EXPECT_GT(max_diff(a.positions, c.positions), 0.01);
    // Heads without an identity are exactly what a batch without people gives them.
    const std::size_t n = head.mesh.vertex_count();
    for (std::size_t i = 1; i < heads.size(); i += 4)
        for (std::size_t j = 0; j < 4 * n; ++j)
            ASSERT_EQ(a.positions[i * 4 * n + j], c.positions[i * 4 * n + j]) << "head " << i;
    EXPECT_EQ(gpu->validation_messages(), 0u);
}

// The FDT stage's eyeball constraint (deform/globe_stage.hpp) on the default head: anger at
// t = 1.25 lifts lid skin over the eyeballs, and deform.comp lifts it as the reference does.
TEST(DeformGpu, LidsGoOverTheEyeballsAsOnTheCpu) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    const qf::Fdt anger = qf::testing::default_fdt("anger");
    std::vector<qf::HeadInstance> heads(3);
    heads[1].fdt = qf::interpolate(anger, 1.25);
    heads[2].fdt = qf::interpolate(anger, 0.6);
    const auto gpu = r->deform(heads);
    expect_match(head, heads, gpu, {});
    // Without the eyeballs the reference puts the same lid skin elsewhere: the lift happened.
    auto mesh = qf::make_deform_mesh(head);
    mesh.globes = {};
    std::vector<float> params(qf::head_param_floats), plain(mesh.vertex_count * 4);
    qf::pack_head_params(mesh, heads[1].fdt, heads[1].faps, {}, params);
    qf::deform_cpu(mesh, params, plain);
    double lifted = 0.0;
    for (std::size_t i = 0; i < plain.size(); ++i)
        lifted =
            std::max(lifted, std::abs(double(gpu.positions[mesh.vertex_count * 4 + i]) - plain[i]));
    EXPECT_GT(lifted, 0.02 * head.fapu.es0);
    EXPECT_EQ(r->validation_messages(), 0u);
}
