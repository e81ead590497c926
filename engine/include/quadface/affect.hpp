#pragma once
// Affect: Whissell's activation/evaluation words (paper §VII-A: t = a_I / a_E) and Plutchik's dyads
// as blends of two expressions. The data are files in scenes/affect/ (whissell.json, plutchik.json)
// that carry their sources; the loaders validate every field (Error(Input) naming file and field).
//
// Expression names are the paper's six: smile, sad, fear, surprise, anger, disgust (the names FDT
// files use for their "expression").
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// The paper's six expressions, in the order of its abstract.
inline constexpr std::array<std::string_view, 6> affect_expressions{"smile", "sad",   "fear",
                                                                    "surprise", "anger", "disgust"};

struct WhissellWord {
    std::string word;        ///< lower case, e.g. "hostile"
    std::string expression;  ///< its expression family, e.g. "anger"
    double activation = 0;   ///< 1..7
    std::optional<double> evaluation; ///< 1..7; absent where no source gives it
    bool archetype = false;  ///< the word whose activation is a_E of its family
    std::string source;      ///< a key of WhissellTable::sources
    bool confirmed = false;  ///< word and values read in the cited source (not presumed)
    std::string note;
};

class WhissellTable {
public:
    WhissellTable() = default;
    /// Checks the invariants the loader checks (unique words, one archetype per family that has
    /// words, known sources); Error(Input) naming `source` otherwise.
    WhissellTable(std::vector<WhissellWord> words, std::vector<std::pair<std::string, std::string>>
                                                       sources, std::string_view source);

    /// Case-insensitive; nullptr when unknown.
    const WhissellWord* find(std::string_view word) const;
    /// Like find, but Error(Usage) listing the known words.
    const WhissellWord& at(std::string_view word) const;
    /// The archetype of an expression family; Error(Usage) when it has none.
    const WhissellWord& archetype(std::string_view expression) const;
    /// The paper's eq. 7: t = a_I / a_E, the word's activation over its family archetype's.
    double intensity(std::string_view word) const;

    const std::vector<WhissellWord>& words() const { return words_; }
    const std::vector<std::pair<std::string, std::string>>& sources() const { return sources_; }

private:
    std::vector<WhissellWord> words_;
    std::vector<std::pair<std::string, std::string>> sources_;
};

/// Schema "quadface.whissell", version 1 (see scenes/affect/whissell.json).
WhissellTable whissell_from_json(std::string_view text, std::string_view source);
WhissellTable read_whissell_file(const std::string& path);

/// One expression of a blend and its weight t_k (for blend(): C = N + Σ t_k (E_k − N)).
struct BlendPart {
    std::string expression;
    double weight = 0;
    bool operator==(const BlendPart&) const = default;
};

struct PlutchikDyad {
    std::string name;                 ///< "awe"
    std::vector<std::string> aliases; ///< "alarm"
    std::string kind;                 ///< primary | secondary | tertiary
    std::array<std::string, 2> emotions; ///< Plutchik primaries, e.g. fear, surprise
    std::string source;
};

class PlutchikTable {
public:
    PlutchikTable() = default;
    PlutchikTable(std::vector<std::pair<std::string, std::optional<std::string>>> emotions,
                  std::vector<PlutchikDyad> dyads, std::string_view source);

    /// By name or alias, case-insensitive; nullptr when unknown.
    const PlutchikDyad* find(std::string_view name) const;
    /// The facial expression of a Plutchik primary (joy -> smile); nullopt for trust and
    /// anticipation, which have none among the six. Error(Usage) for an unknown emotion.
    std::optional<std::string> expression_of(std::string_view emotion) const;
    /// A dyad as blend weights: both expressions at intensity / 2, so that the blend moves the
    /// face as far as one expression at `intensity` (the two displacement fields average).
    /// Error(Usage) for an unknown dyad (listing the ones that resolve), a dyad with an emotion
    /// that has no expression (love = joy + trust), or a negative or non-finite intensity.
    std::vector<BlendPart> resolve(std::string_view name, double intensity = 1.0) const;
    /// Names of the dyads whose two emotions both have an expression.
    std::vector<std::string> resolvable() const;

    const std::vector<PlutchikDyad>& dyads() const { return dyads_; }

private:
    std::vector<std::pair<std::string, std::optional<std::string>>> emotions_;
    std::vector<PlutchikDyad> dyads_;
};

/// Schema "quadface.plutchik", version 1 (see scenes/affect/plutchik.json).
PlutchikTable plutchik_from_json(std::string_view text, std::string_view source);
PlutchikTable read_plutchik_file(const std::string& path);

} // namespace quadface
