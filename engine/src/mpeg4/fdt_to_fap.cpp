// FDT -> FAP (paper §VI) and the region that owns each feature point (paper Fig. 4).
#include "quadface/fdt_to_fap.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace quadface {

namespace {

struct OwnerRow {
    FdpId fdp;
    Region region;
};

// Paper Fig. 4 maps the 16 muscle regions onto the FAP points; the figure is not public, so the
// mapping follows the region proposal of reference/expressions.md §1.3 (which lists the MPEG-4
// points inside or on the border of each region). §1.3 leaves shared border points open ("decide
// one owner per point"); the choices, each for the muscle that moves the point most:
// - lip corners 2.4/2.5 and 8.3/8.4 (cheek R9/R10 and mouth corner R11/R12) -> mouth_corner_*:
//   the one region whose map carries both the zygomaticus pull (AU12) and the depressor (AU15);
// - outer lower lip 8.7/8.8 (R11/R12 and R15) -> lower_lip, with the rest of the lower lip;
// - inner brows 4.1/4.2 (R1/R2, R3/R4, R13) -> brow_*: the brow maps carry AU1, AU2 and AU4 at
//   the brow itself, and the forehead maps deform the skin above it;
// - cheek bones 5.3/5.4 (R7/R8 and R9/R10) -> cheek_*: AU6 lifts the cheek;
// - chin corners 2.11/2.12 (R11/R12 and R16) -> chin; jaw corners 2.13/2.14 -> mouth_corner_*
//   (R11/R12 is "lower mouth corner / jaw side");
// - 9.15 (R13 and the upper border of R14) -> nose.
// Eye corners follow the side they belong to: 3.7/3.11 are the left eye's, 3.8/3.12 the right's.
constexpr std::array<OwnerRow, 59> owner_rows{{
    {{2, 1}, Region::Chin},
    {{2, 2}, Region::UpperLip},
    {{2, 3}, Region::LowerLip},
    {{2, 4}, Region::MouthCornerLeft},
    {{2, 5}, Region::MouthCornerRight},
    {{2, 6}, Region::UpperLip},
    {{2, 7}, Region::UpperLip},
    {{2, 8}, Region::LowerLip},
    {{2, 9}, Region::LowerLip},
    {{2, 10}, Region::Chin},
    {{2, 11}, Region::Chin},
    {{2, 12}, Region::Chin},
    {{2, 13}, Region::MouthCornerLeft},
    {{2, 14}, Region::MouthCornerRight},
    {{3, 1}, Region::UpperEyelidLeft},
    {{3, 2}, Region::UpperEyelidRight},
    {{3, 3}, Region::LowerEyelidLeft},
    {{3, 4}, Region::LowerEyelidRight},
    {{3, 7}, Region::UpperEyelidLeft},
    {{3, 8}, Region::UpperEyelidRight},
    {{3, 9}, Region::LowerEyelidLeft},
    {{3, 10}, Region::LowerEyelidRight},
    {{3, 11}, Region::UpperEyelidLeft},
    {{3, 12}, Region::UpperEyelidRight},
    {{3, 13}, Region::UpperEyelidLeft},
    {{3, 14}, Region::UpperEyelidRight},
    {{4, 1}, Region::BrowLeft},
    {{4, 2}, Region::BrowRight},
    {{4, 3}, Region::BrowLeft},
    {{4, 4}, Region::BrowRight},
    {{4, 5}, Region::BrowLeft},
    {{4, 6}, Region::BrowRight},
    {{5, 1}, Region::CheekLeft},
    {{5, 2}, Region::CheekRight},
    {{5, 3}, Region::CheekLeft},
    {{5, 4}, Region::CheekRight},
    {{8, 1}, Region::UpperLip},
    {{8, 2}, Region::LowerLip},
    {{8, 3}, Region::MouthCornerLeft},
    {{8, 4}, Region::MouthCornerRight},
    {{8, 5}, Region::UpperLip},
    {{8, 6}, Region::UpperLip},
    {{8, 7}, Region::LowerLip},
    {{8, 8}, Region::LowerLip},
    {{8, 9}, Region::UpperLip},
    {{8, 10}, Region::UpperLip},
    {{9, 1}, Region::Nose},
    {{9, 2}, Region::Nose},
    {{9, 3}, Region::Nose},
    {{9, 4}, Region::Nose},
    {{9, 5}, Region::Nose},
    {{9, 6}, Region::Nose},
    {{9, 7}, Region::Nose},
    {{9, 12}, Region::Nose},
    {{9, 13}, Region::Nose},
    {{9, 14}, Region::Nose},
    {{9, 15}, Region::Nose},
    {{11, 2}, Region::ForeheadRight},
    {{11, 3}, Region::ForeheadLeft},
}};

void require_finite(const glm::dvec3& p, std::string_view what) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw_input(std::string(what) + " is not finite");
    }
}

