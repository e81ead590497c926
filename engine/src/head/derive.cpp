// Everything a head derives from its mesh and FDPs at import (DESIGN.md "Heads", "FAP-driven
// deformation"): FAPUs and the face frame, soft weights for the 16 regions, per-vertex FAP
// influences, and the rigid parts (jaw, eyeballs, head).
//
// Distances are geodesic over the skin (head/geodesic.hpp), so the upper and lower lips, and the
// upper and lower eyelids, are far apart although they touch in space. All lengths below are in
// units of ES0 (the pupil distance), so the same numbers suit any head size.
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include "head/fap_fields.hpp"
#include "head/geodesic.hpp"

#include <Eigen/Dense>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

namespace quadface {

namespace {

using head_detail::EdgeGraph;
using head_detail::unreachable;

// 1 at t <= 0, 0 at t >= 1, a raised cosine in between (C1 at both ends).
double raised_cosine(double t) {
    if (t <= 0.0) {
        return 1.0;
    }
    if (t >= 1.0) {
        return 0.0;
    }
    return 0.5 * (1.0 + std::cos(std::numbers::pi * t));
}
// 0 below `lo`, 1 above `hi`, smooth in between.
double ramp(double x, double lo, double hi) { return 1.0 - raised_cosine((x - lo) / (hi - lo)); }

// The ten anatomical zones of reference/expressions.md §1.3; the first six come in left/right
// pairs (R1/R2 ... R11/R12), the last four are midline regions (R13-R16).
enum Zone : std::size_t {
    Forehead,
    Brow,
    UpperLid,
    LowerLid,
    Cheek,
    JawSide,
    NoseZone,
    UpperLipZone,
    LowerLipZone,
    ChinZone,
    zone_count
};
constexpr std::size_t bilateral_zones = 6;

// Region of a zone on the face's left (+x) or right side (fdt.hpp order).
Region zone_region(std::size_t zone, bool left) {
    if (zone < bilateral_zones) {
        return region_at(zone * 2 + (left ? 0 : 1));
    }
    return region_at(12 + (zone - bilateral_zones));
}

// Region weights (ES0 units): zones blend over `zone_band` past their geodesic Voronoi border;
// the face proper is everything within `face_inner` of a zone seed and fades to nothing at
// `face_outer`; left and right blend over ±`midline_half_width` about the face frame's x = 0.
// The fade is wide because the maps are 2D: a jaw drop carried by the chin and jaw regions
// creased the ICT head along the jaw line where a 0.35 ES0 fade (face_outer 0.75) cut it off.
constexpr double zone_band = 0.15;
constexpr double face_inner = 0.40;
constexpr double face_outer = 1.20;
constexpr double midline_half_width = 0.08;

struct Context {
    const HeadAsset& head;
    std::string source;
    double es0 = 1.0;
    EdgeGraph graph;
    std::vector<std::uint8_t> skin;

