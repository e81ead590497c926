#pragma once
// Small descriptor and barrier helpers shared by the render passes.
#include "vk/vk.hpp"

#include <span>

namespace quadface::vk {

VkDescriptorSetLayoutBinding binding(std::uint32_t index, VkDescriptorType type,
                                     VkShaderStageFlags stages);
void write_texel(VkDevice device, VkDescriptorSet set, std::uint32_t index, VkBufferView view,
                 VkDescriptorType type = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
void write_buffer(VkDevice device, VkDescriptorSet set, std::uint32_t index, VkDescriptorType type,
                  VkBuffer buffer);
/// A global memory barrier (all buffers).
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access,
                    VkPipelineStageFlags dst, VkAccessFlags dst_access);

/// A descriptor pool sized for `sizes` and `max_sets`, handing out sets of any layout.
class DescriptorAllocator {
public:
    DescriptorAllocator() = default;
    DescriptorAllocator(const Context& ctx, std::span<const VkDescriptorPoolSize> sizes,
                        std::uint32_t max_sets);
    VkDescriptorSet allocate(VkDescriptorSetLayout layout) const;

private:
    VkDevice device_ = VK_NULL_HANDLE;
    DescriptorPool pool_;
};

/// A primary command buffer from `pool` (freed with the pool).
VkCommandBuffer allocate_command_buffer(const Context& ctx, VkCommandPool pool);

} // namespace quadface::vk
