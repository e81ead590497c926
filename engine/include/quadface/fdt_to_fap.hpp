#pragma once
// FDT -> FAP values (paper §VI) and conformity with the FACS AU rules (paper §V, Fig. 3).
#include "quadface/fdt.hpp"
#include "quadface/mpeg4.hpp"

#include <string>
#include <vector>

namespace quadface {

/// Neutral feature points of one head, in the face frame (xy used by FDTs), with its FAPUs.
struct NeutralFace {
    FdpPositions face_points; ///< FDP -> position in the face frame (unit ES0)
    Fapu fapu;                ///< in face-frame units (so es0 == 1)
};

/// Which region's map moves each FDP (paper Fig. 4; one owner per point).
Region owner_region(FdpId fdp);

/// Applies an FDT to the neutral FDPs (x,y mapped, z kept): the transformed points P'.
FdpPositions apply_fdt(const Fdt& fdt, const NeutralFace& neutral);

enum class FapMapping {
    Standard,   ///< displacement along the FAP direction / FAPU (default)
    LinearRange ///< the paper's getFAPValueY linear mapping onto the model's FAP range
};

/// FAP values of an (interpolated / blended) FDT on a neutral face. Sets the mask for every FAP
/// whose feature point is known and moved by the FDT path (translations; not angles).
FapFrame fdt_to_fap(const Fdt& fdt, const NeutralFace& neutral,
                    FapMapping mapping = FapMapping::Standard);

} // namespace quadface
