// The frame graph: per batch of heads, deform -> normals -> raster into the heads' tiles, then the
// readback copy, or, with the edge filter (the default), the copy out and the filter into the
// readback buffer. Each part is its own module (frame_ring, deform_pass, mesh_pass, aa_pass,
// camera, gpu_mesh); this file owns their order and the public API (quadface/renderer.hpp).
#include "quadface/renderer.hpp"
#include "quadface/identity.hpp"

#include "quadface/error.hpp"
#include "render/aa_pass.hpp"
#include "render/camera.hpp"
#include "render/deform_pass.hpp"
#include "render/frame_ring.hpp"
#include "render/gpu_mesh.hpp"
#include "render/lod.hpp"
#include "render/mesh_pass.hpp"
#include "vk/vk.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

namespace quadface {
namespace {

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

} // namespace

const char* backend_name(DeformBackend backend) {
    return backend == DeformBackend::Cpu ? "cpu" : backend == DeformBackend::Auto ? "auto" : "gpu";
}

std::optional<DeformBackend> backend_from_name(std::string_view name) {
    for (const auto b : {DeformBackend::Gpu, DeformBackend::Cpu, DeformBackend::Auto})
        if (name == backend_name(b))
            return b;
    return std::nullopt;
}

namespace {

// Auto: the compute shaders on every device kind. On a GPU they are the point; on lavapipe,
// since the slot-count grouping (issue 16), deform.comp measured 12x the CPU kernel on the FDT
// path and level with it on the FAP path at H = 256 in one bench run on 2 loaded cores, and the
// CPU backend's upload of positions and normals costs more than normals.comp
// (docs/performance.md, "Device policy"). The CPU backend stays selectable.
DeformBackend resolve_backend(DeformBackend wanted) {
    return wanted == DeformBackend::Auto ? DeformBackend::Gpu : wanted;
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
    if (best >= 0)
        out[static_cast<std::size_t>(best)].preferred = true;
    return out;
}

// One level of detail on the device (render/lod.hpp): its mesh, its deform and normals passes,
// and its number in the mesh pass.
struct DeviceLevel {
    render::GpuMesh mesh;
    std::unique_ptr<render::GeometryPasses> geometry;
    std::uint32_t draw = 0;
};

// Coarser levels keep 1/2, 1/4, ... of the triangles; the coarsest is 1/2^max_lod_halvings.
constexpr int max_lod_halvings = 4;
// Per deformed-vertex buffer of one batch on a CPU device (choose_batch_limit). lavapipe holds
// a batch's binned triangles until the frame is read back, and the ring keeps two frames in
// flight, so peak memory follows the batch: `crowd --tile 64` peaked at 755 / 1,228 MB for 256 /
// 1024 heads with 32 MiB (370 MakeHuman heads), 491 / 495 / 614 MB for 256 / 1024 / 2048 with
// 8 MiB (92 heads), and ran faster (issue 16).
constexpr std::uint64_t cpu_device_batch_bytes = 8ull << 20;

struct Renderer::Impl {
    RendererOptions options;
    vk::Context ctx;
    DeformBackend backend; ///< options.backend with Auto resolved for this device
    HeadAsset source;      ///< kept for building coarser levels when a frame first needs them
    std::unique_ptr<DeviceLevel> full_level;
    DeviceLevel& full;
    render::GpuMesh& mesh; ///< the full level's
    std::uint32_t n = 0;
    std::uint32_t batch_limit = 1;
    std::uint64_t next_ticket = 1;
    render::DeformTargets targets;
    render::MeshPass mesh_pass;
    std::map<int, std::unique_ptr<DeviceLevel>> coarser; ///< by halvings
    render::FrameRing ring;
    std::optional<render::AaPass> aa; ///< edge antialiasing of a single-sampled frame
    IdentityRig people;         // issue 19
    bool standard_axes = false; // issue 19: the FAP axes follow each person's FAPU

    Impl(const HeadAsset& head, const RendererOptions& opts)
        : options(validated(head, opts)), ctx(vk::ContextOptions{opts.device, opts.validation}),
          backend(resolve_backend(options.backend)), source(options.lod ? head : HeadAsset{}),
          full_level(make_level(render::optimise_order(head), nullptr)), full(*full_level),
          mesh(full.mesh), n(mesh.vertex_count), mesh_pass(ctx, mesh, options),
          ring(ctx, ring_size()), people(head), standard_axes(opts.fap_axes.empty()) {
        choose_batch_limit();
        if (options.edge_aa && !mesh_pass.multisampled())
            aa.emplace(ctx, ring_size());
    }

