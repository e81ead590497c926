// Whissell words and Plutchik dyads: loaders and lookups (data: scenes/affect/*.json).
#include "quadface/affect.hpp"

#include "io/json_reader.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace quadface {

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

std::vector<std::pair<std::string, std::string>> read_sources(const JsonField& doc) {
    const auto members = doc.at("sources").members("a non-empty object of source descriptions");
    if (members.empty()) {
        doc.at("sources").fail("must be a non-empty object of source descriptions");
    }
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [key, value] : members) {
        out.emplace_back(key, value.string());
    }
    return out;
}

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
    const JsonDocument json_doc = JsonDocument::parse(text, std::string(source));
    const JsonField doc = json_doc.root();
    expect_header(doc, "quadface.whissell", 1);
    doc.only_keys({"schema", "version", "scale", "sources", "words"});
    if (const auto scale = doc.find("scale")) {
        scale->string(true);
    }
    auto sources = read_sources(doc);
    std::vector<WhissellWord> words;
    for (const JsonField& item : doc.at("words").elements(1)) {
        item.only_keys({"word", "expression", "activation", "evaluation", "archetype", "source",
                        "confirmed", "note"});
        WhissellWord w;
        w.word = item.at("word").string();
        w.expression = item.at("expression").string();
        w.activation = item.at("activation").number_in(1, 7);
        if (const auto evaluation = item.find("evaluation")) {
            w.evaluation = evaluation->number_in(1, 7);
        }
        if (const auto archetype = item.find("archetype")) {
            w.archetype = archetype->boolean();
        }
        w.source = item.at("source").string();
        w.confirmed = item.at("confirmed").boolean();
        if (const auto note = item.find("note")) {
            w.note = note->string(true);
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
    const JsonDocument json_doc = JsonDocument::parse(text, std::string(source));
    const JsonField doc = json_doc.root();
    expect_header(doc, "quadface.plutchik", 1);
    doc.only_keys({"schema", "version", "sources", "emotions", "dyads"});
    const auto sources = read_sources(doc);
    std::vector<std::pair<std::string, std::optional<std::string>>> emotions;
    for (const auto& [key, value] :
         doc.at("emotions").members("an object of emotion -> expression (or null)")) {
        if (value.json().is_null()) {
            emotions.emplace_back(key, std::nullopt);
        } else if (value.json().is_string()) {
            emotions.emplace_back(key, value.json().get<std::string>());
        } else {
            value.fail("must be an expression name or null");
        }
    }
    std::vector<PlutchikDyad> dyads;
    for (const JsonField& item : doc.at("dyads").elements(1)) {
        item.only_keys({"name", "aliases", "kind", "emotions", "source"});
        PlutchikDyad d;
        d.name = item.at("name").string();
        if (const auto aliases = item.find("aliases")) {
            for (const JsonField& alias : aliases->elements()) {
                d.aliases.push_back(alias.string(true));
            }
        }
        d.kind = item.at("kind").string();
        const auto pair = item.at("emotions").elements(2, 2);
        d.emotions = {pair[0].string(), pair[1].string()};
        const JsonField source_field = item.at("source");
        d.source = source_field.string();
        if (!has_source(sources, d.source)) {
            source_field.fail("'" + d.source + "' is not a key of sources");
        }
        dyads.push_back(std::move(d));
    }
    return PlutchikTable(std::move(emotions), std::move(dyads), source);
}

PlutchikTable read_plutchik_file(const std::string& path) {
    return plutchik_from_json(read_text_file(path), path);
}

} // namespace quadface