    glm::dvec3 fdp(int group, int index) const {
        return head.fdp_positions.at(FdpId{static_cast<std::uint8_t>(group),
                                           static_cast<std::uint8_t>(index)});
    }
    std::uint32_t fdp_vertex(int group, int index) const {
        return head.fdp_vertex.at(FdpId{static_cast<std::uint8_t>(group),
                                        static_cast<std::uint8_t>(index)});
    }
    // The skin vertex nearest to a point (seeds between FDPs).
    std::uint32_t nearest_skin(glm::dvec3 p) const {
        double best = unreachable;
        std::uint32_t best_v = 0;
        const auto& pos = head.mesh.positions;
        for (std::size_t v = 0; v < pos.size(); ++v) {
            if (skin[v] == 0) {
                continue;
            }
            const double d = glm::distance(glm::dvec3(pos[v]), p);
            if (d < best) {
                best = d;
                best_v = static_cast<std::uint32_t>(v);
            }
        }
        return best_v;
    }
    // A face-frame x coordinate in ES0 units (> 0 on the face's left).
    double side_x(std::size_t v) const {
        return head.frame.to_face(glm::dvec3(head.mesh.positions[v])).x;
    }
};

glm::dvec3 mid(glm::dvec3 a, glm::dvec3 b) { return 0.5 * (a + b); }

// Seeds of each zone: its FDPs (reference/expressions.md §1.3 table) plus a few points between
// FDPs where the zone is much larger than its points (forehead, cheek, upper lip, and the brow:
// halfway between its three FDPs the upper lid zone used to reach the brow line).
std::array<std::vector<std::uint32_t>, zone_count> zone_seeds(const Context& c) {
    std::array<std::vector<std::uint32_t>, zone_count> s;
    auto v = [&](int g, int i) { return c.fdp_vertex(g, i); };
    auto at = [&](glm::dvec3 p) { return c.nearest_skin(p); };
    s[Forehead] = {v(11, 1), v(11, 2), v(11, 3), at(mid(c.fdp(4, 3), c.fdp(11, 3))),
                   at(mid(c.fdp(4, 4), c.fdp(11, 2))),
                   at(mid(mid(c.fdp(4, 1), c.fdp(4, 2)), c.fdp(11, 1)))};
    s[Brow] = {v(4, 1), v(4, 2), v(4, 3), v(4, 4), v(4, 5), v(4, 6)};
    for (int side = 0; side < 2; ++side) {
        s[Brow].push_back(at(mid(c.fdp(4, 1 + side), c.fdp(4, 3 + side))));
        s[Brow].push_back(at(mid(c.fdp(4, 3 + side), c.fdp(4, 5 + side))));
    }
    s[UpperLid] = {v(3, 1), v(3, 2), v(3, 13), v(3, 14)};
    s[LowerLid] = {v(3, 3), v(3, 4), v(3, 9), v(3, 10), v(5, 3), v(5, 4)};
    s[Cheek] = {v(5, 1), v(5, 2), at(mid(c.fdp(5, 1), c.fdp(8, 3))),
                at(mid(c.fdp(5, 2), c.fdp(8, 4)))};
    s[JawSide] = {at(mid(c.fdp(8, 3), c.fdp(2, 11))), at(mid(c.fdp(8, 4), c.fdp(2, 12))),
                  v(2, 13), v(2, 14)};
    s[NoseZone] = {v(9, 1),  v(9, 2),  v(9, 3),  v(9, 4),  v(9, 5),
                   v(9, 6),  v(9, 7),  v(9, 12), v(9, 13), v(9, 14),
                   v(9, 15), at(mid(c.fdp(4, 1), c.fdp(4, 2)))};
    s[UpperLipZone] = {v(8, 1), v(8, 5), v(8, 6), v(8, 9), v(8, 10), v(2, 2), v(2, 6), v(2, 7),
                       at(mid(c.fdp(8, 1), c.fdp(9, 15)))};
    s[LowerLipZone] = {v(8, 2), v(8, 7), v(8, 8), v(2, 3), v(2, 8), v(2, 9)};
    s[ChinZone] = {v(2, 1), v(2, 10), v(2, 11), v(2, 12)};
    for (std::size_t z = 0; z < zone_count; ++z) {
        for (auto seed : s[z]) {
            if (c.skin[seed] == 0) {
                throw_input(c.source + ": a feature point of the " +
                            std::string(region_name(zone_region(z, true))) +
                            " region is not on the skin (vertex " + std::to_string(seed) + ")");
            }
        }
    }
    return s;
}

struct ZoneField {
    std::vector<std::array<float, zone_count>> weight; ///< per vertex, sums to 1 on reached skin
    std::vector<float> mask;                           ///< 1 on the face, fading to 0 outside
};

ZoneField zone_field(const Context& c) {
    const std::size_t n = c.head.mesh.vertex_count();
    const auto seeds = zone_seeds(c);
    const double reach = (face_outer + zone_band) * c.es0 * 4.0;
    std::array<std::vector<double>, zone_count> d;
    for (std::size_t z = 0; z < zone_count; ++z) {
        d[z] = head_detail::geodesic_distances(c.graph, seeds[z], c.skin, reach);
    }
    ZoneField f;
    f.weight.assign(n, {});
    f.mask.assign(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        double d_min = unreachable;
        for (std::size_t z = 0; z < zone_count; ++z) {
            d_min = std::min(d_min, d[z][v]);
        }
        if (d_min == unreachable) {
            continue;
        }
        std::array<double, zone_count> raw{};
        double sum = 0.0;
        for (std::size_t z = 0; z < zone_count; ++z) {
            raw[z] = raised_cosine((d[z][v] - d_min) / (zone_band * c.es0));
            sum += raw[z];
        }
        for (std::size_t z = 0; z < zone_count; ++z) {
            f.weight[v][z] = static_cast<float>(raw[z] / sum);
        }
        f.mask[v] = static_cast<float>(
            raised_cosine((d_min / c.es0 - face_inner) / (face_outer - face_inner)));
    }
    return f;
}

std::vector<RegionWeights> region_weights(const Context& c, const ZoneField& f) {
    const std::size_t n = c.head.mesh.vertex_count();
    std::vector<RegionWeights> out(n);
    for (std::size_t v = 0; v < n; ++v) {
        if (f.mask[v] <= 0.0f) {
            continue;
        }
        const double left = ramp(c.side_x(v), -midline_half_width, midline_half_width);
        std::array<std::pair<double, std::size_t>, region_count> w{};
        for (std::size_t r = 0; r < region_count; ++r) {
            w[r] = {0.0, r};
        }
        for (std::size_t z = 0; z < zone_count; ++z) {
            const double wz = f.weight[v][z];
            if (z < bilateral_zones) {
                w[region_index(zone_region(z, true))].first += wz * left;
                w[region_index(zone_region(z, false))].first += wz * (1.0 - left);
            } else {
                w[region_index(zone_region(z, true))].first += wz;
            }
        }
        std::partial_sort(w.begin(), w.begin() + max_regions_per_vertex, w.end(),
                          [](const auto& a, const auto& b) { return a.first > b.first; });
        double kept = 0.0;
        for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
            kept += w[k].first;
        }
        std::size_t slot = 0;
        for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
            if (w[k].first <= 0.0) {
                continue;
            }
            out[v].region[slot] = static_cast<std::uint8_t>(w[k].second);
            out[v].weight[slot] = static_cast<float>(w[k].first / kept * f.mask[v]);
            ++slot;
        }
        if (f.mask[v] >= 1.0f) {
            // Make face vertices sum to exactly 1 in float (the largest weight absorbs rounding).
            float sum = 0.0f;
            for (std::size_t k = 1; k < slot; ++k) {
                sum += out[v].weight[k];
            }
            out[v].weight[0] = 1.0f - sum;
        }
    }
    return out;
}

