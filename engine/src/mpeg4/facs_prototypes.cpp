#include "quadface/facs_prototypes.hpp"

#include "io/json_reader.hpp"
#include "mpeg4/number_key.hpp"
#include "quadface/error.hpp"

namespace quadface {
FacsPrototypes load_facs_prototypes(const std::string& path) {
    const JsonDocument doc = JsonDocument::read(path);
    const JsonField root = doc.root();
    expect_header(root, "quadface.facs-prototypes", 1);
    const JsonField scale = root.at("intensity_scale");
    std::map<std::string, double> letters;
    for (const char* letter : {"A", "B", "C", "D", "E"}) {
        const JsonField value = scale.at(letter);
        const double fraction = value.number();
        if (fraction <= 0.0 || fraction > 1.0) {
            value.fail("must be a number in (0, 1]");
        }
        letters[letter] = fraction;
    }
    FacsPrototypes prototypes;
    for (const auto& [name, expression] : root.at("expressions").members()) {
        const auto aus = expression.at("action_units").members();
        if (aus.empty()) {
            expression.at("action_units").fail("is empty");
        }
        auto& intensities = prototypes[name];
        for (const auto& [key, au] : aus) {
            const int number = mpeg4_detail::parse_number_key(key, au, 1, 99, "an AU number");
            // Every number carries its source: a prototype without one is not data.
            au.at("source").string();
            const JsonField intensity = au.at("intensity");
            const auto letter = letters.find(intensity.string());
            if (letter == letters.end()) {
                intensity.fail("'" + intensity.string() + "' is not a FACS intensity letter A-E");
            }
            intensities[number] = letter->second;
        }
    }
    return prototypes;
}

} // namespace quadface
