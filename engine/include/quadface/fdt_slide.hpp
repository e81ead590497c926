#pragma once
// Where the FDT's 2D maps would push oblique skin through the skull (issue 15, the ICT temple
// pinch): the per-vertex axis along which the FDT stage takes out the normal part of its
// displacement. See fdt_slide.cpp for why and where.
#include "quadface/head.hpp"

#include <glm/vec2.hpp>

namespace quadface {

/// How the FDT stage moves vertex `v` (all zero: exactly as the maps say). With the vertex's
/// neutral unit normal n in the face frame and a strength s in [0, 1], the stage turns its map
/// displacement d (face-frame x, y) into d − (d·axis) axis and adds −(d·axis) · depth along the
/// face frame's z: the displacement nearest to d (an xy change costing 1, depth `depth_cost`)
/// that does not go along the normal, for s = 1. s is 0 on skin facing the front and outside
/// the forehead and brow regions, so the lips, lids, nose and the feature points there move as
/// before; it is 1 on forehead and brow skin seen edge-on (temples, the top of the forehead).
struct FdtSlide {
    glm::vec2 axis{0.0f}; ///< sqrt(s / K) · (n_x, n_y), K = n_x² + n_y² + n_z² / depth_cost
    float depth = 0.0f;   ///< sqrt(s / K) · n_z / depth_cost
};
FdtSlide fdt_slide(const HeadAsset& head, std::size_t v);

} // namespace quadface