// ---- rigid parts ---------------------------------------------------------------------------

// Least-squares sphere through the eyeball's vertices (|p|² = 2 c·p + k); the vertex centroid
// would sit in front of the centre, since the iris and cornea add vertices at the front.
glm::vec3 sphere_centre(const HeadMesh& mesh, Part part, const std::string& source) {
    std::vector<glm::dvec3> pts;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.parts[v] == part) {
            pts.emplace_back(mesh.positions[v]);
        }
    }
    if (pts.size() < 4) {
        throw_input(source + ": the head has no " + std::string(part_name(part)) + " eyeball");
    }
    Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 4);
    Eigen::VectorXd b(static_cast<Eigen::Index>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto r = static_cast<Eigen::Index>(i);
        a(r, 0) = 2 * pts[i].x;
        a(r, 1) = 2 * pts[i].y;
        a(r, 2) = 2 * pts[i].z;
        a(r, 3) = 1.0;
        b(r) = glm::dot(pts[i], pts[i]);
    }
    const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
    return glm::vec3(glm::dvec3(x(0), x(1), x(2)));
}

void rigid_parts(const Context& c, const head_detail::FeatureSides& sides, RigidParts& rigid) {
    const HeadMesh& mesh = c.head.mesh;
    const std::size_t n = mesh.vertex_count();
    rigid.eye_centre[0] = sphere_centre(mesh, Part::EyeLeft, c.source);
    rigid.eye_centre[1] = sphere_centre(mesh, Part::EyeRight, c.source);

    // Jaw pivot: the temporomandibular joint sits just in front of the ear, at about the height
    // of the ear's lower attachment. With ears: midway between the ears' attachment points
    // (10.7-10.10) in height, 0.1 ES0 in front of them. Without: above the jaw corners 2.13/2.14.
    glm::dvec3 pivot;
    if (c.head.has_ears) {
        const glm::dvec3 lo = mid(c.fdp(10, 7), c.fdp(10, 8));
        const glm::dvec3 hi = mid(c.fdp(10, 9), c.fdp(10, 10));
        pivot = glm::dvec3(0.0, 0.65 * lo.y + 0.35 * hi.y, 0.5 * (lo.z + hi.z) + 0.1 * c.es0);
    } else {
        const glm::dvec3 corner = mid(c.fdp(2, 13), c.fdp(2, 14));
        pivot = glm::dvec3(0.0, corner.y + 0.5 * c.es0, corner.z);
    }
    pivot.x = c.head.frame.origin.x;
    rigid.jaw_pivot = glm::vec3(pivot);

    // Jaw weights: everything below the lip line, seen from the pivot in the sagittal plane,
    // follows the jaw. Near the mouth the lip split decides instead (the whole lower lip follows,
    // the upper lip never): a smooth step in the difference of the geodesic distances to the two
    // lips, which is large across the mouth opening and passes through 0 only beside the corners.
    const glm::dvec3 lip_line = mid(c.fdp(2, 2), c.fdp(2, 3));
    const double lip_angle = std::atan2(lip_line.y - pivot.y, lip_line.z - pivot.z);
    constexpr double angle_band = 8.0 * std::numbers::pi / 180.0;
    const double chin_y = c.fdp(2, 1).y;
    // The band is wide for the jaw's range: open_jaw = 1080 MNS moves the chin 0.35 ES0 and the
    // mouth corners half of that, and over a band of 0.2 ES0 the skin at the commissures tore
    // (2.62x on MakeHuman, 2.80x and 8 flipped triangles on ICT).
    const double split_band = 0.3 * c.es0, mouth_reach = 0.7 * c.es0;
    rigid.jaw_weight.assign(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        const Part part = mesh.parts[v];
        const glm::dvec3 p(mesh.positions[v]);
        if (part == Part::TeethLower) {
            rigid.jaw_weight[v] = 1.0f;
            continue;
        }
        if (part != Part::Skin && part != Part::Tongue && part != Part::MouthSocket) {
            continue;
        }
        const double angle = std::atan2(p.y - pivot.y, p.z - pivot.z);
        double w = ramp(lip_angle - angle, 0.0, angle_band);
        w *= ramp(p.z - pivot.z, -0.1 * c.es0, 0.25 * c.es0); // nothing behind the joint
        if (part == Part::Skin) {
            w *= ramp(p.y - chin_y, -0.8 * c.es0, 0.0); // the throat follows less and less
            const double up = sides.upper_lip[v], lo = sides.lower_lip[v];
            const double near = std::min(up, lo);
            if (near < mouth_reach) {
                const double split = ramp(up - lo, -split_band, split_band);
                const double lambda = raised_cosine(near / mouth_reach);
                w = lambda * split + (1.0 - lambda) * w;
            }
        }
        rigid.jaw_weight[v] = static_cast<float>(std::clamp(w, 0.0, 1.0));
    }

    // Head pivot: 7.1 in fdp.json is the skin vertex at the nape at skull-base height; the spine
    // is inside the neck, a third of the way from the nape to the chin in depth.
    const glm::dvec3 nape = c.fdp(7, 1);
    rigid.head_pivot =
        glm::vec3(glm::dvec3(c.head.frame.origin.x, nape.y, nape.z + (c.fdp(2, 1).z - nape.z) / 3));
    float bottom = 1e30f;
    for (const auto& p : mesh.positions) {
        bottom = std::min(bottom, p.y);
    }
    const double drop = rigid.head_pivot.y - bottom;
    rigid.head_weight.assign(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        const double below = rigid.head_pivot.y - mesh.positions[v].y;
        rigid.head_weight[v] = static_cast<float>(drop > 0 ? raised_cosine(below / (0.85 * drop))
                                                           : 1.0);
    }
}

} // namespace

