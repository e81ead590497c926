// The frame graph of one frame: per batch of heads, deform (compute or CPU upload) -> normals ->
// raster into the heads' tiles; then one copy of the resolved image into the slot's readback
// buffer. See quadface/renderer.hpp for the API and shaders/*.comp for the data layout.
#include "quadface/renderer.hpp"

#include "quadface/error.hpp"
#include "vk/vk.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdint.h>

namespace quadface {
namespace shaders {
#include "deform.comp.h"
#include "mesh.frag.h"
#include "mesh.vert.h"
#include "normals.comp.h"
} // namespace shaders

namespace {

constexpr std::uint32_t workgroup = 128;        // reference/lavapipe.md §3a: 64-512 are all fine
constexpr std::uint32_t heads_per_invocation = 8; // per-vertex fetches amortised over 8 heads

// deform.comp's optional stages (its USE_FDT, USE_FAP, USE_RIGID specialisation constants): a batch
// whose parameters leave a stage exactly zero (or the identity) runs a pipeline without it.
constexpr std::uint8_t stage_fdt = 1, stage_fap = 2, stage_rigid = 4, stage_all = 7;

// The stages one packed head block needs (deform.hpp layout): non-zero FDT coefficients, non-zero
// FAP displacements, a rotation that is not the identity.
std::uint8_t stages_used(std::span<const float> block) {
    std::uint8_t stages = 0;
    for (std::size_t i = param_fdt_texel * 4; i < param_fap_texel * 4; ++i)
        if (block[i] != 0.0f) stages |= stage_fdt;
    for (std::size_t i = param_fap_texel * 4; i < param_rigid_texel * 4; ++i)
        if (block[i] != 0.0f) stages |= stage_fap;
    for (std::size_t i = 0; i < 48; ++i) {
        const float identity = (i % 12) % 5 == 0 ? 1.0f : 0.0f;
        if (block[param_rigid_texel * 4 + i] != identity) stages |= stage_rigid;
    }
    return stages;
}
constexpr std::uint32_t timestamp_count = 128;
constexpr std::uint32_t timed_batches = (timestamp_count - 2) / 4;

struct DeformPush {
    float frame[16];
    std::uint32_t vertex_count, head_count, param_first, pad;
};
struct NormalsPush {
    std::uint32_t vertex_count, head_count;
};
struct MeshPush {
    glm::mat4 view;
    glm::vec4 proj;
    std::uint32_t info[4];
};
static_assert(sizeof(DeformPush) <= 128 && sizeof(MeshPush) <= 128,
              "push constants must fit the 128-byte minimum (reference/lavapipe.md §2)");
struct AssetUniforms {
    glm::vec4 eye_centre[2];
    glm::vec4 face_z;
    glm::vec4 eye_radius;
    // The look and light rig (RendererOptions::look, ::light); mesh.frag reads these.
    glm::vec4 light_dir[3]; // w: wrap
    glm::vec4 light_colour[3];
    glm::vec4 ambient;      // w: specular scale
    std::uint32_t look[4];  // x: 1 = painted albedo for every part, 0 = grey clay
};

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

VkDescriptorSetLayoutBinding binding(std::uint32_t index, VkDescriptorType type,
                                     VkShaderStageFlags stages) {
    VkDescriptorSetLayoutBinding b{};
    b.binding = index;
    b.descriptorType = type;
    b.descriptorCount = 1;
    b.stageFlags = stages;
    return b;
}

void write_texel(VkDevice dev, VkDescriptorSet set, std::uint32_t index, VkBufferView view) {
    VkWriteDescriptorSet w{};
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set;
    w.dstBinding = index;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    w.pTexelBufferView = &view;
    vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
}

void write_buffer(VkDevice dev, VkDescriptorSet set, std::uint32_t index, VkDescriptorType type,
                  VkBuffer buffer) {
    VkDescriptorBufferInfo info{buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{};
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set;
    w.dstBinding = index;
    w.descriptorCount = 1;
    w.descriptorType = type;
    w.pBufferInfo = &info;
    vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access,
                    VkPipelineStageFlags dst, VkAccessFlags dst_access) {
    VkMemoryBarrier b{};
    b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    b.srcAccessMask = src_access;
    b.dstAccessMask = dst_access;
    vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

} // namespace

std::vector<VulkanDevice> list_vulkan_devices() {
    const auto infos = vk::enumerate_devices();
    std::vector<VulkanDevice> out;
    int best = -1, best_rank = -1;
    for (const auto& d : infos) {
        VulkanDevice v;
        v.index = d.index;
        v.name = d.name;
        v.type = vk::device_type_name(d.type);
        v.api_version = version_string(d.api_version);
        v.driver = d.driver_name + (d.driver_info.empty() ? "" : " " + d.driver_info);
        v.device_local_bytes = d.device_local_bytes;
        v.suitable = d.suitable;
        const int rank = d.type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 4
                         : d.type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 3
                         : d.type == VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU    ? 2
                         : d.type == VK_PHYSICAL_DEVICE_TYPE_CPU            ? 1
                                                                            : 0;
        if (d.suitable && rank > best_rank) {
            best_rank = rank;
            best = static_cast<int>(out.size());
        }
        out.push_back(std::move(v));
    }
    if (best >= 0) out[static_cast<std::size_t>(best)].preferred = true;
    return out;
}

struct Renderer::Impl {
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        vk::Fence fence;
        vk::QueryPool queries;
        vk::Buffer params;
        vk::BufferViewHandle params_view;
        std::size_t params_heads = 0;
        vk::Buffer staging; // CPU backend: deformed positions then normals of every head
        vk::Buffer readback;
        VkDescriptorSet deform_set = VK_NULL_HANDLE;
        std::vector<std::uint8_t> stages; // per head of the frame: stages_used of its block
        std::uint64_t ticket = 0;
        bool in_flight = false;
        std::uint32_t width = 0, height = 0, batches = 0;
        double cpu_deform_ms = 0.0;
    };

    RendererOptions options;
    vk::Context ctx;
    DeformMesh mesh;
    std::uint32_t n = 0;
    std::uint32_t index_count = 0;
    bool has_albedo = false;
    glm::vec3 centre{0.0f};
    float radius = 1.0f;
    // Face framing (RendererOptions::face_fraction): the orbit centre at the face's height, the
    // face's width at the eyes and how far the pupils lie before the orbit centre.
    bool has_face = false;
    glm::vec3 face_orbit{0.0f};
    float face_width = 0.0f, face_front = 0.0f;
    VertexAdjacency adjacency;
    std::uint32_t batch_limit = 1;
    std::uint64_t next_ticket = 1;

    vk::Buffer pos, weights, ids, offsets, others, albedo, indices, asset_ubo;
    vk::BufferViewHandle pos_view, weights_view, ids_view, offsets_view, others_view, albedo_view;
    vk::Buffer deformed, normals;
    vk::BufferViewHandle deformed_view, normals_view;
    std::uint32_t deformed_heads = 0;

    vk::DescriptorSetLayout deform_layout, normals_layout, mesh_layout;
    vk::PipelineLayout deform_pl, normals_pl, mesh_pl;
    vk::ShaderModule deform_module;
    std::array<vk::Pipeline, stage_all + 1> deform_pipes; // by stage mask, created on first use
    vk::Pipeline normals_pipe, mesh_pipe;
    vk::DescriptorPool pool;
    VkDescriptorSet normals_set = VK_NULL_HANDLE, mesh_set = VK_NULL_HANDLE;
    vk::CommandPool cmd_pool;
    std::array<Slot, ring_size()> slots;

    VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB, depth_format = VK_FORMAT_D32_SFLOAT;
    vk::RenderPass pass_clear, pass_load;
    // 1 sample: the colour attachment is `resolve` itself (no msaa image, no resolve step).
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_4_BIT;
    std::uint32_t lit_lights = 3; // mesh.frag's light_count specialisation
    vk::Image msaa, depth, resolve;
    vk::Framebuffer framebuffer;
    VkExtent2D extent{0, 0};

    Impl(const HeadAsset& head, const RendererOptions& opts)
        : options(opts), ctx(vk::ContextOptions{opts.device, opts.validation}),
          mesh(make_deform_mesh(head)) {
        if (options.fap_axes.empty()) options.fap_axes = standard_fap_axes(head.fapu);
        if (options.fap_axes.size() != fap_count)
            throw_usage("the FAP axis table must have 68 entries");
        if (!std::isfinite(options.face_fraction) || options.face_fraction < 0.0 ||
            options.face_fraction > 1.5)
            throw_usage("face_fraction must lie in 0..1.5 (0 fits the whole head)");
        n = static_cast<std::uint32_t>(mesh.vertex_count);
        adjacency = build_adjacency(head.mesh.indices, mesh.vertex_count);
        has_albedo = head.mesh.albedo.size() == mesh.vertex_count;
        choose_batch_limit();
        choose_samples();
        create_static_buffers(head);
        create_pipelines();
        create_descriptors();
        cmd_pool = ctx.command_pool();
        for (auto& s : slots) {
            VkCommandBufferAllocateInfo ai{};
            ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
            ai.commandPool = cmd_pool.get();
            ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
            ai.commandBufferCount = 1;
            vk::check(vkAllocateCommandBuffers(ctx.device(), &ai, &s.cmd),
                      "vkAllocateCommandBuffers");
            s.fence = ctx.fence(false);
            VkQueryPoolCreateInfo qi{};
            qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
            qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
            qi.queryCount = timestamp_count;
            VkQueryPool q = VK_NULL_HANDLE;
            vk::check(vkCreateQueryPool(ctx.device(), &qi, nullptr, &q), "vkCreateQueryPool");
            s.queries = vk::QueryPool(ctx.device(), q);
        }
    }

    ~Impl() {
        if (ctx.device()) vkDeviceWaitIdle(ctx.device());
    }

    void choose_batch_limit() {
        const auto& lim = ctx.limits();
        std::uint64_t bytes = lim.maxStorageBufferRange;
        bytes = std::min<std::uint64_t>(bytes, std::uint64_t{lim.maxTexelBufferElements} * 16);
        // Two such buffers (positions, normals) per batch; leave most memory to everything else.
        if (ctx.device_local_bytes() > 0) bytes = std::min(bytes, ctx.device_local_bytes() / 8);
        if (options.max_batch_bytes > 0) bytes = std::min(bytes, options.max_batch_bytes);
        const std::uint64_t per_head = std::uint64_t{n} * 16;
        if (per_head > bytes)
            throw Error(options.max_batch_bytes > 0 && per_head <= lim.maxStorageBufferRange
                            ? ErrorKind::Usage
                            : ErrorKind::Device,
                        "one head of " + std::to_string(n) + " vertices needs " +
                            std::to_string(per_head) + " bytes per buffer, more than the " +
                            std::to_string(bytes) + " a batch may use");
        batch_limit = static_cast<std::uint32_t>(
            std::min<std::uint64_t>({bytes / per_head, lim.maxComputeWorkGroupCount[1], 1u << 20}));
    }

    // Antialiasing samples: the option, clamped to what colour and depth attachments support.
    void choose_samples() {
        if (options.samples != 1 && options.samples != 2 && options.samples != 4)
            throw_usage("samples must be 1, 2 or 4 (got " + std::to_string(options.samples) + ")");
        const auto& lim = ctx.limits();
        const VkSampleCountFlags supported =
            lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts;
        samples = VK_SAMPLE_COUNT_1_BIT;
        for (const auto want : {VK_SAMPLE_COUNT_4_BIT, VK_SAMPLE_COUNT_2_BIT})
            if (static_cast<std::uint32_t>(want) <= options.samples && (supported & want)) {
                samples = want;
                break;
            }
    }

    template <typename T>
    vk::Buffer make_static(std::span<const T> data, VkBufferUsageFlags usage) {
        vk::Buffer b(ctx, std::max<std::size_t>(data.size_bytes(), 16), usage,
                     vk::MemoryIntent::Device);
        ctx.upload(b, data.data(), data.size_bytes());
        return b;
    }

    void create_static_buffers(const HeadAsset& head) {
        const auto texel = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
        pos = make_static(std::span<const float>(mesh.positions), texel);
        weights = make_static(std::span<const float>(mesh.weights), texel);
        ids = make_static(std::span<const std::uint32_t>(mesh.indices), texel);
        offsets = make_static(std::span<const std::uint32_t>(adjacency.offsets), texel);
        std::vector<std::uint32_t> others_data = adjacency.others;
        if (others_data.empty()) others_data = {0, 0};
        others = make_static(std::span<const std::uint32_t>(others_data), texel);
        std::vector<float> albedo_data(4, 0.0f);
        if (has_albedo) {
            albedo_data.assign(std::size_t{n} * 4, 1.0f);
            for (std::size_t v = 0; v < n; ++v)
                for (int c = 0; c < 3; ++c) albedo_data[v * 4 + static_cast<std::size_t>(c)] =
                    head.mesh.albedo[v][c];
        }
        albedo = make_static(std::span<const float>(albedo_data), texel);
        // Triangles touching hidden helper geometry are not drawn.
        std::vector<std::uint32_t> draw;
        draw.reserve(head.mesh.indices.size());
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (std::size_t t = 0; t + 2 < head.mesh.indices.size(); t += 3) {
            bool hidden = false;
            for (int k = 0; k < 3; ++k) {
                const auto v = head.mesh.indices[t + static_cast<std::size_t>(k)];
                if (!head.mesh.parts.empty() && head.mesh.parts[v] == Part::Hidden) hidden = true;
            }
            if (hidden) continue;
            for (int k = 0; k < 3; ++k) {
                const auto v = head.mesh.indices[t + static_cast<std::size_t>(k)];
                draw.push_back(v);
                lo = glm::min(lo, head.mesh.positions[v]);
                hi = glm::max(hi, head.mesh.positions[v]);
            }
        }
        if (draw.empty()) throw_input("head '" + head.name + "' has no visible triangles");
        index_count = static_cast<std::uint32_t>(draw.size());
        indices = make_static(std::span<const std::uint32_t>(draw), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
        centre = 0.5f * (lo + hi);
        radius = 0.0f;
        for (auto v : draw) radius = std::max(radius, glm::length(head.mesh.positions[v] - centre));
        measure_face(head);

        AssetUniforms u{};
        u.eye_centre[0] = glm::vec4(glm::vec3(mesh.eye_centre[0]), 0.0f);
        u.eye_centre[1] = glm::vec4(glm::vec3(mesh.eye_centre[1]), 0.0f);
        u.face_z = glm::vec4(glm::vec3(mesh.face_frame.z_axis), 0.0f);
        u.eye_radius = glm::vec4(0.82f, 0.965f, 0.0f, 0.0f); // iris ~35°, pupil ~15° half-angle
        lit_lights = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            const Light& l = options.light.lights[i];
            const float len = glm::length(l.direction);
            if (!(len > 0.0f) || !std::isfinite(len) || !std::isfinite(l.wrap) || l.wrap < 0.0f)
                throw_usage("light " + std::to_string(i) +
                            " needs a finite non-zero direction and a wrap >= 0");
            // A black light adds exactly nothing: mesh.frag loops over the lit ones only.
            if (l.colour == glm::vec3(0.0f)) continue;
            u.light_dir[lit_lights] = glm::vec4(l.direction / len, l.wrap);
            u.light_colour[lit_lights] = glm::vec4(l.colour, 0.0f);
            ++lit_lights;
        }
        u.ambient = glm::vec4(options.light.ambient, options.light.specular);
        u.look[0] = options.look == Look::Painted ? 1u : 0u;
        asset_ubo = vk::Buffer(ctx, sizeof(u), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               vk::MemoryIntent::Device);
        ctx.upload(asset_ubo, &u, sizeof(u));

        pos_view = ctx.texel_view(pos, VK_FORMAT_R32G32B32A32_SFLOAT);
        weights_view = ctx.texel_view(weights, VK_FORMAT_R32G32B32A32_SFLOAT);
        ids_view = ctx.texel_view(ids, VK_FORMAT_R32G32B32A32_UINT);
        offsets_view = ctx.texel_view(offsets, VK_FORMAT_R32_UINT);
        others_view = ctx.texel_view(others, VK_FORMAT_R32G32_UINT);
        albedo_view = ctx.texel_view(albedo, VK_FORMAT_R32G32B32A32_SFLOAT);
    }

    void create_pipelines() {
        const auto texel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        const auto storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
        const auto vs = VK_SHADER_STAGE_VERTEX_BIT;
        const std::array deform_b{binding(0, texel, cs), binding(1, texel, cs),
                                  binding(2, texel, cs), binding(3, texel, cs),
                                  binding(4, storage, cs)};
        const std::array normals_b{binding(0, texel, cs), binding(1, texel, cs),
                                   binding(2, texel, cs), binding(3, storage, cs)};
        const std::array mesh_b{binding(0, texel, vs), binding(1, texel, vs), binding(2, texel, vs),
                                binding(3, texel, vs), binding(4, texel, vs),
                                binding(5, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                        vs | VK_SHADER_STAGE_FRAGMENT_BIT)};
        deform_layout = ctx.set_layout(deform_b);
        normals_layout = ctx.set_layout(normals_b);
        mesh_layout = ctx.set_layout(mesh_b);
        const VkDescriptorSetLayout dl = deform_layout.get(), nl = normals_layout.get(),
                                    ml = mesh_layout.get();
        deform_pl = ctx.pipeline_layout({&dl, 1}, sizeof(DeformPush), cs);
        normals_pl = ctx.pipeline_layout({&nl, 1}, sizeof(NormalsPush), cs);
        mesh_pl = ctx.pipeline_layout({&ml, 1}, sizeof(MeshPush), vs);
        deform_module = ctx.shader(shaders::spv_deform_comp);
        {
            auto module = ctx.shader(shaders::spv_normals_comp);
            const std::array<std::uint32_t, 1> spec{workgroup};
            normals_pipe = ctx.compute_pipeline(normals_pl.get(), module, spec);
        }
        pick_depth_format();
        pass_clear = make_render_pass(true);
        pass_load = make_render_pass(false);
        create_mesh_pipeline();
    }

    void pick_depth_format() {
        for (VkFormat f : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D16_UNORM}) {
            VkFormatProperties p{};
            vkGetPhysicalDeviceFormatProperties(ctx.physical(), f, &p);
            if (p.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
                depth_format = f;
                return;
            }
        }
        throw Error(ErrorKind::Device, "no depth attachment format (vkGetPhysicalDeviceFormatProperties)");
    }

