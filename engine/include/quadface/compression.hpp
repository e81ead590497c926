#pragma once
// Local compression of a deformed surface against its neutral (issue 15, expression wrinkles):
// the CPU twin of shaders/compression.glsl, which the normals pass runs beside the normals.
//
// Per vertex v with neighbours u_k (the normals pass's fan entries), in the tangent plane
// (t1, t2) of the neutral surface at v:
//   e_k  = p_uk − p_v (neutral),  e'_k the same edge deformed,  L_k² = |e_k|²
//   ε_k  = (|e'_k|² − L_k²) / (2 L_k²)          the edge's Green strain
//   E    = the symmetric 2×2 strain (E11, E12, E22) fitting ε_k ≈ ûᵀ E û in least squares, where
//          û is e_k projected on the plane and normalised: E = Σ_k g_k (|e'_k|² − L_k²) with
//          g_k = M⁻¹ r_k / (2 L_k²), r_k = (û1², 2 û1 û2, û2²), M = Σ r_k r_kᵀ (all neutral data,
//          built once: build_compression_rest)
//   λ    = the smaller eigenvalue of E;  s = sqrt(1 + 2λ) the stretch along its eigenvector
//   c    = 1 − s, the fraction by which the skin is shortened along the most compressed direction,
//          0 when it is below compression_dead_zone (stretch, rounding, or too little to fold)
//   d    = that eigenvector in model space (unit, neutral tangent plane; its sign is arbitrary)
// Output per head and vertex: (d.x, d.y, d.z, c), or exactly (0, 0, 0, 0) where c is 0 — at
// neutral, where every e'_k equals e_k, it is 0 everywhere. No Vulkan types here.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace quadface {

/// Compression below this (0.5 % shortening) is reported as none: it neither folds skin nor
/// survives the GPU's fused multiply-adds, which make |e'|² differ from L² in the last bit.
inline constexpr float compression_dead_zone = 0.005f;

/// The neutral-surface data of the measure, in the order of a neighbour list.
struct CompressionRest {
    std::vector<float> entries;  ///< 4 per neighbour entry: g_k (3), L_k²; g_k = 0 for an entry
                                 ///< repeating a neighbour (closed fans) or a degenerate ring
    std::vector<float> tangents; ///< 8 per vertex: t1 (xyz, 0), t2 (xyz, 0)
};

/// Builds the rest data from a neighbour list in the normals pass's fan format
/// (render/fan_adjacency.hpp: neighbours of v are entries offsets[v] .. offsets[v+1]−1, the index
/// in the low 31 bits, bit 31 starting a fan of consecutive triangles (v, u_i, u_i+1)) and the
/// neutral positions (4 floats per vertex). Throws Error(Usage) when the sizes disagree.
CompressionRest build_compression_rest(std::span<const std::uint32_t> offsets,
                                       std::span<const std::uint32_t> entries,
                                       std::span<const float> rest_positions);

/// The measure for `head_count` deformed copies. Contract: positions.size() == out.size() ==
/// head_count × vertex_count × 4 (head-major, as deform_cpu writes them). threads = 0 uses the
/// hardware concurrency.
void compute_compression_cpu(std::span<const std::uint32_t> offsets,
                             std::span<const std::uint32_t> entries, const CompressionRest& rest,
                             std::size_t head_count, std::span<const float> positions,
                             std::span<float> out, unsigned threads = 0);

/// The per-vertex step shared by the CPU kernel and its tests: (d, c) from the strain E and the
/// tangents t1, t2 of the vertex (the shader's compression_from_strain).
void compression_from_strain(const float strain[3], const float* t1, const float* t2, float out[4]);

} // namespace quadface
