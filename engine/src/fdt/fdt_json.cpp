#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "io/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace quadface {
using nlohmann::json;

namespace {

Fdt fdt_from_object(const JsonField& doc) {
    doc.only_keys({"schema", "version", "expression", "provenance", "regions"});
    expect_header(doc, "quadface.fdt", fdt_schema_version);
    Fdt fdt;
    fdt.expression = doc.at("expression").string();
    if (const auto prov = doc.find("provenance")) {
        for (const auto& [key, value] : prov->members()) {
            fdt.provenance[key] = value.json().is_string() ? value.json().get<std::string>()
                                                           : value.json().dump();
        }
    }
    const JsonField regions = doc.at("regions");
    for (const auto& [key, value] : regions.members()) {
        if (!region_from_name(key)) {
            value.fail("is an unknown region");
        }
    }
    const auto& names = QuadraticMap::coefficient_names;
    for (std::size_t r = 0; r < region_count; ++r) {
        const JsonField region = regions.at(region_name(region_at(r)));
        for (const auto& [key, value] : region.members("an object of 12 coefficients")) {
            if (std::find(names.begin(), names.end(), key) == names.end()) {
                value.fail("is an unknown coefficient");
            }
        }
        for (std::size_t c = 0; c < 12; ++c) {
            fdt.regions[r].coefficient(c) = region.at(names[c]).number();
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

} // namespace

std::string fdt_to_json(const Fdt& fdt) {
    // max_digits10 keeps a write/read round trip lossless.
    return fdt_to_object(fdt).dump(2) + "\n";
}

Fdt fdt_from_json(std::string_view text, std::string_view source) {
    const JsonDocument doc = JsonDocument::parse(text, std::string(source));
    return fdt_from_object(doc.root());
}

std::vector<Fdt> parse_fdt_file(std::string_view text, std::string_view source) {
    const JsonDocument doc = JsonDocument::parse(text, std::string(source));
    const JsonField root = doc.root();
    if (const auto schema = root.find("schema");
        schema && schema->json() == "quadface.fdt-library") {
        root.only_keys({"schema", "version", "expressions"});
        expect_header(root, "quadface.fdt-library", fdt_schema_version);
        std::vector<Fdt> out;
        for (const JsonField& item : root.at("expressions").elements()) {
            out.push_back(fdt_from_object(item));
        }
        return out;
    }
    return {fdt_from_object(root)};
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
