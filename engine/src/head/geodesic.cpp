#include "head/geodesic.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <map>
#include <queue>
#include <tuple>

namespace quadface::head_detail {

EdgeGraph build_edge_graph(std::span<const glm::vec3> positions,
                           std::span<const std::uint32_t> indices) {
    const std::size_t n = positions.size();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(indices.size() * 2 + n);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t a = indices[t + k], b = indices[t + (k + 1) % 3];
            edges.emplace_back(a, b);
            edges.emplace_back(b, a);
        }
    }
    std::map<std::tuple<float, float, float>, std::uint32_t> first_at;
    for (std::size_t v = 0; v < n; ++v) {
        const auto& p = positions[v];
        auto [it, inserted] =
            first_at.emplace(std::make_tuple(p.x, p.y, p.z), static_cast<std::uint32_t>(v));
        if (!inserted) {
            edges.emplace_back(it->second, static_cast<std::uint32_t>(v));
            edges.emplace_back(static_cast<std::uint32_t>(v), it->second);
        }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    EdgeGraph g;
    g.offsets.assign(n + 1, 0);
    for (const auto& e : edges) {
        g.offsets[e.first + 1]++;
    }
    for (std::size_t v = 0; v < n; ++v) {
        g.offsets[v + 1] += g.offsets[v];
    }
    g.neighbours.reserve(edges.size());
    g.lengths.reserve(edges.size());
    for (const auto& e : edges) {
        g.neighbours.push_back(e.second);
        g.lengths.push_back(
            static_cast<double>(glm::distance(positions[e.first], positions[e.second])));
    }
    return g;
}

std::vector<double> geodesic_distances(const EdgeGraph& graph, std::span<const std::uint32_t> seeds,
                                       std::span<const std::uint8_t> allowed, double max_distance) {
    return geodesic_field(graph, seeds, allowed, max_distance).distance;
}

namespace {

// Dijkstra over allowed vertices; `parent` receives the predecessor of each reached vertex and
// `nearest` the index of its nearest seed. Stops early once `target` is settled.
void dijkstra(const EdgeGraph& graph, std::span<const std::uint32_t> seeds,
              std::span<const std::uint8_t> allowed, double max_distance, std::uint32_t target,
              std::vector<double>& dist, std::vector<std::uint32_t>& nearest,
              std::vector<std::uint32_t>& parent) {
    const std::size_t n = graph.offsets.size() - 1;
    dist.assign(n, unreachable);
    nearest.assign(n, no_seed);
    parent.assign(n, no_seed);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        const std::uint32_t s = seeds[i];
        if (s < n && allowed[s] != 0 && dist[s] > 0.0) {
            dist[s] = 0.0;
            nearest[s] = static_cast<std::uint32_t>(i);
            queue.emplace(0.0, s);
        }
    }
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > dist[v]) {
            continue;
        }
        if (v == target) {
            return;
        }
        for (std::uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
            const std::uint32_t u = graph.neighbours[e];
            const double nd = d + graph.lengths[e];
            if (allowed[u] != 0 && nd < dist[u] && nd <= max_distance) {
                dist[u] = nd;
                nearest[u] = nearest[v];
                parent[u] = v;
                queue.emplace(nd, u);
            }
        }
    }
}

} // namespace

GeodesicField geodesic_field(const EdgeGraph& graph, std::span<const std::uint32_t> seeds,
                             std::span<const std::uint8_t> allowed, double max_distance) {
    GeodesicField f;
    std::vector<std::uint32_t> parent;
    dijkstra(graph, seeds, allowed, max_distance, no_seed, f.distance, f.nearest, parent);
    return f;
}

std::vector<std::uint32_t> geodesic_path(const EdgeGraph& graph, std::uint32_t from,
                                         std::uint32_t to, std::span<const std::uint8_t> allowed) {
    std::vector<double> dist;
    std::vector<std::uint32_t> nearest, parent;
    const std::uint32_t seed[] = {from};
    dijkstra(graph, seed, allowed, unreachable, to, dist, nearest, parent);
    std::vector<std::uint32_t> path;
    if (to >= dist.size() || dist[to] == unreachable) {
        return path;
    }
    for (std::uint32_t v = to; v != no_seed; v = parent[v]) {
        path.push_back(v);
    }
    std::reverse(path.begin(), path.end());
    return path;
}

} // namespace quadface::head_detail
