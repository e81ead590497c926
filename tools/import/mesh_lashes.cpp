// quadface import mesh (issue 21): the lower lids' lash cards, found inside welded lash pieces.
#include "mesh.hpp"

#include "import.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

namespace quadface::import {

std::vector<bool> lower_lash_triangles(const HeadMesh& mesh,
                                       const std::vector<MeshComponent>& components) {
    const std::size_t triangles = mesh.indices.size() / 3;
    std::vector<bool> lower(triangles, false);
    std::vector<const MeshComponent*> eyes;
    for (const Part side : {Part::EyeLeft, Part::EyeRight}) {
        // Components are sorted by size: the first of a side is its eyeball, not a cornea.
        const auto it = std::find_if(components.begin(), components.end(),
                                     [&](const MeshComponent& c) { return c.part == side; });
        if (it != components.end()) {
            eyes.push_back(&*it);
        }
    }
    if (eyes.empty()) {
        return lower;
    }
    const auto lash = [&](std::size_t t) {
        return mesh.parts[mesh.indices[3 * t]] == Part::Eyelashes &&
               mesh.parts[mesh.indices[3 * t + 1]] == Part::Eyelashes &&
               mesh.parts[mesh.indices[3 * t + 2]] == Part::Eyelashes;
    };
    // Sheets: triangles joined where they share an edge (a triple per shared edge for
    // connected_pieces, whose "vertices" here are triangles).
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> first_on_edge;
    std::vector<std::uint32_t> joins;
    for (std::size_t t = 0; t < triangles; ++t) {
        if (!lash(t)) {
            continue;
        }
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
            const auto [it, inserted] =
                first_on_edge.emplace(std::minmax(a, b), static_cast<std::uint32_t>(t));
            if (!inserted) {
                joins.insert(joins.end(), {it->second, static_cast<std::uint32_t>(t),
                                           static_cast<std::uint32_t>(t)});
            }
        }
    }
    const std::vector<std::uint32_t> sheet = connected_pieces(triangles, joins);
    std::map<std::uint32_t, std::pair<glm::dvec3, double>> sums;
    for (std::size_t t = 0; t < triangles; ++t) {
        if (lash(t)) {
            auto& sum_count = sums[sheet[t]];
            for (std::size_t k = 0; k < 3; ++k) {
                sum_count.first += glm::dvec3(mesh.positions[mesh.indices[3 * t + k]]);
            }
            sum_count.second += 3.0;
        }
    }
    std::set<std::uint32_t> lower_sheets;
    for (const auto& [root, sum_count] : sums) {
        const glm::dvec3 centre = sum_count.first / sum_count.second;
        const MeshComponent& eye = **std::min_element(
            eyes.begin(), eyes.end(), [&](const MeshComponent* a, const MeshComponent* b) {
                return glm::distance(a->sphere_centre, centre) <
                       glm::distance(b->sphere_centre, centre);
            });
        if (centre.y < eye.sphere_centre.y - 0.25 * eye.radius) {
            lower_sheets.insert(root);
        }
    }
    for (std::size_t t = 0; t < triangles; ++t) {
        lower[t] = lash(t) && lower_sheets.count(sheet[t]) != 0;
    }
    return lower;
}

} // namespace quadface::import
