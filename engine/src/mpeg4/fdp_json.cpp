// FDP position files ("quadface.fdps"): see mpeg4.hpp for the layout.
#include "io/json_reader.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/mpeg4.hpp"

#include <nlohmann/json.hpp>

namespace quadface {
using nlohmann::json;

FdpPositions fdp_positions_from_json(std::string_view text, std::string_view source) {
    const JsonDocument doc = JsonDocument::parse(text, std::string(source));
    const JsonField root = doc.root();
    root.only_keys({"schema", "version", "provenance", "points"});
    expect_header(root, "quadface.fdps", fdps_schema_version);
    if (const auto provenance = root.find("provenance")) {
        for (const auto& [key, value] : provenance->members()) {
            value.string(true);
        }
    }
    const auto points = root.at("points").members();
    if (points.empty()) {
        root.at("points").fail("is empty");
    }
    FdpPositions out;
    for (const auto& [key, value] : points) {
        const auto id = FdpId::parse(key);
        if (!id) {
            value.fail("is not a standard MPEG-4 feature point (2.1 .. 11.6)");
        }
        out.emplace(*id, value.vec3());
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
