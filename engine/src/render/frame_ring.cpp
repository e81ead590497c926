#include "render/frame_ring.hpp"

#include "quadface/error.hpp"
#include "vk/descriptors.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace quadface::render {

FrameRing::FrameRing(const vk::Context& ctx, std::uint32_t size)
    : ctx_(&ctx), pool_(ctx.command_pool()), slots_(size) {
    for (auto& s : slots_) {
        s.cmd = vk::allocate_command_buffer(ctx, pool_.get());
        s.fence = ctx.fence(false);
        VkQueryPoolCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = 2 * stamp_capacity;
        VkQueryPool q = VK_NULL_HANDLE;
        vk::check(vkCreateQueryPool(ctx.device(), &qi, nullptr, &q), "vkCreateQueryPool");
        s.queries = vk::QueryPool(ctx.device(), q);
    }
}

FrameSlot& FrameRing::slot_for(std::uint64_t ticket) {
    FrameSlot& s = slots_[index_of(ticket)];
    if (s.in_flight)
        throw_usage("all " + std::to_string(slots_.size()) +
                    " readback slots hold frames that were not collected");
    return s;
}

VkCommandBuffer FrameRing::begin(FrameSlot& s) const {
    VkCommandBuffer cmd = s.cmd;
    vk::check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk::check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    vkCmdResetQueryPool(cmd, s.queries.get(), 0, 2 * stamp_capacity);
    stamp(s, static_cast<std::uint32_t>(Stamp::FrameBegin));
    return cmd;
}

void FrameRing::stamp(const FrameSlot& s, std::uint32_t index) const {
    if (index >= stamp_capacity)
        return;
    vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(), index);
    vkCmdWriteTimestamp(s.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(),
                        stamp_capacity + index);
}

void FrameRing::ensure_readback(FrameSlot& s, VkExtent2D e) const {
    const VkDeviceSize bytes = VkDeviceSize{e.width} * e.height * 4;
    // Storage too: the edge antialiasing pass writes it (render/aa_pass.hpp).
    if (!s.readback.get() || s.readback.size() != bytes)
        s.readback =
            vk::Buffer(*ctx_, bytes,
                       VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT,
                       vk::MemoryIntent::Readback);
}

void FrameRing::finish(FrameSlot& s, VkImage image, VkExtent2D e) const {
    ensure_readback(s, e);
    stamp(s, static_cast<std::uint32_t>(Stamp::ReadbackBegin));
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {e.width, e.height, 1};
    vkCmdCopyImageToBuffer(s.cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.readback.get(), 1,
                           &copy);
    vk::buffer_barrier(s.cmd, s.readback.get(), VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                       VK_ACCESS_HOST_READ_BIT);
    stamp(s, static_cast<std::uint32_t>(Stamp::ReadbackEnd));
    // Every stamp below Batches is read back with WAIT_BIT: an unwritten one would never be
    // available.
    stamp(s, static_cast<std::uint32_t>(Stamp::AaBegin));
    stamp(s, static_cast<std::uint32_t>(Stamp::AaEnd));
    s.filtered = false;
    submit(s, e);
}

void FrameRing::finish_filtered(
    FrameSlot& s, VkExtent2D e, const std::function<void(VkCommandBuffer)>& copy,
    const std::function<void(VkCommandBuffer, const vk::Buffer&)>& filter) const {
    ensure_readback(s, e);
    stamp(s, static_cast<std::uint32_t>(Stamp::ReadbackBegin));
    copy(s.cmd);
    stamp(s, static_cast<std::uint32_t>(Stamp::ReadbackEnd));
    stamp(s, static_cast<std::uint32_t>(Stamp::AaBegin));
    filter(s.cmd, s.readback);
    stamp(s, static_cast<std::uint32_t>(Stamp::AaEnd));
    s.filtered = true;
    submit(s, e);
}

void FrameRing::submit(FrameSlot& s, VkExtent2D e) const {
    stamp(s, static_cast<std::uint32_t>(Stamp::FrameEnd));
    vk::check(vkEndCommandBuffer(s.cmd), "vkEndCommandBuffer");
    VkFence f = s.fence.get();
    vk::check(vkResetFences(ctx_->device(), 1, &f), "vkResetFences");
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &s.cmd;
    vk::check(vkQueueSubmit(ctx_->queue(), 1, &si, f), "vkQueueSubmit");
    s.in_flight = true;
    s.width = e.width;
    s.height = e.height;
}

void FrameRing::wait(FrameSlot& s) const {
    VkFence f = s.fence.get();
    vk::check(vkWaitForFences(ctx_->device(), 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    s.in_flight = false;
}

SlotTimes FrameRing::times(const FrameSlot& s) const {
    const std::uint32_t timed = std::min(s.batches, timed_batches);
    const std::uint32_t used = batch_stamp(timed, 0);
    std::array<std::uint64_t, stamp_capacity> t{};
    vk::check(vkGetQueryPoolResults(ctx_->device(), s.queries.get(), 0, used,
                                    sizeof(std::uint64_t) * used, t.data(), sizeof(std::uint64_t),
                                    VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
              "vkGetQueryPoolResults");
    const double ms = ctx_->limits().timestampPeriod * 1e-6;
    auto span = [&](std::uint32_t a) { return static_cast<double>(t[a + 1] - t[a]) * ms; };
    SlotTimes out;
    out.frame_ms = static_cast<double>(t[static_cast<std::uint32_t>(Stamp::FrameEnd)] -
                                       t[static_cast<std::uint32_t>(Stamp::FrameBegin)]) *
                   ms;
    out.readback_ms = span(static_cast<std::uint32_t>(Stamp::ReadbackBegin));
    if (s.filtered)
        out.aa_ms = span(static_cast<std::uint32_t>(Stamp::AaBegin));
    for (std::uint32_t b = 0; b < timed; ++b) {
        out.deform_ms += span(batch_stamp(b, 0));
        out.normals_ms += span(batch_stamp(b, 2));
        out.raster_ms += span(batch_stamp(b, 4));
    }
    return out;
}

} // namespace quadface::render
