// Whissell words and Plutchik dyads: loaders and lookups (data: scenes/affect/*.json).
#include "quadface/affect.hpp"

#include "io/json_file.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace quadface {
using nlohmann::json;

namespace {

// Plutchik's eight primaries and the opposite pairs that do not combine (expressions.md §5).
constexpr std::array<std::string_view, 8> plutchik_primaries{
    "joy", "trust", "fear", "surprise", "sadness", "disgust", "anger", "anticipation"};
constexpr std::array<std::pair<std::string_view, std::string_view>, 4> plutchik_opposites{{
    {"joy", "sadness"}, {"trust", "disgust"}, {"fear", "anger"}, {"surprise", "anticipation"}}};

std::string lower(std::string_view text) {
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

bool is_expression(std::string_view name) {
    return std::find(affect_expressions.begin(), affect_expressions.end(), name) !=
           affect_expressions.end();
}

std::string join(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) {
        out += (out.empty() ? "" : ", ") + n;
    }
    return out;
}

/// Field access with errors that name the file and the field.
class Reader {
public:
    explicit Reader(std::string_view source) : source_(source) {}

    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw_input(std::string(source_) + ": " + field + " " + what);
    }

    void only_keys(const json& object, const std::string& prefix,
                   std::initializer_list<std::string_view> keys) const {
        for (const auto& [key, value] : object.items()) {
            if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
                fail(prefix + key, "is an unknown key");
            }
        }
    }

    const json& require(const json& object, const std::string& prefix,
                        const std::string& key) const {
        if (!object.contains(key)) {
            fail(prefix + key, "is missing");
        }
        return object[key];
    }

    std::string string(const json& object, const std::string& prefix, const std::string& key,
                       bool allow_empty = false) const {
        const json& v = require(object, prefix, key);
        if (!v.is_string() || (!allow_empty && v.get<std::string>().empty())) {
            fail(prefix + key, allow_empty ? "must be a string" : "must be a non-empty string");
        }
        return v.get<std::string>();
    }

    double number(const json& v, const std::string& field, double min, double max) const {
        if (!v.is_number()) {
            fail(field, "must be a number");
        }
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < min || d > max) {
            fail(field, "must be a finite number in [" + format(min) + ", " + format(max) + "]");
        }
        return d;
    }

    bool boolean(const json& v, const std::string& field) const {
        if (!v.is_boolean()) {
            fail(field, "must be true or false");
        }
        return v.get<bool>();
    }

    void header(const json& doc, std::string_view schema) const {
        if (!doc.is_object()) {
            fail("document", "must be an object");
        }
        if (!doc.contains("schema") || doc["schema"] != schema) {
            fail("schema", "must be \"" + std::string(schema) + "\"");
        }
        if (!doc.contains("version") || !doc["version"].is_number_integer() ||
            doc["version"].get<long long>() != 1) {
            fail("version", "must be 1");
        }
    }

    std::vector<std::pair<std::string, std::string>> sources(const json& doc) const {
        const json& s = require(doc, "", "sources");
        if (!s.is_object() || s.empty()) {
            fail("sources", "must be a non-empty object of source descriptions");
        }
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& [key, value] : s.items()) {
            if (!value.is_string() || value.get<std::string>().empty()) {
                fail("sources." + key, "must be a non-empty string");
            }
            out.emplace_back(key, value.get<std::string>());
        }
        return out;
    }

private:
    static std::string format(double v) {
        std::string s = std::to_string(v);
        s.erase(s.find_last_not_of('0') + 1);
        if (!s.empty() && s.back() == '.') {
            s.pop_back();
        }
        return s;
    }
    std::string_view source_;
};

bool has_source(const std::vector<std::pair<std::string, std::string>>& sources,
                const std::string& key) {
    return std::any_of(sources.begin(), sources.end(),
                       [&](const auto& s) { return s.first == key; });
}

} // namespace

