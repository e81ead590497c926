// The lip and lid splits stored in the head asset (issue 14, Deliver 2): every skin vertex's side
// of the mouth and eye openings, as found at import, with the FDPs of each lip and lid on their
// own side and at most one lip and one lid side per vertex.
#include "head/fap_fields.hpp"
#include "head/geodesic.hpp"
#include "unit/head_fixture.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using namespace quadface;

constexpr unsigned upper_lip = upper_lip_side, lower_lip = lower_lip_side,
                   upper_lid = upper_lid_side, lower_lid = lower_lid_side;

unsigned side_of(const HeadAsset& h, int g, int i) {
    return h.feature_side.at(
        h.fdp_vertex.at(FdpId{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)}));
}

TEST(FeatureSide, TheSplitsAreStoredWithEachFeaturePointOnItsOwnSide) {
    for (const HeadAsset* h : test::both_heads()) {
        SCOPED_TRACE(h->name);
        const std::size_t n = h->mesh.vertex_count();
        ASSERT_EQ(h->feature_side.size(), n);
        for (auto [g, i] : {std::pair{2, 2}, {2, 6}, {2, 7}, {8, 1}, {8, 5}, {8, 6}}) {
            EXPECT_EQ(side_of(*h, g, i) & 3u, upper_lip) << g << "." << i;
        }
        for (auto [g, i] : {std::pair{2, 3}, {2, 8}, {2, 9}, {8, 2}, {8, 7}, {8, 8}}) {
            EXPECT_EQ(side_of(*h, g, i) & 3u, lower_lip) << g << "." << i;
        }
        for (auto [g, i] : {std::pair{3, 1}, {3, 2}, {3, 13}, {3, 14}}) {
            EXPECT_EQ(side_of(*h, g, i) & 12u, upper_lid) << g << "." << i;
        }
        for (auto [g, i] : {std::pair{3, 3}, {3, 4}, {3, 9}, {3, 10}}) {
            EXPECT_EQ(side_of(*h, g, i) & 12u, lower_lid) << g << "." << i;
        }
        // The stored bits are the import's geodesic split, and only skin carries them.
        std::vector<std::uint8_t> skin(n);
        for (std::size_t v = 0; v < n; ++v) {
            skin[v] = h->mesh.parts[v] == Part::Skin ? 1 : 0;
        }
        const auto graph = head_detail::build_edge_graph(h->mesh.positions, h->mesh.indices);
        const head_detail::FieldContext fields{*h, graph, skin, h->fapu.es0, h->name};
        const auto sides = head_detail::feature_sides(fields);
        std::size_t upper = 0, lower = 0, mismatch = 0;
        for (std::size_t v = 0; v < n; ++v) {
            const unsigned b = h->feature_side[v];
            EXPECT_NE(b & 3u, 3u) << v;
            EXPECT_NE(b & 12u, 12u) << v;
            if (skin[v] == 0) {
                EXPECT_EQ(b, 0u) << v;
                continue;
            }
            upper += (b & upper_lip) != 0;
            lower += (b & lower_lip) != 0;
            if (sides.upper_lip[v] < sides.lower_lip[v] && (b & upper_lip) == 0) ++mismatch;
            if (sides.lower_lip[v] < sides.upper_lip[v] && (b & lower_lip) == 0) ++mismatch;
        }
        EXPECT_EQ(mismatch, 0u);
        EXPECT_GT(upper, 100u);
        EXPECT_GT(lower, 100u);
    }
}

} // namespace
