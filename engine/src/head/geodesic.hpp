#pragma once
// Geodesic (along-the-surface) distances over a mesh's edge graph. Region weights and FAP
// influences use these instead of Euclidean distance so that weights do not jump across the mouth
// or eye openings (an upper-lip point is close to the lower lip in space, far along the skin).
#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace quadface::head_detail {

inline constexpr double unreachable = std::numeric_limits<double>::infinity();

/// Vertex graph in CSR form; coincident vertices (seams, sub-mesh borders) are joined by
/// zero-length edges.
struct EdgeGraph {
    std::vector<std::uint32_t> offsets; ///< vertex_count + 1
    std::vector<std::uint32_t> neighbours;
    std::vector<double> lengths;
};

/// Contract: every index < positions.size(), indices.size() % 3 == 0.
EdgeGraph build_edge_graph(std::span<const glm::vec3> positions,
                           std::span<const std::uint32_t> indices);

/// Multi-source Dijkstra from `seeds` through vertices with allowed[v] != 0, stopping at
/// `max_distance`. Contract: allowed.size() == vertex count. Vertices not reached get unreachable.
std::vector<double> geodesic_distances(const EdgeGraph& graph, std::span<const std::uint32_t> seeds,
                                       std::span<const std::uint8_t> allowed, double max_distance);

/// geodesic_distances plus, per reached vertex, the index into `seeds` of its nearest seed
/// (feature-line fields take the arc length of the nearest line vertex); no_seed elsewhere.
inline constexpr std::uint32_t no_seed = 0xffffffffu;
struct GeodesicField {
    std::vector<double> distance;
    std::vector<std::uint32_t> nearest;
};
GeodesicField geodesic_field(const EdgeGraph& graph, std::span<const std::uint32_t> seeds,
                             std::span<const std::uint8_t> allowed, double max_distance);

/// The shortest path from `from` to `to` through allowed vertices, both ends included; empty when
/// `to` cannot be reached.
std::vector<std::uint32_t> geodesic_path(const EdgeGraph& graph, std::uint32_t from,
                                         std::uint32_t to, std::span<const std::uint8_t> allowed);

} // namespace quadface::head_detail
