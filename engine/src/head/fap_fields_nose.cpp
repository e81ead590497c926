// raise_nose (63) over the whole nose: see below. Lengths in ES0 or between the head's FDPs.
#include "head/fap_fields_impl.hpp"

#include <algorithm>

namespace quadface::head_detail::fap_fields_impl {

// raise_nose (63): the nose tip's FDP alone, but the nose lifts as one (AU9 pulls the skin
// over the nose up). A disc about the tip (0.32 ES0) left the wings and the sides of the nose
// behind, where the FDT path's nose region moves them as far as the tip: disgust through the FAP
// path was 65-69 % off the FDT path, two thirds of it on the nose. So the field is 1 on the
// FDT's nose region (its region weight, the same skin the FDT path's nose map moves) below the
// tip, falling to 0 at the pupil line up the bridge (so the inner eye corners stay) and over
// `side` beyond the region into the cheeks, and stopping at the upper lip's inner contour (it has
// FAPs of its own) and short of the lower lids' margins. Over 0.45 ES0 beside the nose and 0.4
// from the lids, raise_nose = 340 folded 12 (MakeHuman) and 54 (ICT) triangles at the lower lids
// and cheek bones (5.3/5.4); over 0.7 and 0.6, 6 and 2. Below the nose base the field falls
// linearly to 0 across the upper lip's red, nine tenths of the way from the outer (8.1) to the
// inner lip (2.2). A raised cosine ending at 8.1 put 0.28 ES0 of motion (raise_nose = -340)
// over 0.3 ES0 of philtrum and folded 82 (MakeHuman) and 297 (ICT) triangles there; now 6 and
// 0. (All the way to 2.2: 2 and 0, but fear at t = 1.5 stretched past 2.5; a linear fall ending
// at 8.1: 106 and 401; a cosine ending at 2.2: 98 and 244.) What it costs: the upper lip's red
// rises a little with the nose, on top of its own FAPs, so disgust's upper lip pushes harder
// into the nose base (its folds near 9.15 at t = 1: 12 and 32 before, 14 and 60 now; -680 folds
// more as well, 262 and 742 against 110 and 397).
void raise_nose(const Helper& h, const FeatureSides& sides,
                const std::array<std::vector<double>, 2>& lower_lid_field, Accumulator& acc) {
    const auto& c = h.c;
    const auto nose = static_cast<std::uint8_t>(region_index(Region::Nose));
    auto region_weight = [&](std::size_t v) {
        const RegionWeights& rw = c.head.regions[v];
        for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
            if (rw.region[k] == nose) {
                return static_cast<double>(rw.weight[k]);
            }
        }
        return 0.0;
    };
    const auto upper = side_mask(c, sides.upper_lip, sides.lower_lip, 0.0);
    std::vector<std::uint8_t> allowed(c.skin.begin(), c.skin.end());
    std::vector<std::uint32_t> core;
    for (std::size_t v = 0; v < h.n(); ++v) {
        if (upper[v] == 0 && sides.upper_lip[v] < c.es0) {
            allowed[v] = 0;
        } else if (allowed[v] != 0 && region_weight(v) >= 0.5) {
            core.push_back(static_cast<std::uint32_t>(v));
        }
    }
    const double side = 0.7 * c.es0;
    const auto d = geodesic_distances(c.graph, core, allowed, side);
    const double tip = h.face(h.vertex(id(9, 3))).y;
    const double base = h.face(h.vertex(id(9, 15))).y;
    const double lip = 0.1 * h.face(h.vertex(id(8, 1))).y + 0.9 * h.face(h.vertex(id(2, 2))).y;
    // Face-frame heights: the tip below the pupil line, 2.2 below 9.15 (any head whose FDPs say
    // otherwise gets the field without that fade rather than a division by nothing).
    const double bridge = -tip, philtrum = base - lip;
    const double lid_band = 0.6 * c.es0;
    for (std::size_t v = 0; v < h.n(); ++v) {
        if (d[v] == unreachable) {
            continue;
        }
        const double y = h.face(v).y;
        double w = std::max(region_weight(v), fall(d[v] / side));
        if (y > tip && bridge > 0.0) {
            w *= fall((y - tip) / bridge);
        }
        if (y < base && philtrum > 0.0) {
            w *= 1.0 - std::min(1.0, (base - y) / philtrum); // linear: the least steep fall
        }
        for (const auto& lid : lower_lid_field) {
            if (!lid.empty() && lid[v] != unreachable) {
                w *= smooth(lid[v] / lid_band);
            }
        }
        acc.add(v, 63, w);
    }
}

} // namespace quadface::head_detail::fap_fields_impl
