#include "render/deform_pass.hpp"

#include "vk/descriptors.hpp"

#include <array>
#include <chrono>
#include <cstring>
#include <unordered_map>

namespace quadface::render {
namespace shaders {
#include "deform.comp.h"
#include "normals.comp.h"
} // namespace shaders

namespace {

constexpr std::uint32_t compute_workgroup = 128;  // reference/lavapipe.md §3a: 64-512 are all fine
constexpr std::uint32_t heads_per_invocation = 8; // per-vertex fetches amortised over 8 heads
constexpr std::uint32_t normals_heads_per_invocation = 4; // adjacency read once per 4 heads

// deform.comp's optional stages (its USE_FDT, USE_FAP, USE_RIGID specialisation constants): a batch
// whose parameters leave a stage exactly zero (or the identity) runs a pipeline without it.
constexpr std::uint8_t stage_fdt = 1, stage_fap = 2, stage_rigid = 4;
constexpr std::uint8_t stage_identity = 8; // issue 19: IDENTITY_SLOTS > 0
constexpr std::uint8_t head_turn = 16;     // the rigid stage's head rows are not the identity
constexpr auto all_fap_slots =
    static_cast<std::uint32_t>(max_faps_per_vertex - 1); // deform.comp's whole FAP stage

std::uint8_t stages_used(std::span<const float> block) {
    std::uint8_t stages = 0;
    for (std::size_t i = param_fdt_texel * 4; i < param_fap_texel * 4; ++i)
        if (block[i] != 0.0f)
            stages |= stage_fdt;
    for (std::size_t i = param_fap_texel * 4; i < param_rigid_texel * 4; ++i)
        if (block[i] != 0.0f)
            stages |= stage_fap;
    for (std::size_t i = 0; i < 48; ++i) {
        const float identity = (i % 12) % 5 == 0 ? 1.0f : 0.0f;
        if (block[param_rigid_texel * 4 + i] != identity)
            stages |= i >= 36 ? stage_rigid | head_turn : stage_rigid; // rows 9-11: the head
    }
    if (block[param_identity_texel * 4] != 0.0f)
        stages |= stage_identity;
    return stages;
}

struct DeformPush {
    float frame[16];
    float globes[8]; // DeformMesh::globes (deform/globe_stage.hpp)
    std::uint32_t vertex_count, head_count, param_first, vertex_first, vertex_end, pad[3];
};
struct NormalsPush {
    std::uint32_t vertex_count, head_count;
    /// normals.comp's still-fan test (fan_adjacency.hpp still_fan_normals): 1 in a batch that runs
    /// the FDT stage alone, 2 in one without a head turn or identity, 0 otherwise
    std::uint32_t still_fans;
};
static_assert(sizeof(DeformPush) <= 128, "push constants must fit the 128-byte minimum");

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class GpuPasses final : public GeometryPasses {
public:
    GpuPasses(const vk::Context& ctx, const GpuMesh& mesh, std::uint32_t slots)
        : ctx_(ctx), mesh_(mesh), slots_(slots) {
        const auto texel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        const auto storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
        const auto storage_texel = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        const std::array deform_b{
            vk::binding(0, texel, cs),   vk::binding(1, texel, cs),
            vk::binding(2, texel, cs),   vk::binding(3, storage_texel, cs),
            vk::binding(4, storage, cs), vk::binding(5, texel, cs)}; // 5: identity basis (issue 19)
        // 4-6: the compression beside the normals (issue 15, wrinkles; compression.glsl).
        // Every input a storage texel buffer (normals.comp reads them with imageLoad).
        const std::array normals_b{
            vk::binding(0, storage_texel, cs), vk::binding(1, storage_texel, cs),
            vk::binding(2, storage_texel, cs), vk::binding(3, storage, cs),
            vk::binding(4, storage_texel, cs), vk::binding(5, storage_texel, cs),
            vk::binding(6, storage, cs),       vk::binding(7, storage_texel, cs)}; // 7: still fans
        deform_layout_ = ctx.set_layout(deform_b);
        normals_layout_ = ctx.set_layout(normals_b);
        const VkDescriptorSetLayout dl = deform_layout_.get(), nl = normals_layout_.get();
        deform_pl_ = ctx.pipeline_layout({&dl, 1}, sizeof(DeformPush), cs);
        normals_pl_ = ctx.pipeline_layout({&nl, 1}, sizeof(NormalsPush), cs);
        deform_module_ = ctx.shader(shaders::spv_deform_comp);
        {
            auto module = ctx.shader(shaders::spv_normals_comp);
            const std::array<std::uint32_t, 2> spec{compute_workgroup,
                                                    normals_heads_per_invocation};
            normals_pipe_ = ctx.compute_pipeline(normals_pl_.get(), module, spec);
        }
        // Per slot's deform set: 4 uniform texel, 1 storage, 1 storage texel (the head blocks);
        // the normals set: 6 storage texel, 2 storage.
        const std::array<VkDescriptorPoolSize, 3> sizes{
            VkDescriptorPoolSize{texel, 4 * slots}, VkDescriptorPoolSize{storage, slots + 2},
            VkDescriptorPoolSize{storage_texel, slots + 6}};
        descriptors_ = vk::DescriptorAllocator(ctx, sizes, slots + 1);
        const VkDevice dev = ctx.device();
        for (std::uint32_t i = 0; i < slots; ++i) {
            Slot& s = slots_[i];
            s.set = descriptors_.allocate(deform_layout_.get());
            vk::write_texel(dev, s.set, 0, mesh.pos_view.get());
            vk::write_texel(dev, s.set, 1, mesh.weights_view.get());
            vk::write_texel(dev, s.set, 2, mesh.ids_view.get());
            vk::write_texel(dev, s.set, 5, mesh.identity_view.get()); // issue 19
        }
        normals_set_ = descriptors_.allocate(normals_layout_.get());
        const auto st = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        vk::write_texel(dev, normals_set_, 0, mesh.offsets_view.get(), st);
        vk::write_texel(dev, normals_set_, 1, mesh.others_view.get(), st);
        vk::write_texel(dev, normals_set_, 4, mesh.comp_entry_view.get(), st);   // wrinkles
        vk::write_texel(dev, normals_set_, 5, mesh.comp_tangent_view.get(), st); // wrinkles
        vk::write_texel(dev, normals_set_, 7, mesh.still_view.get(), st);
    }

    DeformBackend backend() const override { return DeformBackend::Gpu; }

    std::pair<double, double> prepare(std::uint32_t slot, std::span<const float> params) override {
        Slot& s = slots_[slot];
        const std::size_t h = params.size() / head_param_floats;
        s.stages.resize(h);
        for (std::size_t i = 0; i < h; ++i)
            s.stages[i] = stages_used(params.subspan(i * head_param_floats, head_param_floats));
        if (h > s.params_heads) {
            s.params_view.reset();
            s.params =
                vk::Buffer(ctx_, h * head_param_floats * 4,
                           VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, vk::MemoryIntent::Upload);
            s.params_view = ctx_.texel_view(s.params, VK_FORMAT_R32G32B32A32_SFLOAT);
            s.params_heads = h;
            vk::write_texel(ctx_.device(), s.set, 3, s.params_view.get(),
                            VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER);
        }
        std::memcpy(s.params.mapped(), params.data(), params.size_bytes());
        s.params.flush();
        return {0.0, 0.0};
    }

    void bind(const DeformTargets& t) override {
        const VkDevice dev = ctx_.device();
        for (auto& s : slots_)
            vk::write_buffer(dev, s.set, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, t.positions.get());
        vk::write_texel(dev, normals_set_, 2, t.positions_view.get(),
                        VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER);
        vk::write_buffer(dev, normals_set_, 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, t.normals.get());
        vk::write_buffer(dev, normals_set_, 6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                         t.compression.get()); // wrinkles
    }

    void record_deform(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                       std::uint32_t count) override {
        const Slot& s = slots_[slot];
        barrier_before_targets_write(cmd);
        DeformPush dp{};
        std::memcpy(dp.frame, mesh_.mesh.frame.data(), sizeof(dp.frame));
        std::memcpy(dp.globes, mesh_.mesh.globes.data(), sizeof(dp.globes));
        dp.vertex_count = mesh_.vertex_count;
        dp.head_count = count;
        dp.param_first = first;
        std::uint8_t stages = 0;
        for (std::uint32_t i = first; i < first + count; ++i)
            stages |= s.stages[i];
        stages &= static_cast<std::uint8_t>(~head_turn); // the normals pass's, not a variant
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, deform_pl_.get(), 0, 1, &s.set,
                                0, nullptr);
        const std::uint32_t groups_y = (count + heads_per_invocation - 1) / heads_per_invocation;
        // Consecutive ranges with one pipeline go out as one dispatch.
        VkPipeline run_pipe = VK_NULL_HANDLE;
        std::uint32_t run_begin = 0, run_end = 0;
        auto flush = [&] {
            if (run_end == run_begin)
                return;
            dp.vertex_first = run_begin;
            dp.vertex_end = run_end;
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, run_pipe);
            vkCmdPushConstants(cmd, deform_pl_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(dp),
                               &dp);
            vkCmdDispatch(cmd, (run_end - run_begin + compute_workgroup - 1) / compute_workgroup,
                          groups_y, 1);
        };
        auto dispatch = [&](std::uint32_t begin, std::uint32_t end, VkPipeline pipe) {
            if (end == begin)
                return;
            if (pipe == run_pipe && begin == run_end) {
                run_end = end;
                return;
            }
            flush();
            run_pipe = pipe;
            run_begin = begin;
            run_end = end;
        };
        // One dispatch per group of vertices with the same non-zero slots (gpu_mesh.hpp
        // SlotOrder). The FAP path reads only its group's FAP slots; with the FDT stage as well,
        // a group only skips the FAP stage or runs all of it, which keeps the variants (JIT
        // compiles) to 2 per region count. Only the FDT stage: by region slots. Neither: one.
        const bool fdt = (stages & stage_fdt) != 0, fap = (stages & stage_fap) != 0;
        const auto& begin = mesh_.slots.group_begin;
        if (fap) {
            for (const SlotGroup& g : mesh_.slots.groups) {
                const bool any = g.fap_slots > 0 || g.fap_last;
                dispatch(g.begin, g.end,
                         fdt ? pipeline(stages, g.region_slots, any ? all_fap_slots : 0, any)
                             : pipeline(stages, 0, g.fap_slots, g.fap_last));
            }
        } else if (fdt) {
            for (std::uint32_t k = 0; k <= max_regions_per_vertex; ++k)
                dispatch(begin[k], begin[k + 1], pipeline(stages, k, all_fap_slots, true));
        } else {
            dispatch(0, mesh_.vertex_count, pipeline(stages, 0, all_fap_slots, true));
        }
        flush();
        vk::memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                           VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                               VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                               VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT |
                               VK_ACCESS_TRANSFER_READ_BIT);
    }

    void record_normals(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                        std::uint32_t count) override {
        // A batch that runs the FDT stage alone leaves every still fan at rest (a 0-slot vertex
        // only stores its position), and one without a head turn or identity those without FAP,
        // jaw or eyeball vertices: normals.comp writes their neutral normals.
        std::uint8_t stages = 0;
        for (std::uint32_t i = first; i < first + count; ++i)
            stages |= slots_[slot].stages[i];
        const std::uint32_t still = (stages & ~stage_fdt) == 0                     ? 1u
                                    : (stages & (head_turn | stage_identity)) == 0 ? 2u
                                                                                   : 0u;
        NormalsPush np{mesh_.vertex_count, count, still};
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, normals_pipe_.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, normals_pl_.get(), 0, 1,
                                &normals_set_, 0, nullptr);
        vkCmdPushConstants(cmd, normals_pl_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(np), &np);
        vkCmdDispatch(cmd, groups_x(),
                      (count + normals_heads_per_invocation - 1) / normals_heads_per_invocation, 1);
        barrier_targets_to_vertex(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                  VK_ACCESS_SHADER_WRITE_BIT);
    }

