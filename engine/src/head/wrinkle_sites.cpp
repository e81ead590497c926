#include "head/wrinkle_sites.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace quadface {
namespace {

constexpr double full_turn = 2.0 * std::numbers::pi;

double site_ramp(double lo, double hi, double x) {
    const double t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}
// 1 inside [lo, hi], falling to 0 over `soft` either side of each end.
double soft_box(double x, double lo, double hi, double soft) {
    return site_ramp(lo - soft, lo + soft, x) * (1.0 - site_ramp(hi - soft, hi + soft, x));
}

// The face-frame FDP positions the sites are placed from (ES0 units, x to the face's left).
struct Landmarks {
    glm::dvec3 inner_brow[2], brow_top[2], outer_brow[2], outer_eye[2], nostril[2], mouth[2];
    glm::dvec3 nose_root, nose_tip, hairline;
};

// nullopt when the head lacks one of the points (a bare test mesh): it then has no sites.
std::optional<Landmarks> landmarks_of(const HeadAsset& head) {
    bool missing = false;
    auto face = [&](int group, int index) {
        const auto it = head.fdp_positions.find(
            FdpId{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)});
        if (it == head.fdp_positions.end()) {
            missing = true;
            return glm::dvec3(0.0);
        }
        return head.frame.to_face(it->second);
    };
    Landmarks l;
    // [0] the face's left (odd FDPs, +x), [1] its right.
    l.inner_brow[0] = face(4, 1);
    l.inner_brow[1] = face(4, 2);
    l.brow_top[0] = face(4, 3);
    l.brow_top[1] = face(4, 4);
    l.outer_brow[0] = face(4, 5);
    l.outer_brow[1] = face(4, 6);
    l.outer_eye[0] = face(3, 7);
    l.outer_eye[1] = face(3, 12);
    l.nostril[0] = face(9, 1);
    l.nostril[1] = face(9, 2);
    l.mouth[0] = face(8, 3);
    l.mouth[1] = face(8, 4);
    l.nose_root = 0.5 * (face(9, 6) + face(9, 7)); // upper edge of the nose bone
    l.nose_tip = face(9, 3);
    l.hairline = face(11, 1);
    if (missing)
        return std::nullopt;
    return l;
}

struct SiteShape {
    double wavelength = 0.0; // ES0
    double phase = 0.0;      // 0: a furrow where s = 0; π: a ridge there, furrows either side
    double slope = 0.0;
    double darkening = 0.0;
    bool gated = true; // folds only when squeezed across its furrows
};

// Spacing of the lines, in ES0 (adult ES0 ≈ 6.3 cm): glabellar furrows ~1.2-1.5 cm apart either
// side of the midline, forehead lines ~1-1.5 cm apart, nose and crow's-feet lines ~0.5-0.6 cm, and
// the nasolabial fold a single groove (its wavelength spans the whole band, so one floor shows).
SiteShape shape_of(WrinkleSite s, const Landmarks& l) {
    switch (s) {
    case WrinkleSite::Glabella: {
        const double inner = 0.5 * (l.inner_brow[0].x - l.inner_brow[1].x);
        return {1.1 * inner, std::numbers::pi, 0.9, 0.22};
    }
    case WrinkleSite::Forehead:
        return {0.20, 0.0, 0.55, 0.14};
    case WrinkleSite::Nose:
        return {0.09, 0.0, 0.55, 0.16};
    // The groove and the crow's feet deepen under a squeeze from any side: the cheek pushed up
    // (AU 6, 12) or drawn up with the lip (AU 10) folds them alike.
    case WrinkleSite::Nasolabial:
        return {0.60, 0.0, 1.0, 0.32, false};
    case WrinkleSite::EyeCorner:
        return {0.10, 0.0, 0.5, 0.08, false};
    }
    return {};
}

struct SiteHit {
    double mask = 0.0;
    double s = 0.0;         // the furrow coordinate (ES0): furrows are its level lines
    glm::dvec2 across{0.0}; // its direction of increase in the face plane (unit), the squeeze
                            // direction that folds the site
};