// ---- Whissell ------------------------------------------------------------------------------

WhissellTable::WhissellTable(std::vector<WhissellWord> words,
                             std::vector<std::pair<std::string, std::string>> sources,
                             std::string_view source)
    : words_(std::move(words)), sources_(std::move(sources)) {
    const std::string where(source);
    std::set<std::string> seen;
    for (std::size_t i = 0; i < words_.size(); ++i) {
        const WhissellWord& w = words_[i];
        const std::string field = where + ": words[" + std::to_string(i) + "]";
        if (w.word.empty() || lower(w.word) != w.word) {
            throw_input(field + ".word must be a non-empty lower-case word");
        }
        if (!seen.insert(w.word).second) {
            throw_input(field + ".word '" + w.word + "' appears twice");
        }
        if (!is_expression(w.expression)) {
            throw_input(field + ".expression '" + w.expression +
                        "' is not one of smile, sad, fear, surprise, anger, disgust");
        }
        if (!has_source(sources_, w.source)) {
            throw_input(field + ".source '" + w.source + "' is not a key of sources");
        }
    }
    for (std::string_view expression : affect_expressions) {
        const auto family = std::count_if(words_.begin(), words_.end(), [&](const auto& w) {
            return w.expression == expression;
        });
        const auto archetypes = std::count_if(words_.begin(), words_.end(), [&](const auto& w) {
            return w.expression == expression && w.archetype;
        });
        if (family > 0 && archetypes != 1) {
            throw_input(where + ": words: expression '" + std::string(expression) + "' has " +
                        std::to_string(archetypes) + " archetype words (needs exactly 1)");
        }
    }
}

const WhissellWord* WhissellTable::find(std::string_view word) const {
    const std::string key = lower(word);
    for (const auto& w : words_) {
        if (w.word == key) {
            return &w;
        }
    }
    return nullptr;
}

const WhissellWord& WhissellTable::at(std::string_view word) const {
    if (const WhissellWord* w = find(word)) {
        return *w;
    }
    std::vector<std::string> known;
    for (const auto& w : words_) {
        known.push_back(w.word);
    }
    throw_usage("unknown Whissell word '" + std::string(word) + "' (known: " + join(known) + ")");
}

const WhissellWord& WhissellTable::archetype(std::string_view expression) const {
    for (const auto& w : words_) {
        if (w.expression == expression && w.archetype) {
            return w;
        }
    }
    throw_usage("no Whissell archetype word for expression '" + std::string(expression) + "'");
}

double WhissellTable::intensity(std::string_view word) const {
    const WhissellWord& w = at(word);
    return w.activation / archetype(w.expression).activation;
}

WhissellTable whissell_from_json(std::string_view text, std::string_view source) {
    const Reader r(source);
    const json doc = parse_json_text(text, source);
    r.header(doc, "quadface.whissell");
    r.only_keys(doc, "", {"schema", "version", "scale", "sources", "words"});
    if (doc.contains("scale") && !doc["scale"].is_string()) {
        r.fail("scale", "must be a string");
    }
    auto sources = r.sources(doc);
    const json& list = r.require(doc, "", "words");
    if (!list.is_array() || list.empty()) {
        r.fail("words", "must be a non-empty array");
    }
    std::vector<WhissellWord> words;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& item = list[i];
        const std::string prefix = "words[" + std::to_string(i) + "].";
        if (!item.is_object()) {
            r.fail("words[" + std::to_string(i) + "]", "must be an object");
        }
        r.only_keys(item, prefix,
                    {"word", "expression", "activation", "evaluation", "archetype", "source",
                     "confirmed", "note"});
        WhissellWord w;
        w.word = r.string(item, prefix, "word");
        w.expression = r.string(item, prefix, "expression");
        w.activation = r.number(r.require(item, prefix, "activation"), prefix + "activation", 1, 7);
        if (item.contains("evaluation")) {
            w.evaluation = r.number(item["evaluation"], prefix + "evaluation", 1, 7);
        }
        if (item.contains("archetype")) {
            w.archetype = r.boolean(item["archetype"], prefix + "archetype");
        }
        w.source = r.string(item, prefix, "source");
        w.confirmed = r.boolean(r.require(item, prefix, "confirmed"), prefix + "confirmed");
        if (item.contains("note")) {
            w.note = r.string(item, prefix, "note", true);
        }
        words.push_back(std::move(w));
    }
    return WhissellTable(std::move(words), std::move(sources), source);
}

