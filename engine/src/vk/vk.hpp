#pragma once
// Headless Vulkan: context, move-only RAII handles, memory by intent, buffers, texel-buffer views,
// images, pipelines, one-shot submission. Internal to the engine (engine/src only); the public API
// (quadface/renderer.hpp) carries no Vulkan types.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace quadface::vk {

/// "VK_ERROR_OUT_OF_DEVICE_MEMORY" etc.
const char* result_name(VkResult result);
/// Throws Error(Runtime) "<call> failed: <VkResult name>" unless result is VK_SUCCESS.
void check(VkResult result, const char* call);

/// A device-owned handle destroyed with vkDestroyX(device, handle, nullptr). Move-only.
template <typename T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)> class Handle {
public:
    Handle() = default;
    Handle(VkDevice device, T handle) : device_(device), handle_(handle) {}
    Handle(Handle&& o) noexcept
        : device_(std::exchange(o.device_, VK_NULL_HANDLE)),
          handle_(std::exchange(o.handle_, VK_NULL_HANDLE)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            device_ = std::exchange(o.device_, VK_NULL_HANDLE);
            handle_ = std::exchange(o.handle_, VK_NULL_HANDLE);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }
    void reset() {
        if (handle_ != VK_NULL_HANDLE) Destroy(device_, handle_, nullptr);
        handle_ = VK_NULL_HANDLE;
    }
    T get() const { return handle_; }
    explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    T handle_ = VK_NULL_HANDLE;
};

using BufferHandle = Handle<VkBuffer, vkDestroyBuffer>;
using MemoryHandle = Handle<VkDeviceMemory, vkFreeMemory>;
using BufferViewHandle = Handle<VkBufferView, vkDestroyBufferView>;
using ImageHandle = Handle<VkImage, vkDestroyImage>;
using ImageViewHandle = Handle<VkImageView, vkDestroyImageView>;
using ShaderModule = Handle<VkShaderModule, vkDestroyShaderModule>;
using PipelineLayout = Handle<VkPipelineLayout, vkDestroyPipelineLayout>;
using Pipeline = Handle<VkPipeline, vkDestroyPipeline>;
using DescriptorSetLayout = Handle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using DescriptorPool = Handle<VkDescriptorPool, vkDestroyDescriptorPool>;
using CommandPool = Handle<VkCommandPool, vkDestroyCommandPool>;
using Fence = Handle<VkFence, vkDestroyFence>;
using QueryPool = Handle<VkQueryPool, vkDestroyQueryPool>;
using RenderPass = Handle<VkRenderPass, vkDestroyRenderPass>;
using Framebuffer = Handle<VkFramebuffer, vkDestroyFramebuffer>;

/// What a buffer or image is for decides its memory (Granite/VMA style).
enum class MemoryIntent {
    Device,   ///< GPU only: DEVICE_LOCAL
    Upload,   ///< host writes, GPU reads: HOST_VISIBLE | HOST_COHERENT, mapped
    Readback, ///< GPU writes, host reads: HOST_VISIBLE, HOST_CACHED preferred, mapped
};

struct DeviceInfo {
    std::uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::uint32_t api_version = 0;
    std::string driver_name, driver_info;
    std::uint32_t vendor_id = 0, device_id = 0;
    std::uint64_t device_local_bytes = 0;
    bool suitable = false; ///< Vulkan ≥ 1.2 with a graphics + compute queue
};
const char* device_type_name(VkPhysicalDeviceType type);

struct ContextOptions {
    std::string device;      ///< "" = best; a number = index; else a case-insensitive name part
    bool validation = false; ///< also on when QUADFACE_VALIDATION=1
};

class Context;

/// A buffer with its own allocation; mapped when its intent is host-visible.
class Buffer {
public:
    Buffer() = default;
    Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryIntent intent);
    Buffer(Buffer&&) noexcept = default;
    Buffer& operator=(Buffer&&) noexcept = default;
    ~Buffer();
    VkBuffer get() const { return buffer_.get(); }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return mapped_; }
    /// Makes device writes visible to the host (no-op on coherent memory).
    void invalidate() const;
    /// Makes host writes visible to the device (no-op on coherent memory).
    void flush() const;

private:
    VkDevice device_ = VK_NULL_HANDLE;
    MemoryHandle memory_; // declared first: destroyed after the buffer bound to it
    BufferHandle buffer_;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
    bool coherent_ = true;
};

/// A 2-D image with one view.
class Image {
public:
    Image() = default;
    Image(const Context& ctx, VkFormat format, VkExtent2D extent, VkSampleCountFlagBits samples,
          VkImageUsageFlags usage, VkImageAspectFlags aspect);
    VkImage get() const { return image_.get(); }
    VkImageView view() const { return view_.get(); }

private:
    MemoryHandle memory_;
    ImageHandle image_;
    ImageViewHandle view_;
};

class Context {
public:
    explicit Context(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family() const { return queue_family_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
    const DeviceInfo& info() const { return info_; }
    std::uint64_t device_local_bytes() const { return info_.device_local_bytes; }
    bool validation_enabled() const { return validation_; }
    /// Validation messages of severity warning or error since creation.
    std::uint64_t validation_messages() const { return messages_.load(); }

    /// Index of a memory type with all `required` flags, preferring `preferred` as well.
    std::uint32_t memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                              VkMemoryPropertyFlags preferred) const;
    VkMemoryPropertyFlags memory_flags(std::uint32_t type) const;

    BufferViewHandle texel_view(const Buffer& buffer, VkFormat format, VkDeviceSize offset = 0,
                                VkDeviceSize range = VK_WHOLE_SIZE) const;
    ShaderModule shader(std::span<const std::uint32_t> spirv) const;
    Pipeline compute_pipeline(VkPipelineLayout layout, const ShaderModule& module,
                              std::span<const std::uint32_t> specialization) const;
    PipelineLayout pipeline_layout(std::span<const VkDescriptorSetLayout> sets,
                                   std::uint32_t push_bytes, VkShaderStageFlags push_stages) const;
    DescriptorSetLayout set_layout(std::span<const VkDescriptorSetLayoutBinding> bindings) const;

    /// Records with `record` into a fresh command buffer, submits and waits (uploads, tests).
    template <typename Fn> void one_shot(Fn&& record) const {
        VkCommandBuffer cmd = begin_one_shot();
        record(cmd);
        end_one_shot(cmd);
    }
    /// Copies bytes into a buffer: memcpy when mapped, else through a staging buffer.
    void upload(const Buffer& dst, const void* data, std::size_t bytes) const;

    CommandPool command_pool() const;
    Fence fence(bool signaled) const;


private:
    void release() noexcept;
    VkCommandBuffer begin_one_shot() const;
    void end_one_shot(VkCommandBuffer cmd) const;

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_ = 0;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    DeviceInfo info_;
    bool validation_ = false;
    std::atomic<std::uint64_t> messages_{0};
    CommandPool one_shot_pool_;
};

/// Lists the physical devices (creates a short-lived instance). Throws Error(Device) when the
/// loader or a driver is missing.
std::vector<DeviceInfo> enumerate_devices();

/// A buffer memory barrier helper (whole buffer).
void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags src_stage,
                    VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                    VkAccessFlags dst_access);

} // namespace quadface::vk
