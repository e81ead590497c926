#pragma once
// The static, per-asset data on the device, uploaded once: the deformer's per-vertex inputs, the
// normals adjacency, albedo, the index buffer of the drawn triangles, and the camera framing.
#include "quadface/compression.hpp"
#include "quadface/deform.hpp"
#include "quadface/head.hpp"
#include "render/camera.hpp"
#include "vk/vk.hpp"

namespace quadface::render {

/// Device vertices [begin, end) that all have `region_slots` non-zero region slots, at most
/// `fap_slots` (0, 2, 4 or 7) non-zero displacement FAP slots, first among slots 0-6, and, when
/// `fap_last`, a FAP in slot 7 (the one a lid turn may use): a deform dispatch each when the FAP
/// stage runs.
struct SlotGroup {
    std::uint32_t begin = 0, end = 0;
    std::uint32_t region_slots = 0, fap_slots = 0;
    bool fap_last = false;
};

/// The device's vertex order: vertices sorted by their count of non-zero region weights (the
/// deform pass runs one dispatch per count), then by their FAP slots, each vertex's non-zero
/// region slots and FAP slots 0-6 first.
struct SlotOrder {
    std::vector<std::uint32_t> order; ///< device vertex i is the head's vertex order[i]
    std::vector<std::uint32_t> rank;  ///< the inverse: head vertex v is device vertex rank[v]
    /// Device vertices with k non-zero region slots: [group_begin[k], group_begin[k + 1]).
    std::array<std::uint32_t, max_regions_per_vertex + 2> group_begin{};
    /// The finer groups (region and FAP slots), in device order, covering every vertex; each
    /// lies inside one region group.
    std::vector<SlotGroup> groups;
};
/// Compacts every vertex's region slots and FAP slots 0-6 (non-zero weights first, in their
/// order, so a sum over them is the same sum; slot 7 stays where the kernels turn a lid) and
/// returns the order; `mesh` itself is not reordered.
/// With `triangles` (the head's index list), the vertices on no triangle with a region weight
/// (still fans, fan_adjacency.hpp) come first within their group (issue 16), those on no
/// triangle that moves without a head turn (moves_without_head_turn) first of all.
SlotOrder order_by_region_slots(DeformMesh& mesh, std::span<const std::uint32_t> triangles = {});
/// `mesh` with its per-vertex arrays in `order`.
DeformMesh permuted(const DeformMesh& mesh, std::span<const std::uint32_t> order);

struct GpuMesh {
    DeformMesh mesh; ///< in device order (SlotOrder): what both backends deform
    SlotOrder slots;
    /// The level of detail's vertex i (before SlotOrder) is the full head's vertex source[i]
    /// (render/lod.hpp); device vertex d is the head's source[slots.order[d]].
    std::vector<std::uint32_t> source;
    std::uint32_t triangle_count = 0; ///< drawn
    VertexAdjacency adjacency;
    std::uint32_t vertex_count = 0;
    std::uint32_t index_count = 0; ///< of the drawn triangles (hidden parts left out)
    bool has_albedo = false;
    CameraFraming framing;

    /// pos, ids and albedo are also the mesh pass's static vertex buffers (albedo: one vec4 per
    /// vertex, -1 when the head has none).
    vk::Buffer pos, weights, ids, albedo, indices;
    vk::Buffer offsets, others; ///< the normals fans (fan_adjacency.hpp): offsets, entries
    vk::BufferViewHandle pos_view, weights_view, ids_view, offsets_view, others_view;
    /// Issue 16: the neutral normal and the still-fan flag per vertex (still_fan_normals).
    vk::Buffer still;
    vk::BufferViewHandle still_view;

    // Issue 15, wrinkles: the fans' neighbour list (the CPU backend's compression runs over it),
    // the compression measure's neutral data for the normals pass, and the wrinkle sites
    // (head/wrinkle_sites.hpp) for the mesh pass, all in device order.
    std::vector<std::uint32_t> fan_offsets, fan_entries;
    CompressionRest compression_rest;
    vk::Buffer comp_entry, comp_tangent, wrinkle_sites;
    vk::BufferViewHandle comp_entry_view, comp_tangent_view, wrinkle_sites_view;

    // Issue 19: the identity basis (DeformMesh::identity in device order; one zero texel when
    // the head has none, so the deform set is always complete).
    vk::Buffer identity;
    vk::BufferViewHandle identity_view;
};

/// One level of detail of a head (render/lod.hpp). `framing` (that of the full head, so every
/// level sits in the tile where the full head would) is measured from this level when null.
/// Throws Error(Input) when the head has no visible triangle.
GpuMesh upload_mesh(const vk::Context& ctx, const HeadAsset& head,
                    std::vector<std::uint32_t> source, const CameraFraming* framing = nullptr);

/// The deformed positions and normals of one batch of heads (head-major, vec4 per vertex): the
/// deform and normals passes write them, the mesh pass reads them.
struct DeformTargets {
    vk::Buffer positions, normals;
    vk::BufferViewHandle positions_view, normals_view;
    vk::Buffer compression; ///< issue 15, wrinkles: (d, c) per vertex (quadface/compression.hpp)
    vk::BufferViewHandle compression_view;
    std::uint32_t heads = 0; ///< capacity
};

/// Grows `targets` to `heads` heads of `vertex_count` vertices; false when it already fits.
/// The caller must have waited for every use of the old buffers.
bool grow_targets(const vk::Context& ctx, DeformTargets& targets, std::uint32_t heads,
                  std::uint32_t vertex_count);

} // namespace quadface::render
