#include "vk/vk.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

namespace quadface::vk {

namespace {

constexpr const char* validation_layer = "VK_LAYER_KHRONOS_validation";
constexpr const char* no_device_help =
    "no usable Vulkan device: install a GPU driver or the CPU driver lavapipe (Debian/Ubuntu "
    "package mesa-vulkan-drivers)";

[[noreturn]] void throw_device(const std::string& message) {
    throw Error(ErrorKind::Device, message);
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data,
                                          void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        static_cast<std::atomic<std::uint64_t>*>(user)->fetch_add(1);
        std::fprintf(stderr, "vulkan validation: %s\n", data && data->pMessage ? data->pMessage : "");
    }
    return VK_FALSE;
}

bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && std::strcmp(v, "1") == 0;
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

int type_rank(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
    }
}

std::optional<std::uint32_t> pick_queue_family(VkPhysicalDevice pd) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, families.data());
    for (std::uint32_t i = 0; i < count; ++i) {
        const auto need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need && families[i].timestampValidBits > 0) return i;
    }
    return std::nullopt;
}

DeviceInfo describe(VkPhysicalDevice pd, std::uint32_t index) {
    VkPhysicalDeviceDriverProperties driver{};
    driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
    VkPhysicalDeviceProperties2 props{};
    props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    VkPhysicalDeviceProperties basic{};
    vkGetPhysicalDeviceProperties(pd, &basic);
    DeviceInfo info;
    info.index = index;
    info.name = basic.deviceName;
    info.type = basic.deviceType;
    info.api_version = basic.apiVersion;
    info.vendor_id = basic.vendorID;
    info.device_id = basic.deviceID;
    if (basic.apiVersion >= VK_API_VERSION_1_2) {
        props.pNext = &driver;
        vkGetPhysicalDeviceProperties2(pd, &props);
        info.driver_name = driver.driverName;
        info.driver_info = driver.driverInfo;
    }
    VkPhysicalDeviceMemoryProperties mem{};
    vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h) {
        if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            info.device_local_bytes += mem.memoryHeaps[h].size;
    }
    info.suitable = basic.apiVersion >= VK_API_VERSION_1_2 && pick_queue_family(pd).has_value();
    return info;
}

