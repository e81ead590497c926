#pragma once
// The deform and normals passes of a frame. The backend is chosen once per renderer
// (make_geometry_passes): the GPU one dispatches deform.comp and normals.comp; the CPU one runs
// the head-vectorised kernel and the CPU normals on the host and its passes upload the results.
// Either way the passes leave the batch's positions and normals in DeformTargets.
#include "quadface/renderer.hpp"
#include "render/gpu_mesh.hpp"

#include <memory>

namespace quadface::render {

class GeometryPasses {
public:
    virtual ~GeometryPasses() = default;
    virtual DeformBackend backend() const = 0;
    /// Host side of a frame in ring slot `slot`: `params` holds every head's packed block
    /// (head_param_floats each). Returns host milliseconds {deform, normals} (0 on the GPU).
    virtual std::pair<double, double> prepare(std::uint32_t slot,
                                              std::span<const float> params) = 0;
    /// The targets were (re)allocated: rebind them.
    virtual void bind(const DeformTargets& targets) = 0;
    /// Heads [first, first + count) of the frame in `slot` into the targets (from element 0).
    virtual void record_deform(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                               std::uint32_t count) = 0;
    virtual void record_normals(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                                std::uint32_t count) = 0;
};

std::unique_ptr<GeometryPasses> make_geometry_passes(DeformBackend backend, const vk::Context& ctx,
                                                     const GpuMesh& mesh, std::uint32_t slots,
                                                     unsigned cpu_threads);

/// The barrier before a batch writes the targets: the previous batch (or frame) may still read
/// them in its vertex stage or copies (write after read).
void barrier_before_targets_write(VkCommandBuffer cmd);
/// After the targets are written, before the mesh pass's vertex stage (or a copy) reads them.
void barrier_targets_to_vertex(VkCommandBuffer cmd, VkPipelineStageFlags writer,
                               VkAccessFlags write_access);

} // namespace quadface::render
