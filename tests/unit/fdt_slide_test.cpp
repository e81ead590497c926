// Issue 15, the temple pinch: the FDT's 2D maps pushed forehead and brow skin seen edge-on from
// the front along its normal (into the head at the temples under sad and anger). The FDT stage
// now slides that skin (quadface/fdt_slide.hpp); everything facing the front moves as before.
#include "support/deform_by_fdt.hpp"
#include "unit/head_fixture.hpp"

#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_slide.hpp"
#include "quadface/fdt_to_fap.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace quadface {

namespace {

using testing::deform_by_fdt;

Fdt shipped(const std::string& expression, double t) {
    const FdtLibrary library = load_fdt_library(test::source_dir() + "/scenes/fdt");
    return interpolate(library.at(expression), t);
}

// The same head without normals: no vertex slides, the plain maps of the old FDT stage.
HeadAsset plain_maps(const HeadAsset& head) {
    HeadAsset out = head;
    for (auto& n : out.mesh.normals)
        n = glm::vec3(0.0f);
    return out;
}

// A vertex's region weights in all, and those of the forehead and brow regions (ids 0-3).
struct Shares {
    double total = 0.0, upper = 0.0;
};
Shares shares(const RegionWeights& rw) {
    Shares out;
    for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
        if (rw.region[j] == no_region)
            continue;
        out.total += rw.weight[j];
        if (rw.region[j] <= region_index(Region::BrowRight))
            out.upper += rw.weight[j];
    }
    return out;
}

bool mostly_upper_face(const RegionWeights& rw) {
    const Shares s = shares(rw);
    return s.total >= 0.5 && s.upper >= 0.5 * s.total;
}

// The 95th percentile of |displacement · neutral normal| (ES0) over forehead and brow skin that
// faces away from the front by more than 72 degrees (normal z < 0.3): temples, top of the forehead.
double edge_on_push(const HeadAsset& head, const std::vector<glm::dvec3>& deformed) {
    std::vector<double> along;
    for (std::size_t v = 0; v < deformed.size(); ++v) {
        if (head.mesh.parts[v] != Part::Skin || !mostly_upper_face(head.regions[v]))
            continue;
        const glm::dvec3 n = glm::normalize(glm::dvec3(head.mesh.normals[v]));
        if (glm::dot(n, head.frame.z_axis) > 0.3)
            continue;
        along.push_back(std::abs(glm::dot(deformed[v] - glm::dvec3(head.mesh.positions[v]), n)) /
                        head.fapu.es0);
    }
    EXPECT_GT(along.size(), 40u) << head.name; // the heads have such skin
    std::sort(along.begin(), along.end());
    return along.empty() ? 0.0 : along[along.size() * 95 / 100];
}

std::vector<const HeadAsset*> heads() {
    std::vector<const HeadAsset*> out{&test::makehuman_head()};
    if (const HeadAsset* ict = test::ict_head())
        out.push_back(ict);
    return out;
}

} // namespace

// Measured with the plain maps at t = 1.25: 0.085 (sad) and 0.095 (anger) ES0 on MakeHuman,
// 0.106 and 0.113 on ICT (2-7 mm: the pinch in the silhouette); with the slide 0.015-0.017 and
// 0.004.
TEST(FdtSlide, TheTemplesSlideInsteadOfSinkingUnderSadAndAnger) {
    for (const HeadAsset* head : heads()) {
        for (const char* expression : {"sad", "anger"}) {
            const Fdt fdt = shipped(expression, 1.25);
            const double before = edge_on_push(*head, deform_by_fdt(plain_maps(*head), fdt));
            const double after = edge_on_push(*head, deform_by_fdt(*head, fdt));
            EXPECT_GT(before, 0.05) << head->name << " " << expression;
            EXPECT_LT(after, 0.025) << head->name << " " << expression;
        }
    }
}