VkInstance create_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "quadface";
    app.pEngineName = "quadface";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> layers, extensions;
    if (validation) {
        std::uint32_t count = 0;
        vkEnumerateInstanceLayerProperties(&count, nullptr);
        std::vector<VkLayerProperties> available(count);
        vkEnumerateInstanceLayerProperties(&count, available.data());
        const bool found = std::any_of(available.begin(), available.end(), [](const auto& l) {
            return std::strcmp(l.layerName, validation_layer) == 0;
        });
        if (!found)
            throw Error(ErrorKind::Runtime,
                        std::string("validation was asked for but the layer ") + validation_layer +
                            " is not installed (Debian package vulkan-validationlayers)");
        layers.push_back(validation_layer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkInstanceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    if (validation) ci.pNext = messenger_info;
    VkInstance instance = VK_NULL_HANDLE;
    const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
        throw_device(std::string(no_device_help) + " (vkCreateInstance: " + result_name(r) + ")");
    check(r, "vkCreateInstance");
    return instance;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
    std::uint32_t count = 0;
    VkResult r = vkEnumeratePhysicalDevices(instance, &count, nullptr);
    if (r == VK_ERROR_INITIALIZATION_FAILED)
        throw_device(std::string(no_device_help) + " (vkEnumeratePhysicalDevices: " +
                     result_name(r) + ")");
    check(r, "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devices(count);
    check(vkEnumeratePhysicalDevices(instance, &count, devices.data()),
          "vkEnumeratePhysicalDevices");
    devices.resize(count);
    return devices;
}

} // namespace

const char* result_name(VkResult r) {
    switch (r) {
#define QF_CASE(x) \
    case x: return #x;
        QF_CASE(VK_SUCCESS)
        QF_CASE(VK_NOT_READY)
        QF_CASE(VK_TIMEOUT)
        QF_CASE(VK_EVENT_SET)
        QF_CASE(VK_EVENT_RESET)
        QF_CASE(VK_INCOMPLETE)
        QF_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        QF_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        QF_CASE(VK_ERROR_INITIALIZATION_FAILED)
        QF_CASE(VK_ERROR_DEVICE_LOST)
        QF_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        QF_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        QF_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        QF_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        QF_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        QF_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        QF_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        QF_CASE(VK_ERROR_FRAGMENTED_POOL)
        QF_CASE(VK_ERROR_UNKNOWN)
        QF_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        QF_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        QF_CASE(VK_ERROR_FRAGMENTATION)
        QF_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
#undef QF_CASE
    default: return "VK_RESULT_UNKNOWN";
    }
}

void check(VkResult result, const char* call) {
    if (result == VK_SUCCESS) return;
    const auto kind = result == VK_ERROR_FEATURE_NOT_PRESENT ||
                              result == VK_ERROR_FORMAT_NOT_SUPPORTED ||
                              result == VK_ERROR_INCOMPATIBLE_DRIVER
                          ? ErrorKind::Device
                          : ErrorKind::Runtime;
    throw Error(kind, std::string(call) + " failed: " + result_name(result));
}

const char* device_type_name(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

std::vector<DeviceInfo> enumerate_devices() {
    VkInstance instance = create_instance(false, nullptr);
    std::vector<DeviceInfo> out;
    try {
        const auto devices = physical_devices(instance);
        for (std::uint32_t i = 0; i < devices.size(); ++i) out.push_back(describe(devices[i], i));
    } catch (...) {
        vkDestroyInstance(instance, nullptr);
        throw;
    }
    vkDestroyInstance(instance, nullptr);
    return out;
}

Context::Context(const ContextOptions& options) {
    validation_ = options.validation || env_flag("QUADFACE_VALIDATION");
    VkDebugUtilsMessengerCreateInfoEXT mi{};
    mi.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = on_message;
    mi.pUserData = &messages_;
    instance_ = create_instance(validation_, &mi);
    try {
        if (validation_) {
            auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            if (!create) throw Error(ErrorKind::Runtime, "vkCreateDebugUtilsMessengerEXT missing");
            check(create(instance_, &mi, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
        }
        const auto devices = physical_devices(instance_);
        std::vector<DeviceInfo> infos;
        for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
        auto listing = [&] {
            std::string s;
            for (const auto& d : infos)
                s += (s.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
            return s.empty() ? std::string("none") : s;
        };
        const DeviceInfo* chosen = nullptr;
        if (options.device.empty()) {
            for (const auto& d : infos) {
                if (d.suitable && (!chosen || type_rank(d.type) > type_rank(chosen->type)))
                    chosen = &d;
            }
            if (!chosen) throw_device(std::string(no_device_help) + " (devices: " + listing() + ")");
        } else {
            const bool numeric = std::all_of(options.device.begin(), options.device.end(),
                                             [](char c) { return std::isdigit(
                                                              static_cast<unsigned char>(c)); });
            for (const auto& d : infos) {
                if (numeric ? std::to_string(d.index) == options.device
                            : lower(d.name).find(lower(options.device)) != std::string::npos) {
                    chosen = &d;
                    break;
                }
            }
            if (!chosen)
                throw_usage("'" + options.device + "' matches no Vulkan device (devices: " +
                            listing() + ")");
            if (!chosen->suitable)
                throw_device("device '" + chosen->name +
                             "' lacks Vulkan 1.2 or a graphics+compute queue");
        }
        info_ = *chosen;
        physical_ = devices[chosen->index];
        queue_family_ = *pick_queue_family(physical_);
        vkGetPhysicalDeviceProperties(physical_, &properties_);
        vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qi.queueFamilyIndex = queue_family_;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        VkDeviceCreateInfo di{};
        di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        check(vkCreateDevice(physical_, &di, nullptr, &device_), "vkCreateDevice");
        vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
        one_shot_pool_ = command_pool();
    } catch (...) {
        release();
        throw;
    }
}

Context::~Context() { release(); }

void Context::release() noexcept {
    one_shot_pool_.reset();
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroyDevice(device_, nullptr);
        device_ = VK_NULL_HANDLE;
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
        messenger_ = VK_NULL_HANDLE;
    }
    if (instance_) {
        vkDestroyInstance(instance_, nullptr);
        instance_ = VK_NULL_HANDLE;
    }
}

std::uint32_t Context::memory_type(std::uint32_t bits, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred) const {
    for (int pass = 0; pass < 2; ++pass) {
        const VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
        for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
            if ((bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
        }
    }
    throw Error(ErrorKind::Device, "no Vulkan memory type fits the request (vkAllocateMemory)");
}

VkMemoryPropertyFlags Context::memory_flags(std::uint32_t type) const {
    return memory_.memoryTypes[type].propertyFlags;
}

BufferViewHandle Context::texel_view(const Buffer& buffer, VkFormat format, VkDeviceSize offset,
                                     VkDeviceSize range) const {
    VkBufferViewCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    ci.buffer = buffer.get();
    ci.format = format;
    ci.offset = offset;
    ci.range = range;
    VkBufferView view = VK_NULL_HANDLE;
    check(vkCreateBufferView(device_, &ci, nullptr, &view), "vkCreateBufferView");
    return {device_, view};
}

ShaderModule Context::shader(std::span<const std::uint32_t> spirv) const {
    VkShaderModuleCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    ci.codeSize = spirv.size_bytes();
    ci.pCode = spirv.data();
    VkShaderModule m = VK_NULL_HANDLE;
    check(vkCreateShaderModule(device_, &ci, nullptr, &m), "vkCreateShaderModule");
    return {device_, m};
}

Pipeline Context::compute_pipeline(VkPipelineLayout layout, const ShaderModule& module,
                                   std::span<const std::uint32_t> specialization) const {
    std::vector<VkSpecializationMapEntry> entries;
    for (std::uint32_t i = 0; i < specialization.size(); ++i)
        entries.push_back({i, i * 4u, 4u});
    VkSpecializationInfo spec{static_cast<std::uint32_t>(entries.size()), entries.data(),
                              specialization.size_bytes(), specialization.data()};
    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module.get();
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    ci.layout = layout;
    VkPipeline p = VK_NULL_HANDLE;
    check(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &p),
          "vkCreateComputePipelines");
    return {device_, p};
}

PipelineLayout Context::pipeline_layout(std::span<const VkDescriptorSetLayout> sets,
                                        std::uint32_t push_bytes,
                                        VkShaderStageFlags push_stages) const {
    VkPushConstantRange range{push_stages, 0, push_bytes};
    VkPipelineLayoutCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    ci.setLayoutCount = static_cast<std::uint32_t>(sets.size());
    ci.pSetLayouts = sets.data();
    ci.pushConstantRangeCount = push_bytes ? 1 : 0;
    ci.pPushConstantRanges = &range;
    VkPipelineLayout l = VK_NULL_HANDLE;
    check(vkCreatePipelineLayout(device_, &ci, nullptr, &l), "vkCreatePipelineLayout");
    return {device_, l};
}

DescriptorSetLayout Context::set_layout(
    std::span<const VkDescriptorSetLayoutBinding> bindings) const {
    VkDescriptorSetLayoutCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    ci.bindingCount = static_cast<std::uint32_t>(bindings.size());
    ci.pBindings = bindings.data();
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    check(vkCreateDescriptorSetLayout(device_, &ci, nullptr, &l), "vkCreateDescriptorSetLayout");
    return {device_, l};
}

CommandPool Context::command_pool() const {
    VkCommandPoolCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    ci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    ci.queueFamilyIndex = queue_family_;
    VkCommandPool pool = VK_NULL_HANDLE;
    check(vkCreateCommandPool(device_, &ci, nullptr, &pool), "vkCreateCommandPool");
    return {device_, pool};
}

Fence Context::fence(bool signaled) const {
    VkFenceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    if (signaled) ci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VkFence f = VK_NULL_HANDLE;
    check(vkCreateFence(device_, &ci, nullptr, &f), "vkCreateFence");
    return {device_, f};
}

VkCommandBuffer Context::begin_one_shot() const {
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = one_shot_pool_.get();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(device_, &ai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    return cmd;
}

void Context::end_one_shot(VkCommandBuffer cmd) const {
    struct FreeOnExit {
        VkDevice d;
        VkCommandPool p;
        VkCommandBuffer c;
        ~FreeOnExit() { vkFreeCommandBuffers(d, p, 1, &c); }
    } guard{device_, one_shot_pool_.get(), cmd};
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    Fence done = fence(false);
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    check(vkQueueSubmit(queue_, 1, &si, done.get()), "vkQueueSubmit");
    VkFence f = done.get();
    check(vkWaitForFences(device_, 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void Context::upload(const Buffer& dst, const void* data, std::size_t bytes) const {
    if (bytes == 0) return;
    if (bytes > dst.size()) throw Error(ErrorKind::Runtime, "upload larger than its buffer");
    if (dst.mapped()) {
        std::memcpy(dst.mapped(), data, bytes);
        dst.flush();
        return;
    }
    Buffer staging(*this, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryIntent::Upload);
    std::memcpy(staging.mapped(), data, bytes);
    staging.flush();
    one_shot([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(cmd, staging.get(), dst.get(), 1, &region);
    });
}

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
               MemoryIntent intent)
    : device_(ctx.device()), size_(size) {
    VkBufferCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    ci.size = std::max<VkDeviceSize>(size, 16);
    ci.usage = usage | (intent == MemoryIntent::Device ? static_cast<VkBufferUsageFlags>(VK_BUFFER_USAGE_TRANSFER_DST_BIT) : VkBufferUsageFlags{0});
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer b = VK_NULL_HANDLE;
    check(vkCreateBuffer(device_, &ci, nullptr, &b), "vkCreateBuffer");
    buffer_ = BufferHandle(device_, b);
    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(device_, b, &req);
    VkMemoryPropertyFlags required = 0, preferred = 0;
    switch (intent) {
    case MemoryIntent::Device: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
    case MemoryIntent::Upload:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        break;
    case MemoryIntent::Readback:
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
        break;
    }
    const std::uint32_t type = ctx.memory_type(req.memoryTypeBits, required, preferred);
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    VkDeviceMemory m = VK_NULL_HANDLE;
    check(vkAllocateMemory(device_, &ai, nullptr, &m), "vkAllocateMemory");
    memory_ = MemoryHandle(device_, m);
    check(vkBindBufferMemory(device_, b, m, 0), "vkBindBufferMemory");
    const auto flags = ctx.memory_flags(type);
    coherent_ = (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
    if (intent != MemoryIntent::Device) check(vkMapMemory(device_, m, 0, VK_WHOLE_SIZE, 0, &mapped_),
                                              "vkMapMemory");
}

Buffer::~Buffer() {
    if (mapped_ && memory_) vkUnmapMemory(device_, memory_.get());
}

void Buffer::invalidate() const {
    if (coherent_ || !mapped_) return;
    VkMappedMemoryRange r{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_.get(), 0,
                          VK_WHOLE_SIZE};
    check(vkInvalidateMappedMemoryRanges(device_, 1, &r), "vkInvalidateMappedMemoryRanges");
}

void Buffer::flush() const {
    if (coherent_ || !mapped_) return;
    VkMappedMemoryRange r{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_.get(), 0,
                          VK_WHOLE_SIZE};
    check(vkFlushMappedMemoryRanges(device_, 1, &r), "vkFlushMappedMemoryRanges");
}

Image::Image(const Context& ctx, VkFormat format, VkExtent2D extent,
             VkSampleCountFlagBits samples, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    const VkDevice dev = ctx.device();
    VkImageCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = format;
    ci.extent = {extent.width, extent.height, 1};
    ci.mipLevels = 1;
    ci.arrayLayers = 1;
    ci.samples = samples;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = usage;
    ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage img = VK_NULL_HANDLE;
    check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage");
    image_ = ImageHandle(dev, img);
    VkMemoryRequirements req{};
    vkGetImageMemoryRequirements(dev, img, &req);
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex =
        ctx.memory_type(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkDeviceMemory m = VK_NULL_HANDLE;
    check(vkAllocateMemory(dev, &ai, nullptr, &m), "vkAllocateMemory");
    memory_ = MemoryHandle(dev, m);
    check(vkBindImageMemory(dev, img, m, 0), "vkBindImageMemory");
    VkImageViewCreateInfo vi{};
    vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
    vi.image = img;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    VkImageView v = VK_NULL_HANDLE;
    check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView");
    view_ = ImageViewHandle(dev, v);
}

void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags src_stage,
                    VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                    VkAccessFlags dst_access) {
    VkBufferMemoryBarrier b{};
    b.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
    b.srcAccessMask = src_access;
    b.dstAccessMask = dst_access;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = buffer;
    b.offset = 0;
    b.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 1, &b, 0, nullptr);
}

} // namespace quadface::vk
