#include "render/aa_pass.hpp"

#include "quadface/error.hpp"

#include <array>
#include <string>

namespace quadface::render {
namespace shaders {
#include "edge_aa.comp.h"
} // namespace shaders

namespace {

struct AaPush {
    std::uint32_t width, height, tile_width, tile_height, pitch;
};
// edge_aa.comp's local size; each invocation filters 4 pixels of a row.
constexpr std::uint32_t group_x = 16, group_y = 8;
constexpr auto aa_texel_type = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;

} // namespace

AaPass::AaPass(const vk::Context& ctx, std::uint32_t slots) : ctx_(ctx), slots_(slots) {
    const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const std::array b{vk::binding(0, aa_texel_type, cs), vk::binding(1, aa_texel_type, cs),
                       vk::binding(2, aa_texel_type, cs), vk::binding(3, aa_texel_type, cs),
                       vk::binding(4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs)};
    layout_ = ctx.set_layout(b);
    const VkDescriptorSetLayout l = layout_.get();
    pipeline_layout_ = ctx.pipeline_layout({&l, 1}, sizeof(AaPush), cs);
    module_ = ctx.shader(shaders::spv_edge_aa_comp);
    const std::array<VkDescriptorPoolSize, 2> sizes{
        VkDescriptorPoolSize{aa_texel_type, 4 * slots},
        VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, slots}};
    descriptors_ = vk::DescriptorAllocator(ctx, sizes, slots);
    for (Slot& s : slots_)
        s.set = descriptors_.allocate(layout_.get());
}

void AaPass::ensure_targets(VkExtent2D e) {
    if (e.width == extent_.width && e.height == extent_.height)
        return;
    // Rows padded to whole 4-word groups, so the shader reads 4 pixels with one load.
    const std::uint32_t pitch = (e.width + 3u) & ~3u;
    const std::uint64_t words = std::uint64_t{pitch} * e.height;
    if (words > ctx_.limits().maxTexelBufferElements)
        throw_usage("edge antialiasing: a " + std::to_string(e.width) + "x" +
                    std::to_string(e.height) + " frame is more than this device's " +
                    std::to_string(ctx_.limits().maxTexelBufferElements) +
                    " texel-buffer elements; use --aa msaa or off");
    vk::check(vkQueueWaitIdle(ctx_.queue()), "vkQueueWaitIdle");
    frame_view_.reset();
    frame_quads_.reset();
    frame_ = vk::Buffer(ctx_, words * 4,
                        VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT,
                        vk::MemoryIntent::Device);
    frame_view_ = ctx_.texel_view(frame_, VK_FORMAT_R32_UINT);
    frame_quads_ = ctx_.texel_view(frame_, VK_FORMAT_R32G32B32A32_UINT);
    // The count, the FILTER dispatch's size, then room to list every pixel.
    work_ = vk::Buffer(ctx_, 16 + std::uint64_t{e.width} * e.height * 4,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                           VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       vk::MemoryIntent::Device);
    extent_ = e;
    pitch_ = pitch;
    // A new buffer may reuse a freed one's handle: rewrite every set at its next use.
    for (Slot& s : slots_)
        s.bound_src = s.bound_dst = VK_NULL_HANDLE;
}

void AaPass::record_copy(VkCommandBuffer cmd, VkImage image) const {
    // The previous frame's filter may still read the buffer (write after read).
    vk::buffer_barrier(cmd, frame_.get(), VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_TRANSFER_WRITE_BIT);
    VkBufferImageCopy copy{};
    copy.bufferRowLength = pitch_;
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, frame_.get(), 1,
                           &copy);
    vk::buffer_barrier(cmd, frame_.get(), VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_SHADER_READ_BIT);
}

VkPipeline AaPass::pipeline(std::uint32_t mode, bool quads) {
    vk::Pipeline& p = pipelines_[mode == 0 && quads ? 3 : mode];
    if (!p.get()) {
        const std::array<std::uint32_t, 2> spec{quads ? 1u : 0u, mode};
        p = ctx_.compute_pipeline(pipeline_layout_.get(), module_, spec);
    }
    return p.get();
}

void AaPass::record_filter(VkCommandBuffer cmd, std::uint32_t slot, const vk::Buffer& readback,
                           std::uint32_t tile_width, std::uint32_t tile_height) {
    Slot& s = slots_.at(slot);
    // Rewritten only when its buffers changed (the ring's slot is not in flight then).
    if (s.bound_src != frame_.get() || s.bound_dst != readback.get()) {
        const VkDevice dev = ctx_.device();
        s.dst_view = ctx_.texel_view(readback, VK_FORMAT_R32_UINT);
        // Whole 16-byte groups only (all of it when the width is a multiple of 4, the one case
        // the shader stores through this view).
        s.dst_quads =
            ctx_.texel_view(readback, VK_FORMAT_R32G32B32A32_UINT, 0, readback.size() / 16 * 16);
        vk::write_texel(dev, s.set, 0, frame_view_.get(), aa_texel_type);
        vk::write_texel(dev, s.set, 1, s.dst_view.get(), aa_texel_type);
        vk::write_texel(dev, s.set, 2, frame_quads_.get(), aa_texel_type);
        vk::write_texel(dev, s.set, 3, s.dst_quads.get(), aa_texel_type);
        vk::write_buffer(dev, s.set, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, work_.get());
        s.bound_src = frame_.get();
        s.bound_dst = readback.get();
    }
    const auto compute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    const auto rw = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    // The previous frame's FILTER may still read the list (write after read).
    vk::memory_barrier(cmd, compute | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, 0);
    vkCmdFillBuffer(cmd, work_.get(), 0, 4, 0);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, compute,
                       rw);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1,
                            &s.set, 0, nullptr);
    const AaPush push{extent_.width, extent_.height, tile_width, tile_height, pitch_};
    vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push),
                       &push);
    // CLASSIFY: whole 4-pixel groups per tile row (QUADS), any other width pixel by pixel; one
    // workgroup z per tile (the frame is whole tiles, Renderer::submit).
    const bool quads = tile_width % 4 == 0;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(0, quads));
    const std::uint32_t tiles = (extent_.width / tile_width) * (extent_.height / tile_height);
    const std::uint32_t columns = quads ? tile_width / 4 : tile_width;
    vkCmdDispatch(cmd, (columns + group_x - 1) / group_x, (tile_height + group_y - 1) / group_y,
                  tiles);
    vk::memory_barrier(cmd, compute, rw, compute, rw);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(1, false)); // ARGS
    vkCmdDispatch(cmd, 1, 1, 1);
    vk::memory_barrier(cmd, compute, rw, compute | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                       rw | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(2, false)); // FILTER
    vkCmdDispatchIndirect(cmd, work_.get(), 4);
    vk::buffer_barrier(cmd, readback.get(), VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                       VK_ACCESS_HOST_READ_BIT);
}

} // namespace quadface::render
