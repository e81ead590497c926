#include "render/gpu_mesh.hpp"

#include "head/wrinkle_sites.hpp"
#include "quadface/error.hpp"
#include "render/fan_adjacency.hpp"

#include <algorithm>
#include <array>

namespace quadface::render {
namespace {

template <typename T>
vk::Buffer make_static(const vk::Context& ctx, std::span<const T> data, VkBufferUsageFlags usage) {
    vk::Buffer b(ctx, std::max<std::size_t>(data.size_bytes(), 16), usage,
                 vk::MemoryIntent::Device);
    ctx.upload(b, data.data(), data.size_bytes());
    return b;
}

} // namespace

namespace {

// Moves vertex v's non-zero region slots first; returns their count.
std::uint32_t compact_regions(DeformMesh& mesh, std::size_t v) {
    float* w = &mesh.weights[v * 16];
    std::uint32_t& ids = mesh.indices[v * 4];
    std::array<float, max_regions_per_vertex> kept_w{};
    std::uint32_t kept_ids = 0xffffffffu, k = 0;
    for (std::uint32_t j = 0; j < max_regions_per_vertex; ++j) {
        const std::uint32_t r = (ids >> (8 * j)) & 0xffu;
        if (w[j] == 0.0f || r == 0xffu)
            continue;
        kept_w[k] = w[j];
        kept_ids = (kept_ids & ~(0xffu << (8 * k))) | (r << (8 * k));
        ++k;
    }
    // Empty slots: weight 0 and no region (0xff), as make_deform_mesh packs absent ones.
    for (std::uint32_t j = 0; j < max_regions_per_vertex; ++j)
        w[j] = kept_w[j];
    ids = kept_ids;
    return k;
}

// The same for FAP slots 0-6 (weights 4-10, ids in indices 1 and the low 3 bytes of 2); slot 7
// stays put, since the kernels turn a lid there only. Returns the count of non-zero slots 0-6.
std::uint32_t compact_faps(DeformMesh& mesh, std::size_t v) {
    constexpr auto displacement_slots = static_cast<std::uint32_t>(max_faps_per_vertex - 1);
    float* w = &mesh.weights[v * 16 + 4];
    std::uint32_t* ids = &mesh.indices[v * 4 + 1];
    auto id_at = [&](std::uint32_t k) { return (ids[k / 4] >> (8 * (k % 4))) & 0xffu; };
    std::array<float, displacement_slots> kept_w{};
    std::array<std::uint32_t, displacement_slots> kept_id{};
    std::uint32_t m = 0;
    for (std::uint32_t k = 0; k < displacement_slots; ++k) {
        if (w[k] == 0.0f || id_at(k) == 0xffu)
            continue;
        kept_w[m] = w[k];
        kept_id[m] = id_at(k);
        ++m;
    }
    for (std::uint32_t k = 0; k < displacement_slots; ++k) {
        w[k] = k < m ? kept_w[k] : 0.0f;
        const std::uint32_t id = k < m ? kept_id[k] : 0xffu;
        ids[k / 4] = (ids[k / 4] & ~(0xffu << (8 * (k % 4)))) | (id << (8 * (k % 4)));
    }
    return m;
}

// The FAP slots a group's dispatch reads: the count rounded up to 2, 4 or 7, so a head needs at
// most 4 × 2 FAP variants (each one a JIT compile on lavapipe) for ~10 % more reads.
std::uint32_t fap_bucket(std::uint32_t m) {
    return m == 0 ? 0 : m <= 2 ? 2 : m <= 4 ? 4 : 7;
}

} // namespace

SlotOrder order_by_region_slots(DeformMesh& mesh, std::span<const std::uint32_t> triangles) {
    constexpr auto fap_counts = static_cast<std::uint32_t>(max_faps_per_vertex); // 0-7 in slots 0-6
    const std::size_t n = mesh.vertex_count;
    std::vector<std::uint32_t> count(n, 0), key(n, 0);
    for (std::size_t v = 0; v < n; ++v)
        count[v] = compact_regions(mesh, v);
    // Issue 16: a vertex on a triangle with a region weight is not still (fan_adjacency.hpp);
    // the still ones go first within their group, those also still without a head turn first
    // of all, so the normals pass skips whole subgroups.
    // Bit 0: moves in an FDT-only batch (a region weight); bit 1: without a head turn.
    auto moves = [&](std::uint32_t u) {
        return count[u] > 0 ? 3u : moves_without_head_turn(mesh, u) ? 2u : 0u;
    };
    std::vector<std::uint32_t> moving(n, 0);
    for (std::size_t v = 0; v < n; ++v)
        moving[v] = moves(static_cast<std::uint32_t>(v));
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        if (a >= n || b >= n || c >= n)
            throw_input("a triangle's vertex index is out of range");
        const std::uint32_t m = moves(a) | moves(b) | moves(c);
        moving[a] |= m;
        moving[b] |= m;
        moving[c] |= m;
    }
    for (std::size_t v = 0; v < n; ++v) {
        const std::uint32_t faps = fap_bucket(compact_faps(mesh, v));
        const bool last =
            mesh.weights[v * 16 + 11] != 0.0f && (mesh.indices[v * 4 + 2] >> 24) != 0xffu;
        const std::uint32_t still_class = (moving[v] & 1u) ? 2u : (moving[v] & 2u) ? 1u : 0u;
        key[v] = ((count[v] * fap_counts + faps) * 2 + (last ? 1u : 0u)) * 3 + still_class;
    }
    SlotOrder out;
    out.order.resize(n);
    for (std::uint32_t i = 0; i < n; ++i)
        out.order[i] = i;
    std::stable_sort(out.order.begin(), out.order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    out.rank.resize(n);
    for (std::uint32_t i = 0; i < n; ++i)
        out.rank[out.order[i]] = i;
    std::array<std::uint32_t, max_regions_per_vertex + 1> sizes{};
    for (const auto c : count)
        ++sizes[c];
    for (std::size_t k = 0; k <= max_regions_per_vertex; ++k)
        out.group_begin[k + 1] = out.group_begin[k] + sizes[k];
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t k = key[out.order[i]] / 3; // without the still class
        if (i == 0 || key[out.order[i - 1]] != key[out.order[i]]) {
            SlotGroup g;
            g.begin = i;
            g.fap_last = (k & 1u) != 0;
            g.fap_slots = (k / 2) % fap_counts;
            g.region_slots = k / 2 / fap_counts;
            out.groups.push_back(g);
        }
        out.groups.back().end = i + 1;
    }
    return out;
}

