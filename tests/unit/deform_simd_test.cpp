// The head-vectorised CPU deformer against the scalar reference deform_cpu, on every instruction
// set this CPU can run, for head counts that do not fill the 16-lane blocks.
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "support/synthetic_head.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace qf = quadface;
using qf::testing::make_synthetic_head;

namespace {

// The kernels reorder and fuse the float sums; on a mesh of radius ~1 the reference rounds to
// ~1e-7, so 1e-5 of the mesh size is rounding, while any wrong term moves vertices by ≥1e-3.
constexpr double tolerance = 1e-5;

void set_fap(qf::FapFrame& f, int number, double v) {
    f.value[static_cast<std::size_t>(number - 1)] = v;
    f.mask.set(static_cast<std::size_t>(number - 1));
}

enum class Kind { Fdt, Faps, Both, Neutral };

// `heads` parameter blocks of the given kind; FAP heads also turn the jaw, the eyes and the head.
std::vector<float> random_params(const qf::DeformMesh& mesh, std::span<const qf::FapAxis> axes,
                                 std::size_t heads, Kind kind, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<float> params(heads * qf::head_param_floats);
    for (std::size_t h = 0; h < heads; ++h) {
        qf::Fdt fdt = qf::Fdt::neutral();
        qf::FapFrame faps;
        if (kind == Kind::Fdt || kind == Kind::Both) fdt = qf::testing::random_fdt(rng, 0.08);
        if (kind == Kind::Faps || kind == Kind::Both) {
            for (int i = 1; i <= 68; ++i) set_fap(faps, i, 300.0 * u(rng));
            set_fap(faps, 3, 500.0 + 400.0 * u(rng));
            set_fap(faps, 23, 20000.0 * u(rng));
            set_fap(faps, 26, 15000.0 * u(rng));
            set_fap(faps, 48, 1500.0 * u(rng));
            set_fap(faps, 49, 1500.0 * u(rng));
            set_fap(faps, 50, 1500.0 * u(rng));
        }
        qf::pack_head_params(mesh, fdt, faps, axes,
                             std::span(params).subspan(h * qf::head_param_floats,
                                                       qf::head_param_floats));
    }
    return params;
}

std::vector<qf::SimdLevel> runnable_levels() {
    std::vector<qf::SimdLevel> levels{qf::SimdLevel::Portable};
    if (qf::best_simd_level() != qf::SimdLevel::Portable) levels.push_back(qf::SimdLevel::Avx2);
    if (qf::best_simd_level() == qf::SimdLevel::Avx512) levels.push_back(qf::SimdLevel::Avx512);
    return levels;
}

struct Compared {
    double max_diff = 0.0;  // max |simd − reference| over all components
    double max_moved = 0.0; // max |reference − rest| (the deformation was not trivial)
};

Compared compare(const qf::DeformMesh& mesh, const std::vector<float>& params,
                 qf::SimdLevel level, unsigned threads) {
    const std::size_t heads = params.size() / qf::head_param_floats;
    std::vector<float> ref(heads * mesh.vertex_count * 4), fast(ref.size(), -7.0f);
    qf::deform_cpu(mesh, params, ref, 1);
    qf::deform_cpu_simd(mesh, params, fast, threads, level);
    Compared c;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        c.max_diff = std::max(c.max_diff, std::abs(double(ref[i]) - double(fast[i])));
        const std::size_t v = (i / 4) % mesh.vertex_count;
        c.max_moved = std::max(c.max_moved, std::abs(double(ref[i]) - mesh.positions[v * 4 + i % 4]));
    }
    return c;
}

} // namespace

TEST(DeformSimd, MatchesTheReferenceForEveryPathLevelAndRaggedHeadCount) {
    const auto head = make_synthetic_head({.rings = 30, .segments = 40, .seed = 4, .jitter = 0.15f});
    const auto mesh = qf::make_deform_mesh(head);
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    std::uint32_t seed = 100;
    for (const Kind kind : {Kind::Fdt, Kind::Faps, Kind::Both}) {
        for (const std::size_t heads : {1u, 3u, 15u, 16u, 17u, 37u}) {
            const auto params = random_params(mesh, axes, heads, kind, ++seed);
            for (const auto level : runnable_levels()) {
                const Compared c = compare(mesh, params, level, 2);
                SCOPED_TRACE(std::string(qf::simd_level_name(level)) + ", " +
                             std::to_string(heads) + " heads, kind " +
                             std::to_string(static_cast<int>(kind)));
                EXPECT_LE(c.max_diff, tolerance);
                EXPECT_GT(c.max_moved, 0.01);
            }
        }
    }
}

TEST(DeformSimd, MixedBlocksSkipNothingThatMoves) {
    // One FAP head among FDT-only heads: the block's FAP and rotation terms must still apply to
    // that lane, and the FDT-only lanes must be unaffected by them.
    const auto head = make_synthetic_head({.rings = 20, .segments = 24, .seed = 8});
    const auto mesh = qf::make_deform_mesh(head);
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    auto params = random_params(mesh, axes, 20, Kind::Fdt, 5);
    const auto fap = random_params(mesh, axes, 1, Kind::Faps, 6);
    std::copy(fap.begin(), fap.end(), params.begin() + 9 * qf::head_param_floats);
    const Compared c = compare(mesh, params, qf::SimdLevel::Auto, 1);
    EXPECT_LE(c.max_diff, tolerance);
    EXPECT_GT(c.max_moved, 0.01);
}

TEST(DeformSimd, NeutralIsExactlyTheRestPose) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    const auto params = random_params(mesh, {}, 5, Kind::Neutral, 1);
    std::vector<float> out(5 * mesh.vertex_count * 4);
    qf::deform_cpu_simd(mesh, params, out);
    for (std::size_t h = 0; h < 5; ++h)
        for (std::size_t i = 0; i < mesh.vertex_count * 4; ++i) // w: 1 out, slide depth in
            ASSERT_EQ(out[h * mesh.vertex_count * 4 + i], i % 4 == 3 ? 1.0f : mesh.positions[i])
                << h << " " << i;
}

TEST(DeformSimd, ThreadCountDoesNotChangeTheResult) {
    const auto head = make_synthetic_head({.rings = 60, .segments = 80, .seed = 2});
    const auto mesh = qf::make_deform_mesh(head);
    const auto axes = qf::testing::synthetic_fap_axes(head.fapu.es0 / 1024);
    const auto params = random_params(mesh, axes, 19, Kind::Both, 3);
    std::vector<float> a(19 * mesh.vertex_count * 4), b(a.size());
    qf::deform_cpu_simd(mesh, params, a, 1);
    qf::deform_cpu_simd(mesh, params, b, 2);
    EXPECT_EQ(a, b);
}

TEST(DeformSimd, SizeContractIsChecked) {
    const auto head = make_synthetic_head();
    const auto mesh = qf::make_deform_mesh(head);
    std::vector<float> params(2 * qf::head_param_floats), out(2 * mesh.vertex_count * 4 - 4);
    EXPECT_THROW(qf::deform_cpu_simd(mesh, params, out), qf::Error);
    std::vector<float> ragged(qf::head_param_floats + 3), one(mesh.vertex_count * 4);
    EXPECT_THROW(qf::deform_cpu_simd(mesh, ragged, one), qf::Error);
}
