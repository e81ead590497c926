// Issue 19: identities. The identity stage of the CPU deformer (the shader's twin is checked in
// tests/gpu/deform_gpu_test.cpp), the people's FAPUs and frames, the basis on disk, and the ICT
// basis built from ../shared's 100 identities.
#include "head_fixture.hpp"
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/identity.hpp"
#include "support/scratch.hpp"
#include "support/synthetic_head.hpp"
#include "support/synthetic_identity.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

namespace qf = quadface;

namespace {

// `globes`: the eyeballs the FDT stage keeps lids out of, when not the head's own fit.
std::vector<float> deform(const qf::HeadAsset& head, const std::vector<qf::Fdt>& fdts,
                          const std::vector<std::vector<float>>& people,
                          const std::array<float, 8>* globes = nullptr) {
    auto mesh = qf::make_deform_mesh(head);
    if (globes != nullptr)
        mesh.globes = *globes;
    std::vector<float> params(fdts.size() * qf::head_param_floats);
    for (std::size_t i = 0; i < fdts.size(); ++i) {
        const auto block = std::span(params).subspan(i * qf::head_param_floats,
                                                     qf::head_param_floats);
        qf::pack_head_params(mesh, fdts[i], {}, {}, block);
        qf::pack_identity(people[i], block);
    }
    std::vector<float> out(fdts.size() * mesh.vertex_count * 4);
    qf::deform_cpu(mesh, params, out);
    return out;
}

double max_diff(std::span<const float> a, std::span<const float> b) {
    double m = 0.0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        m = std::max(m, std::abs(double(a[i]) - double(b[i])));
    return m;
}

} // namespace

TEST(IdentityStage, NeutralPersonIsTheHeadPlusItsOffset) {
    auto head = qf::testing::make_synthetic_head();
    qf::testing::add_synthetic_identity(head);
    const auto& c = head.identity.people[1];
    const auto out = deform(head, {qf::Fdt::neutral()}, {c});
    const auto person = qf::person_positions(head, c);
    double worst = 0.0, moved = 0.0;
    for (std::size_t v = 0; v < person.size(); ++v)
        for (int k = 0; k < 3; ++k) {
            worst = std::max(worst, double(std::abs(out[4 * v + std::size_t(k)] - person[v][k])));
            moved = std::max(moved, double(std::abs(person[v][k] - head.mesh.positions[v][k])));
        }
    EXPECT_LE(worst, 1e-5);
    EXPECT_GT(moved, 0.01) << "the person differs from the head";
}

TEST(IdentityStage, AnExpressionOnAPersonIsTheExpressionOnThatPersonsMesh) {
    auto head = qf::testing::make_synthetic_head();
    qf::testing::add_synthetic_identity(head);
    std::mt19937 rng(3);
    const qf::Fdt fdt = qf::testing::random_fdt(rng, 0.08);
    const auto& c = head.identity.people[2];
    const auto with_stage = deform(head, {fdt}, {c});
    // The same head with the person's neutral baked into its mesh and no basis.
    qf::HeadAsset baked = head;
    baked.mesh.positions = qf::person_positions(head, c);
    baked.identity = {};
    // With the head's eyeballs: a person keeps to them from its own neutral (globe_stage.hpp).
    const auto globes = qf::make_deform_mesh(head).globes;
    const auto reference = deform(baked, {fdt}, {{}}, &globes);
    EXPECT_LE(max_diff(with_stage, reference), 1e-5);
}

TEST(IdentityStage, NoCoefficientsLeaveTheDeformationBitForBit) {
    auto head = qf::testing::make_synthetic_head();
    std::mt19937 rng(5);
    const std::vector<qf::Fdt> fdts{qf::testing::random_fdt(rng, 0.08), qf::Fdt::neutral()};
    const auto without_basis = deform(head, fdts, {{}, {}});
    qf::testing::add_synthetic_identity(head);
    const auto with_basis = deform(head, fdts, {{}, {}});
    ASSERT_EQ(without_basis.size(), with_basis.size());
    EXPECT_EQ(0, std::memcmp(without_basis.data(), with_basis.data(), 4 * with_basis.size()));
}

TEST(IdentityStage, MixedBatchesAgreeWithTheSimdKernel) {
    auto head = qf::testing::make_synthetic_head();
    qf::testing::add_synthetic_identity(head);
    const auto mesh = qf::make_deform_mesh(head);
    std::mt19937 rng(9);
    const std::size_t heads = 20;
    std::vector<float> params(heads * qf::head_param_floats);
    for (std::size_t i = 0; i < heads; ++i) {
        const auto block = std::span(params).subspan(i * qf::head_param_floats,
                                                     qf::head_param_floats);
        qf::pack_head_params(mesh, qf::testing::random_fdt(rng, 0.05), {}, {}, block);
        if (i % 3 != 0) qf::pack_identity(head.identity.people[i % 4], block);
    }
    std::vector<float> a(heads * mesh.vertex_count * 4), b(a.size());
    qf::deform_cpu(mesh, params, a);
    qf::deform_cpu_simd(mesh, params, b);
    EXPECT_LE(max_diff(a, b), 1e-5);
}

