#pragma once
// What the FAP influence fields' builders share (fap_fields.cpp, fap_fields_lids.cpp): the
// falloffs, the feature lines traced between FDPs on the skin, and the dense weight accumulator.
// Private to engine/src/head.
#include "head/fap_fields.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace quadface::head_detail::fap_fields_impl {

/// 1 at t <= 0, 0 at t >= 1, a C1 ramp between (steepest slope 4/3, see fap_fields.cpp).
double fall(double t);
/// 0 at t <= 0, 1 at t >= 1, a smoothstep between.
double smooth(double t);
FdpId id(int g, int i);

// ES0: the distance from the lower lid margin over which a lifted cheek (41/42) fades out. The
// cheek moves up, so a fade steeper than 1 / the lift folds the skin under the lid: over 0.25
// ES0, lift_cheek = 450 ENS alone flipped 154 (MakeHuman) and 246 (ICT) triangles there; over 0.7
// none (900 still flips 14 and 111).
inline constexpr double cheek_lid_fade = 0.7;

struct Line {
    std::vector<std::uint32_t> vertices;
    std::vector<double> arc;      ///< model units from the first knot
    std::vector<double> knot_arc; ///< arc length of each knot
};

struct Helper {
    const FieldContext& c;
    std::size_t n() const { return c.head.mesh.vertex_count(); }
    std::uint32_t vertex(FdpId f) const {
        const auto it = c.head.fdp_vertex.find(f);
        if (it == c.head.fdp_vertex.end()) {
            throw_input(c.source + ": the FAP fields need feature point " + f.to_string());
        }
        return it->second;
    }
    glm::dvec3 pos(std::size_t v) const { return glm::dvec3(c.head.mesh.positions[v]); }
    glm::dvec3 face(std::size_t v) const { return c.head.frame.to_face(pos(v)); }
    double fdp_distance(FdpId a, FdpId b) const {
        return glm::distance(pos(vertex(a)), pos(vertex(b)));
    }

    Line trace(std::span<const FdpId> knots, std::vector<std::uint8_t> allowed) const {
        Line line;
        for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
            const std::uint32_t a = vertex(knots[k]), b = vertex(knots[k + 1]);
            allowed[a] = allowed[b] = 1;
            const auto path = geodesic_path(c.graph, a, b, allowed);
            if (path.empty()) {
                throw_input(c.source + ": no skin path from feature point " + knots[k].to_string() +
                            " to " + knots[k + 1].to_string());
            }
            if (line.vertices.empty()) {
                line.vertices.push_back(a);
                line.arc.push_back(0.0);
                line.knot_arc.push_back(0.0);
            }
            for (std::size_t i = 1; i < path.size(); ++i) {
                line.arc.push_back(line.arc.back() + glm::distance(pos(path[i - 1]), pos(path[i])));
                line.vertices.push_back(path[i]);
            }
            line.knot_arc.push_back(line.arc.back());
        }
        return line;
    }
};

struct LineField {
    std::vector<double> d;              ///< geodesic distance to the line
    std::vector<std::uint32_t> nearest; ///< index into Line::vertices (no_seed where unreached)
};
LineField line_field(const Helper& h, const Line& line, std::span<const std::uint8_t> allowed,
                     double reach);

// Dense accumulator: n × 68 weights.
struct Accumulator {
    std::size_t n;
    std::vector<float> w;
    explicit Accumulator(std::size_t count) : n(count), w(count * fap_count, 0.0f) {}
    void add(std::size_t v, int fap, double weight) {
        if (weight > 0.0) {
            w[v * fap_count + static_cast<std::size_t>(fap - 1)] += static_cast<float>(weight);
        }
    }
};

/// The skin nearer `own` than `other` (plus `tolerance`).
std::vector<std::uint8_t> side_mask(const FieldContext& c, const std::vector<double>& own,
                                    const std::vector<double>& other, double tolerance);
/// Margin knots of an eye (0 left) and margin (0 upper).
std::array<FdpId, 3> lid_knots(int eye, int m);
/// Where each margin's field of an eye may reach: [0] upper, [1] lower.
std::array<std::vector<std::uint8_t>, 2> lid_allowed(const FieldContext& c,
                                                     const FeatureSides& sides, int eye);

/// The lid FAPs 19-22 (fap_fields_lids.cpp); `lower_lid_field` gets each eye's distance from its
/// lower margin, for the cheek FAPs.
void lids(const Helper& h, const FeatureSides& sides, Accumulator& acc,
          std::array<std::vector<double>, 2>& lower_lid_field);

/// raise_nose (63) over the FDT's nose region (fap_fields_nose.cpp); `lower_lid_field` as lids
/// gives it.
void raise_nose(const Helper& h, const FeatureSides& sides,
                const std::array<std::vector<double>, 2>& lower_lid_field, Accumulator& acc);

} // namespace quadface::head_detail::fap_fields_impl
