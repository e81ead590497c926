// The normals pass's fans (render/fan_adjacency.hpp): every incident triangle of every vertex in
// exactly one fan, with its winding, on a closed mesh, an open one and a non-manifold one; and a
// closed fan reads fewer neighbours than the triangle list.
#include "render/fan_adjacency.hpp"
#include "support/synthetic_head.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace qf = quadface;

namespace {

using Pairs = std::vector<std::array<std::uint32_t, 2>>;

// The (b, c) pairs of each vertex, as the triangle list has them and as its fans spell them.
void expect_same_triangles(const std::vector<std::uint32_t>& indices, std::size_t n) {
    const auto adj = qf::build_adjacency(indices, n);
    const auto fans = qf::render::build_fans(adj, n);
    ASSERT_EQ(fans.offsets.size(), n + 1);
    for (std::size_t v = 0; v < n; ++v) {
        Pairs want, got;
        for (std::uint32_t e = adj.offsets[v]; e < adj.offsets[v + 1]; ++e)
            want.push_back({adj.others[e * 2], adj.others[e * 2 + 1]});
        std::uint32_t prev = 0;
        for (std::uint32_t e = fans.offsets[v]; e < fans.offsets[v + 1]; ++e) {
            const std::uint32_t word = fans.entries[e];
            const std::uint32_t u = word & qf::render::fan_index_mask;
            if ((word & qf::render::fan_start) == 0)
                got.push_back({prev, u});
            else
                EXPECT_LT(e + 1, fans.offsets[v + 1]) << "a fan of no triangle";
            prev = u;
        }
        std::sort(want.begin(), want.end());
        std::sort(got.begin(), got.end());
        EXPECT_EQ(want, got) << "vertex " << v;
    }
}

TEST(FanAdjacency, EveryTriangleOnceWithItsWinding) {
    // A closed fan (vertex 0 inside a hexagon), open fans on the rim.
    std::vector<std::uint32_t> hexagon;
    for (std::uint32_t i = 0; i < 6; ++i)
        hexagon.insert(hexagon.end(), {0, 1 + i, 1 + (i + 1) % 6});
    expect_same_triangles(hexagon, 7);
    // Non-manifold: three triangles on one edge, a duplicate and a degenerate one.
    expect_same_triangles({0, 1, 2, 0, 1, 3, 1, 0, 4, 0, 1, 2, 2, 2, 3}, 5);
    const auto head = qf::testing::make_synthetic_head({.rings = 12, .segments = 16, .seed = 2});
    expect_same_triangles(head.mesh.indices, head.mesh.vertex_count());
}

TEST(FanAdjacency, ClosedFanReadsEachNeighbourOnceAndTheFirstTwice) {
    std::vector<std::uint32_t> hexagon;
    for (std::uint32_t i = 0; i < 6; ++i)
        hexagon.insert(hexagon.end(), {0, 1 + i, 1 + (i + 1) % 6});
    const auto fans = qf::render::build_fans(qf::build_adjacency(hexagon, 7), 7);
    EXPECT_EQ(fans.offsets[1] - fans.offsets[0], 7u); // against 12 in the triangle list
    EXPECT_EQ(fans.entries[0] & qf::render::fan_index_mask, fans.entries[6]);
}

TEST(FanAdjacency, StillFansAreThoseWithoutARegionWeightAnywhereAndKeepTheNeutralNormal) {
    // The flat hexagon of the test above, one rim vertex (1) with a region weight: the centre and
    // the rim neighbours 2 and 6 share a triangle with it, so only 3, 4 and 5 are still.
    std::vector<std::uint32_t> hexagon;
    for (std::uint32_t i = 0; i < 6; ++i)
        hexagon.insert(hexagon.end(), {0, 1 + i, 1 + (i + 1) % 6});
    qf::DeformMesh mesh;
    mesh.vertex_count = 7;
    mesh.positions.assign(7 * 4, 0.0f);
    for (std::size_t i = 0; i < 6; ++i) {
        mesh.positions[(1 + i) * 4] = static_cast<float>(std::cos(double(i) * 1.0471975512));
        mesh.positions[(1 + i) * 4 + 1] = static_cast<float>(std::sin(double(i) * 1.0471975512));
    }
    mesh.weights.assign(7 * 16, 0.0f);
    mesh.indices.assign(7 * 4, 0);    // part 0: skin
    mesh.weights[1 * 16 + 2] = 0.25f; // any slot counts, not only the first
    const auto adj = qf::build_adjacency(hexagon, 7);
    const auto fans = qf::render::build_fans(adj, 7);
    auto still = qf::render::still_fan_normals(mesh, adj, fans);
    ASSERT_EQ(still.size(), 7u * 4);
    std::vector<float> normals(7 * 4);
    qf::compute_normals_cpu(adj, 7, 1, mesh.positions, normals, 1);
    // Without FAP, jaw or eyeball weights, 3-5 are also still in a batch without a head turn.
    for (std::size_t v = 0; v < 7; ++v) {
        EXPECT_EQ(still[v * 4 + 3], v >= 3 && v <= 5 ? qf::render::still_without_head_turn : 0.0f)
            << "vertex " << v;
        for (std::size_t c = 0; c < 3; ++c)
            EXPECT_EQ(still[v * 4 + c], normals[v * 4 + c]) << "vertex " << v;
    }
    EXPECT_NEAR(still[2], 1.0f, 1e-6); // the flat hexagon faces +z
    // A jaw weight on the centre, in every rim fan, leaves 3-5 still in FDT batches only; so does
    // an eyeball vertex there.
    mesh.weights[0 * 16 + 12] = 0.5f;
    still = qf::render::still_fan_normals(mesh, adj, fans);
    for (std::size_t v = 0; v < 7; ++v)
        EXPECT_EQ(still[v * 4 + 3], v >= 3 && v <= 5 ? qf::render::still_in_fdt : 0.0f)
            << "vertex " << v;
    mesh.weights[0 * 16 + 12] = 0.0f;
    mesh.indices[0 * 4 + 3] = static_cast<std::uint32_t>(qf::Part::EyeLeft);
    still = qf::render::still_fan_normals(mesh, adj, fans);
    EXPECT_EQ(still[4 * 4 + 3], qf::render::still_in_fdt);
}

} // namespace
