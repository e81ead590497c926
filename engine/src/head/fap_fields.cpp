// FAP influence fields along feature lines: see fap_fields.hpp. Lengths in the constants below
// are in ES0 (pupil distance) or in distances between FDPs of the head itself, so they suit any
// head size.
#include "head/fap_fields.hpp"
#include "head/fap_fields_impl.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace quadface::head_detail {

namespace fap_fields_impl {

// 1 at t <= 0, 0 at t >= 1, a C1 ramp between: quadratic ends, linear middle.
double fall(double t) {
    if (t <= 0.0) {
        return 1.0;
    }
    if (t >= 1.0) {
        return 0.0;
    }
    // A C1 ramp whose slope rises linearly over the first quarter, holds, and falls over the
    // last: its steepest slope is 4/3 over the fade's length, against pi/2 for a raised cosine,
    // and a field that moves a vertex m over a fade r crushes or stretches its steepest edge by
    // that slope times m / r.
    constexpr double a = 0.25, v = 1.0 / (1.0 - a);
    if (t < a) {
        return 1.0 - v * t * t / (2.0 * a);
    }
    if (t > 1.0 - a) {
        return v * (1.0 - t) * (1.0 - t) / (2.0 * a);
    }
    return 1.0 - v * (0.5 * a + (t - a));
}
double smooth(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Face's left (+x) share: 0 right of the midline band, 1 left of it (as derive.cpp's regions).
constexpr double midline_half_width = 0.08;
double left_share(double x) { return 1.0 - fall((x + midline_half_width) / (2 * midline_half_width)); }

FdpId id(int g, int i) { return FdpId{static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(i)}; }

// A FAP's profile along a line: `coef` per knot, blended with a C1 smoothstep between adjacent
// knots, so coefficients that are all 1 give exactly 1 everywhere (partition of unity).
double profile(const Line& line, std::span<const double> coef, double s) {
    const auto& k = line.knot_arc;
    if (s <= k.front()) {
        return coef.front();
    }
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
        if (s <= k[i + 1]) {
            const double span = k[i + 1] - k[i];
            const double h = span > 0.0 ? smooth((s - k[i]) / span) : 1.0;
            return coef[i] * (1.0 - h) + coef[i + 1] * h;
        }
    }
    return coef.back();
}

// The same over a coordinate (face-frame x) instead of arc length: `at` holds each knot's
// coordinate, in order along the line (rising or falling). The lips blend half linearly, half by
// the smoothstep: a smoothstep is flat at every knot, so a lip whose FAPs rise towards the
// corners (smile: 4 = -363, 8 = -418, 12 = 612) rose in steps, a wavy upper lip; the mix keeps
// half the slope at the knots and a partition of unity (single-FAP sweep 160 -> 156 failing
// cases, speech frames 19 -> 18).
double profile_at(std::span<const double> at, std::span<const double> coef, double x) {
    const double dir = at.back() >= at.front() ? 1.0 : -1.0;
    if (dir * (x - at.front()) <= 0.0) {
        return coef.front();
    }
    for (std::size_t i = 0; i + 1 < at.size(); ++i) {
        if (dir * (x - at[i + 1]) <= 0.0) {
            const double span = at[i + 1] - at[i];
            const double t = span != 0.0 ? std::clamp((x - at[i]) / span, 0.0, 1.0) : 1.0;
            const double h = 0.5 * t + 0.5 * smooth(t);
            return coef[i] * (1.0 - h) + coef[i + 1] * h;
        }
    }
    return coef.back();
}

LineField line_field(const Helper& h, const Line& line, std::span<const std::uint8_t> allowed,
                     double reach) {
    auto f = geodesic_field(h.c.graph, line.vertices, allowed, reach);
    return {std::move(f.distance), std::move(f.nearest)};
}

struct LineFap {
    int fap;
    std::vector<double> coef; ///< per knot
};

std::vector<std::uint8_t> side_mask(const FieldContext& c, const std::vector<double>& own,
                                    const std::vector<double>& other, double tolerance) {
    std::vector<std::uint8_t> m(c.skin.begin(), c.skin.end());
    for (std::size_t v = 0; v < m.size(); ++v) {
        if (own[v] == unreachable || own[v] > other[v] + tolerance) {
            m[v] = 0;
        }
    }
    return m;
}

