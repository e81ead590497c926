// Correspondence files for fitting (schema "quadface.correspondences", version 1; documented in
// docs/formats.md "Correspondence files").
#include "io/json_reader.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/landmarks.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace quadface {

namespace {

constexpr int correspondence_schema_version = 1;
// Coordinates beyond this are not positions on a face in any unit a head is modelled in.
constexpr double max_coordinate = 1e7;

double coordinate(const JsonField& field) {
    const double v = field.number();
    if (std::fabs(v) > max_coordinate) {
        field.fail("is not a finite number of at most 1e7");
    }
    return v;
}

glm::dvec3 vector_of(const JsonField& field, std::size_t size) {
    if (!field.json().is_array() || field.json().size() != size) {
        field.fail("must be an array of " + std::to_string(size) + " numbers");
    }
    const auto components = field.elements(size, size);
    glm::dvec3 v{0.0};
    for (std::size_t i = 0; i < size; ++i) {
        v[static_cast<glm::length_t>(i)] = coordinate(components[i]);
    }
    return v;
}

double non_negative(const JsonField& field) {
    const double v = coordinate(field);
    if (v < 0.0) {
        field.fail("must be >= 0");
    }
    return v;
}

struct ModelFrame {
    glm::dvec3 origin{0.0}, x{1, 0, 0}, y{0, 1, 0};
    double scale = 1.0;

    glm::dvec2 to_face(glm::dvec3 p) const {
        const glm::dvec3 r = p - origin;
        return glm::dvec2{glm::dot(r, x), glm::dot(r, y)} / scale;
    }
};

ModelFrame read_frame(const JsonField& frame) {
    ModelFrame f;
    if (frame.has("left_pupil") || frame.has("right_pupil")) {
        frame.only_keys({"left_pupil", "right_pupil"});
        if (!frame.has("left_pupil") || !frame.has("right_pupil")) {
            frame.fail("needs both left_pupil and right_pupil (FDP 3.5 and 3.6)");
        }
        const glm::dvec3 left = vector_of(frame.at("left_pupil"), 3);
        const glm::dvec3 right = vector_of(frame.at("right_pupil"), 3);
        // DESIGN.md face frame: origin between the pupils, x towards the face's left, y up
        // (the model's +y made orthogonal to x), unit = pupil distance.
        const glm::dvec3 d = left - right;
        f.scale = glm::length(d);
        if (!(f.scale > 0.0)) {
            frame.fail("has left_pupil and right_pupil at the same place");
        }
        f.x = d / f.scale;
        const glm::dvec3 up = glm::dvec3{0, 1, 0} - f.x.y * f.x;
        if (glm::length(up) < 1e-6) {
            frame.fail("has a vertical pupil line: no up direction");
        }
        f.y = glm::normalize(up);
        f.origin = 0.5 * (left + right);
        return f;
    }
    frame.only_keys({"origin", "x_axis", "y_axis", "scale"});
    for (const char* key : {"origin", "x_axis", "y_axis", "scale"}) {
        if (!frame.has(key)) {
            frame.fail(std::string("needs ") + key +
                       " (give origin, x_axis, y_axis, scale, or left_pupil and right_pupil)");
        }
    }
    f.origin = vector_of(frame.at("origin"), 3);
    f.x = vector_of(frame.at("x_axis"), 3);
    f.y = vector_of(frame.at("y_axis"), 3);
    f.scale = coordinate(frame.at("scale"));
    if (!(f.scale > 0.0)) {
        frame.at("scale").fail("must be > 0");
    }
    if (std::fabs(glm::length(f.x) - 1.0) > 1e-6 || std::fabs(glm::length(f.y) - 1.0) > 1e-6 ||
        std::fabs(glm::dot(f.x, f.y)) > 1e-6) {
        frame.fail("needs x_axis and y_axis to be orthogonal unit vectors");
    }
    return f;
}

void read_membership(const JsonField& p, Correspondence& c, std::string& label) {
    const int membership =
        (p.has("fdp") ? 1 : 0) + (p.has("region") ? 1 : 0) + (p.has("regions") ? 1 : 0);
    if (membership != 1) {
        p.fail("needs exactly one of \"fdp\", \"region\" or \"regions\"");
    }
    if (const auto fdp = p.find("fdp")) {
        if (!fdp->json().is_string()) {
            fdp->fail("must be a string such as \"4.1\"");
        }
        const std::string text_id = fdp->string(true);
        const auto id = FdpId::parse(text_id);
        if (!id) {
            fdp->fail("names an unknown FDP '" + text_id + "'");
        }
        const auto regions = regions_of_fdp(*id);
        if (regions.empty()) {
            fdp->fail("FDP " + text_id + " belongs to no region; give \"region\" instead");
        }
        for (const Region r : regions) {
            c.region_weights[region_index(r)] = 1.0;
        }
        label += " (" + text_id + ")";
    } else if (const auto region = p.find("region")) {
        const std::string name = region->string(true);
        const auto r = region_from_name(name);
        if (!r) {
            region->fail("names an unknown region '" + name + "'");
        }
        c.region_weights[region_index(*r)] = 1.0;
    } else {
        const JsonField regions = p.at("regions");
        const auto members = regions.members("an object of region weights");
        if (members.empty()) {
            regions.fail("must be an object of region weights");
        }
        for (const auto& [name, weight] : members) {
            const auto r = region_from_name(name);
            if (!r) {
                weight.fail("is an unknown region");
            }
            c.region_weights[region_index(*r)] = non_negative(weight);
        }
    }
}

} // namespace

