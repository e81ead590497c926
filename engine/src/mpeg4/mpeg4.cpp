#include "quadface/error.hpp"
#include "quadface/mpeg4.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace quadface {

namespace {

// Points per FDP group 2..11 (mpeg4.md §2, from the _MPEG4ELEMENTS_H header; 84 in all).
constexpr std::array<int, 12> group_size{0, 0, 14, 14, 6, 4, 4, 1, 10, 15, 10, 6};

std::optional<int> parse_small_number(std::string_view text) {
    // One or two digits, no sign, no leading zero: "2.10" and "2.1" are different points, so
    // "2.01" must not quietly mean 2.1.
    if (text.empty() || text.size() > 2 || (text.size() == 2 && text[0] == '0')) {
        return std::nullopt;
    }
    int value = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || ptr != text.data() + text.size()) {
        return std::nullopt;
    }
    return value;
}

const glm::dvec3& require_point(const FdpPositions& points, FdpId id, std::string_view source,
                                std::string_view purpose) {
    auto it = points.find(id);
    if (it == points.end()) {
        throw_input(std::string(source) + ": FDP " + id.to_string() + " is missing (needed for " +
                    std::string(purpose) + ")");
    }
    const glm::dvec3& p = it->second;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw_input(std::string(source) + ": FDP " + id.to_string() + " is not finite");
    }
    return p;
}

} // namespace

std::string FdpId::to_string() const {
    return std::to_string(static_cast<int>(group)) + "." + std::to_string(static_cast<int>(index));
}

std::optional<FdpId> FdpId::parse(std::string_view text) {
    const auto dot = text.find('.');
    if (dot == std::string_view::npos) {
        return std::nullopt;
    }
    const auto group = parse_small_number(text.substr(0, dot));
    const auto index = parse_small_number(text.substr(dot + 1));
    if (!group || !index) {
        return std::nullopt;
    }
    const FdpId id{static_cast<std::uint8_t>(*group), static_cast<std::uint8_t>(*index)};
    if (!is_standard_fdp(id)) {
        return std::nullopt;
    }
    return id;
}

bool is_standard_fdp(FdpId id) {
    return id.group >= 2 && id.group <= 11 && id.index >= 1 &&
           id.index <= group_size[id.group];
}

std::string_view fap_unit_name(FapUnit unit) {
    switch (unit) {
    case FapUnit::None:
        return "none";
    case FapUnit::IRISD:
        return "IRISD";
    case FapUnit::ES:
        return "ES";
    case FapUnit::ENS:
        return "ENS";
    case FapUnit::MNS:
        return "MNS";
    case FapUnit::MW:
        return "MW";
    case FapUnit::AU:
        return "AU";
    }
    return "none";
}

const FapInfo& fap_info(int number) {
    if (number < 1 || number > static_cast<int>(fap_count)) {
        throw_usage("FAP number " + std::to_string(number) + " is not in 1..68");
    }
    return fap_table()[static_cast<std::size_t>(number - 1)];
}

std::optional<int> fap_from_name(std::string_view name) {
    for (const FapInfo& fap : fap_table()) {
        if (fap.name == name) {
            return fap.number;
        }
    }
    return std::nullopt;
}

double Fapu::unit(FapUnit u) const {
    constexpr double per = 1.0 / 1024.0;
    switch (u) {
    case FapUnit::IRISD:
        return irisd0 * per;
    case FapUnit::ES:
        return es0 * per;
    case FapUnit::ENS:
        return ens0 * per;
    case FapUnit::MNS:
        return mns0 * per;
    case FapUnit::MW:
        return mw0 * per;
    case FapUnit::AU:
        return 1e-5; // mpeg4.md §1 notes: the angle unit is 1e-5 rad
    case FapUnit::None:
        break;
    }
    return 0.0;
}