    vk::RenderPass make_render_pass(bool clear) {
        const bool multisampled = samples != VK_SAMPLE_COUNT_1_BIT;
        std::array<VkAttachmentDescription, 3> a{};
        a[0].format = color_format;
        a[0].samples = samples;
        a[0].loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
        a[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE; // later batches of the frame load it
        a[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        // Single-sampled, the colour attachment is the image the readback copies from.
        const VkImageLayout color_final = multisampled ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL
                                                       : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        a[0].initialLayout = clear ? VK_IMAGE_LAYOUT_UNDEFINED : color_final;
        a[0].finalLayout = color_final;
        a[1].format = depth_format;
        a[1].samples = samples;
        a[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR; // tiles never overlap: each batch starts fresh
        a[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        a[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        a[2].format = color_format;
        a[2].samples = VK_SAMPLE_COUNT_1_BIT;
        a[2].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[2].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a[2].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[2].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[2].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        a[2].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL; // ready for the readback copy
        VkAttachmentReference color{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkAttachmentReference resolve_ref{2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &color;
        sub.pResolveAttachments = multisampled ? &resolve_ref : nullptr;
        sub.pDepthStencilAttachment = &depth_ref;
        std::array<VkSubpassDependency, 2> deps{};
        const auto att_stages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = att_stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[0].dstStageMask = att_stages;
        deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT |
                                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT |
                               VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_READ_BIT |
                                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        VkRenderPassCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
        ci.attachmentCount = multisampled ? 3u : 2u;
        ci.pAttachments = a.data();
        ci.subpassCount = 1;
        ci.pSubpasses = &sub;
        ci.dependencyCount = static_cast<std::uint32_t>(deps.size());
        ci.pDependencies = deps.data();
        VkRenderPass rp = VK_NULL_HANDLE;
        vk::check(vkCreateRenderPass(ctx.device(), &ci, nullptr, &rp), "vkCreateRenderPass");
        return {ctx.device(), rp};
    }

    void create_mesh_pipeline() {
        auto vert = ctx.shader(shaders::spv_mesh_vert);
        auto frag = ctx.shader(shaders::spv_mesh_frag);
        std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
        for (auto& s : stages) s.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = vert.get();
        stages[0].pName = "main";
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = frag.get();
        stages[1].pName = "main";
        const VkSpecializationMapEntry light_entry{0, 0, sizeof(std::uint32_t)};
        VkSpecializationInfo frag_spec{1, &light_entry, sizeof(lit_lights), &lit_lights};
        stages[1].pSpecializationInfo = &frag_spec;
        VkPipelineVertexInputStateCreateInfo vin{};
        vin.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
        VkPipelineInputAssemblyStateCreateInfo ia{};
        ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        VkPipelineViewportStateCreateInfo vp{};
        vp.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        VkPipelineRasterizationStateCreateInfo rs{};
        rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = VK_CULL_MODE_BACK_BIT;
        // Meshes are counter-clockwise seen from outside; the projection flips y for Vulkan's
        // y-down framebuffer, which keeps them counter-clockwise on screen.
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{};
        ms.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
        ms.rasterizationSamples = samples;
        VkPipelineDepthStencilStateCreateInfo ds{};
        ds.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        VkPipelineColorBlendAttachmentState blend{};
        blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                               VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
        VkPipelineColorBlendStateCreateInfo cb{};
        cb.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
        cb.attachmentCount = 1;
        cb.pAttachments = &blend;
        const std::array<VkDynamicState, 2> dyn{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
        VkPipelineDynamicStateCreateInfo dy{};
        dy.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
        dy.dynamicStateCount = static_cast<std::uint32_t>(dyn.size());
        dy.pDynamicStates = dyn.data();
        VkGraphicsPipelineCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
        ci.stageCount = static_cast<std::uint32_t>(stages.size());
        ci.pStages = stages.data();
        ci.pVertexInputState = &vin;
        ci.pInputAssemblyState = &ia;
        ci.pViewportState = &vp;
        ci.pRasterizationState = &rs;
        ci.pMultisampleState = &ms;
        ci.pDepthStencilState = &ds;
        ci.pColorBlendState = &cb;
        ci.pDynamicState = &dy;
        ci.layout = mesh_pl.get();
        ci.renderPass = pass_clear.get();
        ci.subpass = 0;
        VkPipeline p = VK_NULL_HANDLE;
        vk::check(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p),
                  "vkCreateGraphicsPipelines");
        mesh_pipe = vk::Pipeline(ctx.device(), p);
    }

    void create_descriptors() {
        const std::array<VkDescriptorPoolSize, 3> sizes{
            VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 4 * ring_size() + 8},
            VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ring_size() + 1},
            VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}};
        VkDescriptorPoolCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        ci.maxSets = ring_size() + 2;
        ci.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
        ci.pPoolSizes = sizes.data();
        VkDescriptorPool p = VK_NULL_HANDLE;
        vk::check(vkCreateDescriptorPool(ctx.device(), &ci, nullptr, &p), "vkCreateDescriptorPool");
        pool = vk::DescriptorPool(ctx.device(), p);
        auto allocate = [&](VkDescriptorSetLayout layout) {
            VkDescriptorSetAllocateInfo ai{};
            ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
            ai.descriptorPool = pool.get();
            ai.descriptorSetCount = 1;
            ai.pSetLayouts = &layout;
            VkDescriptorSet set = VK_NULL_HANDLE;
            vk::check(vkAllocateDescriptorSets(ctx.device(), &ai, &set), "vkAllocateDescriptorSets");
            return set;
        };
        const VkDevice dev = ctx.device();
        for (auto& s : slots) {
            s.deform_set = allocate(deform_layout.get());
            write_texel(dev, s.deform_set, 0, pos_view.get());
            write_texel(dev, s.deform_set, 1, weights_view.get());
            write_texel(dev, s.deform_set, 2, ids_view.get());
        }
        normals_set = allocate(normals_layout.get());
        write_texel(dev, normals_set, 0, offsets_view.get());
        write_texel(dev, normals_set, 1, others_view.get());
        mesh_set = allocate(mesh_layout.get());
        write_texel(dev, mesh_set, 2, pos_view.get());
        write_texel(dev, mesh_set, 3, ids_view.get());
        write_texel(dev, mesh_set, 4, albedo_view.get());
        write_buffer(dev, mesh_set, 5, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, asset_ubo.get());
    }

    // Grows the deformed-vertex buffers to `heads` (≤ batch_limit); waits for in-flight work.
    void ensure_deformed(std::uint32_t heads) {
        if (heads <= deformed_heads) return;
        vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
        const VkDeviceSize bytes = VkDeviceSize{heads} * n * 16;
        const auto usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                           VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                           VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        deformed_view.reset();
        normals_view.reset();
        deformed = vk::Buffer(ctx, bytes, usage, vk::MemoryIntent::Device);
        normals = vk::Buffer(ctx, bytes, usage, vk::MemoryIntent::Device);
        deformed_view = ctx.texel_view(deformed, VK_FORMAT_R32G32B32A32_SFLOAT);
        normals_view = ctx.texel_view(normals, VK_FORMAT_R32G32B32A32_SFLOAT);
        deformed_heads = heads;
        const VkDevice dev = ctx.device();
        for (auto& s : slots)
            write_buffer(dev, s.deform_set, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, deformed.get());
        write_texel(dev, normals_set, 2, deformed_view.get());
        write_buffer(dev, normals_set, 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, normals.get());
        write_texel(dev, mesh_set, 0, deformed_view.get());
        write_texel(dev, mesh_set, 1, normals_view.get());
    }

    // The deform pipeline without the stages `stages` leaves out (lavapipe JIT-compiles each
    // variant on its first dispatch, ~50 ms: a benchmark warms up first).
    VkPipeline deform_pipeline(std::uint8_t stages) {
        vk::Pipeline& p = deform_pipes[stages];
        if (!p) {
            const std::array<std::uint32_t, 6> spec{
                workgroup, std::uint32_t{head_param_texels}, heads_per_invocation,
                (stages & stage_fdt) ? 1u : 0u, (stages & stage_fap) ? 1u : 0u,
                (stages & stage_rigid) ? 1u : 0u};
            p = ctx.compute_pipeline(deform_pl.get(), deform_module, spec);
        }
        return p.get();
    }

    // Packs every head's parameters into the slot (GPU) or deforms them on the host (CPU).
    void prepare_slot(Slot& s, std::span<const HeadInstance> heads) {
        const std::size_t h = heads.size();
        std::vector<float> params(h * head_param_floats);
        for (std::size_t i = 0; i < h; ++i)
            pack_head_params(mesh, heads[i].fdt, heads[i].faps, options.fap_axes,
                             std::span(params).subspan(i * head_param_floats, head_param_floats));
        if (options.backend == DeformBackend::Gpu) {
            s.stages.resize(h);
            for (std::size_t i = 0; i < h; ++i)
                s.stages[i] = stages_used(
                    std::span<const float>(params).subspan(i * head_param_floats,
                                                           head_param_floats));
            if (h > s.params_heads) {
                s.params_view.reset();
                s.params = vk::Buffer(ctx, h * head_param_floats * 4,
                                      VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                      vk::MemoryIntent::Upload);
                s.params_view = ctx.texel_view(s.params, VK_FORMAT_R32G32B32A32_SFLOAT);
                s.params_heads = h;
                write_texel(ctx.device(), s.deform_set, 3, s.params_view.get());
            }
            std::memcpy(s.params.mapped(), params.data(), params.size() * 4);
            s.params.flush();
            s.cpu_deform_ms = 0.0;
        } else {
            const auto t0 = std::chrono::steady_clock::now();
            const std::size_t floats = h * n * 4;
            const VkDeviceSize bytes = floats * 4 * 2;
            if (!s.staging.get() || s.staging.size() < bytes)
                s.staging = vk::Buffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                       vk::MemoryIntent::Upload);
            auto* base = static_cast<float*>(s.staging.mapped());
            std::span<float> out_pos(base, floats), out_nrm(base + floats, floats);
            // The head-vectorised kernel (deform_cpu's twin within 1e-5, ~10x faster).
            deform_cpu_simd(mesh, params, out_pos, options.cpu_threads);
            compute_normals_cpu(adjacency, n, h, out_pos, out_nrm, options.cpu_threads);
            s.staging.flush();
            s.cpu_deform_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
        }
    }

    // Deform + normals of heads [first, first + count) into the deformed buffers.
    // `mid_query` (when not ~0u) is written between the deform and normals dispatches.
    void record_deform(VkCommandBuffer cmd, const Slot& s, std::uint32_t first,
                       std::uint32_t count, std::uint32_t total, std::uint32_t mid_query = ~0u) {
        // The previous batch (or frame) may still read these buffers: write after read.
        memory_barrier(cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                VK_PIPELINE_STAGE_TRANSFER_BIT,
                       0, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0);
        const VkDeviceSize bytes = VkDeviceSize{count} * n * 16;
        if (options.backend == DeformBackend::Cpu) {
            const VkDeviceSize normals_offset = VkDeviceSize{total} * n * 16;
            VkBufferCopy p{VkDeviceSize{first} * n * 16, 0, bytes};
            VkBufferCopy q{normals_offset + VkDeviceSize{first} * n * 16, 0, bytes};
            vkCmdCopyBuffer(cmd, s.staging.get(), deformed.get(), 1, &p);
            vkCmdCopyBuffer(cmd, s.staging.get(), normals.get(), 1, &q);
            memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                           VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
            return;
        }
        DeformPush dp{};
        std::memcpy(dp.frame, mesh.frame.data(), sizeof(dp.frame));
        dp.vertex_count = n;
        dp.head_count = count;
        dp.param_first = first;
        std::uint8_t stages = 0;
        for (std::uint32_t i = first; i < first + count; ++i) stages |= s.stages[i];
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, deform_pipeline(stages));
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, deform_pl.get(), 0, 1,
                                &s.deform_set, 0, nullptr);
        vkCmdPushConstants(cmd, deform_pl.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(dp), &dp);
        const std::uint32_t groups_x = (n + workgroup - 1) / workgroup;
        vkCmdDispatch(cmd, groups_x, (count + heads_per_invocation - 1) / heads_per_invocation, 1);
        memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
        if (mid_query != ~0u)
            vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, s.queries.get(),
                                mid_query);
        NormalsPush np{n, count};
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, normals_pipe.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, normals_pl.get(), 0, 1,
                                &normals_set, 0, nullptr);
        vkCmdPushConstants(cmd, normals_pl.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(np), &np);
        vkCmdDispatch(cmd, groups_x, count, 1);
        memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
    }

