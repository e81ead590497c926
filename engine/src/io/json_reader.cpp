#include "io/json_reader.hpp"

#include "io/json_file.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <unordered_set>

namespace quadface {

namespace {

using nlohmann::json;

/// A char iterator that publishes how far the parser has read. nlohmann's SAX interface passes
/// no positions, and its input adapter keeps its own copy of the iterator, so the copy reports
/// through a shared cursor.
class CursorIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    CursorIterator(const char* at, const char** cursor) : at_(at), cursor_(cursor) {}
    reference operator*() const { return *at_; }
    CursorIterator& operator++() {
        ++at_;
        *cursor_ = at_;
        return *this;
    }
    CursorIterator operator++(int) {
        CursorIterator before = *this;
        ++*this;
        return before;
    }
    bool operator==(const CursorIterator& other) const { return at_ == other.at_; }
    bool operator!=(const CursorIterator& other) const { return at_ != other.at_; }

private:
    const char* at_;
    const char** cursor_;
};

/// Records the line of every object member and of every array element that is an object or an
/// array (a long array of numbers would cost a map entry each and its line says enough).
class LineRecorder : public nlohmann::json_sax<json> {
public:
    LineRecorder(std::string_view text, const char** cursor,
                 std::unordered_map<std::string, std::size_t>& lines)
        : text_(text), cursor_(cursor), lines_(lines) {}

    bool null() override { return scalar(false); }
    bool boolean(bool) override { return scalar(false); }
    bool number_integer(number_integer_t) override { return scalar(true); }
    bool number_unsigned(number_unsigned_t) override { return scalar(true); }
    bool number_float(number_float_t, const string_t&) override { return scalar(true); }
    bool string(string_t&) override { return scalar(false); }
    bool binary(binary_t&) override { return scalar(false); }
    bool start_object(std::size_t) override { return open(false); }
    bool key(string_t& name) override {
        if (frames_.empty()) {
            return true;
        }
        Frame& parent = frames_.back();
        parent.key = name;
        // nlohmann keeps the last of two equal keys without a word; a second value for the same
        // field is a mistake in the file, so it is reported where it is. Each object keeps its
        // own keys: dotted paths could not tell a key "x.y" from y in an object x.
        if (!parent.keys.insert(name).second && !duplicate_) {
            duplicate_ = std::pair{parent.path.empty() ? name : parent.path + "." + name,
                                   current_line(false)};
        }
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(true); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        return false;
    }

private:
    struct Frame {
        std::string path;
        bool array = false;
        std::size_t index = 0;
        std::string key;
        std::unordered_set<std::string> keys; ///< of an object, so far
    };

    /// The line of the value just read: its last character is the last one consumed, except
    /// for a number, which the lexer reads one character past (unless the text ends there).
    std::size_t current_line(bool number) const {
        auto end = static_cast<std::size_t>(*cursor_ - text_.data());
        if (number && end > 0 && !std::isdigit(static_cast<unsigned char>(text_[end - 1]))) {
            --end;
        }
        return line_of_offset(text_, end == 0 ? 0 : end - 1);
    }

    std::string next_path() {
        if (frames_.empty()) {
            return {};
        }
        Frame& parent = frames_.back();
        if (parent.array) {
            return parent.path + "[" + std::to_string(parent.index++) + "]";
        }
        return parent.path.empty() ? parent.key : parent.path + "." + parent.key;
    }

    bool scalar(bool number) {
        const bool in_array = !frames_.empty() && frames_.back().array;
        std::string path = next_path();
        if (!in_array) {
            lines_.emplace(std::move(path), current_line(number));
        }
        return true;
    }

    bool open(bool array) {
        std::string path = next_path();
        lines_.emplace(path, current_line(false));
        frames_.push_back({std::move(path), array, 0, {}, {}});
        return true;
    }

    bool close() {
        frames_.pop_back();
        return true;
    }

public:
    /// The first key that appears twice in one object, and the line of its second appearance.
    std::optional<std::pair<std::string, std::size_t>> duplicate_;

private:
    std::string_view text_;
    const char** cursor_;
    std::unordered_map<std::string, std::size_t>& lines_;
    std::vector<Frame> frames_;
};

/// A range bound as messages show it: shortest form, no trailing zeros.
std::string bound_text(double value) {
    std::ostringstream out;
    out.precision(15);
    out << value;
    return out.str();
}

std::string joined(std::initializer_list<std::string_view> names) {
    std::string out;
    for (std::string_view name : names) {
        out += (out.empty() ? "" : ", ") + std::string(name);
    }
    return out;
}

} // namespace

JsonDocument JsonDocument::parse(std::string_view text, std::string source) {
    JsonDocument doc;
    doc.value_ = parse_json_text(text, source);
    doc.source_ = std::move(source);
    const char* cursor = text.data();
    LineRecorder recorder(text, &cursor, doc.lines_);
    // The text parsed above, so this pass only fails where nlohmann stops early (a NUL byte);
    // the lines read until then stay, the rest fall back to their ancestors.
    json::sax_parse(CursorIterator(text.data(), &cursor),
                    CursorIterator(text.data() + text.size(), &cursor), &recorder);
    if (recorder.duplicate_) {
        throw_input(doc.source_ + ":" + std::to_string(recorder.duplicate_->second) + ": key '" +
                    recorder.duplicate_->first + "' appears more than once");
    }
    return doc;
}

JsonDocument JsonDocument::read(const std::string& path) {
    return parse(read_text_file(path), path);
}

