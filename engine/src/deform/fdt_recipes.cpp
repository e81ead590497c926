#include "quadface/fdt_recipes.hpp"

#include "mpeg4/number_key.hpp"
#include "quadface/deform.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <cmath>

namespace quadface {

std::vector<Correspondence> correspondences_from_deformation(const HeadAsset& head,
                                                             std::span<const glm::vec3> deformed) {
    const auto& mesh = head.mesh;
    if (deformed.size() != mesh.vertex_count() || head.regions.size() != mesh.vertex_count()) {
        throw_input("head '" + head.name + "': deformed positions (" +
                    std::to_string(deformed.size()) + ") and region weights (" +
                    std::to_string(head.regions.size()) + ") must match its " +
                    std::to_string(mesh.vertex_count()) + " vertices");
    }
    std::vector<Correspondence> points;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const RegionWeights& rw = head.regions[v];
        if (!is_face_vertex(rw)) {
            continue;
        }
        const glm::dvec3 before = head.frame.to_face(glm::dvec3(mesh.positions[v]));
        const glm::dvec3 after = head.frame.to_face(glm::dvec3(deformed[v]));
        if (!std::isfinite(after.x) || !std::isfinite(after.y)) {
            throw_input("head '" + head.name + "': deformed vertex " + std::to_string(v) +
                        " is not finite");
        }
        Correspondence c;
        for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
            if (rw.region[j] != no_region && rw.weight[j] > 0.0f) {
                c.region_weights[rw.region[j]] += rw.weight[j];
            }
        }
        c.neutral = {before.x, before.y};
        c.expressive = {after.x, after.y};
        c.label = "vertex " + std::to_string(v);
        points.push_back(std::move(c));
    }
    return points;
}

std::vector<glm::vec3> deform_with_faps(const HeadAsset& head, const FapFrame& faps) {
    const DeformMesh mesh = make_deform_mesh(head);
    const std::vector<FapAxis> axes = standard_fap_axes(head.fapu);
    std::vector<float> params(head_param_floats);
    pack_head_params(mesh, Fdt::neutral(), faps, axes, params);
    std::vector<float> out(mesh.vertex_count * 4);
    deform_cpu(mesh, params, out);
    std::vector<glm::vec3> positions(mesh.vertex_count);
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        positions[v] = {out[v * 4], out[v * 4 + 1], out[v * 4 + 2]};
    }
    return positions;
}

IctAuShapes load_ict_au_shapes(const std::string& path) {
    const JsonDocument doc = JsonDocument::read(path);
    expect_header(doc.root(), "quadface.ict-au-shapes", 1);
    IctAuShapes table;
    for (const auto& [key, au] : doc.root().at("action_units").members()) {
        const int number = mpeg4_detail::parse_number_key(key, au, 1, 99, "an AU number");
        for (const auto& [shape, weight] : au.at("shapes").members()) {
            table.shapes_of_au[number][shape] = weight.number_in(0.0, max_ict_shape_weight);
        }
    }
    return table;
}

std::map<std::string, double> ict_shape_weights(const IctAuShapes& table,
                                                const std::map<int, double>& au_intensities,
                                                std::vector<int>* undefined) {
    std::map<std::string, double> weights;
    for (const auto& [au, intensity] : au_intensities) {
        auto it = table.shapes_of_au.find(au);
        if (it == table.shapes_of_au.end()) {
            if (undefined != nullptr) {
                undefined->push_back(au);
            }
            continue;
        }
        for (const auto& [shape, weight] : it->second) {
            weights[shape] += intensity * weight;
        }
    }
    for (auto& [shape, weight] : weights) {
        weight = std::clamp(weight, 0.0, max_ict_shape_weight);
    }
    return weights;
}

std::vector<glm::vec3> combine_shapes(
    std::span<const glm::vec3> neutral,
    const std::vector<std::pair<std::vector<glm::vec3>, double>>& weighted_shapes) {
    std::vector<glm::vec3> out(neutral.begin(), neutral.end());
    for (const auto& [shape, weight] : weighted_shapes) {
        if (shape.size() != neutral.size()) {
            throw_input("combine_shapes: a shape has " + std::to_string(shape.size()) +
                        " vertices, the neutral mesh " + std::to_string(neutral.size()));
        }
        const auto w = static_cast<float>(weight);
        for (std::size_t v = 0; v < out.size(); ++v) {
            out[v] += w * (shape[v] - neutral[v]);
        }
    }
    return out;
}

} // namespace quadface