std::vector<std::uint8_t> strict_side(const FieldContext& c, const std::vector<double>& own,
                                      const std::vector<double>& other) {
    return side_mask(c, own, other, 0.0);
}

// Never the lower lid, the cheek below it or the lips.
std::vector<std::uint8_t> brow_allowed(const FieldContext& c, const FeatureSides& sides, int side) {
    std::vector<std::uint8_t> allowed(c.skin.begin(), c.skin.end());
    for (std::size_t v = 0; v < allowed.size(); ++v) {
        // The lower lid's side only near the eye (3.3/3.9): beyond, at the temple below the
        // brow's outer end, a hard edge of the field tore the skin when the brows rose (2.55x
        // on MakeHuman, 3.66x on ICT for surprise).
        if ((sides.lower_lid[side][v] < sides.upper_lid[side][v] &&
             sides.lower_lid[side][v] < 0.35 * c.es0) ||
            sides.upper_lip[v] < 0.6 * c.es0 || sides.lower_lip[v] < 0.6 * c.es0) {
            allowed[v] = 0;
        }
    }
    return allowed;
}

std::array<FdpId, 3> brow_knots(int side) {
    return side == 0 ? std::array{id(4, 1), id(4, 3), id(4, 5)}
                     : std::array{id(4, 2), id(4, 4), id(4, 6)};
}

std::array<FdpId, 3> lid_knots(int eye, int m) {
    const bool left = eye == 0;
    const FdpId mid = m == 0 ? (left ? id(3, 1) : id(3, 2)) : (left ? id(3, 3) : id(3, 4));
    return {left ? id(3, 7) : id(3, 12), mid, left ? id(3, 11) : id(3, 8)};
}

std::array<std::vector<std::uint8_t>, 2> lid_allowed(const FieldContext& c,
                                                     const FeatureSides& sides, int eye) {
    const double tolerance = 0.3 * c.es0;
    return {side_mask(c, sides.upper_lid[eye], sides.lower_lid[eye], tolerance),
            side_mask(c, sides.lower_lid[eye], sides.upper_lid[eye], tolerance)};
}