// The mask of site `kind` at face-frame point f, and its furrow coordinate there.
SiteHit site_at(WrinkleSite kind, const Landmarks& l, glm::dvec3 f) {
    const double brow_y = 0.5 * (l.brow_top[0].y + l.brow_top[1].y);
    const double inner_x = 0.5 * (l.inner_brow[0].x - l.inner_brow[1].x);
    const double outer_x = 0.5 * (l.outer_brow[0].x - l.outer_brow[1].x);
    const int side = f.x >= 0.0 ? 0 : 1;
    const double mirror = side == 0 ? 1.0 : -1.0;
    switch (kind) {
    case WrinkleSite::Glabella:
        // Between the brow heads, from the nose root to a little above the brows: vertical
        // furrows, squeezed across.
        return {soft_box(f.x, -0.8 * inner_x, 0.8 * inner_x, 0.25 * inner_x) *
                    soft_box(f.y, l.nose_root.y + 0.06, brow_y + 0.2, 0.07),
                f.x,
                {1.0, 0.0}};
    case WrinkleSite::Forehead:
        // Above the brows to below the hairline, as wide as the brows: horizontal lines,
        // squeezed up and down.
        return {soft_box(f.x, -outer_x, outer_x, 0.15) *
                    soft_box(f.y, brow_y + 0.25, l.hairline.y - 0.15, 0.1),
                f.y - (brow_y + 0.2),
                {0.0, 1.0}};
    case WrinkleSite::Nose: {
        // The bridge and the upper sides, from the nose root half-way to the tip: transverse
        // lines.
        const double low = 0.5 * (l.nose_root.y + l.nose_tip.y);
        const double half = 0.9 * std::abs(l.nostril[0].x - l.nostril[1].x) * 0.5;
        return {soft_box(f.x, -half, half, 0.06) * soft_box(f.y, low, l.nose_root.y + 0.02, 0.06),
                f.y - l.nose_root.y,
                {0.0, 1.0}};
    }
    case WrinkleSite::Nasolabial: {
        // One groove along the line from just outside the nose wing to just outside the mouth
        // corner, folding when the cheek is pushed against it.
        const glm::dvec2 a(l.nostril[side].x + mirror * 0.07, l.nostril[side].y + 0.03);
        const glm::dvec2 b(l.mouth[side].x + mirror * 0.08, l.mouth[side].y - 0.02);
        const glm::dvec2 p(f.x, f.y);
        const glm::dvec2 ab = b - a;
        const double t = glm::dot(p - a, ab) / glm::dot(ab, ab);
        const glm::dvec2 across = glm::normalize(glm::dvec2(-ab.y, ab.x));
        const double dist = glm::dot(p - a, across);
        return {(1.0 - site_ramp(0.03, 0.11, std::abs(dist))) * soft_box(t, 0.05, 0.95, 0.1), dist,
                across};
    }
    case WrinkleSite::EyeCorner: {
        // Lateral to the outer eye corner: lines fanning out from it, their coordinate the
        // angle about the corner (as arc length at 0.15 ES0), squeezed around it.
        const glm::dvec2 c(l.outer_eye[side].x, l.outer_eye[side].y);
        const glm::dvec2 r(f.x - c.x, f.y - c.y);
        const double out = mirror * r.x;
        const double len = glm::length(r);
        if (!(len > 1e-9))
            return {};
        const glm::dvec2 around = mirror * glm::dvec2(-r.y, r.x) / len;
        return {site_ramp(0.02, 0.07, out) * (1.0 - site_ramp(0.18, 0.3, len)),
                0.15 * std::atan2(r.y, out), around};
    }
    }
    return {};
}

constexpr WrinkleSite all_sites[wrinkle_site_count] = {WrinkleSite::Glabella, WrinkleSite::Forehead,
                                                       WrinkleSite::Nose, WrinkleSite::Nasolabial,
                                                       WrinkleSite::EyeCorner};

// Per vertex: the strongest site and its mask less the runner-up's, so that neighbouring sites
// (whose coordinates and spacings differ) fade out before they meet instead of blending.
struct Winner {
    int site = -1;
    double mask = 0.0;
    SiteHit hit;
};

Winner winner_at(const HeadAsset& head, const Landmarks& l, std::size_t v) {
    Winner w;
    if (!head.mesh.parts.empty() && head.mesh.parts[v] != Part::Skin)
        return w;
    if (v >= head.regions.size())
        return w;
    double face = 0.0; // 1 on the face proper, fading over its fringe (region weights)
    for (float x : head.regions[v].weight)
        face += x;
    const glm::dvec3 f = head.frame.to_face(glm::dvec3(head.mesh.positions[v]));
    // The front of the face only: the boxes are in x and y, the back of the head is not.
    face *= site_ramp(l.outer_eye[0].z - 0.45, l.outer_eye[0].z - 0.3, f.z);
    if (!(face > 0.0))
        return w;
    double best = 0.0, second = 0.0;
    for (std::size_t i = 0; i < wrinkle_site_count; ++i) {
        const SiteHit hit = site_at(all_sites[i], l, f);
        if (hit.mask > best) {
            second = best;
            best = hit.mask;
            w.site = static_cast<int>(i);
            w.hit = hit;
        } else if (hit.mask > second) {
            second = hit.mask;
        }
    }
    w.mask = std::clamp((best - second) * face, 0.0, 1.0);
    if (!(w.mask > 0.0))
        w.site = -1;
    return w;
}

} // namespace

std::vector<float> wrinkle_sites(const HeadAsset& head) {
    const std::size_t n = head.mesh.vertex_count();
    std::vector<float> out(n * wrinkle_site_floats, 0.0f);
    const auto found = landmarks_of(head);
    if (!found)
        return out;
    const Landmarks& l = *found;
    for (std::size_t v = 0; v < n; ++v) {
        const Winner w = winner_at(head, l, v);
        if (w.site < 0)
            continue;
        const SiteShape shape = shape_of(all_sites[static_cast<std::size_t>(w.site)], l);
        const glm::dvec3 across =
            head.frame.direction_to_model(glm::dvec3(w.hit.across.x, w.hit.across.y, 0.0));
        float* o = &out[v * wrinkle_site_floats];
        o[0] = static_cast<float>(across.x);
        o[1] = static_cast<float>(across.y);
        o[2] = static_cast<float>(across.z);
        o[3] = static_cast<float>(w.hit.s);
        o[4] = static_cast<float>(full_turn / shape.wavelength);
        o[5] = static_cast<float>(shape.phase);
        o[6] = static_cast<float>(shape.slope);
        o[7] = static_cast<float>(shape.darkening);
        o[8] = static_cast<float>(w.mask);
        o[9] = shape.gated ? 1.0f : 0.0f;
    }
    return out;
}

std::vector<int> wrinkle_site_of(const HeadAsset& head) {
    std::vector<int> out(head.mesh.vertex_count(), -1);
    const auto found = landmarks_of(head);
    for (std::size_t v = 0; found && v < out.size(); ++v)
        out[v] = winner_at(head, *found, v).site;
    return out;
}

} // namespace quadface