WhissellTable read_whissell_file(const std::string& path) {
    return whissell_from_json(read_text_file(path), path);
}

// ---- Plutchik ------------------------------------------------------------------------------

PlutchikTable::PlutchikTable(std::vector<std::pair<std::string, std::optional<std::string>>>
                                 emotions,
                             std::vector<PlutchikDyad> dyads, std::string_view source)
    : emotions_(std::move(emotions)), dyads_(std::move(dyads)) {
    const std::string where(source);
    for (std::string_view primary : plutchik_primaries) {
        const bool present = std::any_of(emotions_.begin(), emotions_.end(),
                                         [&](const auto& e) { return e.first == primary; });
        if (!present) {
            throw_input(where + ": emotions." + std::string(primary) + " is missing");
        }
    }
    for (const auto& [emotion, expression] : emotions_) {
        if (std::find(plutchik_primaries.begin(), plutchik_primaries.end(), emotion) ==
            plutchik_primaries.end()) {
            throw_input(where + ": emotions." + emotion + " is not a Plutchik primary emotion");
        }
        if (expression && !is_expression(*expression)) {
            throw_input(where + ": emotions." + emotion + " '" + *expression +
                        "' is not one of smile, sad, fear, surprise, anger, disgust (or null)");
        }
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < dyads_.size(); ++i) {
        const PlutchikDyad& d = dyads_[i];
        const std::string field = where + ": dyads[" + std::to_string(i) + "]";
        for (const auto& name : [&] {
                 auto all = d.aliases;
                 all.push_back(d.name);
                 return all;
             }()) {
            if (name.empty() || lower(name) != name) {
                throw_input(field + ": name '" + name + "' must be non-empty and lower case");
            }
            if (!names.insert(name).second) {
                throw_input(field + ": name '" + name + "' is used twice");
            }
        }
        if (d.kind != "primary" && d.kind != "secondary" && d.kind != "tertiary") {
            throw_input(field + ".kind must be primary, secondary or tertiary");
        }
        for (const auto& e : d.emotions) {
            if (std::find(plutchik_primaries.begin(), plutchik_primaries.end(), e) ==
                plutchik_primaries.end()) {
                throw_input(field + ".emotions: '" + e + "' is not a Plutchik primary emotion");
            }
        }
        if (d.emotions[0] == d.emotions[1]) {
            throw_input(field + ".emotions must name two different emotions");
        }
        for (const auto& [a, b] : plutchik_opposites) {
            if ((d.emotions[0] == a && d.emotions[1] == b) ||
                (d.emotions[0] == b && d.emotions[1] == a)) {
                throw_input(field + ".emotions: " + std::string(a) + " and " + std::string(b) +
                            " are opposites and do not form a dyad");
            }
        }
    }
}

const PlutchikDyad* PlutchikTable::find(std::string_view name) const {
    const std::string key = lower(name);
    for (const auto& d : dyads_) {
        if (d.name == key || std::find(d.aliases.begin(), d.aliases.end(), key) != d.aliases.end()) {
            return &d;
        }
    }
    return nullptr;
}

std::optional<std::string> PlutchikTable::expression_of(std::string_view emotion) const {
    for (const auto& [name, expression] : emotions_) {
        if (name == emotion) {
            return expression;
        }
    }
    throw_usage("'" + std::string(emotion) + "' is not a Plutchik primary emotion");
}