// Brows: one line per brow through 4.1-4.3-4.5 (left) and 4.2-4.4-4.6 (right). The forehead
// follows a raised brow further than the lid below it.
void brows(const Helper& h, const FeatureSides& sides, Accumulator& acc) {
    const auto& c = h.c;
    for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const std::array<FdpId, 3> knots = brow_knots(side);
        // The squeezes (37/38, at the inner brow) move the whole brow sideways: the corrugator
        // pulls the brow towards the midline as one, as the FDT path's brow maps do. A squeeze
        // fading along the brow (1, 0.6, 0.2 of it at 4.1, 4.3, 4.5) left the outer brow behind:
        // sad and anger through the FAP path were 52.7-73.1 % off the FDT path, a third of it
        // the brows' x; with the whole brow 48.1-67.9 % (docs/fdt.md).
        const std::vector<LineFap> faps =
            left ? std::vector<LineFap>{{31, {1, 0, 0}}, {33, {0, 1, 0}}, {35, {0, 0, 1}},
                                        {37, {1, 1, 1}}}
                 : std::vector<LineFap>{{32, {1, 0, 0}}, {34, {0, 1, 0}}, {36, {0, 0, 1}},
                                        {38, {1, 1, 1}}};
        const auto allowed = brow_allowed(c, sides, side);
        const Line line = h.trace(knots, allowed);
        // Sized to the brows' range (500 ENS moves 0.4 ES0): over 0.7 ES0 a raised brow crushed
        // the forehead above it. Over 1.1 ES0 the forehead rose 1.5-2x as far as the FDT's
        // forehead maps move it under fear and surprise; over 0.8 the brow sweep holds as before
        // (one case fewer fails) and fear on ICT is 5 points nearer the FDT path.
        const double above = 0.8 * c.es0;
        // Below the brow the fade ends at the height of the upper lid's top (3.1/3.2), so the
        // skin between brow and lid follows the brow as the FDT's brow maps carry it: over 0.9
        // of that height every expression was 0.4-1.2 points further off the FDT path (mean
        // 52.8 %, now 52.1 %). Further down (1.15) the brow moves the lid margin itself and a
        // blink with the brows folds MakeHuman's lid corner.
        const FdpId lid = left ? id(3, 1) : id(3, 2);
        const double below =
            1.0 * (h.face(h.vertex(knots[1])).y - h.face(h.vertex(lid)).y) * c.head.frame.scale;
        const LineField f = line_field(h, line, allowed, std::max(above, below));
        // The field ends at the lower lid's skin near the eye (brow_allowed). Where a raised
        // brow's skin meets it, beside the outer corner, the weight must already be 0 there:
        // MakeHuman's outer corner kept a fifth of FAP 36 next to skin with none, and the brows
        // of expression_10fps.fap (240-320 ENS) stretched the edge between 2.58x.
        std::vector<std::uint32_t> lid_skin;
        for (std::size_t v = 0; v < h.n(); ++v) {
            if (c.skin[v] != 0 && allowed[v] == 0 && sides.lower_lid[side][v] < 0.35 * c.es0) {
                lid_skin.push_back(static_cast<std::uint32_t>(v));
            }
        }
        const double lid_band = 0.15 * c.es0;
        const auto from_lid = geodesic_distances(c.graph, lid_skin, c.skin, lid_band);
        // The squeezes (37/38) pull the two brows towards each other, so the skin between them
        // must go from the inner brow's motion to none at the midline. The midline band's
        // shares of one half each cancelled there while the skin beside it moved in full:
        // anger at t = 1 (37 = 38 = 92 ES) folded 43 triangles of ICT's glabella.
        const double inner_x = std::abs(h.face(h.vertex(knots[0])).x);
        for (std::size_t v = 0; v < h.n(); ++v) {
            if (f.nearest[v] == no_seed) {
                continue;
            }
            const std::uint32_t at = line.vertices[f.nearest[v]];
            const double dy = h.face(v).y - h.face(at).y;
            // Below the brow the skin runs back into the orbit, nearly along the brow's motion:
            // a fade in geodesic distance dropped 0.2 of its weight over 0.02 ES0 of height there
            // and folded ICT's inner brow at 31 = -250. Below, the fade goes by height (within
            // the wide geodesic fade, which ends the field beside the brow's ends).
            double off = fall(f.d[v] / above);
            if (dy < 0.0) {
                off *= fall(-dy * c.head.frame.scale / below);
            }
            if (from_lid[v] != unreachable) {
                off *= smooth(from_lid[v] / lid_band);
            }
            const double share = left ? left_share(h.face(v).x) : 1.0 - left_share(h.face(v).x);
            const double s = line.arc[f.nearest[v]];
            const double squeeze = inner_x > 0.0 ? smooth(std::abs(h.face(v).x) / inner_x) : 1.0;
            for (const LineFap& lf : faps) {
                const double mid = lf.fap >= 37 ? squeeze : 1.0;
                acc.add(v, lf.fap, profile(line, lf.coef, s) * off * share * mid);
            }
        }
    }
}

