// The FDT stage's eyeball constraint (engine/src/deform/globe_stage.hpp): sad, anger and smile
// moved lid skin into the eyeballs at the same depth, and white eyeball showed through the lids
// above the outer corners in the default sheet. Lid skin now goes over the globe, in depth only.
#include "unit/head_fixture.hpp"

#include "deform/globe_stage.hpp"
#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace quadface {

namespace {

Fdt shipped(const std::string& expression, double t) {
    const FdtLibrary library = load_fdt_library(test::source_dir() + "/scenes/fdt");
    return interpolate(library.at(expression), t);
}

std::vector<glm::dvec3> positions_of(const std::vector<float>& out) {
    std::vector<glm::dvec3> p(out.size() / 4);
    for (std::size_t v = 0; v < p.size(); ++v)
        p[v] = {out[4 * v], out[4 * v + 1], out[4 * v + 2]};
    return p;
}

// The head deformed by the reference (or the SIMD) kernel, with or without its eyeballs.
std::vector<glm::dvec3> deform(const HeadAsset& head, const Fdt& fdt, bool globes, bool simd) {
    DeformMesh mesh = make_deform_mesh(head);
    if (!globes)
        mesh.globes = {};
    std::vector<float> params(head_param_floats);
    pack_head_params(mesh, fdt, FapFrame{}, {}, params);
    std::vector<float> out(mesh.vertex_count * 4);
    if (simd)
        deform_cpu_simd(mesh, params, out, 0);
    else
        deform_cpu(mesh, params, out, 0);
    return positions_of(out);
}

// An eyeball as this test sees it, independently of the stage's own fit: its centre and the
// outermost of its vertices between 30 and 90 degrees from the face's forward axis (the sclera,
// not the cornea's bulge), in face units.
struct Sclera {
    glm::dvec3 centre{0.0};
    double radius = 0.0;
};
Sclera sclera(const HeadAsset& head, int eye) {
    const FaceFrame& f = head.frame;
    Sclera s{f.to_face(glm::dvec3(head.rigid.eye_centre[eye])), 0.0};
    for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
        if (head.mesh.parts[v] != (eye == 0 ? Part::EyeLeft : Part::EyeRight))
            continue;
        const glm::dvec3 q = f.to_face(glm::dvec3(head.mesh.positions[v])) - s.centre;
        if (q.z >= 0.0 && q.z <= 0.866 * glm::length(q))
            s.radius = std::max(s.radius, glm::length(q));
    }
    return s;
}

// Skin vertices in front of an eyeball's centre, outside it at neutral, that end up more than
// 0.005 ES0 inside it.
std::size_t skin_inside_the_eyes(const HeadAsset& head, const std::vector<glm::dvec3>& deformed) {
    const Sclera eyes[2] = {sclera(head, 0), sclera(head, 1)};
    std::size_t count = 0;
    for (std::size_t v = 0; v < deformed.size(); ++v) {
        if (head.mesh.parts[v] != Part::Skin)
            continue;
        const glm::dvec3 p0 = head.frame.to_face(glm::dvec3(head.mesh.positions[v]));
        const glm::dvec3 p1 = head.frame.to_face(deformed[v]);
        for (const Sclera& s : eyes) {
            count += p0.z > s.centre.z && glm::length(p0 - s.centre) >= s.radius &&
                     glm::length(p1 - s.centre) < s.radius - 0.005;
        }
    }
    return count;
}

} // namespace

// Measured at t = 1.25 without the constraint (skin vertices > 0.005 ES0 inside): MakeHuman sad
// 74, anger 153, smile 128; ICT 26, 166, 159. With it: none, on either kernel.
TEST(GlobeStage, LidSkinGoesOverTheEyeballNotIntoIt) {
    for (const HeadAsset* head : test::both_heads()) {
        for (const char* expression : {"sad", "anger", "smile"}) {
            const Fdt fdt = shipped(expression, 1.25);
            const std::size_t before =
                skin_inside_the_eyes(*head, deform(*head, fdt, false, false));
            EXPECT_GT(before, 20u) << head->name << " " << expression;
            EXPECT_EQ(skin_inside_the_eyes(*head, deform(*head, fdt, true, false)), 0u)
                << head->name << " " << expression << " (without: " << before << ")";
            EXPECT_EQ(skin_inside_the_eyes(*head, deform(*head, fdt, true, true)), 0u)
                << head->name << " " << expression << " (SIMD kernel)";
        }
    }
}

