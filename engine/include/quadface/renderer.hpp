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

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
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
    /// Issue 16: whichever measured faster on this kind of device, resolved once when the
    /// renderer is made (Renderer::backend() says which): Gpu on GPUs, and on lavapipe too, where
    /// deform.comp and normals.comp measured faster than the CPU kernel plus its uploads
    /// (docs/performance.md, "Device policy").
    Auto,
};
/// "gpu", "cpu", "auto"
const char* backend_name(DeformBackend backend);
/// "gpu", "cpu" or "auto"; nullopt for anything else.
std::optional<DeformBackend> backend_from_name(std::string_view name);

/// How surfaces are coloured: the head's painted albedo (quadface/appearance.hpp; heads without
/// one fall back to per-part colours), or plain grey clay for looking at the shape alone.
enum class Look { Painted, Grey };
std::optional<Look> look_from_name(std::string_view name); ///< "painted", "grey"
std::string_view look_name(Look look);

/// One directional light fixed to the camera. `direction` points towards the light in view space
/// (+z towards the viewer, +y up); `wrap` softens the terminator (0 = Lambert, 0.5 = very soft).
struct Light {
    glm::vec3 direction{0.0f, 0.0f, 1.0f};
    glm::vec3 colour{0.0f};
    float wrap = 0.0f;
};
/// The light rig and background of a frame (linear RGB).
struct LightRig {
    std::array<Light, 3> lights{};
    glm::vec3 ambient{0.2f};
    glm::vec3 background{0.214f}; ///< mid grey: sRGB 128
    float specular = 1.0f;        ///< scales the materials' specular highlights

    /// The default, for legible sheets: one soft key from the front and a little above, a low
    /// fill from the other side, ambient 0.2, mid-grey background.
    static LightRig soft_front();
    /// The earlier dramatic rig: key upper left, fill right, rim from behind; dark background.
    static LightRig three_point();
};
/// "soft" or "three-point"; nullopt for anything else.
std::optional<LightRig> light_rig_from_name(std::string_view name);

struct RendererOptions {
    std::string device;     ///< "" = best device; a number = index; else part of its name
    bool validation = false; ///< Khronos validation layer (also with QUADFACE_VALIDATION=1)
    DeformBackend backend = DeformBackend::Gpu;
    /// FAP directions and units (68 entries) for the FAP path; empty = the standard table
    /// (standard_fap_axes with the head's FAPU).
    std::vector<FapAxis> fap_axes;
    /// Upper bound on one batch's deformed-vertex buffer in bytes (0 = the device's limits, and
    /// on a CPU device 8 MiB). Heads beyond it go to further batches of the same frame. Set, it
    /// replaces the CPU device's default (the bench's deform section uses that for one batch).
    std::uint64_t max_batch_bytes = 0;
    unsigned cpu_threads = 0;
    Look look = Look::Painted;
    LightRig light = LightRig::soft_front();
    /// Framing: the face (its width at the eyes) spans this fraction of the tile width, the
    /// camera orbiting a point just behind the pupils (so three-quarter views stay centred; the
    /// back of the head may leave the tile in profile). 0 = orbit and fit the whole mesh, as
    /// turntables want.
    double face_fraction = 0.6;
    /// Multisample antialiasing: 1 (the default, with `edge_aa`), 2 or 4. On lavapipe 4x costs
    /// ~3-4x the raster time of 1x (docs/performance.md), and lavapipe offers no 2x: a count
    /// the device lacks falls to the next lower one it has.
    unsigned samples = 1;
    /// Issue 16: edge-directed post-process antialiasing (FXAA-style, render/edge_aa.hpp) of a
    /// single-sampled frame, the default quality; ignored when the frame is multisampled.
    /// samples = 1 with edge_aa = false draws with no antialiasing at all.
    bool edge_aa = true;
    /// Levels of detail (issue 16): a frame of small tiles draws a simplified level of the head
    /// (meshoptimizer), deformed on its own vertices, chosen from the tile width; false always
    /// draws the full mesh. Renderer::deform() always deforms the full mesh.
    bool lod = true;
};