std::vector<std::string> PlutchikTable::resolvable() const {
    std::vector<std::string> out;
    for (const auto& d : dyads_) {
        if (expression_of(d.emotions[0]) && expression_of(d.emotions[1])) {
            out.push_back(d.name);
        }
    }
    return out;
}

std::vector<BlendPart> PlutchikTable::resolve(std::string_view name, double intensity) const {
    if (!std::isfinite(intensity) || intensity < 0.0) {
        throw_usage("dyad intensity must be a finite number >= 0");
    }
    const PlutchikDyad* d = find(name);
    if (d == nullptr) {
        throw_usage("unknown Plutchik dyad '" + std::string(name) +
                    "' (dyads of the six expressions: " + join(resolvable()) + ")");
    }
    std::vector<BlendPart> parts;
    for (const auto& emotion : d->emotions) {
        const auto expression = expression_of(emotion);
        if (!expression) {
            throw_usage("dyad '" + d->name + "' = " + d->emotions[0] + " + " + d->emotions[1] +
                        ": " + emotion + " has no facial expression among the six");
        }
        parts.push_back({*expression, 0.5 * intensity});
    }
    return parts;
}

PlutchikTable plutchik_from_json(std::string_view text, std::string_view source) {
    const Reader r(source);
    const json doc = parse_json_text(text, source);
    r.header(doc, "quadface.plutchik");
    r.only_keys(doc, "", {"schema", "version", "sources", "emotions", "dyads"});
    const auto sources = r.sources(doc);
    const json& emotions_json = r.require(doc, "", "emotions");
    if (!emotions_json.is_object()) {
        r.fail("emotions", "must be an object of emotion -> expression (or null)");
    }
    std::vector<std::pair<std::string, std::optional<std::string>>> emotions;
    for (const auto& [key, value] : emotions_json.items()) {
        if (value.is_null()) {
            emotions.emplace_back(key, std::nullopt);
        } else if (value.is_string()) {
            emotions.emplace_back(key, value.get<std::string>());
        } else {
            r.fail("emotions." + key, "must be an expression name or null");
        }
    }
    const json& list = r.require(doc, "", "dyads");
    if (!list.is_array() || list.empty()) {
        r.fail("dyads", "must be a non-empty array");
    }
    std::vector<PlutchikDyad> dyads;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& item = list[i];
        const std::string prefix = "dyads[" + std::to_string(i) + "].";
        if (!item.is_object()) {
            r.fail("dyads[" + std::to_string(i) + "]", "must be an object");
        }
        r.only_keys(item, prefix, {"name", "aliases", "kind", "emotions", "source"});
        PlutchikDyad d;
        d.name = r.string(item, prefix, "name");
        if (item.contains("aliases")) {
            if (!item["aliases"].is_array()) {
                r.fail(prefix + "aliases", "must be an array of names");
            }
            for (const auto& a : item["aliases"]) {
                if (!a.is_string()) {
                    r.fail(prefix + "aliases", "must be an array of names");
                }
                d.aliases.push_back(a.get<std::string>());
            }
        }
        d.kind = r.string(item, prefix, "kind");
        const json& pair = r.require(item, prefix, "emotions");
        if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
            r.fail(prefix + "emotions", "must be an array of two emotion names");
        }
        d.emotions = {pair[0].get<std::string>(), pair[1].get<std::string>()};
        d.source = r.string(item, prefix, "source");
        if (!has_source(sources, d.source)) {
            r.fail(prefix + "source", "'" + d.source + "' is not a key of sources");
        }
        dyads.push_back(std::move(d));
    }
    return PlutchikTable(std::move(emotions), std::move(dyads), source);
}

PlutchikTable read_plutchik_file(const std::string& path) {
    return plutchik_from_json(read_text_file(path), path);
}

} // namespace quadface
