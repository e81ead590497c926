// import mesh: a tongue welded to the gums split off by its UV islands (issue 21). ICT-FaceKit
// models the gums and the tongue as one connected piece; `import ict` splits it by the same
// islands in the OBJ's own centimetres (tools/import/ict.cpp split_tongue). Here the rule is in
// ES0 about the mouth, so that it holds at any scale and placement: on ICT's neutral mesh
// (ES0 6.475 cm, the inner lips' midpoint at z 11.27 cm) the four tongue islands reach back
// 1.10-1.59 ES0 behind the mouth and stay within 0.42 ES0 of the midline; the gum arches are
// wider (0.51-0.55 ES0), and the floor of the mouth, as narrow, ends 0.98 ES0 back.
#include "mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace quadface::import {

namespace {

constexpr double tongue_half_width = 0.43; // ES0 from the midline
constexpr double tongue_reach = 1.05;      // ES0 behind the mouth

struct IslandBounds {
    glm::dvec3 lo{1e300};
    glm::dvec3 hi{-1e300};
    std::vector<std::uint32_t> vertices;
};

} // namespace

std::size_t split_tongue_islands(MeshImport& imported, const MeshComponent& socket,
                                 glm::dvec3 mouth, double es0) {
    HeadMesh& mesh = imported.head.mesh;
    if (imported.islands.size() != mesh.vertex_count()) {
        return 0;
    }
    std::map<std::uint32_t, IslandBounds> islands;
    for (const auto v : socket.vertices) {
        const glm::dvec3 p = (glm::dvec3(mesh.positions[v]) - mouth) / es0;
        for (const auto id : imported.islands[v]) {
            IslandBounds& b = islands[id];
            b.lo = glm::min(b.lo, p);
            b.hi = glm::max(b.hi, p);
            b.vertices.push_back(v);
        }
    }
    if (islands.size() < 2) {
        return 0; // one island: nothing tells the tongue from the gums
    }
    std::size_t tongue = 0;
    for (const auto& [id, b] : islands) {
        const bool crosses_midline = b.lo.x < 0.0 && b.hi.x > 0.0;
        const bool narrow = std::max(-b.lo.x, b.hi.x) < tongue_half_width;
        if (crosses_midline && narrow && b.lo.z < -tongue_reach) {
            for (const auto v : b.vertices) {
                tongue += mesh.parts[v] == Part::Tongue ? 0 : 1;
                mesh.parts[v] = Part::Tongue;
            }
        }
    }
    return tongue;
}

} // namespace quadface::import