Fapu compute_fapu(const FdpPositions& neutral, std::string_view source) {
    // The standard's definitions (mpeg4.md §3) are differences of x or y coordinates on a neutral
    // face whose axes are the world's. Measuring them along the face frame's axes gives the same
    // numbers for such a head and stays right for a head modelled slightly turned or tilted.
    const FaceFrame frame = face_frame_from_fdps(neutral, source);
    auto along = [&](FdpId a, FdpId b, const glm::dvec3& axis, std::string_view what) {
        const glm::dvec3 pa = require_point(neutral, a, source, what);
        const glm::dvec3 pb = require_point(neutral, b, source, what);
        const double d = glm::dot(pa - pb, axis);
        if (!(d > 0.0)) {
            throw_input(std::string(source) + ": " + std::string(what) + " = " + a.to_string() +
                        " - " + b.to_string() + " is not positive (" + std::to_string(d) +
                        "); check the FDP positions and that the face looks along +z, y up");
        }
        return d;
    };
    Fapu fapu;
    fapu.irisd0 = along({3, 1}, {3, 3}, frame.y_axis, "IRISD0");
    fapu.es0 = along({3, 5}, {3, 6}, frame.x_axis, "ES0");
    fapu.ens0 = along({3, 5}, {9, 15}, frame.y_axis, "ENS0");
    fapu.mns0 = along({9, 15}, {2, 2}, frame.y_axis, "MNS0");
    fapu.mw0 = along({8, 3}, {8, 4}, frame.x_axis, "MW0");
    return fapu;
}

glm::dvec3 FaceFrame::to_face(glm::dvec3 model) const {
    const glm::dvec3 d = model - origin;
    return glm::dvec3{glm::dot(d, x_axis), glm::dot(d, y_axis), glm::dot(d, z_axis)} / scale;
}

glm::dvec3 FaceFrame::to_model(glm::dvec3 face) const {
    return origin + scale * (face.x * x_axis + face.y * y_axis + face.z * z_axis);
}

glm::dvec3 FaceFrame::direction_to_model(glm::dvec3 face_direction) const {
    return face_direction.x * x_axis + face_direction.y * y_axis + face_direction.z * z_axis;
}

FaceFrame face_frame_from_fdps(const FdpPositions& neutral, std::string_view source) {
    const glm::dvec3 left = require_point(neutral, {3, 5}, source, "the face frame");
    const glm::dvec3 right = require_point(neutral, {3, 6}, source, "the face frame");
    const glm::dvec3 pupil_line = left - right;
    const double es = glm::length(pupil_line);
    if (!(es > 0.0) || !std::isfinite(es)) {
        throw_input(std::string(source) + ": pupils 3.5 and 3.6 coincide; no face frame");
    }
    FaceFrame frame;
    frame.origin = 0.5 * (left + right);
    frame.x_axis = pupil_line / es;
    // Up is the model's +y made orthogonal to the pupil line, so a head with a rolled pupil line
    // still gets a right-handed orthonormal frame.
    const glm::dvec3 model_up{0, 1, 0};
    const glm::dvec3 up = model_up - glm::dot(model_up, frame.x_axis) * frame.x_axis;
    const double up_length = glm::length(up);
    if (up_length < 1e-6) {
        throw_input(std::string(source) + ": the pupil line 3.6 -> 3.5 is vertical; the face must "
                                          "be upright (y up) with 3.5 on its left (+x)");
    }
    if (frame.x_axis.x <= 0.0) {
        throw_input(std::string(source) + ": the left pupil 3.5 is not on the face's left (+x) of "
                                          "3.6; is the head mirrored or facing -z?");
    }
    frame.y_axis = up / up_length;
    frame.z_axis = glm::cross(frame.x_axis, frame.y_axis);
    frame.scale = es;
    return frame;
}

void FapFrame::set(int fap_number, double v) {
    const FapInfo& info = fap_info(fap_number);
    if (!std::isfinite(v)) {
        throw_usage("FAP " + std::to_string(fap_number) + " (" + std::string(info.name) +
                    "): value is not finite");
    }
    const auto i = static_cast<std::size_t>(fap_number - 1);
    value[i] = v;
    mask.set(i);
}

double FapFrame::get(int fap_number) const {
    fap_info(fap_number);
    const auto i = static_cast<std::size_t>(fap_number - 1);
    return mask.test(i) ? value[i] : 0.0;
}

bool FapFrame::has(int fap_number) const {
    fap_info(fap_number);
    return mask.test(static_cast<std::size_t>(fap_number - 1));
}

} // namespace quadface