TEST(IdentityStage, BadCoefficientsAreUsageErrors) {
    std::vector<float> block(qf::head_param_floats);
    EXPECT_THROW(qf::pack_identity(std::vector<float>(qf::max_identity_components + 1), block),
                 qf::Error);
    EXPECT_THROW(qf::pack_identity(std::vector<float>{NAN}, block), qf::Error);
    auto head = qf::testing::make_synthetic_head();
    EXPECT_THROW(qf::identity_of(head.identity, 0), qf::Error); // no basis
    qf::testing::add_synthetic_identity(head);
    EXPECT_THROW(qf::identity_of(head.identity, 4), qf::Error);
    const qf::IdentityRig rig(head);
    EXPECT_THROW(rig.person(std::vector<float>(2, 0.0f)), qf::Error); // 5 components
}

TEST(Identity, RandomPeopleAreDeterministicAndWithinTheRange) {
    auto head = qf::testing::make_synthetic_head();
    qf::testing::add_synthetic_identity(head);
    const auto a = qf::random_identity(head.identity, 11);
    EXPECT_EQ(a, qf::random_identity(head.identity, 11));
    EXPECT_NE(a, qf::random_identity(head.identity, 12));
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_GE(a[k], head.identity.lo[k]);
        EXPECT_LE(a[k], head.identity.hi[k]);
    }
    const auto crowd = qf::draw_people(head.identity, 6, 3);
    ASSERT_EQ(crowd.size(), 6u);
    for (std::size_t j = 0; j < crowd.size(); j += 2) // even places: source people
        EXPECT_NE(std::find(head.identity.people.begin(), head.identity.people.end(), crowd[j]),
                  head.identity.people.end());
}

TEST(Identity, APersonsFapusAndFrameFollowItsFeaturePoints) {
    qf::HeadAsset head = qf::test::makehuman_head();
    qf::testing::add_synthetic_identity(head);
    const auto& c = head.identity.people[0];
    const qf::PersonShape p = qf::IdentityRig(head).person(c);
    const auto moved = qf::person_positions(head, c);
    qf::FdpPositions fdps;
    for (const auto& [id, v] : head.fdp_vertex) fdps[id] = glm::dvec3(moved[v]);
    const qf::Fapu expected = qf::compute_fapu(fdps, "test");
    EXPECT_NEAR(p.fapu.es0, expected.es0, 1e-5);
    EXPECT_NEAR(p.fapu.mns0, expected.mns0, 1e-5);
    EXPECT_NEAR(p.fapu.mw0, expected.mw0, 1e-5);
    EXPECT_GT(std::abs(p.fapu.es0 - head.fapu.es0), 1e-3) << "the person's eyes sit differently";
    EXPECT_NEAR(p.frame.origin.y, qf::face_frame_from_fdps(fdps, "test").origin.y, 1e-5);
}

TEST(Identity, TheBasisSurvivesSaveAndLoad) {
    const qf::HeadAsset* ict = qf::test::ict_identity_head();
    if (ict == nullptr) GTEST_SKIP() << "../shared has no ICT identities";
    const auto dir = qf::testing::fresh_dir("identity-roundtrip");
    qf::save_head(*ict, dir.string());
    const qf::HeadAsset back = qf::load_head(dir.string());
    std::filesystem::remove_all(dir);
    EXPECT_EQ(back.identity.components, ict->identity.components);
    EXPECT_EQ(back.identity.mean, ict->identity.mean);
    EXPECT_EQ(back.identity.basis, ict->identity.basis);
    EXPECT_EQ(back.identity.people, ict->identity.people);
}

TEST(Identity, IctBasisHoldsTheHundredPeople) {
    const qf::HeadAsset* ict = qf::test::ict_identity_head();
    if (ict == nullptr) GTEST_SKIP() << "../shared has no ICT identities";
    const qf::IdentityBasis& b = ict->identity;
    EXPECT_EQ(b.components, 31u);
    EXPECT_EQ(b.people.size(), 100u);
    EXPECT_GT(b.explained, 0.8);
    EXPECT_LT(b.explained, 1.0);
    std::printf("ICT identity basis: %zu components keep %.2f %% of the variance; worst rebuilt "
                "vertex %.3f cm\n", b.components, 100.0 * b.explained, b.max_error);
    // Each component is centred over the people with unit variance.
    for (std::size_t k = 0; k < b.components; ++k) {
        double sum = 0.0, sq = 0.0;
        for (const auto& p : b.people) sum += p[k], sq += double(p[k]) * p[k];
        EXPECT_NEAR(sum / 100.0, 0.0, 1e-3);
        EXPECT_NEAR(sq / 99.0, 1.0, 1e-3);
        EXPECT_LT(b.lo[k], 0.0f);
        EXPECT_GT(b.hi[k], 0.0f);
    }
    // People differ: FAPUs spread over the hundred.
    const qf::IdentityRig rig(*ict);
    double lo = 1e9, hi = 0.0;
    for (std::size_t i = 0; i < b.people.size(); i += 9) {
        const double es0 = rig.person(b.people[i]).fapu.es0;
        lo = std::min(lo, es0), hi = std::max(hi, es0);
    }
    EXPECT_GT(hi / lo, 1.03) << "eye separations of the people";
}