// Lips: per lip an inner (2.x) and an outer (8.x) contour. Across the red of the lip a vertex
// blends the two contours by where it lies between them, so equal inner and outer values move
// the lip as one; beyond the outer contour the outer profile falls off towards nose or chin,
// beyond the inner one the inner profile falls off into the mouth.
void lips(const Helper& h, const FeatureSides& sides, Accumulator& acc) {
    const auto& c = h.c;
    // The lines reach a little past the split (the corners lie on it); the fields are shared
    // between the lips over a narrower band.
    // (MakeHuman's 2.4/2.5 lie on the upper lip, a quarter ES0 nearer to it than to the lower
    // one along the skin: the lower contour runs round the true commissure to reach them.)
    const double tolerance = 0.4 * c.es0, band = 0.1 * c.es0;
    for (int lip = 0; lip < 2; ++lip) {
        const bool upper = lip == 0;
        const auto allowed = upper ? side_mask(c, sides.upper_lip, sides.lower_lip, tolerance)
                                   : side_mask(c, sides.lower_lip, sides.upper_lip, tolerance);
        const std::array<FdpId, 5> inner_knots =
            upper ? std::array{id(2, 5), id(2, 7), id(2, 2), id(2, 6), id(2, 4)}
                  : std::array{id(2, 5), id(2, 9), id(2, 3), id(2, 8), id(2, 4)};
        const std::array<FdpId, 5> outer_knots =
            upper ? std::array{id(8, 4), id(8, 6), id(8, 1), id(8, 5), id(8, 3)}
                  : std::array{id(8, 4), id(8, 8), id(8, 2), id(8, 7), id(8, 3)};
        const std::vector<LineFap> inner_faps{{7, {1, 0, 0, 0, 0}},
                                              {13, {1, 0, 0, 0, 0}},
                                              {upper ? 9 : 11, {0, 1, 0, 0, 0}},
                                              {upper ? 4 : 5, {0, 0, 1, 0, 0}},
                                              {upper ? 8 : 10, {0, 0, 0, 1, 0}},
                                              {6, {0, 0, 0, 0, 1}},
                                              {12, {0, 0, 0, 0, 1}}};
        const std::vector<LineFap> outer_faps{{54, {1, 0, 0, 0, 0}},
                                              {60, {1, 0, 0, 0, 0}},
                                              {upper ? 56 : 58, {0, 1, 0, 0, 0}},
                                              {upper ? 51 : 52, {0, 0, 1, 0, 0}},
                                              {upper ? 55 : 57, {0, 0, 0, 1, 0}},
                                              {53, {0, 0, 0, 0, 1}},
                                              {59, {0, 0, 0, 0, 1}}};
        const Line inner = h.trace(inner_knots, allowed);
        const Line outer = h.trace(outer_knots, allowed);
        // Lower: the chin has FAP 18 of its own.
        // Beyond the corners (the cheek) both lips reach as far, so the skin beside the mouth
        // moves alike above and below the split.
        // The fades are sized to the range streams use (issue 14: ±500 MNS / MW, 0.13-0.38 ES0 of
        // motion): a fade over r moved by m crushes its steepest edge to 1 - m·(4/3)/r (fall()).
        // Over 0.30-0.35 ES0 lowering the lower lip (5 = -500) crushed the chin to 0.30 and
        // raising the upper one (4 = -500) crushed the skin below the nose to 0.26 (ICT: 0.29
        // with the ramp over 0.30, none past the limit over 0.36); a corner stretched by 500 MW
        // tore the cheek (3.8x) over 0.35. The upper lip's fade reaches into the nose base,
        // which a raised upper lip lifts (levator labii).
        const double r_mid = upper
                                 ? std::max(0.36 * c.es0, 1.2 * h.fdp_distance(id(8, 1), id(9, 15)))
                                 : 0.55 * c.es0;
        const double r_corner = 0.6 * c.es0;
        auto r_out_at = [&](double s) {
            const double e = std::abs(2.0 * s / outer.arc.back() - 1.0);
            return r_mid + (r_corner - r_mid) * smooth((e - 0.4) / 0.6);
        };
        // The profiles go by face-frame x, with each knot's x blended between the inner and the
        // outer FDP's by where a vertex lies across the red, so the rows of a thin lip move
        // alike where their knots do, and every FDP stays exact. Profiles by arc length along
        // each contour moved the one or two rows of a thin lip by different amounts (MakeHuman's
        // inner lower contour runs round the commissure, the outer one does not): 5 or 52 = 500
        // alone stretched an edge between them 5x.
        std::array<double, 5> inner_x{}, outer_x{};
        for (std::size_t k = 0; k < inner_x.size(); ++k) {
            inner_x[k] = h.face(h.vertex(inner_knots[k])).x;
            outer_x[k] = h.face(h.vertex(outer_knots[k])).x;
        }
        // Into the mouth the lining behind the red moves with the lip: on ICT it runs back almost
        // parallel to the lip's motion, and a fade over 0.25 ES0 there folded it at 250 MNS.
        const double r_in = 0.6 * c.es0;
        const double reach = 1.0 * c.es0;
        const LineField fi = line_field(h, inner, allowed, reach);
        const LineField fo = line_field(h, outer, allowed, reach);
        // The lip's height at each inner-contour vertex: its distance to the outer contour.
        std::vector<double> height(inner.vertices.size(), 0.0);
        for (std::size_t k = 0; k < inner.vertices.size(); ++k) {
            height[k] = fo.d[inner.vertices[k]];
        }
        for (std::size_t v = 0; v < h.n(); ++v) {
            const bool has_i = fi.nearest[v] != no_seed, has_o = fo.nearest[v] != no_seed;
            if (!has_i && !has_o) {
                continue;
            }
            // Beside the corners the two lips' skin is one: split it smoothly between them
            // (across the mouth opening the share is exactly 0 or 1).
            const double own = upper ? sides.upper_lip[v] : sides.lower_lip[v];
            const double other = upper ? sides.lower_lip[v] : sides.upper_lip[v];
            const double share = smooth((other - own) / (2.0 * band) + 0.5);
            if (share <= 0.0) {
                continue;
            }
            double t = 1.0;
            if (has_i && has_o) {
                const double hh = height[fi.nearest[v]];
                t = hh > 1e-12 ? std::clamp(((fi.d[v] - fo.d[v]) / hh + 1.0) * 0.5, 0.0, 1.0)
                               : (fi.d[v] <= fo.d[v] ? 0.0 : 1.0);
            } else if (has_i) {
                t = 0.0;
            }
            const double b = smooth(t);
            const double x = h.face(v).x;
            std::array<double, 5> knot_x{};
            for (std::size_t k = 0; k < knot_x.size(); ++k) {
                knot_x[k] = inner_x[k] + b * (outer_x[k] - inner_x[k]);
            }
            // A corner's stretch (6/7, 53/54) moves the whole half lip sideways in proportion to
            // x from the midline (2.2 / 8.1), so the red widens or narrows evenly from the
            // corner to the middle: 500 MW doubles the mouth's width, 2x on every edge. Held at
            // the mid-lip point (2.6/2.7), as the other FAPs of the lip are, 6 = -250 crushed the
            // quarter lip between it and the corner to 0.26 (MakeHuman) and 0.19 (ICT) and folded
            // it, and 6 = 500 stretched it 3.1x / 3.4x. No FAP moves 2.6/2.7 sideways, so every
            // displacement the standard gives an FDP stays exact.
            auto weight_of = [&](const LineFap& lf) {
                if (lf.fap == 6 || lf.fap == 7 || lf.fap == 53 || lf.fap == 54) {
                    const double corner = knot_x[lf.fap == 6 || lf.fap == 53 ? 4 : 0];
                    return corner != knot_x[2]
                               ? std::clamp((x - knot_x[2]) / (corner - knot_x[2]), 0.0, 1.0)
                               : 0.0;
                }
                return profile_at(knot_x, lf.coef, x);
            };
            if (has_i && b < 1.0) {
                const double off = t <= 0.0 ? fall(fi.d[v] / r_in) : 1.0;
                for (const LineFap& lf : inner_faps) {
                    acc.add(v, lf.fap, share * (1.0 - b) * off * weight_of(lf));
                }
            }
            if (has_o && b > 0.0) {
                const double s = outer.arc[fo.nearest[v]];
                const double off = t >= 1.0 ? fall(fo.d[v] / r_out_at(s)) : 1.0;
                for (const LineFap& lf : outer_faps) {
                    acc.add(v, lf.fap, share * b * off * weight_of(lf));
                }
            }
        }
    }
}