/// One head of a frame: its expression (an interpolated/blended FDT), FAP values, and the camera
/// orbit about the head (degrees; positive yaw moves the camera towards the face's left, +x;
/// positive pitch moves it up).
struct HeadInstance {
    Fdt fdt = Fdt::neutral();
    FapFrame faps;
    double yaw_deg = 0.0;
    double pitch_deg = 0.0;
    /// Issue 19: the person, as coefficients of the head's identity basis (identity.hpp); empty
    /// = the head's own neutral. Its FAPUs, face frame and pivots follow from it.
    std::vector<float> identity;
    /// Issue 19: multiplies the painted albedo of the skin (e.g. one skin preset over the one
    /// the head was painted with, appearance.hpp); each channel in [0, 8), 1 = as painted.
    glm::vec3 skin_tint{1.0f};
};

/// The camera of one head's tile, for labels (issue 19): `view` takes model space to view space
/// (column-major, the camera looks along -z); a view-space point v lands at pixel
/// x = (fx · v.x / -v.z · 0.5 + 0.5) · width, y = (fy · v.y / -v.z · 0.5 + 0.5) · height.
struct TileCamera {
    glm::mat4 view{1.0f};
    float fx = 1.0f, fy = 1.0f; ///< fy is negative: the image's y runs down
};

/// Heads are laid out row by row in tiles of tile_width × tile_height, `columns` per row.
struct FrameLayout {
    std::uint32_t tile_width = 512;
    std::uint32_t tile_height = 512;
    std::uint32_t columns = 1;
};

/// Where a frame's time went. Device figures come from timestamps around each pass, each one
/// taken as soon as the pass has finished (frame_ring.hpp says how on lavapipe); host figures are
/// steady_clock spans of work done on the CPU.
struct FrameStats {
    double gpu_ms = 0.0;     ///< timestamp span of the whole frame on the device
    double compute_ms = 0.0; ///< deform_ms + normals_ms
    double deform_ms = 0.0;  ///< deform pass: deform.comp (GPU backend) or the upload of the
                             ///< CPU kernel's positions (CPU backend), summed over the batches
    double normals_ms = 0.0; ///< normals pass: normals.comp, or the upload of the CPU normals
    double raster_ms = 0.0;  ///< the render passes
    double readback_ms = 0.0; ///< the image copy into the readback buffer (device)
    double aa_ms = 0.0;       ///< the edge antialiasing pass (RendererOptions::edge_aa; device)
    double host_readback_ms = 0.0; ///< fence wait after the device finished + memcpy (host)
    double cpu_deform_ms = 0.0;  ///< host deformation (CPU backend)
    double cpu_normals_ms = 0.0; ///< host normals (CPU backend)
    std::uint32_t batches = 0;
};

struct DeformedHeads {
    std::vector<float> positions; ///< heads × vertices × 4 (xyz1), head-major
    std::vector<float> normals;   ///< heads × vertices × 4 (xyz0)
    /// heads × vertices × 4: (d, c), the compression the wrinkles are shaded from
    /// (quadface/compression.hpp; issue 15)
    std::vector<float> compression;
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
    /// The deformation backend this renderer uses (chosen once, at construction).
    DeformBackend backend() const;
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

    /// Where a model-space point (e.g. a deformed FDP) lands in a head's tile under that head's
    /// camera: pixel coordinates within the tile (x right, y down) and the view depth in z.
    glm::vec3 project(const HeadInstance& head, const FrameLayout& layout, glm::vec3 point) const;
    /// The camera project() uses for `head` in a tile of `layout`.
    TileCamera tile_camera(const HeadInstance& head, const FrameLayout& layout) const;

    /// Only the deformation and normals of `heads` with the selected backend, read back (tests,
    /// benchmarks). Batches split exactly as in submit().
    DeformedHeads deform(std::span<const HeadInstance> heads, FrameStats* stats = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace quadface