    void ensure_targets(VkExtent2D e) {
        if (e.width == extent.width && e.height == extent.height) return;
        vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
        framebuffer.reset();
        const bool multisampled = samples != VK_SAMPLE_COUNT_1_BIT;
        if (multisampled)
            msaa = vk::Image(ctx, color_format, e, samples, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                             VK_IMAGE_ASPECT_COLOR_BIT);
        depth = vk::Image(ctx, depth_format, e, samples,
                          VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
        resolve = vk::Image(ctx, color_format, e, VK_SAMPLE_COUNT_1_BIT,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            VK_IMAGE_ASPECT_COLOR_BIT);
        const std::array<VkImageView, 3> views =
            multisampled ? std::array<VkImageView, 3>{msaa.view(), depth.view(), resolve.view()}
                         : std::array<VkImageView, 3>{resolve.view(), depth.view(), VK_NULL_HANDLE};
        VkFramebufferCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
        ci.renderPass = pass_clear.get();
        ci.attachmentCount = multisampled ? 3u : 2u;
        ci.pAttachments = views.data();
        ci.width = e.width;
        ci.height = e.height;
        ci.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        vk::check(vkCreateFramebuffer(ctx.device(), &ci, nullptr, &fb), "vkCreateFramebuffer");
        framebuffer = vk::Framebuffer(ctx.device(), fb);
        extent = e;
    }

    // The face's width at the eyes (skin in front of the ears within a band about the pupils),
    // its height from chin to hairline and the depth of the eyes, all from the neutral mesh.
    void measure_face(const HeadAsset& head) {
        const FaceFrame& f = head.frame;
        const auto chin = head.fdp_positions.find({2, 1});
        const auto hair = head.fdp_positions.find({11, 1});
        if (chin == head.fdp_positions.end() || hair == head.fdp_positions.end() ||
            head.mesh.parts.size() != head.mesh.vertex_count() || !(f.scale > 0.0))
            return;
        double lo = 0.0, hi = 0.0;
        for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
            if (head.mesh.parts[v] != Part::Skin) continue;
            const glm::dvec3 p = f.to_face(glm::dvec3(head.mesh.positions[v]));
            if (std::abs(p.y) > 0.15 || p.z < -1.0) continue;
            lo = std::min(lo, p.x);
            hi = std::max(hi, p.x);
        }
        const double width = hi - lo > 1.0 ? hi - lo : 2.2; // ES0; a typical face when unmeasured
        const double mid = 0.5 * (f.to_face(chin->second).y + f.to_face(hair->second).y);
        // The orbit centre lies a little behind the pupils: a three-quarter view then keeps the
        // face in the middle of the tile (orbiting the whole head's centre swings it aside).
        constexpr double pivot_depth = 0.3; // ES0
        face_orbit = glm::vec3(f.to_model({0.0, mid, -pivot_depth}));
        face_width = static_cast<float>(width * f.scale);
        face_front = static_cast<float>(pivot_depth * f.scale);
        has_face = true;
    }