// FAPs of single points: a fall() of geodesic distance from the point, on its own side
// of the mouth, and on its own side of the face for the bilateral ones.
struct PointFap {
    int fap;
    double radius; ///< ES0
    int lip;       ///< +1 upper side only, -1 lower side only, 0 either
    int side;      ///< +1 left, -1 right, 0 midline
};

void points(const Helper& h, const FeatureSides& sides, std::span<const float> face_mask,
            const std::array<std::vector<double>, 2>& lower_lid_field, Accumulator& acc) {
    const auto& c = h.c;
    std::vector<PointFap> list{
        {16, 0.30, -1, 0}, {17, 0.30, +1, 0}, {18, 0.35, -1, 0}, {39, 0.50, 0, +1},
        {40, 0.50, 0, -1}, {41, 0.55, 0, +1}, {42, 0.55, 0, -1}, {61, 0.30, +1, +1},
        {62, 0.30, +1, -1}, {64, 0.32, +1, 0}};
    if (c.head.has_ears) {
        for (int fap : {65, 66, 67, 68}) {
            list.push_back({fap, 0.35, 0, fap % 2 == 1 ? +1 : -1});
        }
    }
    const auto upper = strict_side(c, sides.upper_lip, sides.lower_lip);
    const auto lower = strict_side(c, sides.lower_lip, sides.upper_lip);
    for (const PointFap& p : list) {
        const FapInfo& info = fap_info(p.fap);
        const std::uint32_t seed[] = {h.vertex(*info.fdp)};
        std::vector<std::uint8_t> allowed(c.skin.begin(), c.skin.end());
        for (std::size_t v = 0; v < allowed.size(); ++v) {
            if ((p.lip > 0 && upper[v] == 0 && sides.upper_lip[v] < c.es0) ||
                (p.lip < 0 && lower[v] == 0 && sides.lower_lip[v] < c.es0) ||
                (p.fap >= 65 && face_mask[v] > 0.0f)) {
                allowed[v] = 0; // ears move only off the face proper
            }
        }
        allowed[seed[0]] = c.skin[seed[0]];
        const double radius = p.radius * c.es0;
        const auto d = geodesic_distances(c.graph, seed, allowed, radius);
        for (std::size_t v = 0; v < h.n(); ++v) {
            if (d[v] == unreachable) {
                continue;
            }
            double w = fall(d[v] / radius);
            if (p.side != 0) {
                const double l = left_share(h.face(v).x);
                w *= p.side > 0 ? l : 1.0 - l;
            }
            if (p.fap == 41 || p.fap == 42) {
                // The lower lid has FAPs of its own: a lifted cheek stops short of its margin,
                // fading over cheek_lid_fade from it.
                const auto& lid = lower_lid_field[p.fap == 41 ? 0 : 1];
                if (!lid.empty()) {
                    w *= smooth(lid[v] / (cheek_lid_fade * c.es0));
                }
            }
            acc.add(v, p.fap, w);
        }
    }
}

