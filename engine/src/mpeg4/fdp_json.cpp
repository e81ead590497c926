// FDP position files ("quadface.fdps"): see mpeg4.hpp for the layout.
#include "io/json_file.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/mpeg4.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace quadface {
using nlohmann::json;

namespace {

[[noreturn]] void fail(std::string_view source, const std::string& field, const std::string& what) {
    throw_input(std::string(source) + ": " + field + " " + what);
}

} // namespace

FdpPositions fdp_positions_from_json(std::string_view text, std::string_view source) {
    const json doc = parse_json_text(text, source);
    if (!doc.is_object()) {
        fail(source, "document", "must be an object");
    }
    for (const auto& [key, value] : doc.items()) {
        if (key != "schema" && key != "version" && key != "provenance" && key != "points") {
            fail(source, key, "is an unknown key (expected schema, version, provenance, points)");
        }
    }
    if (!doc.contains("schema") || doc["schema"] != "quadface.fdps") {
        fail(source, "schema", "must be \"quadface.fdps\"");
    }
    if (!doc.contains("version") || !doc["version"].is_number_integer()) {
        fail(source, "version", "is missing or not an integer");
    }
    if (doc["version"].get<long long>() != fdps_schema_version) {
        fail(source, "version",
             doc["version"].dump() + " is not supported (this build reads version " +
                 std::to_string(fdps_schema_version) + ")");
    }
    if (doc.contains("provenance")) {
        if (!doc["provenance"].is_object()) {
            fail(source, "provenance", "must be an object");
        }
        for (const auto& [key, value] : doc["provenance"].items()) {
            if (!value.is_string()) {
                fail(source, "provenance." + key, "must be a string");
            }
        }
    }
    if (!doc.contains("points") || !doc["points"].is_object()) {
        fail(source, "points", "is missing or not an object");
    }
    const json& points = doc["points"];
    if (points.empty()) {
        fail(source, "points", "is empty");
    }
    FdpPositions out;
    for (const auto& [key, value] : points.items()) {
        const std::string field = "points." + key;
        const auto id = FdpId::parse(key);
        if (!id) {
            fail(source, field, "is not a standard MPEG-4 feature point (2.1 .. 11.6)");
        }
        if (!value.is_array() || value.size() != 3) {
            fail(source, field, "must be an array of 3 numbers [x, y, z]");
        }
        glm::dvec3 p{0.0};
        for (glm::length_t c = 0; c < 3; ++c) {
            const json& v = value[static_cast<std::size_t>(c)];
            if (!v.is_number()) {
                fail(source, field + "[" + std::to_string(c) + "]", "must be a number");
            }
            p[c] = v.get<double>();
            if (!std::isfinite(p[c])) {
                fail(source, field + "[" + std::to_string(c) + "]", "is not finite");
            }
        }
        out.emplace(*id, p);
    }
    return out;
}

FdpPositions read_fdp_positions_file(const std::string& path) {
    return fdp_positions_from_json(read_text_file(path), path);
}

std::string fdp_positions_to_json(const FdpPositions& points) {
    json doc;
    doc["schema"] = "quadface.fdps";
    doc["version"] = fdps_schema_version;
    json out = json::object();
    for (const auto& [id, p] : points) {
        out[id.to_string()] = json::array({p.x, p.y, p.z});
    }
    doc["points"] = out;
    return doc.dump(2) + "\n";
}

} // namespace quadface
