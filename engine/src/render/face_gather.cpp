#include "render/face_gather.hpp"

#include "concurrency/thread_pool.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace quadface::render {
namespace {

constexpr std::uint32_t fan_neighbour_mask = 0x7fffffffu; // fan_adjacency.hpp: bit 31 starts a fan

// faces.comp's arithmetic for one face: the normal and the squared edge lengths.
void face_terms(const float* pa, const float* pb, const float* pc, float* out) {
    const float b[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const float c[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
    out[0] = b[1] * c[2] - b[2] * c[1];
    out[1] = b[2] * c[0] - b[0] * c[2];
    out[2] = b[0] * c[1] - b[1] * c[0];
    out[3] = 0.0f;
    const float* p[3] = {pa, pb, pc};
    for (int e = 0; e < 3; ++e) {
        const float* from = p[e];
        const float* to = p[(e + 1) % 3];
        const float q[3] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
        out[4 + e] = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    }
    out[7] = 0.0f;
}

} // namespace

FaceGather build_face_gather(std::span<const std::uint32_t> triangles,
                             std::span<const float> rest_positions, std::span<const float> weights,
                             std::span<const std::uint32_t> fan_offsets,
                             std::span<const std::uint32_t> fan_entries,
                             const CompressionRest& rest) {
    const std::size_t n = rest_positions.size() / 4;
    if (triangles.size() % 3 != 0 || weights.size() != n * 16 || fan_offsets.size() != n + 1 ||
        rest.entries.size() != fan_entries.size() * 4)
        throw_usage("build_face_gather: triangles, weights, fans and rest data disagree");
    if (triangles.size() / 3 > gather_face_mask)
        throw_input("too many triangles for the normals face gather");
    for (const std::uint32_t v : triangles)
        if (v >= n)
            throw_input("build_face_gather: a triangle's vertex is out of range");
    FaceGather g;
    g.face_count = static_cast<std::uint32_t>(triangles.size() / 3);
    auto moves = [&](std::uint32_t v) {
        const float* w = &weights[std::size_t{v} * 16];
        return w[0] != 0.0f || w[1] != 0.0f || w[2] != 0.0f || w[3] != 0.0f;
    };
    // Rest faces first, each class in triangle-list order.
    std::vector<std::uint32_t> order;
    order.reserve(g.face_count);
    for (int pass = 0; pass < 2; ++pass)
        for (std::uint32_t f = 0; f < g.face_count; ++f) {
            const bool at_rest = !moves(triangles[f * 3]) && !moves(triangles[f * 3 + 1]) &&
                                 !moves(triangles[f * 3 + 2]);
            if (at_rest == (pass == 0))
                order.push_back(f);
        }
    g.tris.assign(std::size_t{g.face_count} * 4, 0);
    for (std::uint32_t f = 0; f < g.face_count; ++f) {
        for (std::size_t k = 0; k < 3; ++k)
            g.tris[f * 4 + k] = triangles[std::size_t{order[f]} * 3 + k];
        const std::uint32_t* t = &g.tris[f * 4];
        if (!moves(t[0]) && !moves(t[1]) && !moves(t[2]))
            g.rest_faces = f + 1;
    }
    g.rest_data.assign(std::size_t{g.rest_faces} * 8, 0.0f);
    for (std::uint32_t f = 0; f < g.rest_faces; ++f) {
        const std::uint32_t* t = &g.tris[f * 4];
        face_terms(&rest_positions[t[0] * 4], &rest_positions[t[1] * 4],
                   &rest_positions[t[2] * 4], &g.rest_data[f * 8]);
    }
    // Each vertex's incident faces (corner k of face f), in face order.
    std::vector<std::uint32_t> first(n + 1, 0);
    for (std::uint32_t f = 0; f < g.face_count; ++f)
        for (std::size_t k = 0; k < 3; ++k)
            ++first[g.tris[f * 4 + k] + 1];
    for (std::size_t v = 0; v < n; ++v)
        first[v + 1] += first[v];
    std::vector<std::uint32_t> corners(triangles.size()), fill(first.begin(), first.end() - 1);
    for (std::uint32_t f = 0; f < g.face_count; ++f)
        for (std::uint32_t k = 0; k < 3; ++k)
            corners[fill[g.tris[f * 4 + k]]++] = f * 4 + k;

    g.offsets.reserve(n + 1);
    g.offsets.push_back(0);
    std::vector<std::uint32_t> neighbours, carried;
    std::vector<const float*> coefficient;
    auto add = [&](std::uint32_t face, std::uint32_t edge, bool normal, const float* c) {
        g.slots.push_back(face | (edge << gather_edge_shift) | (normal ? 0u : gather_no_normal));
        for (int i = 0; i < 4; ++i)
            g.coefficients.push_back(c ? c[i] : 0.0f);
    };
    for (std::size_t v = 0; v < n; ++v) {
        // The compression's terms per distinct neighbour: the first fan entry's (a repeat has
        // g = 0 in CompressionRest), so a sum over the slots is the twin's sum over the fan.
        neighbours.clear();
        coefficient.clear();
        for (std::uint32_t e = fan_offsets[v]; e < fan_offsets[v + 1]; ++e) {
            const std::uint32_t u = fan_entries[e] & fan_neighbour_mask;
            if (std::find(neighbours.begin(), neighbours.end(), u) == neighbours.end()) {
                neighbours.push_back(u);
                coefficient.push_back(&rest.entries[std::size_t{e} * 4]);
            }
        }
        carried.assign(neighbours.size(), 0);
        auto take = [&](std::uint32_t u) -> const float* {
            const auto it = std::find(neighbours.begin(), neighbours.end(), u);
            if (it == neighbours.end())
                return nullptr; // not on the fans (cannot happen for the same triangles)
            const auto i = static_cast<std::size_t>(it - neighbours.begin());
            if (carried[i])
                return nullptr;
            carried[i] = 1;
            return coefficient[i];
        };
        for (std::uint32_t s = first[v]; s < first[v + 1]; ++s) {
            const std::uint32_t f = corners[s] / 4, k = corners[s] % 4;
            const std::uint32_t* t = &g.tris[std::size_t{f} * 4];
            if (const float* c = take(t[(k + 1) % 3])) // edge k: v to the next corner
                add(f, k, true, c);
            else if (const float* c2 = take(t[(k + 2) % 3])) // edge k + 2: the previous corner to v
                add(f, (k + 2) % 3, true, c2);
            else
                add(f, k, true, nullptr);
        }
        // A neighbour left over (an open fan's last one): a slot of its own, without the normal.
        for (std::uint32_t s = first[v]; s < first[v + 1]; ++s) {
            const std::uint32_t f = corners[s] / 4, k = corners[s] % 4;
            const std::uint32_t* t = &g.tris[std::size_t{f} * 4];
            if (const float* c = take(t[(k + 1) % 3]))
                add(f, k, false, c);
            if (const float* c = take(t[(k + 2) % 3]))
                add(f, (k + 2) % 3, false, c);
        }
        g.offsets.push_back(static_cast<std::uint32_t>(g.slots.size()));
    }
    return g;
}

void face_data_cpu(const FaceGather& g, std::size_t vertex_count, std::size_t head_count,
                   std::span<const float> positions, std::span<float> faces) {
    if (positions.size() != head_count * vertex_count * 4 ||
        faces.size() != head_count * g.face_count * 8)
        throw_usage("face_data_cpu: positions or faces have the wrong size");
    for (std::size_t h = 0; h < head_count; ++h) {
        const float* base = &positions[h * vertex_count * 4];
        for (std::size_t f = 0; f < g.face_count; ++f) {
            const std::uint32_t* t = &g.tris[f * 4];
            face_terms(base + std::size_t{t[0]} * 4, base + std::size_t{t[1]} * 4,
                       base + std::size_t{t[2]} * 4, &faces[(h * g.face_count + f) * 8]);
        }
    }
}

void face_gather_cpu(const FaceGather& g, const CompressionRest& rest, std::size_t vertex_count,
                     std::size_t head_count, std::span<const float> faces,
                     std::span<float> normals, std::span<float> compression) {
    const std::size_t total = head_count * vertex_count;
    if (faces.size() != head_count * g.face_count * 8 || normals.size() != total * 4 ||
        compression.size() != total * 4 || g.offsets.size() != vertex_count + 1 ||
        rest.tangents.size() != vertex_count * 8)
        throw_usage("face_gather_cpu: faces, outputs or the table have the wrong size");
    ThreadPool::shared().parallel_for(total, 0, 2048, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t h = i / vertex_count, v = i % vertex_count;
            float sum[3] = {0.0f, 0.0f, 0.0f}, strain[3] = {0.0f, 0.0f, 0.0f};
            for (std::uint32_t s = g.offsets[v]; s < g.offsets[v + 1]; ++s) {
                const std::uint32_t word = g.slots[s];
                const float* face = &faces[(h * g.face_count + (word & gather_face_mask)) * 8];
                const float wn = (word & gather_no_normal) != 0 ? 0.0f : 1.0f;
                const float* c = &g.coefficients[std::size_t{s} * 4];
                const float delta = face[4 + ((word >> gather_edge_shift) & 3u)] - c[3];
                for (int k = 0; k < 3; ++k) {
                    sum[k] += wn * face[k];
                    strain[k] += c[k] * delta;
                }
            }
            const float len2 = sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2];
            float* o = &normals[i * 4];
            const float inv = len2 > 1e-30f ? 1.0f / std::sqrt(len2) : 0.0f;
            o[0] = len2 > 1e-30f ? sum[0] * inv : 0.0f;
            o[1] = len2 > 1e-30f ? sum[1] * inv : 0.0f;
            o[2] = len2 > 1e-30f ? sum[2] * inv : 1.0f;
            o[3] = 0.0f;
            compression_from_strain(strain, &rest.tangents[v * 8], &rest.tangents[v * 8 + 4],
                                    &compression[i * 4]);
        }
    });
}

} // namespace quadface::render