    MeshPush camera(const HeadInstance& head, float aspect) const {
        const float fov_y = glm::radians(28.0f);
        const float fov_x = 2.0f * std::atan(std::tan(fov_y / 2.0f) * aspect);
        const bool by_face = has_face && options.face_fraction > 0.0;
        const glm::vec3 target = by_face ? face_orbit : centre;
        const float dist =
            by_face ? face_front + 0.5f * face_width /
                                       static_cast<float>(options.face_fraction) /
                                       std::tan(fov_x / 2.0f)
                    : radius / std::sin(std::min(fov_x, fov_y) / 2.0f) * 1.02f;
        const float yaw = glm::radians(static_cast<float>(head.yaw_deg));
        const float pitch = glm::radians(static_cast<float>(head.pitch_deg));
        const glm::vec3 eye = target + dist * glm::vec3(std::sin(yaw) * std::cos(pitch),
                                                        std::sin(pitch),
                                                        std::cos(yaw) * std::cos(pitch));
        const glm::vec3 up = std::abs(std::cos(pitch)) < 1e-3f ? glm::vec3(0, 0, -1)
                                                               : glm::vec3(0, 1, 0);
        MeshPush p{};
        p.view = glm::lookAt(eye, target, up);
        const float near_z = std::max(dist - 1.6f * radius, 0.01f * dist);
        const float far_z = dist + 1.6f * radius;
        const float fy = 1.0f / std::tan(fov_y / 2.0f);
        p.proj = glm::vec4(fy / aspect, -fy, far_z / (near_z - far_z),
                           near_z * far_z / (near_z - far_z));
        return p;
    }

