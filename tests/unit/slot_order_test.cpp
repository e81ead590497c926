// The deform pass's vertex order (render/gpu_mesh.hpp SlotOrder): vertices grouped by their count
// of non-zero region slots, those slots moved first. Deforming the reordered mesh must give the
// same positions, bit for bit, as the head's own order; the GPU twin relies on it.
#include "quadface/deform.hpp"
#include "render/gpu_mesh.hpp"
#include "support/synthetic_head.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace qf = quadface;

namespace {

TEST(SlotOrder, GroupsByNonZeroSlotsAndDeformsBitIdentically) {
    auto head = qf::testing::make_synthetic_head({.rings = 20, .segments = 24, .seed = 3});
    // Punch holes into some vertices' slots (zero weights between non-zero ones), so every
    // count 0-4 occurs and compaction has to move slots.
    std::mt19937 rng(5);
    std::size_t holes = 0;
    for (auto& r : head.regions) {
        if (r.weight[0] == 0.0f)
            continue;
        for (std::size_t j = 0; j < 4; ++j)
            if (rng() % 3 == 0) {
                r.weight[j] = 0.0f;
                ++holes;
            }
    }
    ASSERT_GT(holes, 10u);
    const qf::DeformMesh original = qf::make_deform_mesh(head);
    qf::DeformMesh compacted = original;
    const auto slots = qf::render::order_by_region_slots(compacted);
    const qf::DeformMesh device = qf::render::permuted(compacted, slots.order);
    const std::size_t n = original.vertex_count;

    ASSERT_EQ(slots.group_begin.front(), 0u);
    ASSERT_EQ(slots.group_begin.back(), n);
    for (std::size_t k = 0; k <= 4; ++k) {
        EXPECT_LT(slots.group_begin[k], slots.group_begin[k + 1]) << "no vertex with " << k;
        for (std::uint32_t i = slots.group_begin[k]; i < slots.group_begin[k + 1]; ++i) {
            const float* w = &device.weights[i * 16];
            const std::uint32_t ids = device.indices[i * 4];
            for (std::size_t j = 0; j < 4; ++j) {
                EXPECT_EQ(w[j] != 0.0f, j < k) << "vertex " << i << " slot " << j;
                EXPECT_EQ(((ids >> (8 * j)) & 0xffu) == 0xffu, j >= k);
            }
        }
    }
    for (std::size_t v = 0; v < n; ++v)
        EXPECT_EQ(slots.order[slots.rank[v]], v);

    std::vector<float> params(3 * qf::head_param_floats);
    const auto axes = qf::standard_fap_axes(head.fapu);
    for (std::size_t h = 0; h < 3; ++h)
        qf::pack_head_params(
            original, qf::testing::random_fdt(rng, 0.1), {}, axes,
            std::span(params).subspan(h * qf::head_param_floats, qf::head_param_floats));
    std::vector<float> a(3 * n * 4), b(a.size());
    qf::deform_cpu(original, params, a, 1);
    qf::deform_cpu(device, params, b, 1);
    bool moved = false;
    for (std::size_t h = 0; h < 3; ++h)
        for (std::size_t i = 0; i < n; ++i) {
            const float* want = &a[(h * n + slots.order[i]) * 4];
            const float* got = &b[(h * n + i) * 4];
            EXPECT_EQ(std::memcmp(want, got, 16), 0) << "head " << h << " vertex " << i;
            moved = moved || want[0] != original.positions[slots.order[i] * 4];
        }
    EXPECT_TRUE(moved);
}

// Issue 16, FAP grouping: FAP slots 0-6 are compacted too (slot 7, where a lid turns, stays), and
// the finer groups split each region group by FAP slots; the FAP path deforms bit-identically.
TEST(SlotOrder, FapSlotsAreCompactedIntoGroupsAndTheFapPathDeformsBitIdentically) {
    auto head = qf::testing::make_synthetic_head({.rings = 20, .segments = 24, .seed = 4});
    std::mt19937 rng(9);
    for (auto& f : head.influences)
        for (std::size_t k = 0; k < qf::max_faps_per_vertex; ++k)
            if (rng() % 3 == 0)
                f.weight[k] = 0.0f;
    const qf::DeformMesh original = qf::make_deform_mesh(head);
    qf::DeformMesh compacted = original;
    const auto slots = qf::render::order_by_region_slots(compacted);
    const qf::DeformMesh device = qf::render::permuted(compacted, slots.order);
    const std::size_t n = original.vertex_count;

    ASSERT_FALSE(slots.groups.empty());
    EXPECT_EQ(slots.groups.front().begin, 0u);
    EXPECT_EQ(slots.groups.back().end, n);
    std::size_t partial = 0;
    for (std::size_t g = 0; g < slots.groups.size(); ++g) {
        const auto& group = slots.groups[g];
        if (g > 0) {
            EXPECT_EQ(group.begin, slots.groups[g - 1].end);
        }
        EXPECT_GE(group.begin, slots.group_begin[group.region_slots]);
        EXPECT_LE(group.end, slots.group_begin[group.region_slots + 1]);
        for (std::uint32_t i = group.begin; i < group.end; ++i) {
            const float* w = &device.weights[i * 16 + 4];
            std::uint32_t used = 0;
            for (std::uint32_t k = 0; k < 7; ++k) {
                const std::uint32_t id =
                    (device.indices[i * 4 + 1 + k / 4] >> (8 * (k % 4))) & 0xffu;
                if (w[k] != 0.0f) {
                    EXPECT_EQ(k, used) << "vertex " << i << ": a FAP slot after an empty one";
                    EXPECT_NE(id, 0xffu);
                    ++used;
                } else {
                    EXPECT_EQ(id, 0xffu) << "vertex " << i << ": an empty slot keeps its FAP";
                }
            }
            EXPECT_LE(used, group.fap_slots) << "vertex " << i;
            EXPECT_EQ(w[7] != 0.0f, group.fap_last) << "vertex " << i;
            partial += used > 0 && used < 7;
        }
    }
    EXPECT_GT(partial, 10u);

    std::vector<float> params(2 * qf::head_param_floats);
    const auto axes = qf::testing::synthetic_fap_axes(0.01);
    for (std::size_t h = 0; h < 2; ++h) {
        qf::FapFrame faps;
        for (int f = 3; f <= static_cast<int>(qf::fap_count); ++f)
            faps.set(f, static_cast<double>(rng() % 200) - 100.0);
        qf::pack_head_params(
            original, qf::Fdt::neutral(), faps, axes,
            std::span(params).subspan(h * qf::head_param_floats, qf::head_param_floats));
    }
    std::vector<float> a(2 * n * 4), b(a.size());
    qf::deform_cpu(original, params, a, 1);
    qf::deform_cpu(device, params, b, 1);
    for (std::size_t h = 0; h < 2; ++h)
        for (std::size_t i = 0; i < n; ++i)
            EXPECT_EQ(std::memcmp(&a[(h * n + slots.order[i]) * 4], &b[(h * n + i) * 4], 16), 0)
                << "head " << h << " vertex " << i;
}

TEST(SlotOrder, WithTrianglesTheStillFansComeFirstInTheirGroups) {
    // Issue 16: normals.comp skips the vertices on no triangle with a region weight in FDT-only
    // batches; ordered first within each group, they fill whole subgroups.
    const auto head = qf::testing::make_synthetic_head({.rings = 20, .segments = 24, .seed = 3});
    qf::DeformMesh plain = qf::make_deform_mesh(head), with_still = plain;
    const auto a = qf::render::order_by_region_slots(plain);
    const auto b = qf::render::order_by_region_slots(with_still, head.mesh.indices);
    EXPECT_EQ(a.group_begin, b.group_begin);
    const std::size_t n = plain.vertex_count;
    std::vector<bool> moving(n, false);
    for (std::size_t t = 0; t < head.mesh.indices.size(); t += 3) {
        bool any = false;
        for (std::size_t k = 0; k < 3; ++k)
            any = any || with_still.weights[head.mesh.indices[t + k] * 16] != 0.0f;
        for (std::size_t k = 0; k < 3 && any; ++k)
            moving[head.mesh.indices[t + k]] = true;
    }
    std::size_t still = 0, runs = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const bool s = !moving[b.order[i]];
        still += s ? 1 : 0;
        if (s && (i == 0 || moving[b.order[i - 1]]))
            ++runs;
    }
    ASSERT_GT(still, 20u);
    // One run per (FAP slots, slot 7) group of the 0-region vertices at most, each at the group's
    // start; the groups carry the same slot counts as without triangles.
    EXPECT_LE(runs, 8u);
    for (const auto& g : b.groups) {
        bool seen_moving = false;
        for (std::uint32_t i = g.begin; i < g.end; ++i) {
            if (moving[b.order[i]])
                seen_moving = true;
            else
                EXPECT_FALSE(seen_moving) << "a still vertex after a moving one at " << i;
        }
    }
    std::size_t a_vertices = 0, b_vertices = 0;
    for (const auto& g : a.groups)
        a_vertices += (g.end - g.begin) * (g.region_slots * 100 + g.fap_slots * 2 + g.fap_last);
    for (const auto& g : b.groups)
        b_vertices += (g.end - g.begin) * (g.region_slots * 100 + g.fap_slots * 2 + g.fap_last);
    EXPECT_EQ(a_vertices, b_vertices);
}

} // namespace