    // The passes keep references to the level's mesh: it is built in place and never moves.
    std::unique_ptr<DeviceLevel> make_level(render::HeadLod lod,
                                            const render::CameraFraming* framing) {
        auto l = std::make_unique<DeviceLevel>();
        l->mesh = render::upload_mesh(ctx, lod.head, std::move(lod.source), framing);
        l->geometry =
            render::make_geometry_passes(backend, ctx, l->mesh, ring_size(), options.cpu_threads);
        return l;
    }

    // The level a frame of `layout` draws: the coarsest with at least the triangles its tiles
    // need (render::triangles_for_tile), built the first time.
    DeviceLevel& level_for(const FrameLayout& layout) {
        if (!options.lod)
            return full;
        const std::size_t want =
            render::triangles_for_tile(layout.tile_width, options.face_fraction);
        int halvings = 0;
        while (halvings < max_lod_halvings && (mesh.triangle_count >> (halvings + 1)) >= want)
            ++halvings;
        if (halvings == 0)
            return full;
        auto& slot = coarser[halvings];
        if (!slot) {
            auto l = make_level(render::simplify_head(source, 1.0 / double(1 << halvings)),
                                &mesh.framing);
            if (targets.heads > 0)
                l->geometry->bind(targets);
            l->draw = mesh_pass.add_level(l->mesh);
            slot = std::move(l);
        }
        return *slot;
    }

    ~Impl() {
        if (ctx.device())
            vkDeviceWaitIdle(ctx.device());
    }

    static RendererOptions validated(const HeadAsset& head, RendererOptions o) {
        if (o.fap_axes.empty())
            o.fap_axes = standard_fap_axes(head.fapu);
        if (o.fap_axes.size() != fap_count)
            throw_usage("the FAP axis table must have 68 entries");
        if (!std::isfinite(o.face_fraction) || o.face_fraction < 0.0 || o.face_fraction > 1.5)
            throw_usage("face_fraction must lie in 0..1.5 (0 fits the whole head)");
        return o;
    }

