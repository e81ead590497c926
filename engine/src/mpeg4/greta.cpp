#include "quadface/greta.hpp"

#include "mpeg4/number_key.hpp"

#include "io/json_file.hpp"
#include "quadface/error.hpp"

#include <cmath>
#include <vector>

namespace quadface {
using nlohmann::json;

namespace {

using mpeg4_detail::parse_number_key;

double finite_number(const json& value, const std::string& where) {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
        throw_input(where + " must be a finite number");
    }
    return value.get<double>();
}

const json& object_field(const json& doc, const char* key, const std::string& where) {
    if (!doc.is_object() || !doc.contains(key) || !doc[key].is_object()) {
        throw_input(where + ": " + key + " is missing or not an object");
    }
    return doc[key];
}

void check_schema(const json& doc, const char* schema, const std::string& path) {
    // Not doc.value(): it throws nlohmann's type_error when "schema" is not a string.
    if (!doc.is_object() || !doc.contains("schema") || doc["schema"] != schema) {
        throw_input(path + ": schema must be \"" + schema + "\"");
    }
    if (!doc.contains("version") || doc["version"] != 1) {
        throw_input(path + ": version is missing or not supported (expected 1)");
    }
}

// AU -> FAP values of an "action_units" object into `library`; an AU already there is an error,
// so an addition can never silently replace Greta's own value.
void read_action_units(const json& doc, const std::string& path, GretaLibrary& library) {
    for (const auto& [au_key, au] : object_field(doc, "action_units", path).items()) {
        const std::string where = path + ": action_units." + au_key;
        const int au_number = parse_number_key(au_key, where, 1, 99);
        if (library.action_units.count(au_number) != 0) {
            throw_input(where + ": AU" + au_key + " is already defined");
        }
        auto& faps = library.action_units[au_number];
        for (const auto& [fap_key, value] : object_field(au, "faps", where).items()) {
            const std::string fap_where = where + ".faps." + fap_key;
            const int fap = parse_number_key(fap_key, fap_where, 1, static_cast<int>(fap_count));
            faps[fap] = finite_number(value, fap_where);
        }
    }
}

} // namespace

GretaLibrary load_greta_library(const std::string& aulibrary_path,
                                const std::string& facelibrary_path) {
    GretaLibrary library;
    const json aus = read_json_file(aulibrary_path);
    check_schema(aus, "quadface.greta-aulibrary", aulibrary_path);
    read_action_units(aus, aulibrary_path, library);
    const json faces = read_json_file(facelibrary_path);
    check_schema(faces, "quadface.greta-facelibrary", facelibrary_path);
    for (const auto& [name, expression] :
         object_field(faces, "expressions", facelibrary_path).items()) {
        const std::string where = facelibrary_path + ": expressions." + name;
        auto& intensities = library.expressions[name];
        for (const auto& [au_key, value] : object_field(expression, "action_units", where).items()) {
            const std::string au_where = where + ".action_units." + au_key;
            const int au = parse_number_key(au_key, au_where, 1, 99);
            const double intensity = finite_number(value, au_where);
            if (intensity < 0.0 || intensity > 1.0) {
                throw_input(au_where + ": intensity must be in [0, 1]");
            }
            intensities[au] = intensity;
        }
    }
    return library;
}

void add_action_units(GretaLibrary& library, const std::string& path) {
    const json doc = read_json_file(path);
    check_schema(doc, "quadface.au-faps", path);
    read_action_units(doc, path, library);
}

FapFrame combine_action_units(const GretaLibrary& library, const std::map<int, double>& intensities,
                              std::vector<int>* undefined) {
    std::array<double, fap_count> most_positive{}, most_negative{};
    std::array<bool, fap_count> has_positive{}, has_negative{};
    for (const auto& [au, intensity] : intensities) {
        auto it = library.action_units.find(au);
        if (it == library.action_units.end()) {
            if (undefined != nullptr) {
                undefined->push_back(au);
            }
            continue;
        }
        for (const auto& [fap, value] : it->second) {
            const auto i = static_cast<std::size_t>(fap - 1);
            const double scaled = value * intensity;
            if (scaled > 0.0 && (!has_positive[i] || scaled > most_positive[i])) {
                most_positive[i] = scaled;
                has_positive[i] = true;
            } else if (scaled < 0.0 && (!has_negative[i] || scaled < most_negative[i])) {
                most_negative[i] = scaled;
                has_negative[i] = true;
            }
        }
    }
    FapFrame frame;
    for (std::size_t i = 0; i < fap_count; ++i) {
        if (has_positive[i] || has_negative[i]) {
            frame.set(static_cast<int>(i + 1), most_positive[i] + most_negative[i]);
        }
    }
    return frame;
}

FapFrame greta_expression_faps(const GretaLibrary& library, std::string_view expression,
                               std::vector<int>* undefined) {
    auto it = library.expressions.find(expression);
    if (it == library.expressions.end()) {
        std::string known;
        for (const auto& [name, aus] : library.expressions) {
            known += (known.empty() ? "" : ", ") + name;
        }
        throw_usage("unknown Greta expression '" + std::string(expression) + "' (known: " + known +
                    ")");
    }
    return combine_action_units(library, it->second, undefined);
}

} // namespace quadface
