// The C++ side of the generated quadface/gpu_layout.h (cmake/GpuLayout.cmake): the enums and
// sizes the shaders hard-code through it must match the engine's, or the build fails.
#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/gpu_layout.h"
#include "quadface/head.hpp"
#include "quadface/mpeg4.hpp"

namespace quadface {

constexpr unsigned part_id(Part p) {
    return static_cast<unsigned>(p);
}
static_assert(part_id(Part::Skin) == QF_PART_SKIN);
static_assert(part_id(Part::EyeLeft) == QF_PART_EYE_LEFT);
static_assert(part_id(Part::EyeRight) == QF_PART_EYE_RIGHT);
static_assert(part_id(Part::Teeth) == QF_PART_TEETH);
static_assert(part_id(Part::TeethLower) == QF_PART_TEETH_LOWER);
static_assert(part_id(Part::Tongue) == QF_PART_TONGUE);
static_assert(part_id(Part::MouthSocket) == QF_PART_MOUTH_SOCKET);
static_assert(part_id(Part::Eyelashes) == QF_PART_EYELASHES);
static_assert(part_id(Part::Hidden) == QF_PART_HIDDEN);
static_assert(part_count == QF_PART_HIDDEN + 1, "a new part needs its id in cmake/GpuLayout.cmake");
static_assert(region_count == QF_REGION_COUNT);
static_assert(fap_count == QF_FAP_COUNT);
// The blocks follow each other: 3 texels per region, one per FAP, 4 rigid 3x4 matrices.
static_assert(QF_PARAM_FAP_TEXEL == QF_PARAM_FDT_TEXEL + 3 * QF_REGION_COUNT);
static_assert(QF_PARAM_RIGID_TEXEL == QF_PARAM_FAP_TEXEL + QF_FAP_COUNT);
static_assert(QF_PARAM_IDENTITY_TEXEL == QF_PARAM_RIGID_TEXEL + 12);
// Issue 19: the identity coefficients last, 4 per texel; the basis' texels come in fours.
static_assert(QF_IDENTITY_SLOTS % 4 == 0);
static_assert(QF_HEAD_PARAM_TEXELS == QF_PARAM_IDENTITY_TEXEL + QF_IDENTITY_SLOTS / 4);

} // namespace quadface
