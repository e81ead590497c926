// The FDT stage's slide axes (quadface/fdt_slide.hpp).
//
// Why: an FDT moves each vertex by 2D maps in the face frame and leaves depth as it is (DESIGN.md,
// the quadratic deformation model). On skin that faces the viewer an (x, y) move slides it along
// the surface, as skin slides over the skull. On skin seen edge-on from the front, the same move
// goes along its normal: at the temples the brow maps' inward x of AU4 (sad, anger) pushed the
// skin into the head and bulged it out again below, in front of the ears, and the forehead's
// downward y dented the top of the forehead. Measured on ICT against its own sculpted shapes (the
// data the maps were fitted to), sad at t = 1.25: temple skin, mean displacement along the normal
// sculpt -0.006 ES0, FDT -0.037; the top of the forehead +0.010 and -0.030. The sculpts slide
// that skin; the maps cannot (a quadratic of x, y fitted to brows that move cannot also hold the
// temple still). So the stage takes the normal part out there.
//
// The normal part becomes a slide partly in depth, partly out of the xy move: the least-squares
// displacement that keeps to the tangent plane, an xy change costing 1 and depth
// `depth_cost` = 0.25 (fitted on ICT's sculpts, sad, anger and surprise at t = 1: the skin of
// forehead and brow that faces away from the front, RMS 3D error against the sculpt 0.081, 0.078,
// 0.050 ES0 with the plain maps, 0.067, 0.065, 0.044 with this; 0.080, 0.077, 0.049 with the normal
// part removed in xy and no depth; 0.1 and 1 fit no better). The sculpted brow tail of sad moves
// in by 0.10 and forward by 0.13 ES0, around the temple.
//
// Where: only the forehead and brow regions (their share of the vertex's region weights). The
// lips, lids and nostrils open and close along their normals by intent, and a jaw drop carried by
// the chin and jaw regions must move the underside of the jaw. Strength by facing: none where the
// neutral normal's face-frame z is above 0.7 (45 degrees from the front), all of it at 0.3 and
// below, a raised cosine between.
#include "quadface/fdt_slide.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace quadface {

namespace {

constexpr double facing_full = 0.3; ///< normal z at and below which all the normal part goes
constexpr double facing_none = 0.7; ///< normal z at and above which none of it goes
constexpr double depth_cost = 0.25; ///< a unit of depth against a unit of xy change

bool upper_face(std::uint8_t region) {
    const Region r = region_at(region);
    return r == Region::ForeheadLeft || r == Region::ForeheadRight || r == Region::BrowLeft ||
           r == Region::BrowRight;
}

} // namespace

FdtSlide fdt_slide(const HeadAsset& head, std::size_t v) {
    if (v >= head.regions.size() || v >= head.mesh.normals.size())
        return {};
    const RegionWeights& rw = head.regions[v];
    double total = 0.0, upper = 0.0;
    for (std::size_t j = 0; j < max_regions_per_vertex; ++j) {
        if (rw.region[j] == no_region || !(rw.weight[j] > 0.0f))
            continue;
        total += rw.weight[j];
        if (upper_face(rw.region[j]))
            upper += rw.weight[j];
    }
    const glm::dvec3 normal(head.mesh.normals[v]);
    const double length = glm::length(normal);
    if (!(upper > 0.0) || !(length > 0.0) || !std::isfinite(length))
        return {};
    const FaceFrame& f = head.frame;
    const glm::dvec3 n = normal / length;
    const double nx = glm::dot(n, f.x_axis), ny = glm::dot(n, f.y_axis), nz = glm::dot(n, f.z_axis);
    double facing = 0.0; // 1 where none of the normal part goes
    if (nz >= facing_none) {
        facing = 1.0;
    } else if (nz > facing_full) {
        facing = 0.5 - 0.5 * std::cos(std::numbers::pi * (nz - facing_full) /
                                      (facing_none - facing_full));
    }
    const double strength = (1.0 - facing) * (upper / total);
    if (!(strength > 0.0))
        return {};
    // d·n = 0 for the new displacement (d − α (n_x, n_y), −α n_z / depth_cost) when
    // α = (d·n_xy) / K; axis and depth carry the square root of s / K so the stage needs one dot.
    const double k = std::sqrt(strength / (nx * nx + ny * ny + nz * nz / depth_cost));
    return {glm::vec2(static_cast<float>(k * nx), static_cast<float>(k * ny)),
            static_cast<float>(k * nz / depth_cost)};
}

} // namespace quadface
