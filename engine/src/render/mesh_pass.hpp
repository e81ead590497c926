#pragma once
// The raster pass: one render pass per batch into the frame's colour image (cleared by the first
// batch, loaded by later ones), one viewport and scissor per head's tile, mesh.vert/mesh.frag.
// Owns the attachments (MSAA colour, depth, single-sampled resolve that the readback copies).
// It draws any of a head's levels of detail (render/lod.hpp): each level added is its own
// descriptor set and static vertex buffers; the pipeline and attachments are shared.
#include "quadface/renderer.hpp"
#include "render/camera.hpp"
#include "render/gpu_mesh.hpp"
#include "vk/descriptors.hpp"

namespace quadface::render {

/// Issue 19: each head's skin tint for mesh.vert, 10 bits a channel of tint × 128 (so [0, 8)
/// in steps of 1/128: dark over light skin is ~0.16, light over dark ~6) and bit 30 set; 0 = as
/// painted.
std::vector<std::uint32_t> pack_skin_tints(std::span<const HeadInstance> heads);

class MeshPass {
public:
    /// `mesh` is the full level (its eye centres and face axis shade every level). Throws
    /// Error(Usage) for bad samples or lights.
    MeshPass(const vk::Context& ctx, const GpuMesh& mesh, const RendererOptions& options);
    /// Another level of detail of the same head; returns its number for record(). `mesh` must
    /// outlive the pass. Level 0 is the constructor's.
    std::uint32_t add_level(const GpuMesh& mesh);
    /// (Re)binds the deformed-vertex targets for every level.
    void bind(const DeformTargets& targets);
    /// (Re)creates the attachments for a frame of extent `e`; waits for the queue when they change.
    void ensure_targets(VkExtent2D e);
    /// One batch: heads [first, first + count) of the frame, cameras[i] for head first + i;
    /// their deformed vertices start at element 0 of the targets.
    void record(VkCommandBuffer cmd, std::uint32_t level, bool first_batch, std::uint32_t first,
                std::uint32_t count, const FrameLayout& layout,
                std::span<const CameraMatrices> cameras,
                std::span<const std::uint32_t> skin_tints = {}) const;
    /// The single-sampled image the readback copies (TRANSFER_SRC after record()).
    VkImage resolved() const { return resolve_.get(); }
    VkExtent2D extent() const { return extent_; }
    /// The sample count the device gave (a count it lacks falls to the next lower one).
    bool multisampled() const { return samples_ != VK_SAMPLE_COUNT_1_BIT; }

private:
    void create_pipeline();
    vk::RenderPass make_render_pass(bool clear) const;

    struct Level {
        const GpuMesh* mesh = nullptr;
        VkDescriptorSet set = VK_NULL_HANDLE;
    };
    static constexpr std::uint32_t max_levels = 8;

    const vk::Context& ctx_;
    std::vector<Level> levels_;
    const DeformTargets* targets_ = nullptr;
    glm::vec3 background_;
    VkFormat color_format_ = VK_FORMAT_R8G8B8A8_SRGB, depth_format_ = VK_FORMAT_D32_SFLOAT;
    // 1 sample: the colour attachment is `resolve_` itself (no msaa image, no resolve step).
    VkSampleCountFlagBits samples_ = VK_SAMPLE_COUNT_4_BIT;
    std::uint32_t lit_lights_ = 3; // mesh.frag's light_count specialisation
    vk::Buffer asset_ubo_;
    vk::DescriptorSetLayout layout_;
    vk::PipelineLayout pipeline_layout_;
    vk::Pipeline pipeline_;
    vk::DescriptorAllocator descriptors_;
    vk::RenderPass pass_clear_, pass_load_;
    vk::Image msaa_, depth_, resolve_;
    vk::Framebuffer framebuffer_;
    VkExtent2D extent_{0, 0};
};

} // namespace quadface::render
