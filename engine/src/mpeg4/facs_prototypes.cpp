#include "quadface/facs_prototypes.hpp"

#include "io/json_file.hpp"
#include "mpeg4/number_key.hpp"
#include "quadface/error.hpp"

#include <cmath>

namespace quadface {
using nlohmann::json;

namespace {

int au_number(const std::string& key, const std::string& where) {
    return mpeg4_detail::parse_number_key(key, where, 1, 99, "an AU number");
}

bool has_string(const json& object, const char* key) {
    return object.is_object() && object.contains(key) && object[key].is_string() &&
           !object[key].get<std::string>().empty();
}

} // namespace

FacsPrototypes load_facs_prototypes(const std::string& path) {
    const json doc = read_json_file(path);
    if (!doc.is_object() || !doc.contains("schema") ||
        doc["schema"] != "quadface.facs-prototypes") {
        throw_input(path + ": schema must be \"quadface.facs-prototypes\"");
    }
    if (!doc.contains("version") || doc["version"] != 1) {
        throw_input(path + ": version is missing or not supported (expected 1)");
    }
    if (!doc.contains("intensity_scale") || !doc["intensity_scale"].is_object()) {
        throw_input(path + ": intensity_scale is missing or not an object");
    }
    const json& scale = doc["intensity_scale"];
    std::map<std::string, double> letters;
    for (const char* letter : {"A", "B", "C", "D", "E"}) {
        const std::string where = path + ": intensity_scale." + letter;
        if (!scale.contains(letter) || !scale[letter].is_number() ||
            !std::isfinite(scale[letter].get<double>()) || scale[letter].get<double>() <= 0.0 ||
            scale[letter].get<double>() > 1.0) {
            throw_input(where + " must be a number in (0, 1]");
        }
        letters[letter] = scale[letter].get<double>();
    }
    if (!doc.contains("expressions") || !doc["expressions"].is_object()) {
        throw_input(path + ": expressions is missing or not an object");
    }
    FacsPrototypes prototypes;
    for (const auto& [name, expression] : doc["expressions"].items()) {
        const std::string where = path + ": expressions." + name;
        if (!expression.is_object() || !expression.contains("action_units") ||
            !expression["action_units"].is_object() || expression["action_units"].empty()) {
            throw_input(where + ".action_units is missing, empty or not an object");
        }
        auto& intensities = prototypes[name];
        for (const auto& [key, au] : expression["action_units"].items()) {
            const std::string au_where = where + ".action_units." + key;
            const int number = au_number(key, au_where);
            // Every number carries its source: a prototype without one is not data.
            if (!has_string(au, "intensity") || !has_string(au, "source")) {
                throw_input(au_where + " needs \"intensity\" (a letter A-E) and \"source\"");
            }
            const auto letter = letters.find(au["intensity"].get<std::string>());
            if (letter == letters.end()) {
                throw_input(au_where + ".intensity: '" + au["intensity"].get<std::string>() +
                            "' is not a FACS intensity letter A-E");
            }
            intensities[number] = letter->second;
        }
    }
    return prototypes;
}

} // namespace quadface
