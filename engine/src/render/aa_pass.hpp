#pragma once
// The edge antialiasing pass (issue 16): copies the single-sampled colour image into a device
// buffer, then runs edge_aa.comp over it into the slot's readback buffer. The method and its
// CPU twin: render/edge_aa.hpp.
#include "vk/descriptors.hpp"
#include "vk/vk.hpp"

#include <array>
#include <vector>

namespace quadface::render {

class AaPass {
public:
    /// One descriptor set per ring slot (each writes its own readback buffer).
    AaPass(const vk::Context& ctx, std::uint32_t slots);
    /// (Re)sizes the copy buffer for frames of extent `e`; waits for the queue when it changes
    /// (a readback buffer the ring re-makes always comes with a new extent).
    void ensure_targets(VkExtent2D e);
    /// The copy of `image` (TRANSFER_SRC) into the pass's buffer, ordered after the previous
    /// frame's filter reads it and before this frame's.
    void record_copy(VkCommandBuffer cmd, VkImage image) const;
    /// The filter into `readback` (ring slot `slot`'s), tiles of `tile_width` × `tile_height`
    /// from the origin, then made visible to the host.
    void record_filter(VkCommandBuffer cmd, std::uint32_t slot, const vk::Buffer& readback,
                       std::uint32_t tile_width, std::uint32_t tile_height);

private:
    /// edge_aa.comp's MODE (0 classify, 1 args, 2 filter); quads only for classify.
    VkPipeline pipeline(std::uint32_t mode, bool quads);

    struct Slot {
        VkDescriptorSet set = VK_NULL_HANDLE;
        VkBuffer bound_src = VK_NULL_HANDLE, bound_dst = VK_NULL_HANDLE;
        vk::BufferViewHandle dst_view, dst_quads;
    };
    const vk::Context& ctx_;
    vk::DescriptorSetLayout layout_;
    vk::PipelineLayout pipeline_layout_;
    vk::ShaderModule module_;
    std::array<vk::Pipeline, 4> pipelines_; // classify, args, filter, classify in quads; at first use
    vk::DescriptorAllocator descriptors_;
    std::vector<Slot> slots_;
    vk::Buffer frame_; // the colour image's words
    vk::BufferViewHandle frame_view_, frame_quads_;
    vk::Buffer work_; // edge_aa.comp's Work: the count, FILTER's dispatch size, the list
    std::uint32_t pitch_ = 0; // words per row of frame_
    VkExtent2D extent_{0, 0};
};

} // namespace quadface::render
