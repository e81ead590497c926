// The lid FAPs 19-22: each margin turns about the eyeball centre onto the other margin (see
// fap_fields.hpp). Lengths are in ES0, IRISD0 or distances between the head's own FDPs.
#include "head/fap_fields_impl.hpp"

#include <algorithm>
#include <cmath>

namespace quadface::head_detail::fap_fields_impl {

namespace {

// The other margin's height (face-frame y about the eye centre) at face-frame x, or nothing
// where x is outside its span.
bool height_at(const std::vector<glm::dvec3>& margin, double x, double& out) {
    for (std::size_t i = 0; i + 1 < margin.size(); ++i) {
        const double x0 = margin[i].x, x1 = margin[i + 1].x;
        if ((x - x0) * (x - x1) <= 0.0 && x0 != x1) {
            const double f = (x - x0) / (x1 - x0);
            out = margin[i].y + f * (margin[i + 1].y - margin[i].y);
            return true;
        }
    }
    return false;
}

// The turn (radians, + towards the other lid) that brings a margin point q (face frame, about the
// eye centre) to the height `target` on its own circle about the eye's x axis. The margins need
// not lie on one circle (ICT's upper margin sits on a wider one than its lower margin), so the
// turn is solved for the height the check and the eye see, not for the other margin's angle.
// `overlap` (model units) closes the lid that much past the other margin, so the two lids still
// meet where both turn part of the way (19 = 21 = 512) and each circle's arc bends the other way.
double turn_to_height(glm::dvec3 q, double target, bool upper, double overlap) {
    const double r = std::hypot(q.y, q.z);
    if (!(r > 0.0)) {
        return 0.0;
    }
    const double e = std::atan2(q.y, q.z);
    const double t = std::clamp((target + (upper ? -overlap : overlap)) / r, -1.0, 1.0);
    return upper ? e - std::asin(t) : std::asin(t) - e;
}

// How far past the other margin a lid closes, IRISD0.
constexpr double lid_overlap = 0.02;
// ES0: how far past the corners, off the split line, a lid's share of the canthus skin reaches 1.
// 0.1 closes the lids to -0.02 IRISD0 on both heads; 0.14 leaves them 0.09-0.17 apart.
constexpr double canthus_band = 0.1;

} // namespace

// Lids: the margins 3.7-3.1-3.11 / 3.7-3.3-3.11 (left) and 3.12-3.2-3.8 / 3.12-3.4-3.8 (right).
// Each margin vertex's weight is the turn about the eyeball centre that brings it to the other
// margin's height at its x (turn_to_height), over lid_turn_unit, so a closing value turns every
// column of the lid onto the other lid; the tarsal skin behind the margin turns with it, then
// the weight fades.
void lids(const Helper& h, const FeatureSides& sides, Accumulator& acc,
          std::array<std::vector<double>, 2>& lower_lid_field) {
    const auto& c = h.c;
    for (int eye = 0; eye < 2; ++eye) {
        const bool left = eye == 0;
        const glm::dvec3 centre = c.head.frame.to_face(glm::dvec3(c.head.rigid.eye_centre[eye]));
        struct Margin {
            Line line;
            std::vector<glm::dvec3> face; ///< line vertices relative to the eye centre
        };
        std::array<Margin, 2> margin; // [0] upper, [1] lower
        const auto allowed = lid_allowed(c, sides, eye);
        for (int m = 0; m < 2; ++m) {
            margin[m].line = h.trace(lid_knots(eye, m), allowed[m]);
            for (auto v : margin[m].line.vertices) {
                margin[m].face.push_back(h.face(v) - centre);
            }
        }
        const std::vector<std::uint8_t> skin(c.skin.begin(), c.skin.end());
        const std::array<std::vector<double>, 2> margin_d{
            line_field(h, margin[0].line, skin, 0.5 * c.es0).d,
            line_field(h, margin[1].line, skin, 0.5 * c.es0).d};
        const double upper_fold =
            h.fdp_distance(left ? id(3, 1) : id(3, 2), left ? id(3, 13) : id(3, 14));
        const double lower_fold =
            h.fdp_distance(left ? id(3, 3) : id(3, 4), left ? id(3, 9) : id(3, 10));
        for (int m = 0; m < 2; ++m) {
            const Margin& own = margin[m];
            const Margin& other = margin[1 - m];
            std::vector<double> weight(own.face.size(), 0.0);
            const double overlap = lid_overlap * c.head.fapu.irisd0 / c.head.frame.scale;
            for (std::size_t k = 0; k < own.face.size(); ++k) {
                double y = 0.0;
                if (height_at(other.face, own.face[k].x, y)) {
                    const double turn = turn_to_height(own.face[k], y, m == 0, overlap);
                    weight[k] = std::clamp(turn / lid_turn_unit, 0.0, 1.0);
                }
            }
            // The tarsal skin turns fully over `flat`, then fades over `fade` up to the fold
            // (3.13/3.14 above the upper margin, 3.9/3.10 below the lower one). A closed upper
            // lid turns its margin by about 90°, so the fade bends the skin between the turning
            // lid and the resting fold: over 1.0 × the fold distance it stretched an edge there to
            // 2.55 (MakeHuman) and 2.77 (ICT) × its length at 19 = 1024, past the 2.5 limit;
            // over 1.4 × the same blink stretches it at most 2.19 / 2.30 (xface_blink.fap) and
            // the lids still meet.
            const double flat = (m == 0 ? 0.45 : 0.3) * (m == 0 ? upper_fold : lower_fold);
            // The lower lid fades over 1.8 x its fold distance: over 0.9 x a lower lid opened by
            // 512 (21 = -512) crushed the skin below it to 0.25 and folded 12 triangles on
            // MakeHuman, and closed by 512 stretched it 2.58x on ICT.
            const double fade = (m == 0 ? 1.4 : 1.8) * (m == 0 ? upper_fold : lower_fold);
            const LineField f = line_field(h, own.line, allowed[m], flat + fade);
            const int fap = m == 0 ? (left ? 19 : 20) : (left ? 21 : 22);
            if (m == 1) {
                // How far from the lower margin, for the cheek FAPs (their own, wider reach).
                lower_lid_field[eye] =
                    line_field(h, own.line, allowed[m], cheek_lid_fade * c.es0).d;
            }
            // Which lid a vertex belongs to is decided by the nearer margin, not the nearer lid
            // FDPs: towards the corners a margin runs nearer to the other lid's FDPs (3.3/3.9
            // lie below the middle), which halved the turn of ICT's outer upper margin and left
            // a quarter IRISD0 open at the closing value.
            const auto& own_d = margin_d[m];
            const auto& other_d = margin_d[1 - m];
            // Past the corners the lids' skin is one sheet and the two lids turn it in opposite
            // directions, so the share of each falls to 0 on the line where both margins are
            // equally far and rises to 1 over canthus_band: a share of one half there (as before)
            // turned both halves of the sheet past each other and folded the canthus at every
            // blink (MakeHuman 34, ICT 70 triangles at 19 = 20 = 1024).
            const double band = canthus_band * c.es0;
            for (std::size_t v = 0; v < h.n(); ++v) {
                if (f.nearest[v] == no_seed) {
                    continue;
                }
                const double share = smooth((other_d[v] - own_d[v]) / band);
                const double off = share * fall((f.d[v] - flat) / fade);
                acc.add(v, fap, weight[f.nearest[v]] * off);
            }
        }
    }
}

} // namespace quadface::head_detail::fap_fields_impl