    void validate_layout(std::span<const HeadInstance> heads, const FrameLayout& layout,
                         VkExtent2D& e) const {
        if (heads.empty()) throw_usage("a frame needs at least one head");
        if (layout.tile_width < 8 || layout.tile_height < 8 || layout.columns == 0)
            throw_usage("tiles must be at least 8x8 pixels and there must be at least one column");
        const std::uint64_t cols = std::min<std::uint64_t>(layout.columns, heads.size());
        const std::uint64_t rows = (heads.size() + layout.columns - 1) / layout.columns;
        const std::uint64_t w = cols * layout.tile_width, h = rows * layout.tile_height;
        const auto& lim = ctx.limits();
        const std::uint64_t max_w = std::min(lim.maxImageDimension2D, lim.maxFramebufferWidth);
        const std::uint64_t max_h = std::min(lim.maxImageDimension2D, lim.maxFramebufferHeight);
        if (w > max_w || h > max_h)
            throw_usage("the frame would be " + std::to_string(w) + "x" + std::to_string(h) +
                        " pixels; this device allows at most " + std::to_string(max_w) + "x" +
                        std::to_string(max_h));
        for (const auto& head : heads)
            if (!std::isfinite(head.yaw_deg) || !std::isfinite(head.pitch_deg))
                throw_usage("camera yaw and pitch must be finite");
        e = {static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h)};
    }

    Slot& wait_for_slot(std::uint64_t ticket) {
        Slot& s = slots[ticket % ring_size()];
        if (s.in_flight)
            throw_usage("all " + std::to_string(ring_size()) +
                        " readback slots hold frames that were not collected");
        return s;
    }

    std::uint64_t submit(std::span<const HeadInstance> heads, const FrameLayout& layout) {
        VkExtent2D e{};
        validate_layout(heads, layout, e);
        const std::uint64_t ticket = next_ticket;
        Slot& s = wait_for_slot(ticket);
        const auto total = static_cast<std::uint32_t>(heads.size());
        ensure_targets(e);
        ensure_deformed(std::min(total, batch_limit));
        prepare_slot(s, heads);
        const VkDeviceSize image_bytes = VkDeviceSize{e.width} * e.height * 4;
        if (!s.readback.get() || s.readback.size() != image_bytes)
            s.readback = vk::Buffer(ctx, image_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                    vk::MemoryIntent::Readback);

        VkCommandBuffer cmd = s.cmd;
        vk::check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
        VkCommandBufferBeginInfo bi{};
        bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        vk::check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
        vkCmdResetQueryPool(cmd, s.queries.get(), 0, timestamp_count);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, s.queries.get(), 0);
        std::uint32_t batch = 0;
        for (std::uint32_t first = 0; first < total; first += batch_limit, ++batch) {
            const std::uint32_t count = std::min(batch_limit, total - first);
            const bool timed = batch < timed_batches;
            const std::uint32_t q = 2 + 4 * batch;
            if (timed) {
                // The CPU backend has no dispatches: its "mid" stamp is taken right away.
                vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, s.queries.get(), q);
                if (options.backend == DeformBackend::Cpu)
                    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, s.queries.get(),
                                        q + 1);
            }
            record_deform(cmd, s, first, count, total, timed ? q + 1 : ~0u);
            if (timed)
                vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(),
                                    q + 2);
            VkClearValue clears[3]{};
            const glm::vec3 bg = options.light.background;
            clears[0].color = {{bg.r, bg.g, bg.b, 1.0f}};
            clears[1].depthStencil = {1.0f, 0};
            VkRenderPassBeginInfo rp{};
            rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
            rp.renderPass = batch == 0 ? pass_clear.get() : pass_load.get();
            rp.framebuffer = framebuffer.get();
            rp.renderArea = {{0, 0}, e};
            rp.clearValueCount = 3;
            rp.pClearValues = clears;
            vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipe.get());
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pl.get(), 0, 1,
                                    &mesh_set, 0, nullptr);
            vkCmdBindIndexBuffer(cmd, indices.get(), 0, VK_INDEX_TYPE_UINT32);
            const float aspect = static_cast<float>(layout.tile_width) /
                                 static_cast<float>(layout.tile_height);
            for (std::uint32_t i = 0; i < count; ++i) {
                const std::uint32_t head = first + i;
                const std::uint32_t col = head % layout.columns, row = head / layout.columns;
                VkViewport vp{static_cast<float>(col * layout.tile_width),
                              static_cast<float>(row * layout.tile_height),
                              static_cast<float>(layout.tile_width),
                              static_cast<float>(layout.tile_height), 0.0f, 1.0f};
                VkRect2D sc{{static_cast<std::int32_t>(col * layout.tile_width),
                             static_cast<std::int32_t>(row * layout.tile_height)},
                            {layout.tile_width, layout.tile_height}};
                vkCmdSetViewport(cmd, 0, 1, &vp);
                vkCmdSetScissor(cmd, 0, 1, &sc);
                MeshPush push = camera(heads[head], aspect);
                push.info[0] = i * n;
                push.info[1] = has_albedo ? 1u : 0u;
                vkCmdPushConstants(cmd, mesh_pl.get(), VK_SHADER_STAGE_VERTEX_BIT, 0,
                                   sizeof(push), &push);
                vkCmdDrawIndexed(cmd, index_count, 1, 0, 0, 0);
            }
            vkCmdEndRenderPass(cmd);
            if (timed)
                vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(),
                                    q + 3);
        }
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {e.width, e.height, 1};
        vkCmdCopyImageToBuffer(cmd, resolve.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               s.readback.get(), 1, &copy);
        vk::buffer_barrier(cmd, s.readback.get(), VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                           VK_ACCESS_HOST_READ_BIT);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries.get(), 1);
        vk::check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
        submit_slot(s);
        s.ticket = ticket;
        s.width = e.width;
        s.height = e.height;
        s.batches = batch;
        ++next_ticket;
        return ticket;
    }

    void submit_slot(Slot& s) {
        VkFence f = s.fence.get();
        vk::check(vkResetFences(ctx.device(), 1, &f), "vkResetFences");
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &s.cmd;
        vk::check(vkQueueSubmit(ctx.queue(), 1, &si, f), "vkQueueSubmit");
        s.in_flight = true;
    }

    void wait_slot(Slot& s) {
        VkFence f = s.fence.get();
        vk::check(vkWaitForFences(ctx.device(), 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        s.in_flight = false;
    }

    void read_stats(const Slot& s, FrameStats* stats) {
        if (!stats) return;
        *stats = {};
        stats->batches = s.batches;
        stats->cpu_deform_ms = s.cpu_deform_ms;
        std::array<std::uint64_t, timestamp_count> t{};
        const std::uint32_t used = 2 + 4 * std::min(s.batches, timed_batches);
        vk::check(vkGetQueryPoolResults(ctx.device(), s.queries.get(), 0, used,
                                        sizeof(std::uint64_t) * used, t.data(),
                                        sizeof(std::uint64_t),
                                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                  "vkGetQueryPoolResults");
        const double ns = ctx.limits().timestampPeriod * 1e-6;
        stats->gpu_ms = static_cast<double>(t[1] - t[0]) * ns;
        for (std::uint32_t b = 0; b < std::min(s.batches, timed_batches); ++b) {
            const std::uint32_t q = 2 + 4 * b;
            stats->deform_ms += static_cast<double>(t[q + 1] - t[q]) * ns;
            stats->normals_ms += static_cast<double>(t[q + 2] - t[q + 1]) * ns;
            stats->raster_ms += static_cast<double>(t[q + 3] - t[q + 2]) * ns;
        }
        stats->compute_ms = stats->deform_ms + stats->normals_ms;
    }

    ImageRGBA8 collect(std::uint64_t ticket, FrameStats* stats) {
        Slot& s = slots[ticket % ring_size()];
        if (s.ticket != ticket || !s.in_flight)
            throw_usage("frame " + std::to_string(ticket) + " is not in flight");
        wait_slot(s);
        s.readback.invalidate();
        ImageRGBA8 image;
        image.width = static_cast<int>(s.width);
        image.height = static_cast<int>(s.height);
        image.pixels.resize(std::size_t{s.width} * s.height * 4);
        std::memcpy(image.pixels.data(), s.readback.mapped(), image.pixels.size());
        read_stats(s, stats);
        return image;
    }

    DeformedHeads deform(std::span<const HeadInstance> heads, FrameStats* stats) {
        if (heads.empty()) throw_usage("deform needs at least one head");
        vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
        for (auto& s : slots)
            if (s.in_flight) throw_usage("collect every submitted frame before deform()");
        Slot& s = slots[0];
        const auto total = static_cast<std::uint32_t>(heads.size());
        ensure_deformed(std::min(total, batch_limit));
        prepare_slot(s, heads);
        DeformedHeads out;
        out.positions.resize(std::size_t{total} * n * 4);
        out.normals.resize(out.positions.size());
        const VkDeviceSize batch_bytes = VkDeviceSize{std::min(total, batch_limit)} * n * 16;
        vk::Buffer rb(ctx, batch_bytes * 2, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryIntent::Readback);
        std::uint32_t batches = 0;
        for (std::uint32_t first = 0; first < total; first += batch_limit, ++batches) {
            const std::uint32_t count = std::min(batch_limit, total - first);
            const VkDeviceSize bytes = VkDeviceSize{count} * n * 16;
            ctx.one_shot([&](VkCommandBuffer cmd) {
                record_deform(cmd, s, first, count, total);
                VkBufferCopy a{0, 0, bytes}, b{0, batch_bytes, bytes};
                vkCmdCopyBuffer(cmd, deformed.get(), rb.get(), 1, &a);
                vkCmdCopyBuffer(cmd, normals.get(), rb.get(), 1, &b);
                vk::buffer_barrier(cmd, rb.get(), VK_PIPELINE_STAGE_TRANSFER_BIT,
                                   VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                                   VK_ACCESS_HOST_READ_BIT);
            });
            rb.invalidate();
            const auto* src = static_cast<const std::uint8_t*>(rb.mapped());
            std::memcpy(out.positions.data() + std::size_t{first} * n * 4, src, bytes);
            std::memcpy(out.normals.data() + std::size_t{first} * n * 4, src + batch_bytes, bytes);
        }
        if (stats) {
            *stats = {};
            stats->batches = batches;
            stats->cpu_deform_ms = s.cpu_deform_ms;
        }
        return out;
    }
};

Renderer::Renderer(const HeadAsset& head, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(head, options)) {}
Renderer::~Renderer() = default;

std::string Renderer::device_description() const {
    const auto& i = impl_->ctx.info();
    return i.name + " [" + vk::device_type_name(i.type) + ", Vulkan " +
           version_string(i.api_version) + "], driver " + i.driver_name +
           (i.driver_info.empty() ? "" : " " + i.driver_info);
}
std::uint64_t Renderer::validation_messages() const { return impl_->ctx.validation_messages(); }
bool Renderer::validation_enabled() const { return impl_->ctx.validation_enabled(); }
std::uint32_t Renderer::heads_per_batch() const { return impl_->batch_limit; }
std::uint64_t Renderer::submit(std::span<const HeadInstance> heads, const FrameLayout& layout) {
    return impl_->submit(heads, layout);
}
ImageRGBA8 Renderer::collect(std::uint64_t ticket, FrameStats* stats) {
    return impl_->collect(ticket, stats);
}
ImageRGBA8 Renderer::render(std::span<const HeadInstance> heads, const FrameLayout& layout,
                            FrameStats* stats) {
    return collect(submit(heads, layout), stats);
}
glm::vec3 Renderer::project(const HeadInstance& head, const FrameLayout& layout,
                            glm::vec3 point) const {
    const float w = static_cast<float>(layout.tile_width);
    const float h = static_cast<float>(layout.tile_height);
    const MeshPush p = impl_->camera(head, w / h);
    const glm::vec4 v = p.view * glm::vec4(point, 1.0f);
    const float clip_w = -v.z;
    return {(p.proj.x * v.x / clip_w * 0.5f + 0.5f) * w,
            (p.proj.y * v.y / clip_w * 0.5f + 0.5f) * h, clip_w};
}
DeformedHeads Renderer::deform(std::span<const HeadInstance> heads, FrameStats* stats) {
    return impl_->deform(heads, stats);
}

} // namespace quadface
