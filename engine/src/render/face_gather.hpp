#pragma once
// Normals (and issue 15's compression) as two passes: faces.comp forms each triangle's
// area-weighted normal and its three squared edge lengths once per head, and normals.comp gathers
// a vertex's incident faces over the fixed table built here (no atomics). The fan loop it
// replaces formed every triangle's cross product once per corner, i.e. three times; on lavapipe
// that arithmetic alone cost as much as all of deform.comp (docs/performance.md, issue 16).
// No Vulkan types: the table and its CPU twin are tested on the CPU.
#include "quadface/compression.hpp"
#include "quadface/deform.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace quadface::render {

inline constexpr std::uint32_t gather_face_mask = (1u << 29) - 1;
inline constexpr std::uint32_t gather_edge_shift = 29; ///< 2 bits: the face's edge 0, 1 or 2
inline constexpr std::uint32_t gather_no_normal = 1u << 31; ///< a compression-only slot

/// Faces are ordered with the rest faces first: [0, rest_faces) have no vertex with a region
/// weight, so a batch that runs the FDT stage alone leaves them exactly at rest and the face pass
/// skips them (their neutral data sits in front of the per-head faces). Face f's edge e runs
/// from corner e to corner e + 1 (mod 3).
struct FaceGather {
    std::uint32_t face_count = 0, rest_faces = 0;
    std::vector<std::uint32_t> tris;    ///< 4 per face: corners a, b, c, then 0
    std::vector<std::uint32_t> offsets; ///< vertex_count + 1: slots of v are [offsets[v], offsets[v+1])
    /// Per slot: face | edge << 29 | gather_no_normal. A vertex's faces come in triangle-list
    /// order, each once with its normal; a neighbour no normal slot can carry gets a slot of its own.
    std::vector<std::uint32_t> slots;
    /// Per slot, 4 floats: the compression coefficient g (xyz) of the slot's edge and its rest
    /// squared length (w), taken from CompressionRest for the edge's neighbour; g = 0 where the
    /// neighbour is carried by another slot.
    std::vector<float> coefficients;
    /// Per rest face, 8 floats: its neutral face normal (xyz, 0) and squared edge lengths (e0, e1,
    /// e2, 0), as faces.comp would compute them.
    std::vector<float> rest_data;
};

/// Builds the table for `triangles` (device vertices) over the fans' compression rest data
/// (render/fan_adjacency.hpp's neighbour lists and quadface::build_compression_rest). `weights`
/// is DeformMesh::weights (16 per vertex: region weights first). Throws Error(Input) for meshes
/// of 2^29 faces or more.
FaceGather build_face_gather(std::span<const std::uint32_t> triangles,
                             std::span<const float> rest_positions, std::span<const float> weights,
                             std::span<const std::uint32_t> fan_offsets,
                             std::span<const std::uint32_t> fan_entries,
                             const CompressionRest& rest);

/// faces.comp's CPU twin: 8 floats per face and head (face-major within a head), the face normal
/// cross(b − a, c − a) and the squared edge lengths.
void face_data_cpu(const FaceGather& gather, std::size_t vertex_count, std::size_t head_count,
                   std::span<const float> positions, std::span<float> faces);

/// normals.comp's face gather on the CPU: unit normals (w = 0; (0, 0, 1) where the sum vanishes)
/// and the compression (compression_from_strain) of every vertex and head.
void face_gather_cpu(const FaceGather& gather, const CompressionRest& rest,
                     std::size_t vertex_count, std::size_t head_count, std::span<const float> faces,
                     std::span<float> normals, std::span<float> compression);

} // namespace quadface::render
