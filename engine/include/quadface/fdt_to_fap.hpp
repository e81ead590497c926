#pragma once
// FDT -> FAP values (paper §VI). The conformity check with the AU rules of Fig. 3 (§V) is in
// quadface/conformity.hpp.
#include "quadface/fdt.hpp"
#include "quadface/mpeg4.hpp"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// The paper's linear mapping (§VI, getFAPValueY) for one FAP: the displacement range
/// [y_min, y_max] of its feature point along the FAP direction (face units) is mapped linearly
/// onto the model's FAP range [fap_min, fap_max].
struct LinearRange {
    double y_min = 0, y_max = 0;
    double fap_min = 0, fap_max = 0;
};
/// One LinearRange per FAP (index = FAP number - 1); built by calibrate_linear_ranges().
using LinearRanges = std::array<LinearRange, fap_count>;

/// Neutral feature points of one head, in the face frame (xy used by FDTs), with its FAPUs.
struct NeutralFace {
    FdpPositions face_points; ///< FDP -> position in the face frame (unit ES0)
    Fapu fapu;                ///< in face-frame units (so es0 == 1)
    /// Needed only by FapMapping::LinearRange (calibrate_linear_ranges); empty otherwise.
    std::optional<LinearRanges> linear_ranges;
    /// Per FDP, the soft region weights of the head's mesh vertex under it. When a point has
    /// them, apply_fdt moves it by Σ w_r · map_r, exactly as the mesh deformer moves that vertex;
    /// points without them use their owner region (Fig. 4). A head fills them
    /// (make_neutral_face(HeadAsset)); FDP files alone cannot.
    std::map<FdpId, std::array<double, region_count>> region_weights;
    /// Issue 15: per FDP with region weights, the mesh vertex's FDT slide axis
    /// (quadface/fdt_slide.hpp), applied as the mesh deformer applies it; absent = none.
    std::map<FdpId, glm::dvec2> slide_axes;
};

/// From model-space FDPs, the head's face frame and its FAPUs (model units): positions move into
/// the face frame and the FAPUs are divided by frame.scale. Non-finite points are Error(Input).
NeutralFace make_neutral_face(const FdpPositions& model_points, const FaceFrame& frame,
                              const Fapu& model_fapu);
/// The same with the frame and FAPUs measured on the points themselves (`source` names them).
NeutralFace make_neutral_face(const FdpPositions& model_points, std::string_view source);

/// Which region's map moves each FDP (paper Fig. 4; one owner per point). Throws Error(Usage)
/// for points that no FDT region moves (see find_owner_region).
Region owner_region(FdpId fdp);
/// nullopt for the points outside every skin region: pupils 3.5/3.6 (the eyeballs rotate), the
/// tongue (6.x), teeth (9.8-9.11), 7.1, the ears (10.x), 11.1 (on the midline border of the two
/// forehead regions) and the skull (11.4-11.6). FDTs leave them where they are.
std::optional<Region> find_owner_region(FdpId fdp);

/// Applies an FDT to the neutral FDPs (x,y mapped, z kept): the transformed points P'.
FdpPositions apply_fdt(const Fdt& fdt, const NeutralFace& neutral);

enum class FapMapping {
    Standard,   ///< displacement along the FAP direction / FAPU (default)
    LinearRange ///< the paper's getFAPValueY linear mapping onto the model's FAP range
};

/// FAP values of an (interpolated / blended) FDT on a neutral face. Sets the mask for every FAP
/// whose feature point is known and moved by the FDT path (translations; not angles).
/// Which FAPs that is: a translation FAP (non-zero direction) with an xy component (the FDT maps
/// x and y only, so 14, 16, 17, 27, 28, 45 are never set), whose feature point is in `neutral` and
/// has an owner region. Unidirectional FAPs (3, 41, 42) are clamped at 0.
/// Standard: value = (P' - P) . direction / FAPU(unit) (mpeg4.md §3, inverted).
/// The lower lip's vertical FAPs (5, 10, 11, 52, 57, 58) and depress_chin (18) are measured
/// against the jaw: the chin's drop that FAP 3 carries is added back (players move the lower lip
/// with the jaw and add these FAPs on top; issue 14).
/// LinearRange: get_fap_value_y() of the same displacement with neutral.linear_ranges, which must
/// be set (Error(Usage) otherwise).
FapFrame fdt_to_fap(const Fdt& fdt, const NeutralFace& neutral,
                    FapMapping mapping = FapMapping::Standard);

/// The paper's getFAPValueY (§VI): ratio = (p - y_min) / (y_max - y_min);
/// value = ratio * (fap_max - fap_min) + fap_min. Error(Usage) when y_max <= y_min or any input
/// is not finite. (The paper's pseudo-code types are Integer; here they are real numbers, and the
/// caller rounds when it writes a .fap file.)
double get_fap_value_y(double p, const LinearRange& range);

/// How Ymin/Ymax are defined for the paper's mapping (the paper only says "the minimum and maximum
/// displacement of the transformed facial points"): over the given expressions at full intensity
/// (t = 1), find per FAP the scale s = max_k d_k / fap_end, where d_k is the displacement of its
/// feature point along the FAP direction under expression k and fap_end is fap_max for d_k > 0 and
/// fap_min for d_k < 0 (fap_min/max = the model's FAP range, FapInfo::range_min/max: Greta's
/// editor ranges). Then y_min = s * fap_min and y_max = s * fap_max. So the neutral face maps to
/// FAP 0, the most extreme expression of the set reaches exactly the end of the model's range on
/// that FAP, and every FAP keeps the sign convention of the standard. FAPs that no expression
/// moves (s = 0), or that have an empty model range, get y_min = y_max = 0 and are then left out of
/// the mask by fdt_to_fap (a non-zero displacement there is Error(Usage): recalibrate with a set
/// that contains the expression).
LinearRanges calibrate_linear_ranges(std::span<const Fdt> expressions, const NeutralFace& neutral);

} // namespace quadface