JsonField JsonDocument::root() const { return JsonField(*this, value_, {}); }

std::size_t JsonDocument::line_of(std::string_view path) const {
    std::string key(path);
    for (;;) {
        if (const auto it = lines_.find(key); it != lines_.end()) {
            return it->second;
        }
        if (key.empty()) {
            return 0;
        }
        const auto cut = key.find_last_of(".[");
        key.resize(cut == std::string::npos ? 0 : cut);
    }
}

void JsonField::fail(std::string_view problem) const {
    const std::size_t line = document_->line_of(path_);
    throw_input(document_->source() + (line ? ":" + std::to_string(line) : std::string()) +
                ": " + (path_.empty() ? std::string("document") : path_) + " " +
                std::string(problem));
}

JsonField JsonField::child(std::string_view key) const {
    return JsonField(*document_, (*value_)[std::string(key)],
                     path_.empty() ? std::string(key) : path_ + "." + std::string(key));
}

const JsonField& JsonField::only_keys(std::initializer_list<std::string_view> allowed) const {
    if (!value_->is_object()) {
        fail("must be an object");
    }
    for (const auto& [key, value] : value_->items()) {
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
            child(key).fail("is an unknown key (expected " + joined(allowed) + ")");
        }
    }
    return *this;
}

bool JsonField::has(std::string_view key) const {
    return value_->is_object() && value_->contains(key);
}

JsonField JsonField::at(std::string_view key) const {
    if (!value_->is_object()) {
        fail("must be an object");
    }
    if (!value_->contains(key)) {
        // The missing member's path, at the line of the object it is missing from.
        JsonField(*document_, *value_,
                  path_.empty() ? std::string(key) : path_ + "." + std::string(key))
            .fail("is missing");
    }
    return child(key);
}

std::optional<JsonField> JsonField::find(std::string_view key) const {
    if (!has(key)) {
        return std::nullopt;
    }
    return child(key);
}

std::vector<std::pair<std::string, JsonField>> JsonField::members(std::string_view what) const {
    if (!value_->is_object()) {
        fail("must be " + std::string(what));
    }
    std::vector<std::pair<std::string, JsonField>> out;
    for (const auto& [key, value] : value_->items()) {
        out.emplace_back(key, child(key));
    }
    return out;
}

std::vector<JsonField> JsonField::elements(std::size_t min_size, std::size_t max_size) const {
    if (!value_->is_array() || value_->size() < min_size || value_->size() > max_size) {
        constexpr auto unbounded = static_cast<std::size_t>(-1);
        const std::string n = std::to_string(min_size);
        fail(min_size == max_size   ? "must be an array of " + n + " elements"
             : max_size != unbounded ? "must be an array of " + n + " to " +
                                           std::to_string(max_size) + " elements"
             : min_size == 0         ? std::string("must be an array")
             : min_size == 1         ? std::string("must be a non-empty array")
                                     : "must be an array of at least " + n + " elements");
    }
    std::vector<JsonField> out;
    out.reserve(value_->size());
    for (std::size_t i = 0; i < value_->size(); ++i) {
        out.emplace_back(*document_, (*value_)[i], path_ + "[" + std::to_string(i) + "]");
    }
    return out;
}

double JsonField::number() const {
    if (!value_->is_number()) {
        fail("must be a number");
    }
    const double d = value_->get<double>();
    if (!std::isfinite(d)) {
        fail("is not finite");
    }
    return d;
}

double JsonField::number_in(double min, double max) const {
    const double d = number();
    if (d < min || d > max) {
        fail("must be a number in [" + bound_text(min) + ", " + bound_text(max) + "]");
    }
    return d;
}

long long JsonField::integer_in(long long min, long long max) const {
    if (!value_->is_number_integer()) {
        fail("must be an integer");
    }
    // Unsigned values past the signed range are out of range whatever the bounds.
    if (value_->is_number_unsigned() &&
        value_->get<unsigned long long>() >
            static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
        fail("must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    const long long v = value_->get<long long>();
    if (v < min || v > max) {
        fail("must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return v;
}

std::string JsonField::string(bool allow_empty) const {
    if (!value_->is_string() || (!allow_empty && value_->get_ref<const std::string&>().empty())) {
        fail(allow_empty ? "must be a string" : "must be a non-empty string");
    }
    return value_->get<std::string>();
}

bool JsonField::boolean() const {
    if (!value_->is_boolean()) {
        fail("must be true or false");
    }
    return value_->get<bool>();
}

glm::dvec3 JsonField::vec3() const {
    if (!value_->is_array() || value_->size() != 3) {
        fail("must be an array of 3 numbers");
    }
    const auto xyz = elements(3, 3);
    glm::dvec3 v{0.0};
    for (glm::length_t c = 0; c < 3; ++c) {
        v[c] = xyz[static_cast<std::size_t>(c)].number();
    }
    return v;
}

void JsonField::expect_string(std::string_view expected) const {
    if (!value_->is_string() || value_->get_ref<const std::string&>() != expected) {
        fail("must be \"" + std::string(expected) + "\"");
    }
}

void expect_header(const JsonField& root, std::string_view schema, long long version) {
    if (!root.json().is_object()) {
        root.fail("must be an object");
    }
    root.at("schema").expect_string(schema);
    const JsonField v = root.at("version");
    if (!v.json().is_number_integer() || v.json().get<long long>() != version) {
        v.fail((v.json().is_number_integer() ? v.json().dump() + " is not supported; "
                                              : std::string()) +
               "this build reads version " + std::to_string(version));
    }
}

} // namespace quadface
