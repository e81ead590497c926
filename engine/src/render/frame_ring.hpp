#pragma once
// The ring of frame slots: per slot a command buffer, a fence, a timestamp pool and the host-
// visible readback buffer; frames are submitted into the next free slot and collected in order.
//
// Honest timestamps: llvmpipe takes a timestamp when the rasteriser runs the scene it was binned
// into, i.e. at the next flush, and a framebuffer stays bound after a render pass, so a stamp
// written after a compute dispatch would be taken only after the following pass (issue 16).
// lavapipe flushes before every timestamp whose stage is not TOP_OF_PIPE, so each stamp here is
// followed by a spare BOTTOM_OF_PIPE stamp whose flush makes the real one be taken right away. On
// a GPU the spare stamps are harmless.
#include "vk/vk.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace quadface::render {

/// Where a pass's two stamps sit in a slot's timestamp pool.
enum class Stamp : std::uint32_t {
    FrameBegin = 0,
    FrameEnd,
    ReadbackBegin,
    ReadbackEnd,
    AaBegin, ///< the edge antialiasing pass (render/aa_pass.hpp), when the frame has one
    AaEnd,
    Batches
};
/// Per timed batch: deform, normals and raster, each a begin/end pair.
inline constexpr std::uint32_t stamps_per_batch = 6;
inline constexpr std::uint32_t timed_batches = 20;
inline constexpr std::uint32_t stamp_capacity =
    static_cast<std::uint32_t>(Stamp::Batches) + stamps_per_batch * timed_batches;

struct FrameSlot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    vk::Fence fence;
    vk::QueryPool queries; ///< stamp_capacity real stamps, then as many spares
    vk::Buffer readback;
    std::uint64_t ticket = 0;
    bool in_flight = false;
    std::uint32_t width = 0, height = 0, batches = 0;
    bool filtered = false; ///< the readback buffer was written by a pass after the copy (AA)
    double host_deform_ms = 0.0, host_normals_ms = 0.0; ///< CPU backend work for this frame
};

/// Device milliseconds of a collected frame, from its stamps.
struct SlotTimes {
    double frame_ms = 0.0, deform_ms = 0.0, normals_ms = 0.0, raster_ms = 0.0, readback_ms = 0.0;
    double aa_ms = 0.0;
};

class FrameRing {
public:
    FrameRing(const vk::Context& ctx, std::uint32_t size);
    std::uint32_t size() const { return static_cast<std::uint32_t>(slots_.size()); }
    FrameSlot& slot(std::uint32_t index) { return slots_[index]; }
    /// The slot a new frame with this ticket goes to; throws Error(Usage) when it is in flight.
    FrameSlot& slot_for(std::uint64_t ticket);
    std::uint32_t index_of(std::uint64_t ticket) const {
        return static_cast<std::uint32_t>(ticket % slots_.size());
    }

    /// Resets and begins the slot's command buffer and stamps FrameBegin.
    VkCommandBuffer begin(FrameSlot& slot) const;
    /// A timestamp taken once all earlier commands have finished (see the file comment).
    void stamp(const FrameSlot& slot, std::uint32_t index) const;
    static std::uint32_t batch_stamp(std::uint32_t batch, std::uint32_t pass_begin) {
        return static_cast<std::uint32_t>(Stamp::Batches) + stamps_per_batch * batch + pass_begin;
    }
    /// Copies `image` (TRANSFER_SRC layout) into the slot's readback buffer between the readback
    /// stamps, stamps FrameEnd, ends the command buffer and submits it with the slot's fence.
    void finish(FrameSlot& slot, VkImage image, VkExtent2D extent) const;
    /// As finish(), for a frame whose pixels reach the readback buffer through a pass of their
    /// own: `copy` records the image's copy out (timed as the readback), `filter` the pass that
    /// writes `slot.readback` from it (timed as AaBegin..AaEnd) and makes it host-visible.
    void
    finish_filtered(FrameSlot& slot, VkExtent2D extent,
                    const std::function<void(VkCommandBuffer)>& copy,
                    const std::function<void(VkCommandBuffer, const vk::Buffer&)>& filter) const;
    /// Waits for the slot's fence.
    void wait(FrameSlot& slot) const;
    /// Reads the stamps of a waited-for slot.
    SlotTimes times(const FrameSlot& slot) const;

private:
    void ensure_readback(FrameSlot& slot, VkExtent2D extent) const;
    void submit(FrameSlot& slot, VkExtent2D extent) const;

    const vk::Context* ctx_;
    vk::CommandPool pool_;
    std::vector<FrameSlot> slots_;
};

} // namespace quadface::render
