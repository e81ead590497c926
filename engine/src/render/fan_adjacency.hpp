#pragma once
// The normals pass's adjacency: each vertex's incident triangles as fans of neighbours, so that a
// neighbour shared by two consecutive triangles is read once. A fan u0, u1, …, uk stands for the
// triangles (v, u0, u1), (v, u1, u2), …, (v, uk−1, uk) in winding order; a closed fan repeats u0
// at its end. On lavapipe every neighbour read is a gather, so ~7 reads per vertex replace the
// 12 of the triangle list (valence 6). No Vulkan types: tested on the CPU.
#include "quadface/deform.hpp"

#include <cstdint>
#include <vector>

namespace quadface::render {

inline constexpr std::uint32_t fan_start = 1u << 31; ///< this entry begins a new fan
inline constexpr std::uint32_t fan_index_mask = fan_start - 1;

struct FanAdjacency {
    std::vector<std::uint32_t>
        offsets; ///< vertex_count + 1: entries of v are [offsets[v], offsets[v+1])
    std::vector<std::uint32_t> entries; ///< neighbour index, | fan_start on each fan's first
};

/// Whether vertex v can move in a batch whose FDT, FAP and rigid stages run with the head rows at
/// the identity (no head turn) and no identity stage: a region weight, a FAP weight (slots 0-7),
/// a jaw weight or an eyeball. deform.comp leaves every other vertex exactly at its rest position
/// then (a zero weight cancels its term exactly; identity rows reproduce p).
bool moves_without_head_turn(const DeformMesh& mesh, std::size_t v);

/// still_fan_normals' flags (w): the fan is at rest in an FDT-only batch; in a batch without a
/// head turn or identity (moves_without_head_turn false over the whole fan).
inline constexpr float still_in_fdt = 1.0f, still_without_head_turn = 3.0f;

/// Per vertex, 4 floats: its neutral normal (compute_normals_cpu over the mesh's positions) and
/// w = still_in_fdt where neither the vertex nor any fan neighbour has a non-zero region weight,
/// still_without_head_turn where none of them moves_without_head_turn either, else 0. Such a fan
/// stays exactly at rest in those batches (deform.comp's vertices without weights only store
/// their position), so its normal is this one and its compression exactly 0: normals.comp's
/// still-fan path writes those instead of gathering the fan (issue 16). Bit 1 of w is the FDT
/// flag, bit 2 the other, matching the pass's still_fans push constant.
std::vector<float> still_fan_normals(const DeformMesh& mesh, const VertexAdjacency& adjacency,
                                     const FanAdjacency& fans);

/// Chains every vertex's triangles (adjacency.others pairs) into fans; every triangle lands in
/// exactly one fan. Throws Error(Input) for meshes of 2^31 vertices or more.
FanAdjacency build_fans(const VertexAdjacency& adjacency, std::size_t vertex_count);

} // namespace quadface::render
