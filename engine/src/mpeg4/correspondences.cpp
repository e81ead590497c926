// Correspondence files for fitting (schema "quadface.correspondences", version 1; documented in
// docs/formats.md "Correspondence files").
#include "io/json_file.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/landmarks.hpp"

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace quadface {

namespace {

using nlohmann::json;

constexpr int correspondence_schema_version = 1;
// Coordinates beyond this are not positions on a face in any unit a head is modelled in.
constexpr double max_coordinate = 1e7;

struct Ctx {
    std::string_view source;
    [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
        throw_input(std::string(source) + ": " + field + ": " + problem);
    }
};

void only_keys(const json& object, std::initializer_list<std::string_view> keys, const Ctx& ctx,
               const std::string& field) {
    for (const auto& [key, value] : object.items()) {
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
            ctx.fail(field.empty() ? key : field + "." + key, "unknown key");
        }
    }
}

double finite_number(const json& value, const Ctx& ctx, const std::string& field) {
    if (!value.is_number()) {
        ctx.fail(field, "must be a number");
    }
    const double v = value.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > max_coordinate) {
        ctx.fail(field, "is not a finite number of at most 1e7");
    }
    return v;
}

glm::dvec3 vector_of(const json& value, std::size_t size, const Ctx& ctx,
                     const std::string& field) {
    if (!value.is_array() || value.size() != size) {
        ctx.fail(field, "must be an array of " + std::to_string(size) + " numbers");
    }
    glm::dvec3 v{0.0};
    for (std::size_t i = 0; i < size; ++i) {
        v[static_cast<glm::length_t>(i)] =
            finite_number(value[i], ctx, field + "[" + std::to_string(i) + "]");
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

ModelFrame read_frame(const json& frame, const Ctx& ctx) {
    if (!frame.is_object()) {
        ctx.fail("frame", "must be an object");
    }
    ModelFrame f;
    if (frame.contains("left_pupil") || frame.contains("right_pupil")) {
        only_keys(frame, {"left_pupil", "right_pupil"}, ctx, "frame");
        if (!frame.contains("left_pupil") || !frame.contains("right_pupil")) {
            ctx.fail("frame", "needs both left_pupil and right_pupil (FDP 3.5 and 3.6)");
        }
        const glm::dvec3 left = vector_of(frame["left_pupil"], 3, ctx, "frame.left_pupil");
        const glm::dvec3 right = vector_of(frame["right_pupil"], 3, ctx, "frame.right_pupil");
        // DESIGN.md face frame: origin between the pupils, x towards the face's left, y up
        // (the model's +y made orthogonal to x), unit = pupil distance.
        const glm::dvec3 d = left - right;
        f.scale = glm::length(d);
        if (!(f.scale > 0.0)) {
            ctx.fail("frame", "left_pupil and right_pupil coincide");
        }
        f.x = d / f.scale;
        const glm::dvec3 up = glm::dvec3{0, 1, 0} - f.x.y * f.x;
        if (glm::length(up) < 1e-6) {
            ctx.fail("frame", "the pupil line is vertical: no up direction");
        }
        f.y = glm::normalize(up);
        f.origin = 0.5 * (left + right);
        return f;
    }
    only_keys(frame, {"origin", "x_axis", "y_axis", "scale"}, ctx, "frame");
    for (const char* key : {"origin", "x_axis", "y_axis", "scale"}) {
        if (!frame.contains(key)) {
            ctx.fail(std::string("frame.") + key,
                     "is missing (give origin, x_axis, y_axis, scale, or left_pupil and "
                     "right_pupil)");
        }
    }
    f.origin = vector_of(frame["origin"], 3, ctx, "frame.origin");
    f.x = vector_of(frame["x_axis"], 3, ctx, "frame.x_axis");
    f.y = vector_of(frame["y_axis"], 3, ctx, "frame.y_axis");
    f.scale = finite_number(frame["scale"], ctx, "frame.scale");
    if (!(f.scale > 0.0)) {
        ctx.fail("frame.scale", "must be > 0");
    }
    if (std::fabs(glm::length(f.x) - 1.0) > 1e-6 || std::fabs(glm::length(f.y) - 1.0) > 1e-6 ||
        std::fabs(glm::dot(f.x, f.y)) > 1e-6) {
        ctx.fail("frame", "x_axis and y_axis must be orthogonal unit vectors");
    }
    return f;
}

} // namespace

CorrespondenceSet parse_correspondences(std::string_view text, std::string_view source) {
    const Ctx ctx{source};
    const json doc = parse_json_text(text, source);
    if (!doc.is_object()) {
        ctx.fail("document", "must be an object");
    }
    only_keys(doc, {"schema", "version", "expression", "space", "frame", "points"}, ctx, "");
    if (!doc.contains("schema") || doc["schema"] != "quadface.correspondences") {
        ctx.fail("schema", "must be \"quadface.correspondences\"");
    }
    if (!doc.contains("version") || !doc["version"].is_number_integer() ||
        doc["version"].get<long long>() != correspondence_schema_version) {
        ctx.fail("version", "must be 1");
    }
    CorrespondenceSet set;
    set.source = std::string(source);
    if (doc.contains("expression")) {
        if (!doc["expression"].is_string() || doc["expression"].get<std::string>().empty()) {
            ctx.fail("expression", "must be a non-empty string");
        }
        set.expression = doc["expression"].get<std::string>();
    }
    std::string space = "face";
    if (doc.contains("space")) {
        if (!doc["space"].is_string() || (doc["space"] != "face" && doc["space"] != "model")) {
            ctx.fail("space", "must be \"face\" or \"model\"");
        }
        space = doc["space"].get<std::string>();
    }
    const bool model = space == "model";
    ModelFrame frame;
    if (model) {
        if (!doc.contains("frame")) {
            ctx.fail("frame", "is required when space is \"model\"");
        }
        frame = read_frame(doc["frame"], ctx);
    } else if (doc.contains("frame")) {
        ctx.fail("frame", "is only meaningful with \"space\": \"model\"");
    }
    if (!doc.contains("points") || !doc["points"].is_array() || doc["points"].empty()) {
        ctx.fail("points", "is missing or not a non-empty array");
    }
    const json& points = doc["points"];
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string field = "points[" + std::to_string(i) + "]";
        const json& p = points[i];
        if (!p.is_object()) {
            ctx.fail(field, "must be an object");
        }
        only_keys(p, {"fdp", "region", "regions", "neutral", "expressive", "weight"}, ctx, field);
        Correspondence c;
        std::string label = std::string(source) + ": " + field;
        const int membership = (p.contains("fdp") ? 1 : 0) + (p.contains("region") ? 1 : 0) +
                               (p.contains("regions") ? 1 : 0);
        if (membership != 1) {
            ctx.fail(field, "needs exactly one of \"fdp\", \"region\" or \"regions\"");
        }
        if (p.contains("fdp")) {
            if (!p["fdp"].is_string()) {
                ctx.fail(field + ".fdp", "must be a string such as \"4.1\"");
            }
            const std::string text_id = p["fdp"].get<std::string>();
            const auto id = FdpId::parse(text_id);
            if (!id) {
                ctx.fail(field + ".fdp", "unknown FDP '" + text_id + "'");
            }
            const auto regions = regions_of_fdp(*id);
            if (regions.empty()) {
                ctx.fail(field + ".fdp",
                         "FDP " + text_id + " belongs to no region; give \"region\" instead");
            }
            for (const Region r : regions) {
                c.region_weights[region_index(r)] = 1.0;
            }
            label += " (" + text_id + ")";
        } else if (p.contains("region")) {
            if (!p["region"].is_string()) {
                ctx.fail(field + ".region", "must be a region name");
            }
            const auto r = region_from_name(p["region"].get<std::string>());
            if (!r) {
                ctx.fail(field + ".region",
                         "unknown region '" + p["region"].get<std::string>() + "'");
            }
            c.region_weights[region_index(*r)] = 1.0;
        } else {
            const json& regions = p["regions"];
            if (!regions.is_object() || regions.empty()) {
                ctx.fail(field + ".regions", "must be an object of region weights");
            }
            for (const auto& [name, weight] : regions.items()) {
                const auto r = region_from_name(name);
                if (!r) {
                    ctx.fail(field + ".regions." + name, "unknown region");
                }
                const double w = finite_number(weight, ctx, field + ".regions." + name);
                if (w < 0.0) {
                    ctx.fail(field + ".regions." + name, "must be >= 0");
                }
                c.region_weights[region_index(*r)] = w;
            }
        }
        for (const char* key : {"neutral", "expressive"}) {
            if (!p.contains(key)) {
                ctx.fail(field + "." + key, "is missing");
            }
            const glm::dvec3 v = vector_of(p[key], model ? 3 : 2, ctx, field + "." + key);
            const glm::dvec2 face = model ? frame.to_face(v) : glm::dvec2{v.x, v.y};
            (std::string_view(key) == "neutral" ? c.neutral : c.expressive) = face;
        }
        if (p.contains("weight")) {
            c.weight = finite_number(p["weight"], ctx, field + ".weight");
            if (c.weight < 0.0) {
                ctx.fail(field + ".weight", "must be >= 0");
            }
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