// The corner FAPs (6, 7, 12, 13 and their outer twins 53, 54, 59, 60) move both lips' skin at
// the commissure. Each lip builds its share from its own geodesic fields, which do not agree
// across the split there: on MakeHuman the upper side of the corner took 0.9 of a stretch and
// the lower side beside it 0.25, and the thin triangles between them folded whenever a speech
// stream narrowed the mouth. A few rounds of neighbour averaging (Jacobi, over the skin) smooth
// that jump out. Nothing is held: holding the corner FDPs, or scaling the field back to 1 there,
// left a steeper rise next to them and folded the corner again (speech_25fps: 10 bad frames
// of 100 as it is, 20 rescaled). The split stays exact for every FAP of one lip: these FAPs
// belong to both.
void smooth_corner_faps(const Helper& h, Accumulator& acc, int rounds) {
    const auto& g = h.c.graph;
    std::vector<float> next;
    for (int fap : {6, 7, 12, 13, 53, 54, 59, 60}) {
        const auto slot = static_cast<std::size_t>(fap - 1);
        auto w = [&](std::size_t v) -> float& { return acc.w[v * fap_count + slot]; };
        for (int r = 0; r < rounds; ++r) {
            next.assign(h.n(), 0.0f);
            for (std::size_t v = 0; v < h.n(); ++v) {
                next[v] = w(v);
                if (h.c.skin[v] == 0) {
                    continue;
                }
                double sum = 0.0;
                std::size_t count = 0;
                for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
                    if (const std::uint32_t u = g.neighbours[e]; h.c.skin[u] != 0) {
                        sum += w(u);
                        ++count;
                    }
                }
                if (count != 0) {
                    next[v] =
                        static_cast<float>(0.5 * w(v) + 0.5 * sum / static_cast<double>(count));
                }
            }
            for (std::size_t v = 0; v < h.n(); ++v) {
                w(v) = next[v];
            }
        }
    }
}