// Skin facing the front, and all of the face outside the forehead and brows (lips, lids, nose,
// chin), moves bit for bit as the maps say; only oblique forehead and brow skin slides.
TEST(FdtSlide, EverythingElseMovesExactlyAsTheMapsSay) {
    const HeadAsset& head = test::makehuman_head();
    const Fdt fdt = shipped("surprise", 1.0);
    const auto plain = deform_by_fdt(plain_maps(head), fdt), slid = deform_by_fdt(head, fdt);
    std::size_t sliding = 0, moved = 0;
    for (std::size_t v = 0; v < plain.size(); ++v) {
        const FdtSlide s = fdt_slide(head, v);
        const bool slides = s.axis != glm::vec2(0.0f);
        if (!slides) {
            ASSERT_EQ(plain[v], slid[v]) << v;
            continue;
        }
        ++sliding;
        moved += glm::length(plain[v] - slid[v]) > 1e-4 * head.fapu.es0;
        const glm::dvec3 n = glm::normalize(glm::dvec3(head.mesh.normals[v]));
        EXPECT_LT(glm::dot(n, head.frame.z_axis), 0.7) << v; // never skin facing the front
        EXPECT_GT(shares(head.regions[v]).upper, 0.0) << v;  // forehead or brow skin
    }
    EXPECT_GT(sliding, 100u);
    EXPECT_GT(moved, 50u);
}

// Where the slide is full (edge-on skin wholly in the forehead or brow regions) the new
// displacement has no part along the normal, and it is the tangent one nearest to the map's: the
// xy part it gives up plus the depth it takes (weighted 1 : 0.25) is the least possible.
TEST(FdtSlide, AFullSlideIsTangentAndTheNearestTangentMove) {
    const HeadAsset& head = test::makehuman_head();
    const Fdt fdt = shipped("anger", 1.0);
    const auto plain = deform_by_fdt(plain_maps(head), fdt), slid = deform_by_fdt(head, fdt);
    const FaceFrame& f = head.frame;
    std::size_t checked = 0;
    for (std::size_t v = 0; v < plain.size(); ++v) {
        const auto [total, upper] = shares(head.regions[v]);
        const glm::dvec3 n = glm::normalize(glm::dvec3(head.mesh.normals[v]));
        const glm::dvec3 nf(glm::dot(n, f.x_axis), glm::dot(n, f.y_axis), glm::dot(n, f.z_axis));
        const glm::dvec3 p(head.mesh.positions[v]);
        const glm::dvec3 map = f.to_face(plain[v]) - f.to_face(p);
        if (total <= 0.0 || upper < total || nf.z > 0.3 || glm::length(map) < 1e-3)
            continue;
        const glm::dvec3 got = f.to_face(slid[v]) - f.to_face(p);
        EXPECT_NEAR(glm::dot(got, nf), 0.0, 2e-5) << v;
        // A tangent move (map.xy + e, dz) costs |e|² + 0.25 dz²; the least over all of them is
        // (d·n)² / (n_x² + n_y² + 4 n_z²), and the slide must cost exactly that.
        const double cost =
            std::pow(got.x - map.x, 2) + std::pow(got.y - map.y, 2) + 0.25 * got.z * got.z;
        const double least =
            std::pow(glm::dot(map, nf), 2) / (nf.x * nf.x + nf.y * nf.y + 4.0 * nf.z * nf.z);
        EXPECT_NEAR(cost, least, 1e-6 + 1e-3 * least) << v;
        ++checked;
    }
    EXPECT_GT(checked, 10u);
}

// The feature points move as the mesh under them: FDT -> FAP and the conformity check see the
// slide (make_neutral_face(HeadAsset) carries each FDP's axis), so they agree with the mesh.
TEST(FdtSlide, FeaturePointsFollowTheMeshVertexUnderThem) {
    for (const HeadAsset* head : heads()) {
        const NeutralFace neutral = make_neutral_face(*head);
        const Fdt fdt = shipped("sad", 1.0);
        const FdpPositions moved = apply_fdt(fdt, neutral);
        const auto mesh = deform_by_fdt(*head, fdt);
        std::size_t with_axis = 0;
        for (const auto& [id, vertex] : head->fdp_vertex) {
            if (!neutral.region_weights.contains(id))
                continue;
            with_axis += neutral.slide_axes.contains(id);
            const glm::dvec3 m = head->frame.to_face(mesh[vertex]);
            const glm::dvec3 a = moved.at(id);
            EXPECT_NEAR(a.x, m.x, 2e-5) << head->name << " " << id.to_string();
            EXPECT_NEAR(a.y, m.y, 2e-5) << head->name << " " << id.to_string();
        }
        EXPECT_GT(with_axis, 0u) << head->name; // some points do slide (the outer brows)
    }
}

} // namespace quadface
