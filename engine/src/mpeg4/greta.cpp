#include "quadface/greta.hpp"

#include "mpeg4/number_key.hpp"

#include "quadface/error.hpp"

#include <vector>

namespace quadface {
namespace {

using mpeg4_detail::parse_number_key;

// AU -> FAP values of an "action_units" object into `library`; an AU already there is an error,
// so an addition can never silently replace Greta's own value.
void read_action_units(const JsonField& doc, GretaLibrary& library) {
    for (const auto& [au_key, au] : doc.at("action_units").members()) {
        const int au_number = parse_number_key(au_key, au, 1, 99);
        if (library.action_units.count(au_number) != 0) {
            au.fail("is already defined (AU" + au_key + ")");
        }
        auto& faps = library.action_units[au_number];
        for (const auto& [fap_key, value] : au.at("faps").members()) {
            const int fap = parse_number_key(fap_key, value, 1, static_cast<int>(fap_count));
            faps[fap] = value.number();
        }
    }
}

} // namespace

GretaLibrary load_greta_library(const std::string& aulibrary_path,
                                const std::string& facelibrary_path) {
    GretaLibrary library;
    const JsonDocument aus = JsonDocument::read(aulibrary_path);
    expect_header(aus.root(), "quadface.greta-aulibrary", 1);
    read_action_units(aus.root(), library);
    const JsonDocument faces = JsonDocument::read(facelibrary_path);
    expect_header(faces.root(), "quadface.greta-facelibrary", 1);
    for (const auto& [name, expression] : faces.root().at("expressions").members()) {
        auto& intensities = library.expressions[name];
        for (const auto& [au_key, value] : expression.at("action_units").members()) {
            const int au = parse_number_key(au_key, value, 1, 99);
            intensities[au] = value.number_in(0.0, 1.0);
        }
    }
    return library;
}

void add_action_units(GretaLibrary& library, const std::string& path) {
    const JsonDocument doc = JsonDocument::read(path);
    expect_header(doc.root(), "quadface.au-faps", 1);
    read_action_units(doc.root(), library);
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
