#include "quadface/fdt_slide.hpp"
#include "quadface/head.hpp"

namespace quadface {

NeutralFace make_neutral_face(const HeadAsset& head) {
    NeutralFace face = make_neutral_face(head.fdp_positions, head.frame, head.fapu);
    for (const auto& [id, vertex] : head.fdp_vertex) {
        if (vertex >= head.regions.size()) {
            continue;
        }
        const RegionWeights& rw = head.regions[vertex];
        std::array<double, region_count> weights{};
        bool any = false;
        for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
            if (rw.region[j] != no_region && rw.weight[j] > 0.0f) {
                weights[rw.region[j]] += rw.weight[j];
                any = true;
            }
        }
        if (any) {
            face.region_weights.emplace(id, weights);
            if (const glm::vec2 q = fdt_slide(head, vertex).axis; q != glm::vec2(0.0f)) {
                face.slide_axes.emplace(id, glm::dvec2(q)); // its depth is not in the face frame's xy
            }
        }
    }
    return face;
}

} // namespace quadface