private:
    struct Slot {
        vk::Buffer params;
        vk::BufferViewHandle params_view;
        std::size_t params_heads = 0;
        VkDescriptorSet set = VK_NULL_HANDLE;
        std::vector<std::uint8_t> stages; ///< per head of the frame: stages_used of its block
    };

    std::uint32_t groups_x() const {
        return (mesh_.vertex_count + compute_workgroup - 1) / compute_workgroup;
    }

    // The deform pipeline without the stages `stages` leaves out, for vertices with `slots`
    // non-zero region slots and `fap_slots` (+ slot 7 when `fap_last`) FAP slots (lavapipe
    // JIT-compiles each variant on its first dispatch, ~50 ms: a benchmark warms up first).
    VkPipeline pipeline(std::uint8_t stages, std::uint32_t slots, std::uint32_t fap_slots,
                        bool fap_last) {
        constexpr auto region_counts = static_cast<std::uint32_t>(max_regions_per_vertex + 1);
        constexpr auto fap_counts = static_cast<std::uint32_t>(max_faps_per_vertex);
        const std::uint32_t key =
            ((std::uint32_t{stages} * region_counts + slots) * fap_counts + fap_slots) * 2 +
            (fap_last ? 1u : 0u);
        vk::Pipeline& p = deform_pipes_[key];
        if (!p) {
            const bool identity = (stages & stage_identity) && !mesh_.mesh.identity.empty();
            const std::array<std::uint32_t, 10> spec{compute_workgroup,
                                                     std::uint32_t{head_param_texels},
                                                     heads_per_invocation,
                                                     (stages & stage_fdt) ? 1u : 0u,
                                                     (stages & stage_fap) ? 1u : 0u,
                                                     (stages & stage_rigid) ? 1u : 0u,
                                                     slots,
                                                     identity ? std::uint32_t{identity_slots} : 0u,
                                                     fap_slots,
                                                     fap_last ? 1u : 0u};
            p = ctx_.compute_pipeline(deform_pl_.get(), deform_module_, spec);
        }
        return p.get();
    }

    const vk::Context& ctx_;
    const GpuMesh& mesh_;
    vk::DescriptorSetLayout deform_layout_, normals_layout_;
    vk::PipelineLayout deform_pl_, normals_pl_;
    vk::ShaderModule deform_module_;
    // By stage mask and slot counts, created on first use.
    std::unordered_map<std::uint32_t, vk::Pipeline> deform_pipes_;
    vk::Pipeline normals_pipe_;
    vk::DescriptorAllocator descriptors_;
    VkDescriptorSet normals_set_ = VK_NULL_HANDLE;
    std::vector<Slot> slots_;
};