DeformMesh permuted(const DeformMesh& mesh, std::span<const std::uint32_t> order) {
    DeformMesh out = mesh;
    auto gather = [&](auto& dst, const auto& src) {
        const std::size_t stride = src.size() / mesh.vertex_count;
        for (std::size_t i = 0; i < order.size(); ++i)
            std::copy_n(src.begin() + static_cast<std::ptrdiff_t>(order[i] * stride), stride,
                        dst.begin() + static_cast<std::ptrdiff_t>(i * stride));
    };
    gather(out.positions, mesh.positions);
    gather(out.weights, mesh.weights);
    gather(out.indices, mesh.indices);
    if (!mesh.identity.empty())
        gather(out.identity, mesh.identity); // issue 19
    return out;
}

GpuMesh upload_mesh(const vk::Context& ctx, const HeadAsset& head,
                    std::vector<std::uint32_t> source, const CameraFraming* framing) {
    GpuMesh g;
    g.source = std::move(source);
    DeformMesh in_head_order = make_deform_mesh(head);
    g.slots = order_by_region_slots(in_head_order, head.mesh.indices);
    g.mesh = permuted(in_head_order, g.slots.order);
    g.vertex_count = static_cast<std::uint32_t>(g.mesh.vertex_count);
    // Everything indexed by vertex follows the device order.
    std::vector<std::uint32_t> triangles(head.mesh.indices.size());
    for (std::size_t i = 0; i < triangles.size(); ++i)
        triangles[i] = g.slots.rank[head.mesh.indices[i]];
    g.adjacency = build_adjacency(triangles, g.mesh.vertex_count);
    g.has_albedo = head.mesh.albedo.size() == g.mesh.vertex_count;
    // Uniform texel buffers for deform.comp, storage texel ones for normals.comp's imageLoad.
    const auto texel =
        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    const auto vertex = texel | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT; // the mesh pass's inputs too
    g.pos = make_static(ctx, std::span<const float>(g.mesh.positions), vertex);
    g.weights = make_static(ctx, std::span<const float>(g.mesh.weights), texel);
    g.ids = make_static(ctx, std::span<const std::uint32_t>(g.mesh.indices), vertex);
    // normals.comp reads the fans (fan_adjacency.hpp); the CPU backend the triangle list.
    const FanAdjacency fans = build_fans(g.adjacency, g.vertex_count);
    g.offsets = make_static(ctx, std::span<const std::uint32_t>(fans.offsets), texel);
    g.others = make_static(ctx, std::span<const std::uint32_t>(fans.entries), texel);
    g.still = make_static(ctx, std::span<const float>(still_fan_normals(g.mesh, g.adjacency, fans)),
                          texel);
    // Issue 15, wrinkles: the compression measure's neutral data and the sites, in device order.
    g.compression_rest = build_compression_rest(fans.offsets, fans.entries, g.mesh.positions);
    g.comp_entry = make_static(ctx, std::span<const float>(g.compression_rest.entries), texel);
    g.comp_tangent = make_static(ctx, std::span<const float>(g.compression_rest.tangents), texel);
    {
        const std::vector<float> sites = wrinkle_sites(head);
        std::vector<float> device(sites.size());
        for (std::size_t i = 0; i < g.vertex_count; ++i)
            std::copy_n(sites.begin() +
                            static_cast<std::ptrdiff_t>(g.slots.order[i] * wrinkle_site_floats),
                        wrinkle_site_floats,
                        device.begin() + static_cast<std::ptrdiff_t>(i * wrinkle_site_floats));
        g.wrinkle_sites = make_static(ctx, std::span<const float>(device), texel);
    }
    g.fan_offsets = fans.offsets;
    g.fan_entries = fans.entries;
    // -1: no painted albedo (mesh.frag then shades by part).
    std::vector<float> albedo(std::size_t{g.vertex_count} * 4, -1.0f);
    if (g.has_albedo) {
        albedo.assign(std::size_t{g.vertex_count} * 4, 1.0f);
        for (std::size_t i = 0; i < g.vertex_count; ++i)
            for (int c = 0; c < 3; ++c)
                albedo[i * 4 + static_cast<std::size_t>(c)] = head.mesh.albedo[g.slots.order[i]][c];
    }
    g.albedo = make_static(ctx, std::span<const float>(albedo), vertex);

    // Triangles touching hidden helper geometry are not drawn.
    std::vector<std::uint32_t> draw;
    draw.reserve(head.mesh.indices.size());
    for (std::size_t t = 0; t + 2 < head.mesh.indices.size(); t += 3) {
        bool hidden = false;
        for (std::size_t k = 0; k < 3; ++k) {
            const auto v = head.mesh.indices[t + k];
            if (!head.mesh.parts.empty() && head.mesh.parts[v] == Part::Hidden)
                hidden = true;
        }
        if (hidden)
            continue;
        for (std::size_t k = 0; k < 3; ++k)
            draw.push_back(head.mesh.indices[t + k]);
    }
    if (draw.empty())
        throw_input("head '" + head.name + "' has no visible triangles");
    g.index_count = static_cast<std::uint32_t>(draw.size());
    g.triangle_count = g.index_count / 3;
    g.framing = framing ? *framing : measure_framing(head, draw);
    for (auto& v : draw)
        v = g.slots.rank[v];
    g.indices =
        make_static(ctx, std::span<const std::uint32_t>(draw), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);

    g.pos_view = ctx.texel_view(g.pos, VK_FORMAT_R32G32B32A32_SFLOAT);
    g.weights_view = ctx.texel_view(g.weights, VK_FORMAT_R32G32B32A32_SFLOAT);
    g.ids_view = ctx.texel_view(g.ids, VK_FORMAT_R32G32B32A32_UINT);
    g.offsets_view = ctx.texel_view(g.offsets, VK_FORMAT_R32_UINT);
    g.others_view = ctx.texel_view(g.others, VK_FORMAT_R32_UINT);
    g.still_view = ctx.texel_view(g.still, VK_FORMAT_R32G32B32A32_SFLOAT);
    g.comp_entry_view = ctx.texel_view(g.comp_entry, VK_FORMAT_R32G32B32A32_SFLOAT);
    g.comp_tangent_view = ctx.texel_view(g.comp_tangent, VK_FORMAT_R32G32B32A32_SFLOAT);
    g.wrinkle_sites_view = ctx.texel_view(g.wrinkle_sites, VK_FORMAT_R32G32B32A32_SFLOAT);
    // Issue 19: the identity basis.
    g.identity = g.mesh.identity.empty()
                     ? make_static(ctx, std::span<const float>(std::vector<float>(4, 0.0f)), texel)
                     : make_static(ctx, std::span<const float>(g.mesh.identity), texel);
    g.identity_view = ctx.texel_view(g.identity, VK_FORMAT_R32G32B32A32_SFLOAT);
    return g;
}

bool grow_targets(const vk::Context& ctx, DeformTargets& t, std::uint32_t heads,
                  std::uint32_t vertex_count) {
    if (heads <= t.heads)
        return false;
    const VkDeviceSize bytes = VkDeviceSize{heads} * vertex_count * 16;
    const auto usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
        VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
        VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    t.positions_view.reset();
    t.normals_view.reset();
    t.compression_view.reset();
    t.positions = vk::Buffer(ctx, bytes, usage, vk::MemoryIntent::Device);
    t.normals = vk::Buffer(ctx, bytes, usage, vk::MemoryIntent::Device);
    t.positions_view = ctx.texel_view(t.positions, VK_FORMAT_R32G32B32A32_SFLOAT);
    t.normals_view = ctx.texel_view(t.normals, VK_FORMAT_R32G32B32A32_SFLOAT);
    t.compression = vk::Buffer(ctx, bytes, usage, vk::MemoryIntent::Device); // wrinkles
    t.compression_view = ctx.texel_view(t.compression, VK_FORMAT_R32G32B32A32_SFLOAT);
    t.heads = heads;
    return true;
}

} // namespace quadface::render
