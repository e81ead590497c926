#pragma once
// The FDT stage's eyeball constraint: lid skin is lifted in depth onto the eyeball instead of
// going into it. The CPU twin of deform.comp's globe_contact / globe_lift (the same float maths
// in the same order); host data in DeformMesh::globes (globe_stage.cpp).
//
// Why: the FDT's 2D maps move skin in x and y and keep its depth (DESIGN.md). Where the lids lie
// on the eyeball, above all at the outer corners, an inward or downward move at the same depth
// goes into the globe, which bulges forwards there. Sad moves MakeHuman's outer lid corners
// 0.05-0.09 ES0 inwards: 33 skin vertices per eye ended up to 0.2 ES0 inside the sclera and white
// eyeball showed through the lid above the corners (the default sheet, session 9); anger and
// smile at t = 1.25 pushed 153 and 128 vertices in. Lids slide over the globe (the old Greta
// engine moved them on the eyeball sphere, reference/mpeg4.md §5.2), so the stage keeps each
// skin vertex that starts outside an eyeball at least min(its neutral distance, radius +
// globe_gap) from the eyeball's centre, by moving it forwards only: x and y stay what the maps
// say, so FDT -> FAP values, the conformity check and the feature points are unchanged. A person
// (identity stage) keeps to the head's fitted eyeballs from its own neutral, as the person's mesh
// baked into a head of its own would (a person's eyes sit a few millimetres from them).
#include "quadface/deform.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace quadface::deform_detail {

/// DeformMesh::globes of `head`: per eye (left, right) the eyeball's centre in the face frame and
/// its sclera radius, face units; all zero for an eye without enough vertices to fit.
std::array<float, 8> eyeball_globes(const HeadAsset& head);

/// The clearance (ES0) a lifted vertex keeps from the sclera when it started farther out.
inline constexpr float globe_gap = 0.02f;

/// One vertex's eyeball: the centre (face units) and the squared distance it keeps from it;
/// keep2 = 0 when the constraint does not apply (not skin, behind the eye's centre, inside the
/// globe at neutral, or no usable eyeball).
struct GlobeContact {
    float cx = 0.0f, cy = 0.0f, cz = 0.0f, keep2 = 0.0f;
};

/// For the neutral vertex at face-frame (x0, y0, z0) of part `part`: the nearer eyeball of
/// `globes` (DeformMesh::globes) in x and y.
inline GlobeContact globe_contact(const float* globes, float x0, float y0, float z0,
                                  std::uint32_t part) {
    GlobeContact g;
    if (part != static_cast<std::uint32_t>(Part::Skin))
        return g;
    const float d0 = (x0 - globes[0]) * (x0 - globes[0]) + (y0 - globes[1]) * (y0 - globes[1]);
    const float d1 = (x0 - globes[4]) * (x0 - globes[4]) + (y0 - globes[5]) * (y0 - globes[5]);
    const float* e = d1 < d0 ? globes + 4 : globes;
    const float qx = x0 - e[0], qy = y0 - e[1], qz = z0 - e[2], radius = e[3];
    const float r2 = qx * qx + qy * qy + qz * qz;
    if (!(radius > 0.0f) || !(qz > 0.0f) || r2 < radius * radius)
        return g;
    const float keep = std::min(std::sqrt(r2), radius + globe_gap);
    g.cx = e[0];
    g.cy = e[1];
    g.cz = e[2];
    g.keep2 = keep * keep;
    return g;
}

/// The depth (face units, >= 0) to add to the deformed vertex at face-frame (x, y, z) so that it
/// keeps its distance from the eyeball; 0 where it already does.
inline float globe_lift(const GlobeContact& g, float x, float y, float z) {
    const float qx = x - g.cx, qy = y - g.cy;
    const float rho2 = qx * qx + qy * qy;
    if (!(rho2 < g.keep2))
        return 0.0f;
    return std::max(std::sqrt(g.keep2 - rho2) - (z - g.cz), 0.0f);
}

} // namespace quadface::deform_detail
