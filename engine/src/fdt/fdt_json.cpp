#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "io/json_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace quadface {
using nlohmann::json;

namespace {

std::string where(std::string_view source, const std::string& field) {
    return std::string(source) + ": " + field;
}

double read_coefficient(const json& region, std::string_view source, const std::string& field) {
    if (!region.is_number()) {
        throw_input(where(source, field) + " must be a number");
    }
    const double value = region.get<double>();
    if (!std::isfinite(value)) {
        throw_input(where(source, field) + " is not finite");
    }
    return value;
}

Fdt fdt_from_object(const json& doc, std::string_view source, const std::string& prefix) {
    if (!doc.is_object()) {
        throw_input(where(source, prefix.empty() ? "document" : prefix) + " must be an object");
    }
    static const std::array<std::string_view, 5> known_keys{"schema", "version", "expression",
                                                            "provenance", "regions"};
    for (const auto& [key, value] : doc.items()) {
        if (std::find(known_keys.begin(), known_keys.end(), key) == known_keys.end()) {
            throw_input(where(source, prefix + key) + ": unknown key");
        }
    }
    if (!doc.contains("schema") || doc["schema"] != "quadface.fdt") {
        throw_input(where(source, prefix + "schema") + " must be \"quadface.fdt\"");
    }
    if (!doc.contains("version") || !doc["version"].is_number_integer()) {
        throw_input(where(source, prefix + "version") + " is missing or not an integer");
    }
    if (doc["version"].get<long long>() != fdt_schema_version) {
        throw_input(where(source, prefix + "version") + " " + doc["version"].dump() +
                    " is not supported (this build reads version " +
                    std::to_string(fdt_schema_version) + ")");
    }
    Fdt fdt;
    if (!doc.contains("expression") || !doc["expression"].is_string() ||
        doc["expression"].get<std::string>().empty()) {
        throw_input(where(source, prefix + "expression") + " is missing or not a non-empty string");
    }
    fdt.expression = doc["expression"].get<std::string>();
    if (doc.contains("provenance")) {
        const json& prov = doc["provenance"];
        if (!prov.is_object()) {
            throw_input(where(source, prefix + "provenance") + " must be an object");
        }
        for (const auto& [key, value] : prov.items()) {
            fdt.provenance[key] = value.is_string() ? value.get<std::string>() : value.dump();
        }
    }
    if (!doc.contains("regions") || !doc["regions"].is_object()) {
        throw_input(where(source, prefix + "regions") + " is missing or not an object");
    }
    const json& regions = doc["regions"];
    for (const auto& [key, value] : regions.items()) {
        if (!region_from_name(key)) {
            throw_input(where(source, prefix + "regions." + key) + ": unknown region");
        }
    }
    for (std::size_t r = 0; r < region_count; ++r) {
        const std::string name(region_name(region_at(r)));
        const std::string field = prefix + "regions." + name;
        if (!regions.contains(name)) {
            throw_input(where(source, field) + " is missing");
        }
        const json& region = regions[name];
        if (!region.is_object()) {
            throw_input(where(source, field) + " must be an object of 12 coefficients");
        }
        for (const auto& [key, value] : region.items()) {
            const auto& names = QuadraticMap::coefficient_names;
            if (std::find(names.begin(), names.end(), key) == names.end()) {
                throw_input(where(source, field + "." + key) + ": unknown coefficient");
            }
        }
        for (std::size_t c = 0; c < 12; ++c) {
            const std::string coefficient(QuadraticMap::coefficient_names[c]);
            if (!region.contains(coefficient)) {
                throw_input(where(source, field + "." + coefficient) + " is missing");
            }
            fdt.regions[r].coefficient(c) =
                read_coefficient(region[coefficient], source, field + "." + coefficient);
        }
    }
    return fdt;
}

json fdt_to_object(const Fdt& fdt) {
    json doc;
    doc["schema"] = "quadface.fdt";
    doc["version"] = fdt_schema_version;
    doc["expression"] = fdt.expression;
    doc["provenance"] = json::object();
    for (const auto& [key, value] : fdt.provenance) {
        doc["provenance"][key] = value;
    }
    json regions = json::object();
    for (std::size_t r = 0; r < region_count; ++r) {
        json region = json::object();
        for (std::size_t c = 0; c < 12; ++c) {
            region[std::string(QuadraticMap::coefficient_names[c])] =
                fdt.regions[r].coefficient(c);
        }
        regions[std::string(region_name(region_at(r)))] = region;
    }
    doc["regions"] = regions;
    return doc;
}

json parse_json(std::string_view text, std::string_view source) {
    return parse_json_text(text, source);
}

} // namespace

std::string fdt_to_json(const Fdt& fdt) {
    // max_digits10 keeps a write/read round trip lossless.
    return fdt_to_object(fdt).dump(2) + "\n";
}

Fdt fdt_from_json(std::string_view text, std::string_view source) {
    return fdt_from_object(parse_json(text, source), source, "");
}

std::vector<Fdt> parse_fdt_file(std::string_view text, std::string_view source) {
    const std::string path(source);
    const json doc = parse_json(text, source);
    if (doc.is_object() && doc.contains("schema") && doc["schema"] == "quadface.fdt-library") {
        if (!doc.contains("version") || doc["version"] != fdt_schema_version) {
            throw_input(path + ": version is missing or not supported");
        }
        if (!doc.contains("expressions") || !doc["expressions"].is_array()) {
            throw_input(path + ": expressions is missing or not an array");
        }
        std::vector<Fdt> out;
        std::size_t index = 0;
        for (const auto& item : doc["expressions"]) {
            out.push_back(
                fdt_from_object(item, path, "expressions[" + std::to_string(index++) + "]."));
        }
        return out;
    }
    return {fdt_from_object(doc, path, "")};
}

std::vector<Fdt> read_fdt_file(const std::string& path) {
    return parse_fdt_file(read_text_file(path), path);
}

std::vector<std::string> list_fdt_files(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(path, ec)) {
        return {path};
    }
    std::vector<std::string> files;
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
        if (it->is_regular_file(ec) && it->path().extension() == ".json") {
            files.push_back(it->path().string());
        }
    }
    if (ec) {
        throw_input(path + ": cannot list directory (" + ec.message() + ")");
    }
    if (files.empty()) {
        throw_input(path + ": no FDT files (*.json) in directory");
    }
    std::sort(files.begin(), files.end());
    return files;
}

FdtLibrary load_fdt_library(const std::string& path) {
    FdtLibrary library;
    for (const auto& file : list_fdt_files(path)) {
        for (auto& fdt : read_fdt_file(file)) {
            library.add(std::move(fdt));
        }
    }
    return library;
}

void write_fdt_file(const std::string& path, const Fdt& fdt) {
    write_file_atomically(path, fdt_to_json(fdt));
}

} // namespace quadface