// Tongue FAPs 43-46 on heads with a tongue (ICT): the tongue has no FDPs in the head's files, so
// its points come from its own shape: the tip (6.1) is its foremost vertex, the body (6.2) lies
// half way back along it. The tip FAPs (43 shift, 44 raise, 45 thrust) move the front of the
// tongue and fade to nothing over its back 40%; raise_tongue (46) lifts the middle of the
// dorsum, the tip and root less. The jaw carries the whole tongue (derive.cpp). tongue_roll (47,
// an angle) is not modelled.
void tongue(const Helper& h, Accumulator& acc) {
    const auto& parts = h.c.head.mesh.parts;
    double front = -1e30, back = 1e30;
    for (std::size_t v = 0; v < h.n(); ++v) {
        if (parts[v] == Part::Tongue) {
            front = std::max(front, h.face(v).z);
            back = std::min(back, h.face(v).z);
        }
    }
    if (!(front > back)) {
        return; // no tongue
    }
    for (std::size_t v = 0; v < h.n(); ++v) {
        if (parts[v] != Part::Tongue) {
            continue;
        }
        const double u = (h.face(v).z - back) / (front - back); // 0 root, 1 tip
        const double tip = smooth((u - 0.4) / 0.6);
        for (int fap : {43, 44, 45}) {
            acc.add(v, fap, tip);
        }
        acc.add(v, 46, fall(std::abs(u - 0.55) / 0.55));
    }
}

std::vector<FapInfluences> pack(const Accumulator& acc) {
    std::vector<FapInfluences> out(acc.n);
    for (std::size_t v = 0; v < acc.n; ++v) {
        std::vector<std::pair<float, int>> w;
        std::pair<float, int> lid{0.0f, 0};
        for (int f = 1; f <= static_cast<int>(fap_count); ++f) {
            const float x = std::min(1.0f, acc.w[v * fap_count + static_cast<std::size_t>(f - 1)]);
            if (x <= 1e-6f) {
                continue;
            }
            if (is_lid_fap(f)) {
                lid = std::max(lid, std::pair{x, f});
            } else {
                w.emplace_back(x, f);
            }
        }
        std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        const std::size_t room = max_faps_per_vertex - (lid.second != 0 ? 1 : 0);
        for (std::size_t k = 0; k < std::min(w.size(), room); ++k) {
            out[v].fap[k] = static_cast<std::uint8_t>(w[k].second - 1);
            out[v].weight[k] = w[k].first;
        }
        if (lid.second != 0) {
            out[v].fap[max_faps_per_vertex - 1] = static_cast<std::uint8_t>(lid.second - 1);
            out[v].weight[max_faps_per_vertex - 1] = lid.first;
        }
    }
    return out;
}

// Eyelashes ride on the lid margin: each takes the influences of the nearest lid skin vertex.
void lashes(const Helper& h, std::vector<FapInfluences>& out) {
    const auto& mesh = h.c.head.mesh;
    std::vector<std::uint32_t> lid;
    for (std::size_t v = 0; v < h.n(); ++v) {
        const auto f = out[v].fap[max_faps_per_vertex - 1];
        if (h.c.skin[v] != 0 && f != no_fap && is_lid_fap(f + 1)) {
            lid.push_back(static_cast<std::uint32_t>(v));
        }
    }
    if (lid.empty()) {
        return;
    }
    const double reach = 0.15 * h.c.es0;
    for (std::size_t v = 0; v < h.n(); ++v) {
        if (mesh.parts[v] != Part::Eyelashes) {
            continue;
        }
        double best = reach;
        std::uint32_t from = no_seed;
        for (auto u : lid) {
            const double d = glm::distance(h.pos(v), h.pos(u));
            if (d < best) {
                best = d;
                from = u;
            }
        }
        if (from != no_seed) {
            out[v] = out[from];
        }
    }
}

} // namespace fap_fields_impl

