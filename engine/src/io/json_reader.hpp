#pragma once
// The one way the engine reads its JSON formats: a parsed document that remembers the line of
// every member and element, and typed field access whose errors say
// "file:line: field.path problem" (issue 17 item 2). Loaders state their schema as a sequence
// of reads: a field that is missing, of the wrong type, out of range or unknown names itself.
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace quadface {

class JsonField;

class JsonDocument {
public:
    /// Parses `text`; `source` names the file in messages. Malformed JSON is Error(Input) with
    /// the line (parse_json_text's messages).
    static JsonDocument parse(std::string_view text, std::string source);
    static JsonDocument read(const std::string& path);

    JsonField root() const;
    const std::string& source() const { return source_; }

    /// The 1-based line where the value at `path` ("regions.jaw.a0", "points[3]") starts, or of
    /// its nearest recorded ancestor (scalar array elements are not recorded); 0 if unknown.
    std::size_t line_of(std::string_view path) const;

private:
    JsonDocument() = default;
    nlohmann::json value_;
    std::string source_;
    std::unordered_map<std::string, std::size_t> lines_;
};

/// A value inside a JsonDocument and the path that names it. Cheap to copy; the document must
/// outlive it.
class JsonField {
public:
    JsonField(const JsonDocument& document, const nlohmann::json& value, std::string path)
        : document_(&document), value_(&value), path_(std::move(path)) {}

    const nlohmann::json& json() const { return *value_; }
    /// "regions.jaw.a0"; empty for the document itself.
    const std::string& path() const { return path_; }
    const JsonDocument& document() const { return *document_; }

    /// Error(Input): "file:line: <path> <problem>" ("document" when the path is empty).
    [[noreturn]] void fail(std::string_view problem) const;

    // ---- objects ----
    /// Fails unless this is an object whose keys are all in `allowed`.
    const JsonField& only_keys(std::initializer_list<std::string_view> allowed) const;
    bool has(std::string_view key) const;
    /// The member `key`; fails "<path>.<key> is missing" (at this object's line) when absent.
    JsonField at(std::string_view key) const;
    std::optional<JsonField> find(std::string_view key) const;
    /// The members in key order; fails unless this is an object (`what` completes "must be ...",
    /// e.g. "an object of region weights").
    std::vector<std::pair<std::string, JsonField>> members(
        std::string_view what = "an object") const;

    // ---- arrays ----
    /// The elements; fails unless this is an array of `min_size` to `max_size` elements.
    std::vector<JsonField> elements(std::size_t min_size = 0,
                                    std::size_t max_size = static_cast<std::size_t>(-1)) const;

    // ---- scalars ----
    double number() const; ///< any finite number
    double number_in(double min, double max) const;
    long long integer_in(long long min, long long max) const;
    std::string string(bool allow_empty = false) const;
    bool boolean() const;
    /// An array of 3 finite numbers.
    glm::dvec3 vec3() const;

    /// Fails unless this is the string `expected` ("must be \"expected\"").
    void expect_string(std::string_view expected) const;

private:
    JsonField child(std::string_view key) const;
    const JsonDocument* document_;
    const nlohmann::json* value_;
    std::string path_;
};

/// The header every quadface format starts with: "schema" equal to `schema` and an integer
/// "version" equal to `version`.
void expect_header(const JsonField& root, std::string_view schema, long long version);

} // namespace quadface