void derive_head_data(HeadAsset& head, std::string_view source) {
    const std::string src(source);
    validate_fdps(head.fdp_vertex, head.has_ears, head.mesh.vertex_count(), src);
    head.fdp_positions.clear();
    for (const auto& [id, v] : head.fdp_vertex) {
        head.fdp_positions[id] = glm::dvec3(head.mesh.positions[v]);
    }
    head.fapu = compute_fapu(head.fdp_positions, src);
    head.frame = face_frame_from_fdps(head.fdp_positions, src);

    Context c{head, src, 1.0, {}, {}};
    c.es0 = head.fapu.es0;
    c.graph = head_detail::build_edge_graph(head.mesh.positions, head.mesh.indices);
    c.skin.resize(head.mesh.vertex_count());
    for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
        c.skin[v] = head.mesh.parts[v] == Part::Skin ? 1 : 0;
    }
    const ZoneField f = zone_field(c);
    head.regions = region_weights(c, f);
    const head_detail::FieldContext fields{head, c.graph, c.skin, c.es0, src};
    const head_detail::FeatureSides sides = head_detail::feature_sides(fields);
    rigid_parts(c, sides, head.rigid);
    head.influences = head_detail::fap_field_influences(fields, sides, f.mask);
    head.feature_side = head_detail::side_bits(sides, c.skin);
}

} // namespace quadface
