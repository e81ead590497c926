// The lid FAPs 19-22: each margin turns about the eyeball centre onto the other margin (see
// fap_fields.hpp). Lengths are in ES0, IRISD0 or distances between the head's own FDPs.
#include "head/fap_fields_impl.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

// Unfolds one lid FAP's weights (`w`, per vertex, a turn of w × lid_turn_unit at the closing
// value) where that turn alone folds skin. Beside the corners the margin's closing drop falls
// from nearly the eye's height to nothing over a few edges, and the canthus skin there is a fold
// of thin triangles in depth (MakeHuman's medial pocket, ICT's skin between the margins at the
// inner corner): a margin vertex sinking below its resting neighbour turned 3 (MakeHuman) and 8
// (ICT) triangles per eye over at every blink. So the closed lid is played here, and each folded
// triangle's `free` vertices (and each edge's near the stretch limits) move towards the
// triangle's (edge's) mean weight, round after round, until nothing folds: the steep step becomes
// a ramp. The opened lid (-1024) is scored too. MakeHuman's corners unfold in full; ICT's keep
// 1 folded triangle per eye and an edge crushed to 0.22. The margin over the middle of the eye is
// not free (it keeps its turn, so the lids still meet where they are measured), nor is skin on the
// other lid's side: a vertex carries one lid FAP (deform.hpp), so skin weighted by both lids
// takes one of them, and neighbours that took different ones folded the corner at any value.
void unfold_lid(const Helper& h, glm::dvec3 centre, bool upper, std::span<const std::uint8_t> free,
                std::vector<double>& w) {
    const auto& c = h.c;
    const auto& idx = c.head.mesh.indices;
    // Only skin triangles the turn can reach: a vertex with a weight, or one free to take one.
    std::vector<std::array<std::uint32_t, 3>> tris;
    std::vector<std::uint32_t> active;
    std::vector<std::uint8_t> seen(h.n(), 0);
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
        const std::array<std::uint32_t, 3> tri{idx[t], idx[t + 1], idx[t + 2]};
        bool skin = true, reached = false;
        for (std::uint32_t v : tri) {
            skin = skin && c.skin[v] != 0;
            reached = reached || w[v] > 0.0 || free[v] != 0;
        }
        if (skin && reached) {
            tris.push_back(tri);
            for (std::uint32_t v : tri) {
                if (seen[v] == 0) {
                    seen[v] = 1;
                    active.push_back(v);
                }
            }
        }
    }
    std::vector<glm::dvec3> rest(h.n());
    for (std::uint32_t v : active) {
        rest[v] = h.face(v) - centre;
    }
    auto normal = [](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& d) {
        return glm::cross(b - a, d - a);
    };
    std::vector<glm::dvec3> moved(h.n());
    // The lid played at sign × the closing value (+1 closed, -1 opened): each active vertex
    // turns about the eye's x axis by its weight.
    auto turn_active = [&](double sign) {
        for (std::uint32_t v : active) {
            const double a = sign * (upper ? 1.0 : -1.0) * w[v] * lid_turn_unit;
            const glm::dvec3& q = rest[v];
            moved[v] = glm::dvec3(q.x, q.y * std::cos(a) - q.z * std::sin(a),
                                  q.y * std::sin(a) + q.z * std::cos(a));
        }
    };
    std::vector<double> pull(h.n()), count(h.n());
    constexpr int max_rounds = 800;
    std::vector<double> best = w;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    double floor = 0.0, ceiling = 0.0;
    for (int round = 0; round < max_rounds; ++round) {
        turn_active(1.0);
        for (std::uint32_t v : active) {
            pull[v] = 0.0;
            count[v] = 0.0;
        }
        std::size_t folded = 0; // folded triangles and edges past the check's limits
        for (const auto& t : tris) {
            if (w[t[0]] <= 0.0 && w[t[1]] <= 0.0 && w[t[2]] <= 0.0) {
                continue;
            }
            const glm::dvec3 n0 = normal(rest[t[0]], rest[t[1]], rest[t[2]]);
            const glm::dvec3 n1 = normal(moved[t[0]], moved[t[1]], moved[t[2]]);
            if (glm::dot(n0, n1) > 0.0 || !(glm::dot(n0, n0) > 0.0)) {
                continue; // not folded, or degenerate at rest
            }
            ++folded;
            const double mean = (w[t[0]] + w[t[1]] + w[t[2]]) / 3.0;
            for (std::uint32_t v : t) {
                pull[v] += mean - w[v];
                count[v] += 1.0;
            }
        }
        // Squeezing a fold flat is no cure: an edge crushed or stretched past the check's limits
        // counts too, closed and opened (-1024) alike.
        double shortest = 1.0, longest = 1.0;
        for (double sign : {1.0, -1.0}) {
            if (sign < 0.0) {
                turn_active(-1.0); // the closed lid is in `moved` already
            }
            for (const auto& t : tris) {
                for (std::size_t e = 0; e < 3; ++e) {
                    const std::uint32_t a = t[e], b = t[(e + 1) % 3];
                    const double length = glm::distance(rest[a], rest[b]);
                    if ((w[a] <= 0.0 && w[b] <= 0.0) || !(length > 0.0)) {
                        continue; // unmoved, or a degenerate triangle's edge
                    }
                    const double ratio = glm::distance(moved[a], moved[b]) / length;
                    shortest = std::min(shortest, ratio);
                    longest = std::max(longest, ratio);
                    if (ratio < 0.3 || ratio > 2.5) {
                        ++folded;
                    }
                    // An edge near the limits, closed, is eased like a fold: both ends move
                    // towards its mean weight (one weight turns it rigidly).
                    if (sign > 0.0 && (ratio < 0.4 || ratio > 2.3)) {
                        const double mean = 0.5 * (w[a] + w[b]);
                        pull[a] += mean - w[a];
                        pull[b] += mean - w[b];
                        count[a] += 1.0;
                        count[b] += 1.0;
                    }
                }
            }
        }
        // Nor is a round that crushes or stretches the worst edge further than the start did.
        if (round == 0) {
            floor = std::min(0.3, shortest);
            ceiling = std::max(2.5, longest);
        }
        if (folded < fewest && shortest >= floor && longest <= ceiling) {
            fewest = folded;
            best = w;
        }
        if (folded == 0) {
            break;
        }
        // A turn with one weight over a triangle is rigid and folds nothing, so each folded
        // triangle's free vertices move a quarter of the way to its mean weight. Half way
        // overshot where neighbouring folds pull a vertex in opposite directions: the rounds
        // oscillated, and ICT's inner corner kept 1 folded triangle per eye and an edge crushed
        // to 0.22 at 19 = 1024 (a white fleck at the closed eye's inner corner).
        for (std::uint32_t v : active) {
            if (count[v] > 0.0 && free[v] != 0) {
                w[v] = std::max(0.0, w[v] + 0.25 * pull[v] / count[v]);
            }
        }
    }
    // Where the rounds do not unfold everything (ICT's inner corner, where the skin between the
    // margins is squeezed), the round with the fewest folds and edges past the limits is kept,
    // and only if no edge is worse than at the start.
    w.swap(best);
}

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
            // The lower lid fades over 3.0 x its fold distance: over 0.9 x a lower lid opened by
            // 512 (21 = -512) crushed the skin below it to 0.25 and folded 12 triangles on
            // MakeHuman, and closed by 512 stretched it 2.58x on ICT; over 1.8 x, opened by 1024
            // it folded 14 (MakeHuman) and 4 (ICT) triangles near 3.9/3.10, and the skin under a
            // lifted lid stayed where the FDT's lower lid maps lift it with the cheek (smile 0.5-1
            // point further off the FDT path). Since fall() is a ramp rather than a raised
            // cosine, over 2.5 x the lid opened by 1024 crushed an edge below it to 0.25 on
            // MakeHuman; over 3.0 x none is past the limit, and the agreement gains 0.1.
            const double fade = (m == 0 ? 1.4 : 3.0) * (m == 0 ? upper_fold : lower_fold);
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
            std::vector<double> w(h.n(), 0.0);
            for (std::size_t v = 0; v < h.n(); ++v) {
                if (f.nearest[v] == no_seed) {
                    continue;
                }
                const double share = smooth((other_d[v] - own_d[v]) / band);
                const double off = share * fall((f.d[v] - flat) / fade);
                w[v] = weight[f.nearest[v]] * off;
            }
            // The middle of the margin, where the lids must meet (the check measures the gap
            // over the middle 70 % of the eye's width), keeps its turn. The lower margin's ends
            // are free from 0.16 / 0.84 of the width: MakeHuman's lower lid has thin triangles
            // running along the margin there, and with its vertex at 0.15-0.16 held, 21/22 = 512
            // (and anger at t = 1) folded one per eye; freed to 0.2 / 0.8 the closed lower lid
            // stayed 0.11 IRISD0 open.
            const double held = m == 0 ? 0.15 : 0.16;
            std::vector<std::uint8_t> free(h.n(), 0);
            for (std::size_t v = 0; v < h.n(); ++v) {
                free[v] = f.nearest[v] != no_seed && other_d[v] > own_d[v] ? 1 : 0;
            }
            const double x0 = own.face.front().x, x1 = own.face.back().x;
            for (std::size_t k = 0; k < own.face.size(); ++k) {
                const double along = (own.face[k].x - x0) / (x1 - x0);
                if (along >= held && along <= 1.0 - held) {
                    free[own.line.vertices[k]] = 0;
                }
            }
            unfold_lid(h, centre, m == 0, free, w);
            for (std::size_t v = 0; v < h.n(); ++v) {
                acc.add(v, fap, w[v]);
            }
        }
    }
}

} // namespace quadface::head_detail::fap_fields_impl
