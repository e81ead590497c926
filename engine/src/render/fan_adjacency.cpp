#include "render/fan_adjacency.hpp"

#include "quadface/error.hpp"

namespace quadface::render {

FanAdjacency build_fans(const VertexAdjacency& adjacency, std::size_t vertex_count) {
    if (vertex_count >= fan_start)
        throw_input("too many vertices for the normals adjacency");
    FanAdjacency out;
    out.offsets.reserve(vertex_count + 1);
    out.offsets.push_back(0);
    out.entries.reserve(adjacency.others.size());
    std::vector<std::uint32_t> b, c;
    std::vector<bool> used;
    for (std::size_t v = 0; v < vertex_count; ++v) {
        b.clear();
        c.clear();
        for (std::uint32_t e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
            b.push_back(adjacency.others[std::size_t{e} * 2]);
            c.push_back(adjacency.others[std::size_t{e} * 2 + 1]);
        }
        const std::size_t k = b.size();
        used.assign(k, false);
        for (std::size_t done = 0; done < k;) {
            // Start where no unused triangle leads in (an open fan's end), else anywhere (closed).
            std::size_t start = k;
            for (std::size_t t = 0; t < k && start == k; ++t) {
                if (used[t])
                    continue;
                bool led_into = false;
                for (std::size_t s = 0; s < k && !led_into; ++s)
                    led_into = !used[s] && s != t && c[s] == b[t];
                if (!led_into)
                    start = t;
            }
            if (start == k)
                for (std::size_t t = 0; t < k && start == k; ++t)
                    if (!used[t])
                        start = t;
            out.entries.push_back(b[start] | fan_start);
            for (std::size_t t = start; t != k;) {
                used[t] = true;
                ++done;
                out.entries.push_back(c[t]);
                std::size_t next = k;
                for (std::size_t s = 0; s < k && next == k; ++s)
                    if (!used[s] && b[s] == c[t])
                        next = s;
                t = next;
            }
        }
        out.offsets.push_back(static_cast<std::uint32_t>(out.entries.size()));
    }
    return out;
}

bool moves_without_head_turn(const DeformMesh& mesh, std::size_t v) {
    const float* w = &mesh.weights[v * 16];
    for (int k = 0; k < 13; ++k) // regions 0-3, FAP slots 4-11, the jaw 12
        if (w[k] != 0.0f)
            return true;
    const std::uint32_t part = mesh.indices[v * 4 + 3];
    return part == static_cast<std::uint32_t>(Part::EyeLeft) ||
           part == static_cast<std::uint32_t>(Part::EyeRight);
}

std::vector<float> still_fan_normals(const DeformMesh& mesh, const VertexAdjacency& adjacency,
                                     const FanAdjacency& fans) {
    const std::size_t n = mesh.vertex_count;
    if (fans.offsets.size() != n + 1 || mesh.weights.size() != n * 16 ||
        mesh.indices.size() != n * 4)
        throw_usage("still_fan_normals: the fans or weights do not match the mesh");
    std::vector<float> out(n * 4);
    compute_normals_cpu(adjacency, n, 1, mesh.positions, out, 1);
    auto moves = [&](std::size_t v) {
        const float* w = &mesh.weights[v * 16];
        return w[0] != 0.0f || w[1] != 0.0f || w[2] != 0.0f || w[3] != 0.0f;
    };
    for (std::size_t v = 0; v < n; ++v) {
        bool still = !moves(v), at_rest = !moves_without_head_turn(mesh, v);
        for (std::uint32_t e = fans.offsets[v]; still && e < fans.offsets[v + 1]; ++e) {
            const std::uint32_t u = fans.entries[e] & fan_index_mask;
            still = !moves(u);
            at_rest = at_rest && !moves_without_head_turn(mesh, u);
        }
        out[v * 4 + 3] = !still ? 0.0f : at_rest ? still_without_head_turn : still_in_fdt;
    }
    return out;
}

} // namespace quadface::render