/// Displacement of the FAP's feature point along its direction, or nullopt when the FDT path does
/// not drive that FAP (see fdt_to_fap in the header).
std::optional<double> fap_displacement(const FapInfo& fap, const FdpPositions& before,
                                       const FdpPositions& after) {
    if (!fap.fdp || (fap.direction.x == 0.0 && fap.direction.y == 0.0)) {
        return std::nullopt;
    }
    if (!find_owner_region(*fap.fdp)) {
        return std::nullopt;
    }
    auto b = before.find(*fap.fdp);
    auto a = after.find(*fap.fdp);
    if (b == before.end() || a == after.end()) {
        return std::nullopt;
    }
    return glm::dot(a->second - b->second, fap.direction);
}

// The vertical FAPs of the lower lip (inner 5, 10, 11; outer 52, 57, 58) and the chin boss (18),
// all "up" in MNS.
bool rides_on_jaw(int fap) {
    return fap == 5 || fap == 10 || fap == 11 || fap == 18 || fap == 52 || fap == 57 || fap == 58;
}

} // namespace

std::optional<Region> find_owner_region(FdpId fdp) {
    for (const OwnerRow& row : owner_rows) {
        if (row.fdp == fdp) {
            return row.region;
        }
    }
    return std::nullopt;
}

Region owner_region(FdpId fdp) {
    if (auto region = find_owner_region(fdp)) {
        return *region;
    }
    throw_usage("FDP " + fdp.to_string() + " is not in any FDT region");
}

NeutralFace make_neutral_face(const FdpPositions& model_points, const FaceFrame& frame,
                              const Fapu& model_fapu) {
    if (!(frame.scale > 0.0) || !std::isfinite(frame.scale)) {
        throw_usage("face frame scale must be a positive finite number");
    }
    NeutralFace face;
    for (const auto& [id, p] : model_points) {
        require_finite(p, "FDP " + id.to_string());
        face.face_points.emplace(id, frame.to_face(p));
    }
    face.fapu = Fapu{model_fapu.irisd0 / frame.scale, model_fapu.es0 / frame.scale,
                     model_fapu.ens0 / frame.scale, model_fapu.mns0 / frame.scale,
                     model_fapu.mw0 / frame.scale};
    return face;
}

NeutralFace make_neutral_face(const FdpPositions& model_points, std::string_view source) {
    return make_neutral_face(model_points, face_frame_from_fdps(model_points, source),
                             compute_fapu(model_points, source));
}

FdpPositions apply_fdt(const Fdt& fdt, const NeutralFace& neutral) {
    FdpPositions out;
    for (const auto& [id, p] : neutral.face_points) {
        if (auto weights = neutral.region_weights.find(id); weights != neutral.region_weights.end()) {
            double total = 0.0;
            glm::dvec2 moved{0.0};
            for (std::size_t r = 0; r < region_count; ++r) {
                if (weights->second[r] > 0.0) {
                    moved += weights->second[r] * fdt.regions[r].apply({p.x, p.y});
                    total += weights->second[r];
                }
            }
            if (total > 0.0) {
                // Weights sum to 1 on face vertices; a fringe vertex keeps the rest unmoved.
                moved += (1.0 - total) * glm::dvec2{p.x, p.y};
                if (auto q = neutral.slide_axes.find(id); q != neutral.slide_axes.end()) {
                    const glm::dvec2 d = moved - glm::dvec2{p.x, p.y};
                    moved -= glm::dot(d, q->second) * q->second; // as the deformer (issue 15)
                }
                out.emplace(id, glm::dvec3{moved.x, moved.y, p.z});
                continue;
            }
        }
        const auto region = find_owner_region(id);
        if (!region) {
            out.emplace(id, p);
            continue;
        }
        const glm::dvec2 moved = fdt.map(*region).apply({p.x, p.y});
        out.emplace(id, glm::dvec3{moved.x, moved.y, p.z});
    }
    return out;
}