CorrespondenceSet parse_correspondences(std::string_view text, std::string_view source) {
    const JsonDocument json_doc = JsonDocument::parse(text, std::string(source));
    const JsonField doc = json_doc.root();
    doc.only_keys({"schema", "version", "expression", "space", "frame", "points"});
    expect_header(doc, "quadface.correspondences", correspondence_schema_version);
    CorrespondenceSet set;
    set.source = std::string(source);
    if (const auto expression = doc.find("expression")) {
        set.expression = expression->string();
    }
    std::string space = "face";
    if (const auto space_field = doc.find("space")) {
        space = space_field->string(true);
        if (space != "face" && space != "model") {
            space_field->fail("must be \"face\" or \"model\"");
        }
    }
    const bool model = space == "model";
    ModelFrame frame;
    if (model) {
        if (!doc.has("frame")) {
            doc.at("frame").fail("is required when space is \"model\"");
        }
        frame = read_frame(doc.at("frame"));
    } else if (doc.has("frame")) {
        doc.at("frame").fail("is only meaningful with \"space\": \"model\"");
    }
    for (const JsonField& p : doc.at("points").elements(1)) {
        p.only_keys({"fdp", "region", "regions", "neutral", "expressive", "weight"});
        Correspondence c;
        std::string label = std::string(source) + ": " + p.path();
        read_membership(p, c, label);
        for (const char* key : {"neutral", "expressive"}) {
            const glm::dvec3 v = vector_of(p.at(key), model ? 3 : 2);
            const glm::dvec2 face = model ? frame.to_face(v) : glm::dvec2{v.x, v.y};
            (std::string_view(key) == "neutral" ? c.neutral : c.expressive) = face;
        }
        if (const auto weight = p.find("weight")) {
            c.weight = non_negative(*weight);
        }
        c.label = std::move(label);
        set.points.push_back(std::move(c));
    }
    return set;
}

CorrespondenceSet read_correspondence_file(const std::string& path) {
    return parse_correspondences(read_text_file(path), path);
}

CorrespondenceSet read_pts_correspondences(const std::string& neutral_path,
                                           const std::string& expressive_path) {
    const auto neutral = ibug_to_face_frame(read_pts_file(neutral_path), neutral_path);
    const auto expressive = ibug_to_face_frame(read_pts_file(expressive_path), expressive_path);
    CorrespondenceSet set;
    set.source = neutral_path + " -> " + expressive_path;
    set.points = ibug_correspondences(neutral, expressive);
    return set;
}

} // namespace quadface