// The CPU backend: positions, then normals, of every head of the frame in one host-visible
// staging buffer per slot; its passes copy a batch of each into the targets.
class CpuPasses final : public GeometryPasses {
public:
    CpuPasses(const vk::Context& ctx, const GpuMesh& mesh, std::uint32_t slots, unsigned threads)
        : ctx_(ctx), mesh_(mesh), threads_(threads), slots_(slots) {}

    DeformBackend backend() const override { return DeformBackend::Cpu; }

    std::pair<double, double> prepare(std::uint32_t slot, std::span<const float> params) override {
        Slot& s = slots_[slot];
        const std::size_t h = params.size() / head_param_floats;
        const std::size_t floats = h * mesh_.vertex_count * 4;
        const VkDeviceSize bytes = floats * 4 * 3; // positions, normals, compression
        if (!s.staging.get() || s.staging.size() < bytes)
            s.staging =
                vk::Buffer(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryIntent::Upload);
        s.normals_offset = VkDeviceSize{floats} * 4;
        auto* base = static_cast<float*>(s.staging.mapped());
        std::span<float> pos(base, floats), nrm(base + floats, floats),
            comp(base + 2 * floats, floats);
        const auto t0 = std::chrono::steady_clock::now();
        // The head-vectorised kernel (deform_cpu's twin within 1e-5, ~10x faster).
        deform_cpu_simd(mesh_.mesh, params, pos, threads_);
        const double deform_ms = ms_since(t0);
        const auto t1 = std::chrono::steady_clock::now();
        compute_normals_cpu(mesh_.adjacency, mesh_.vertex_count, h, pos, nrm, threads_);
        // Wrinkles (issue 15): the compression, timed with the normals as on the GPU.
        compute_compression_cpu(mesh_.fan_offsets, mesh_.fan_entries, mesh_.compression_rest, h,
                                pos, comp, threads_);
        const double normals_ms = ms_since(t1);
        s.staging.flush();
        return {deform_ms, normals_ms};
    }

