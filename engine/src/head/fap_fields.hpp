#pragma once
// FAP influence fields along feature lines (DESIGN.md "FAP-driven deformation"; issue 14 items
// 1-3). Internal to engine/src/head: derive.cpp calls it at import.
//
// A feature line is the shortest skin path through the FDPs of a brow, a lip contour or a lid
// margin. A vertex near the line takes, per FAP, the FAP's profile along the line at the arc
// length of its nearest line vertex (a smooth partition of unity between adjacent FDPs, so equal
// values on all FDPs of a line move the line as one), times a falloff away from the line.
// The lips are two lines per lip (inner and outer contour) blended across the red of the lip, so
// the inner and outer FAPs of one lip agree; the lids carry an angle about the eyeball centre
// (weights proportional to the neutral gap, so lids meet everywhere at the closing value).
#include "quadface/head.hpp"

#include "head/geodesic.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace quadface::head_detail {

/// Which side of the mouth and eye openings each skin vertex lies on, from geodesic distances
/// over the skin (the openings separate the sides; they meet only at the corners).
struct FeatureSides {
    std::vector<double> upper_lip; ///< geodesic distance to the upper lip's FDPs (model units)
    std::vector<double> lower_lip; ///< to the lower lip's FDPs
    /// Per eye ([0] left, [1] right): distance to the upper and lower lid's FDPs.
    std::vector<double> upper_lid[2], lower_lid[2];
    bool is_upper_lip(std::size_t v) const { return upper_lip[v] < lower_lip[v]; }
    bool is_lower_lip(std::size_t v) const { return lower_lip[v] < upper_lip[v]; }
};

struct FieldContext {
    const HeadAsset& head;
    const EdgeGraph& graph;
    std::span<const std::uint8_t> skin;
    double es0;
    std::string source;
};

FeatureSides feature_sides(const FieldContext& c);

/// The splits as HeadAsset::feature_side bits (FeatureSide), for skin vertices.
std::vector<std::uint8_t> side_bits(const FeatureSides& sides, std::span<const std::uint8_t> skin);

/// The skin path through `knots` (shortest paths between consecutive knots over `allowed`).
std::vector<std::uint32_t> feature_line(const FieldContext& c, std::span<const FdpId> knots,
                                        std::vector<std::uint8_t> allowed);

/// The lid margins of one eye (0 left, 1 right): [0] upper (outer corner, 3.1/3.2, inner
/// corner), [1] lower (through 3.3/3.4), each on its own side of the eye opening.
std::array<std::vector<std::uint32_t>, 2> lid_margins(const FieldContext& c,
                                                      const FeatureSides& sides, int eye);
/// The brow line of one side (0 left: 4.1-4.3-4.5, 1 right: 4.2-4.4-4.6).
std::vector<std::uint32_t> brow_line(const FieldContext& c, const FeatureSides& sides, int side);

/// The per-vertex FAP influences of every feature-line and local FAP. Lid FAPs 19-22 come last
/// in a vertex's slots (the deformer turns them into a rotation, deform.hpp); their weight is
/// the vertex's closing angle / (π/2). `face_mask` is 1 on the face, fading to 0 outside.
std::vector<FapInfluences> fap_field_influences(const FieldContext& c, const FeatureSides& sides,
                                                std::span<const float> face_mask);

} // namespace quadface::head_detail
