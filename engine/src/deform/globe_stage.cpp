// The eyeballs as the FDT stage's eyeball constraint sees them (globe_stage.hpp).
#include "deform/globe_stage.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace quadface::deform_detail {

namespace {

// The sclera's radius (face units): the 90th percentile of the eyeball's vertex distances from
// its centre between 30 and 90 degrees from the face's forward axis, away from the cornea's bulge
// in front and the inner shells (MakeHuman's iris disc sits at 0.22 ES0 inside a 0.27 sclera).
// 0 when the eyeball has too few such vertices to say.
double sclera_radius(const HeadAsset& head, Part part, const glm::dvec3& centre) {
    std::vector<double> radii;
    const std::size_t n = std::min(head.mesh.vertex_count(), head.mesh.parts.size());
    for (std::size_t v = 0; v < n; ++v) {
        if (head.mesh.parts[v] != part)
            continue;
        const glm::dvec3 q = head.frame.to_face(glm::dvec3(head.mesh.positions[v])) - centre;
        const double r = glm::length(q);
        if (r > 0.0 && q.z >= 0.0 && q.z <= std::cos(std::numbers::pi / 6) * r)
            radii.push_back(r);
    }
    if (radii.size() < 8)
        return 0.0;
    const auto at = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() * 9 / 10);
    std::nth_element(radii.begin(), at, radii.end());
    return *at;
}

} // namespace

std::array<float, 8> eyeball_globes(const HeadAsset& head) {
    std::array<float, 8> out{};
    const Part parts[2] = {Part::EyeLeft, Part::EyeRight};
    for (std::size_t eye = 0; eye < 2; ++eye) {
        const glm::dvec3 c = head.frame.to_face(glm::dvec3(head.rigid.eye_centre[eye]));
        const double radius = sclera_radius(head, parts[eye], c);
        if (!(radius > 0.0) || !std::isfinite(radius) || !std::isfinite(glm::length(c)))
            continue;
        for (std::size_t i = 0; i < 3; ++i)
            out[4 * eye + i] = static_cast<float>(c[static_cast<glm::length_t>(i)]);
        out[4 * eye + 3] = static_cast<float>(radius);
    }
    return out;
}

} // namespace quadface::deform_detail