double get_fap_value_y(double p, const LinearRange& range) {
    if (!std::isfinite(p) || !std::isfinite(range.y_min) || !std::isfinite(range.y_max) ||
        !std::isfinite(range.fap_min) || !std::isfinite(range.fap_max)) {
        throw_usage("getFAPValueY: inputs must be finite");
    }
    const double y_range = range.y_max - range.y_min;
    if (!(y_range > 0.0)) {
        throw_usage("getFAPValueY: empty displacement range [" + std::to_string(range.y_min) +
                    ", " + std::to_string(range.y_max) + "]");
    }
    const double ratio = (p - range.y_min) / y_range;
    return ratio * (range.fap_max - range.fap_min) + range.fap_min;
}

LinearRanges calibrate_linear_ranges(std::span<const Fdt> expressions,
                                     const NeutralFace& neutral) {
    std::array<double, fap_count> scale{};
    for (const Fdt& fdt : expressions) {
        const FdpPositions moved = apply_fdt(fdt, neutral);
        for (const FapInfo& fap : fap_table()) {
            const auto d = fap_displacement(fap, neutral.face_points, moved);
            if (!d) {
                continue;
            }
            const double end = *d > 0.0 ? fap.range_max : fap.range_min;
            if (end == 0.0 || *d == 0.0) {
                continue;
            }
            auto& s = scale[static_cast<std::size_t>(fap.number - 1)];
            s = std::max(s, *d / end);
        }
    }
    LinearRanges ranges{};
    for (const FapInfo& fap : fap_table()) {
        const auto i = static_cast<std::size_t>(fap.number - 1);
        ranges[i].fap_min = fap.range_min;
        ranges[i].fap_max = fap.range_max;
        ranges[i].y_min = scale[i] * fap.range_min;
        ranges[i].y_max = scale[i] * fap.range_max;
    }
    return ranges;
}

FapFrame fdt_to_fap(const Fdt& fdt, const NeutralFace& neutral, FapMapping mapping) {
    if (mapping == FapMapping::LinearRange && !neutral.linear_ranges) {
        throw_usage("the linear-range FAP mapping needs calibrated ranges "
                    "(calibrate_linear_ranges over the expression library)");
    }
    const FdpPositions moved = apply_fdt(fdt, neutral);
    // The lower lip and the chin boss ride on the jaw: a FAP player moves them by open_jaw and
    // adds their own FAPs on top (reference/mpeg4.md §5: Greta's jaw bone carries the lower lip
    // bones; Xface's jaw area covers the lower lip). Their values are therefore measured against
    // the jaw, not the neutral face: the chin's drop (FAP 3's displacement) is taken out, or the
    // lower lip of an open mouth moved twice as far as the FDT moved it and dropped below the
    // chin into a V (issue 14).
    const auto jaw_drop = fap_displacement(fap_info(3), neutral.face_points, moved);
    const double drop = jaw_drop ? std::max(*jaw_drop, 0.0) : 0.0;
    FapFrame frame;
    for (const FapInfo& fap : fap_table()) {
        auto d = fap_displacement(fap, neutral.face_points, moved);
        if (!d) {
            continue;
        }
        if (mapping == FapMapping::Standard && rides_on_jaw(fap.number)) {
            // "Up" FAPs: the jaw's drop is a negative displacement along them. (The paper's
            // linear ranges are calibrated on the points' own displacements, so they keep them.)
            *d += drop;
        }
        double value = 0.0;
        if (mapping == FapMapping::Standard) {
            const double unit = neutral.fapu.unit(fap.unit);
            if (!(unit > 0.0)) {
                throw_usage("FAP " + std::to_string(fap.number) + " (" + std::string(fap.name) +
                            "): FAPU " + std::string(fap_unit_name(fap.unit)) +
                            " of the neutral face is not positive");
            }
            value = *d / unit;
        } else {
            const LinearRange& range = (*neutral.linear_ranges)[static_cast<std::size_t>(
                fap.number - 1)];
            if (range.y_max <= range.y_min) {
                if (std::abs(*d) > 1e-12) {
                    throw_usage("FAP " + std::to_string(fap.number) + " (" +
                                std::string(fap.name) + ") moves under '" + fdt.expression +
                                "' but its linear range is empty; calibrate with a set of "
                                "expressions that contains it");
                }
                continue;
            }
            value = get_fap_value_y(*d, range);
        }
        if (!fap.bidirectional) {
            value = std::max(value, 0.0);
        }
        if (!std::isfinite(value)) {
            throw_usage("FAP " + std::to_string(fap.number) + " of '" + fdt.expression +
                        "' is not finite");
        }
        frame.set(fap.number, value);
    }
    return frame;
}

} // namespace quadface