    void bind(const DeformTargets& t) override { targets_ = &t; }

    void record_deform(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                       std::uint32_t count) override {
        barrier_before_targets_write(cmd);
        copy(cmd, slots_[slot], 0, targets_->positions.get(), first, count);
    }
    void record_normals(VkCommandBuffer cmd, std::uint32_t slot, std::uint32_t first,
                        std::uint32_t count) override {
        copy(cmd, slots_[slot], slots_[slot].normals_offset, targets_->normals.get(), first, count);
        copy(cmd, slots_[slot], 2 * slots_[slot].normals_offset, targets_->compression.get(), first,
             count); // wrinkles
        barrier_targets_to_vertex(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                                  VK_ACCESS_TRANSFER_WRITE_BIT);
    }

private:
    struct Slot {
        vk::Buffer staging;
        VkDeviceSize normals_offset = 0;
    };
    void copy(VkCommandBuffer cmd, const Slot& s, VkDeviceSize base, VkBuffer dst,
              std::uint32_t first, std::uint32_t count) const {
        const VkDeviceSize head_bytes = VkDeviceSize{mesh_.vertex_count} * 16;
        VkBufferCopy c{base + first * head_bytes, 0, count * head_bytes};
        vkCmdCopyBuffer(cmd, s.staging.get(), dst, 1, &c);
    }

    const vk::Context& ctx_;
    const GpuMesh& mesh_;
    unsigned threads_;
    const DeformTargets* targets_ = nullptr;
    std::vector<Slot> slots_;
};

} // namespace

void barrier_before_targets_write(VkCommandBuffer cmd) {
    vk::memory_barrier(cmd,
                       VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                           VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       0, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0);
}

void barrier_targets_to_vertex(VkCommandBuffer cmd, VkPipelineStageFlags writer,
                               VkAccessFlags write_access) {
    vk::memory_barrier(cmd, writer, write_access,
                       VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                           VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_SHADER_READ_BIT |
                           VK_ACCESS_TRANSFER_READ_BIT);
}

std::unique_ptr<GeometryPasses> make_geometry_passes(DeformBackend backend, const vk::Context& ctx,
                                                     const GpuMesh& mesh, std::uint32_t slots,
                                                     unsigned cpu_threads) {
    if (backend == DeformBackend::Cpu)
        return std::make_unique<CpuPasses>(ctx, mesh, slots, cpu_threads);
    return std::make_unique<GpuPasses>(ctx, mesh, slots);
}

} // namespace quadface::render
