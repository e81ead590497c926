#pragma once
// The offscreen renderer of one head asset: deforms many heads per frame (GPU compute, or the CPU
// reference deformer with Backend::Cpu), computes their normals, rasterises each head into its own
// tile of one image (one viewport per head) and reads the image back through a ring of
// host-visible buffers. No Vulkan types here; engine/src/render/renderer.cpp has the frame graph.
#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/image_io.hpp"
#include "quadface/mpeg4.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace quadface {

/// A Vulkan physical device as `quadface devices` lists it.
struct VulkanDevice {
    std::uint32_t index = 0;
    std::string name;
    std::string type;        ///< "discrete-gpu", "integrated-gpu", "virtual-gpu", "cpu", "other"
    std::string api_version; ///< "1.3.230"
    std::string driver;      ///< driver name and info, e.g. "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"
    std::uint64_t device_local_bytes = 0;
    bool suitable = false;   ///< Vulkan ≥ 1.2 with a graphics + compute queue
    bool preferred = false;  ///< the one picked when no --device is given
};
/// Throws Error(Device) naming mesa-vulkan-drivers when there is no loader driver at all.
std::vector<VulkanDevice> list_vulkan_devices();

enum class DeformBackend {
    Gpu, ///< deform.comp + normals.comp
    Cpu, ///< deform_cpu + compute_normals_cpu, uploaded; the GPU still rasterises
};

struct RendererOptions {
    std::string device;     ///< "" = best device; a number = index; else part of its name
    bool validation = false; ///< Khronos validation layer (also with QUADFACE_VALIDATION=1)
    DeformBackend backend = DeformBackend::Gpu;
    /// FAP directions and units (68 entries) for the FAP path; empty = the standard table
    /// (standard_fap_axes with the head's FAPU).
    std::vector<FapAxis> fap_axes;
    /// Upper bound on one batch's deformed-vertex buffer in bytes (0 = the device's limits).
    /// Heads beyond it go to further batches of the same frame.
    std::uint64_t max_batch_bytes = 0;
    unsigned cpu_threads = 0;
};

/// One head of a frame: its expression (an interpolated/blended FDT), FAP values, and the camera
/// orbit about the head (degrees; positive yaw moves the camera towards the face's left, +x;
/// positive pitch moves it up).
struct HeadInstance {
    Fdt fdt = Fdt::neutral();
    FapFrame faps;
    double yaw_deg = 0.0;
    double pitch_deg = 0.0;
};

/// Heads are laid out row by row in tiles of tile_width × tile_height, `columns` per row.
struct FrameLayout {
    std::uint32_t tile_width = 512;
    std::uint32_t tile_height = 512;
    std::uint32_t columns = 1;
};

struct FrameStats {
    double gpu_ms = 0.0;     ///< timestamp span of the whole frame on the device
    double compute_ms = 0.0; ///< deform + normals (GPU backend: dispatches; CPU: uploads)
    double deform_ms = 0.0;  ///< deform.comp, summed over the batches (GPU backend)
    double normals_ms = 0.0; ///< normals.comp (GPU backend) or the copy of CPU results
    double raster_ms = 0.0;  ///< the render passes
    double cpu_deform_ms = 0.0; ///< host deformation (CPU backend)
    std::uint32_t batches = 0;
};

struct DeformedHeads {
    std::vector<float> positions; ///< heads × vertices × 4 (xyz1), head-major
    std::vector<float> normals;   ///< heads × vertices × 4 (xyz0)
};

class Renderer {
public:
    Renderer(const HeadAsset& head, const RendererOptions& options);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// "llvmpipe (LLVM 15.0.6, 256 bits) [cpu], driver llvmpipe Mesa 22.3.6"
    std::string device_description() const;
    /// Validation messages (warnings and errors) so far; 0 when validation is off.
    std::uint64_t validation_messages() const;
    bool validation_enabled() const;
    /// Heads per batch for this mesh under the device limits and max_batch_bytes.
    std::uint32_t heads_per_batch() const;

    /// Records and submits a frame into the next slot of the readback ring; returns its ticket.
    /// At most ring_size() frames may be in flight; collect them in order.
    std::uint64_t submit(std::span<const HeadInstance> heads, const FrameLayout& layout);
    /// Waits for a submitted frame and returns its image (sRGB RGBA8).
    ImageRGBA8 collect(std::uint64_t ticket, FrameStats* stats = nullptr);
    /// submit + collect.
    ImageRGBA8 render(std::span<const HeadInstance> heads, const FrameLayout& layout,
                      FrameStats* stats = nullptr);
    static constexpr std::uint32_t ring_size() { return 3; }

    /// Only the deformation and normals of `heads` with the selected backend, read back (tests,
    /// benchmarks). Batches split exactly as in submit().
    DeformedHeads deform(std::span<const HeadInstance> heads, FrameStats* stats = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace quadface