    void choose_batch_limit() {
        const auto& lim = ctx.limits();
        std::uint64_t bytes = lim.maxStorageBufferRange;
        bytes = std::min<std::uint64_t>(bytes, std::uint64_t{lim.maxTexelBufferElements} * 16);
        // Three such buffers (positions, normals, compression) per batch; leave most memory to
        // everything else.
        if (ctx.device_local_bytes() > 0)
            bytes = std::min(bytes, ctx.device_local_bytes() / 8);
        // On a CPU device (lavapipe) "device memory" is this process's own: a batch is kept to
        // what a few hundred heads need, so a crowd streamed in batches (render_in_bands) stays
        // flat in resident memory however many heads it has.
        if (ctx.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU && options.max_batch_bytes == 0)
            bytes = std::min<std::uint64_t>(bytes, cpu_device_batch_bytes);
        if (options.max_batch_bytes > 0)
            bytes = std::min(bytes, options.max_batch_bytes);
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

    // Grows the deformed-vertex buffers to `heads` (≤ batch_limit); waits for in-flight work.
    void ensure_targets(std::uint32_t heads) {
        if (heads <= targets.heads)
            return;
        vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
        render::grow_targets(ctx, targets, heads, n);
        full.geometry->bind(targets);
        for (auto& [halvings, level] : coarser)
            level->geometry->bind(targets);
        mesh_pass.bind(targets);
    }

    // Packs every head's block and runs the backend's host side for ring slot `slot`.
    // Every level shares the head-level constants the blocks are packed from.
    void prepare(DeviceLevel& level, std::uint32_t slot, std::span<const HeadInstance> heads,
                 render::FrameSlot* frame) {
        std::vector<float> params(heads.size() * head_param_floats);
        for (std::size_t i = 0; i < heads.size(); ++i) {
            const auto block = std::span(params).subspan(i * head_param_floats, head_param_floats);
            if (heads[i].identity.empty()) {
                pack_head_params(mesh.mesh, heads[i].fdt, heads[i].faps, options.fap_axes, block);
                continue;
            }
            // Issue 19 (marked lines): a person's FAPUs, frame and pivots, then its coefficients.
            const PersonShape who = people.person(heads[i].identity);
            const DeformMesh constants = person_constants(mesh.mesh, who);
            pack_head_params(constants, heads[i].fdt, heads[i].faps,
                             standard_axes ? standard_fap_axes(who.fapu) : options.fap_axes, block);
            pack_identity(heads[i].identity, block);
        }
        const auto [deform_ms, normals_ms] = level.geometry->prepare(slot, params);
        if (frame) {
            frame->host_deform_ms = deform_ms;
            frame->host_normals_ms = normals_ms;
        }
    }

    render::CameraMatrices camera(const HeadInstance& head, float aspect) const {
        return render::orbit_camera(mesh.framing, options.face_fraction, head.yaw_deg,
                                    head.pitch_deg, aspect);
    }

    void validate_layout(std::span<const HeadInstance> heads, const FrameLayout& layout,
                         VkExtent2D& e) const {
        if (heads.empty())
            throw_usage("a frame needs at least one head");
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

    std::uint64_t submit(std::span<const HeadInstance> heads, const FrameLayout& layout) {
        VkExtent2D e{};
        validate_layout(heads, layout, e);
        const std::uint64_t ticket = next_ticket;
        render::FrameSlot& s = ring.slot_for(ticket);
        const std::uint32_t slot = ring.index_of(ticket);
        const auto total = static_cast<std::uint32_t>(heads.size());
        mesh_pass.ensure_targets(e);
        if (aa)
            aa->ensure_targets(e);
        ensure_targets(std::min(total, batch_limit));
        DeviceLevel& level = level_for(layout);
        prepare(level, slot, heads, &s);
        const float aspect =
            static_cast<float>(layout.tile_width) / static_cast<float>(layout.tile_height);
        std::vector<render::CameraMatrices> cameras(heads.size());
        for (std::size_t i = 0; i < heads.size(); ++i)
            cameras[i] = camera(heads[i], aspect);
        const std::vector<std::uint32_t> tints = render::pack_skin_tints(heads); // issue 19

        VkCommandBuffer cmd = ring.begin(s);
        std::uint32_t batch = 0;
        for (std::uint32_t first = 0; first < total; first += batch_limit, ++batch) {
            const std::uint32_t count = std::min(batch_limit, total - first);
            const bool timed = batch < render::timed_batches;
            auto stamp = [&](std::uint32_t k) {
                if (timed)
                    ring.stamp(s, render::FrameRing::batch_stamp(batch, k));
            };
            stamp(0);
            level.geometry->record_deform(cmd, slot, first, count);
            stamp(1);
            stamp(2);
            level.geometry->record_normals(cmd, slot, first, count);
            stamp(3);
            stamp(4);
            mesh_pass.record(cmd, level.draw, batch == 0, first, count, layout,
                             std::span(cameras).subspan(first, count),
                             std::span(tints).subspan(first, count)); // issue 19: skin tints
            stamp(5);
        }
        s.batches = batch;
        if (aa) {
            ring.finish_filtered(
                s, e, [&](VkCommandBuffer c) { aa->record_copy(c, mesh_pass.resolved()); },
                [&](VkCommandBuffer c, const vk::Buffer& readback) {
                    aa->record_filter(c, slot, readback, layout.tile_width, layout.tile_height);
                });
        } else {
            ring.finish(s, mesh_pass.resolved(), e);
        }
        s.ticket = ticket;
        ++next_ticket;
        return ticket;
    }

    ImageRGBA8 collect(std::uint64_t ticket, FrameStats* stats) {
        render::FrameSlot& s = ring.slot(ring.index_of(ticket));
        if (s.ticket != ticket || !s.in_flight)
            throw_usage("frame " + std::to_string(ticket) + " is not in flight");
        ring.wait(s);
        // Host readback: making the buffer visible and copying it out (the fence wait is the
        // frame itself, timed by its stamps).
        const auto t0 = std::chrono::steady_clock::now();
        s.readback.invalidate();
        ImageRGBA8 image;
        image.width = static_cast<int>(s.width);
        image.height = static_cast<int>(s.height);
        image.pixels.resize(std::size_t{s.width} * s.height * 4);
        std::memcpy(image.pixels.data(), s.readback.mapped(), image.pixels.size());
        if (stats) {
            const auto t = ring.times(s);
            *stats = {};
            stats->batches = s.batches;
            stats->gpu_ms = t.frame_ms;
            stats->deform_ms = t.deform_ms;
            stats->normals_ms = t.normals_ms;
            stats->compute_ms = t.deform_ms + t.normals_ms;
            stats->raster_ms = t.raster_ms;
            stats->readback_ms = t.readback_ms;
            stats->aa_ms = t.aa_ms;
            stats->cpu_deform_ms = s.host_deform_ms;
            stats->cpu_normals_ms = s.host_normals_ms;
            stats->host_readback_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
        }
        return image;
    }

    DeformedHeads deform(std::span<const HeadInstance> heads, FrameStats* stats) {
        if (heads.empty())
            throw_usage("deform needs at least one head");
        vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
        for (std::uint32_t i = 0; i < ring.size(); ++i)
            if (ring.slot(i).in_flight)
                throw_usage("collect every submitted frame before deform()");
        const auto total = static_cast<std::uint32_t>(heads.size());
        ensure_targets(std::min(total, batch_limit));
        render::FrameSlot& s = ring.slot(0);
        prepare(full, 0, heads, &s);
        DeformedHeads out;
        out.positions.resize(std::size_t{total} * n * 4);
        out.normals.resize(out.positions.size());
        out.compression.resize(out.positions.size()); // wrinkles
        const VkDeviceSize batch_bytes = VkDeviceSize{std::min(total, batch_limit)} * n * 16;
        vk::Buffer rb(ctx, batch_bytes * 3, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryIntent::Readback);
        std::uint32_t batches = 0;
        for (std::uint32_t first = 0; first < total; first += batch_limit, ++batches) {
            const std::uint32_t count = std::min(batch_limit, total - first);
            const VkDeviceSize bytes = VkDeviceSize{count} * n * 16;
            ctx.one_shot([&](VkCommandBuffer cmd) {
                full.geometry->record_deform(cmd, 0, first, count);
                full.geometry->record_normals(cmd, 0, first, count);
                VkBufferCopy a{0, 0, bytes}, b{0, batch_bytes, bytes};
                vkCmdCopyBuffer(cmd, targets.positions.get(), rb.get(), 1, &a);
                vkCmdCopyBuffer(cmd, targets.normals.get(), rb.get(), 1, &b);
                VkBufferCopy c{0, 2 * batch_bytes, bytes}; // wrinkles
                vkCmdCopyBuffer(cmd, targets.compression.get(), rb.get(), 1, &c);
                vk::buffer_barrier(cmd, rb.get(), VK_PIPELINE_STAGE_TRANSFER_BIT,
                                   VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                                   VK_ACCESS_HOST_READ_BIT);
            });
            rb.invalidate();
            // Back from the device's vertex order (SlotOrder, after the fetch order of
            // render::optimise_order) to the head's.
            const auto* src = static_cast<const float*>(rb.mapped());
            const float* src_normals = src + batch_bytes / sizeof(float);
            const float* src_comp = src + 2 * batch_bytes / sizeof(float);
            std::vector<std::uint32_t> order(n);
            for (std::uint32_t i = 0; i < n; ++i)
                order[i] = mesh.source[mesh.slots.order[i]];
            for (std::uint32_t h = 0; h < count; ++h) {
                float* pos = out.positions.data() + (std::size_t{first} + h) * n * 4;
                float* nrm = out.normals.data() + (std::size_t{first} + h) * n * 4;
                float* comp = out.compression.data() + (std::size_t{first} + h) * n * 4;
                const std::size_t base = std::size_t{h} * n * 4;
                for (std::uint32_t i = 0; i < n; ++i) {
                    std::memcpy(pos + std::size_t{order[i]} * 4, src + base + i * 4, 16);
                    std::memcpy(nrm + std::size_t{order[i]} * 4, src_normals + base + i * 4, 16);
                    std::memcpy(comp + std::size_t{order[i]} * 4, src_comp + base + i * 4, 16);
                }
            }
        }
        if (stats) {
            *stats = {};
            stats->batches = batches;
            stats->cpu_deform_ms = s.host_deform_ms;
            stats->cpu_normals_ms = s.host_normals_ms;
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
std::uint64_t Renderer::validation_messages() const {
    return impl_->ctx.validation_messages();
}
bool Renderer::validation_enabled() const {
    return impl_->ctx.validation_enabled();
}
DeformBackend Renderer::backend() const {
    return impl_->full.geometry->backend();
}
std::uint32_t Renderer::heads_per_batch() const {
    return impl_->batch_limit;
}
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
    return render::project_to_tile(impl_->camera(head, w / h), w, h, point);
}
TileCamera Renderer::tile_camera(const HeadInstance& head, const FrameLayout& layout) const {
    const render::CameraMatrices camera = impl_->camera(
        head, static_cast<float>(layout.tile_width) / static_cast<float>(layout.tile_height));
    return {camera.view, camera.proj.x, camera.proj.y};
}
DeformedHeads Renderer::deform(std::span<const HeadInstance> heads, FrameStats* stats) {
    return impl_->deform(heads, stats);
}

} // namespace quadface