// The lift is in depth only, forwards, and only where the skin would have gone in: x and y stay
// what the maps say (so FDT -> FAP values and the conformity check, which read the feature
// points' x and y, are unchanged), and every other vertex moves bit for bit as before.
TEST(GlobeStage, OnlyTheDepthOfLidSkinChangesAndOnlyForwards) {
    const HeadAsset& head = test::makehuman_head();
    const Fdt fdt = shipped("anger", 1.25);
    const auto plain = deform(head, fdt, false, false), lifted = deform(head, fdt, true, false);
    const FaceFrame& f = head.frame;
    std::size_t changed = 0;
    double most = 0.0;
    for (std::size_t v = 0; v < plain.size(); ++v) {
        if (plain[v] == lifted[v])
            continue;
        ++changed;
        const glm::dvec3 a = f.to_face(plain[v]), b = f.to_face(lifted[v]);
        EXPECT_NEAR(a.x, b.x, 1e-6) << v;
        EXPECT_NEAR(a.y, b.y, 1e-6) << v;
        EXPECT_GT(b.z, a.z) << v;
        most = std::max(most, b.z - a.z);
        EXPECT_EQ(head.mesh.parts[v], Part::Skin) << v;
        const double to_eye =
            std::min(glm::length(f.to_face(glm::dvec3(head.mesh.positions[v])) -
                                 f.to_face(glm::dvec3(head.rigid.eye_centre[0]))),
                     glm::length(f.to_face(glm::dvec3(head.mesh.positions[v])) -
                                 f.to_face(glm::dvec3(head.rigid.eye_centre[1]))));
        EXPECT_LT(to_eye, 0.8) << v; // around the eyes, nowhere else
    }
    EXPECT_GT(changed, 50u);
    EXPECT_GT(most, 0.05); // a visible lift, ES0
    EXPECT_LT(most, 0.4);  // not a spike
}

// t = 0 is the neutral bit for bit, with the constraint in place (a vertex the maps leave where
// it is is never lifted, not even by a rounding of the sphere's radius).
TEST(GlobeStage, TZeroIsTheNeutralBitForBit) {
    for (const HeadAsset* head : test::both_heads()) {
        const auto still = deform(*head, shipped("anger", 0.0), true, false);
        const auto still_simd = deform(*head, shipped("anger", 0.0), true, true);
        for (std::size_t v = 0; v < still.size(); ++v) {
            ASSERT_EQ(still[v], glm::dvec3(head->mesh.positions[v])) << head->name << " " << v;
            ASSERT_EQ(still_simd[v], glm::dvec3(head->mesh.positions[v])) << head->name << " " << v;
        }
    }
}

// The stage's eyeballs: centres where the heads' eyes are, radii those of the scleras (MakeHuman
// 0.27 ES0; a human eyeball of 24 mm against an eye separation of ~63 mm is 0.19 ES0 in radius,
// and stylised or scanned heads differ, so only a plausible range is asserted).
TEST(GlobeStage, TheEyeballsAreTheHeadsScleras) {
    for (const HeadAsset* head : test::both_heads()) {
        const std::array<float, 8> g = deform_detail::eyeball_globes(*head);
        for (int eye = 0; eye < 2; ++eye) {
            const Sclera s = sclera(*head, eye);
            const float* e = &g[4 * static_cast<std::size_t>(eye)];
            EXPECT_NEAR(glm::length(glm::dvec3(e[0], e[1], e[2]) - s.centre), 0.0, 1e-6);
            EXPECT_GT(e[3], 0.15f) << head->name;
            EXPECT_LT(e[3], 0.35f) << head->name;
            EXPECT_LE(e[3], s.radius + 1e-6) << head->name; // not the cornea's bulge
            EXPECT_GT(e[3], s.radius - 0.03) << head->name;
        }
        EXPECT_GT(g[0], 0.0f) << head->name; // the left eye on the face's left (+x)
        EXPECT_LT(g[4], 0.0f) << head->name;
    }
}

} // namespace quadface