FeatureSides feature_sides(const FieldContext& c) {
    using fap_fields_impl::id;
    const fap_fields_impl::Helper h{c};
    auto distances = [&](std::initializer_list<FdpId> ids, double reach) {
        std::vector<std::uint32_t> seeds;
        for (FdpId f : ids) {
            seeds.push_back(h.vertex(f));
        }
        return geodesic_distances(c.graph, seeds, c.skin, reach);
    };
    FeatureSides s;
    const double lip_reach = 1.5 * c.es0;
    s.upper_lip = distances({id(2, 2), id(2, 6), id(2, 7), id(8, 1), id(8, 5), id(8, 6)}, lip_reach);
    s.lower_lip = distances({id(2, 3), id(2, 8), id(2, 9), id(8, 2), id(8, 7), id(8, 8)}, lip_reach);
    const double lid_reach = 0.8 * c.es0;
    s.upper_lid[0] = distances({id(3, 1), id(3, 13)}, lid_reach);
    s.lower_lid[0] = distances({id(3, 3), id(3, 9)}, lid_reach);
    s.upper_lid[1] = distances({id(3, 2), id(3, 14)}, lid_reach);
    s.lower_lid[1] = distances({id(3, 4), id(3, 10)}, lid_reach);
    return s;
}

std::vector<std::uint8_t> side_bits(const FeatureSides& sides, std::span<const std::uint8_t> skin) {
    std::vector<std::uint8_t> bits(skin.size(), 0);
    // One side when it is strictly nearer (unreached counts as far; equal is neither).
    auto side = [](double a, double b, std::uint8_t first, std::uint8_t second) -> std::uint8_t {
        if (a == unreachable && b == unreachable) {
            return 0;
        }
        return a < b ? first : b < a ? second : std::uint8_t{0};
    };
    for (std::size_t v = 0; v < skin.size(); ++v) {
        if (skin[v] == 0) {
            continue;
        }
        std::uint8_t b = side(sides.upper_lip[v], sides.lower_lip[v], upper_lip_side,
                              lower_lip_side);
        // The nearer eye decides the lid side.
        const double near0 = std::min(sides.upper_lid[0][v], sides.lower_lid[0][v]);
        const double near1 = std::min(sides.upper_lid[1][v], sides.lower_lid[1][v]);
        const int eye = near0 <= near1 ? 0 : 1;
        b = static_cast<std::uint8_t>(b | side(sides.upper_lid[eye][v], sides.lower_lid[eye][v],
                                               upper_lid_side, lower_lid_side));
        bits[v] = b;
    }
    return bits;
}

std::vector<std::uint32_t> feature_line(const FieldContext& c, std::span<const FdpId> knots,
                                        std::vector<std::uint8_t> allowed) {
    return fap_fields_impl::Helper{c}.trace(knots, std::move(allowed)).vertices;
}

std::array<std::vector<std::uint32_t>, 2> lid_margins(const FieldContext& c,
                                                      const FeatureSides& sides, int eye) {
    using namespace fap_fields_impl;
    const auto allowed = lid_allowed(c, sides, eye);
    return {feature_line(c, lid_knots(eye, 0), allowed[0]),
            feature_line(c, lid_knots(eye, 1), allowed[1])};
}

std::vector<std::uint32_t> brow_line(const FieldContext& c, const FeatureSides& sides, int side) {
    using namespace fap_fields_impl;
    return feature_line(c, brow_knots(side), brow_allowed(c, sides, side));
}

std::vector<FapInfluences> fap_field_influences(const FieldContext& c, const FeatureSides& sides,
                                                std::span<const float> face_mask) {
    using namespace fap_fields_impl;
    const Helper h{c};
    Accumulator acc(h.n());
    std::array<std::vector<double>, 2> lower_lid_field;
    brows(h, sides, acc);
    lips(h, sides, acc);
    lids(h, sides, acc, lower_lid_field);
    points(h, sides, face_mask, lower_lid_field, acc);
    raise_nose(h, sides, lower_lid_field, acc);
    tongue(h, acc);
    smooth_corner_faps(h, acc, 6);
    auto out = pack(acc);
    lashes(h, out);
    return out;
}

} // namespace quadface::head_detail
