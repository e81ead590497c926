#pragma once
// Recipes that turn a deformed head into dense correspondences for fitting an FDT (issue 4,
// "Default FDTs"): (a) ICT-FaceKit's sculpted shapes combined per each expression's FACS AUs,
// (b) Greta's AU -> FAP values applied to the neutral head through the FAP path.
#include "quadface/fit.hpp"
#include "quadface/head.hpp"

#include <glm/vec3.hpp>

#include <map>
#include <span>
#include <string>
#include <vector>

namespace quadface {

/// One correspondence per face vertex (a vertex with region weights): its soft region weights,
/// its neutral and deformed positions in the face frame. Contract: deformed.size() ==
/// head.mesh.vertex_count(); Error(Input) otherwise or for non-finite positions.
std::vector<Correspondence> correspondences_from_deformation(const HeadAsset& head,
                                                             std::span<const glm::vec3> deformed);

/// The neutral mesh deformed by `faps` through the CPU reference deformer (FAP influences, jaw,
/// eyes, head rotation), with the standard FAP directions and the head's FAPU.
std::vector<glm::vec3> deform_with_faps(const HeadAsset& head, const FapFrame& faps);

/// AU -> ICT shape weights (scenes/expressions/ict-au-shapes.json). A weight above 1 carries a
/// sculpt beyond ICT's own extent where that falls short of the documented FAP range of the AU
/// (the file cites the range and the measured shortfall); at most max_ict_shape_weight.
inline constexpr double max_ict_shape_weight = 4.0;
struct IctAuShapes {
    std::map<int, std::map<std::string, double>> shapes_of_au;
};
IctAuShapes load_ict_au_shapes(const std::string& path);

/// Shape weights for AU intensities: Σ intensity × weight per shape, clamped to
/// [0, max_ict_shape_weight]. AUs without shapes are listed in `undefined`.
std::map<std::string, double> ict_shape_weights(const IctAuShapes& table,
                                                const std::map<int, double>& au_intensities,
                                                std::vector<int>* undefined = nullptr);

/// neutral + Σ w (shape − neutral). Contract: every shape has neutral.size() positions.
std::vector<glm::vec3> combine_shapes(std::span<const glm::vec3> neutral,
                                      const std::vector<std::pair<std::vector<glm::vec3>, double>>&
                                          weighted_shapes);

} // namespace quadface
