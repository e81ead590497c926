#include "io/json_file.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <algorithm>

namespace quadface {

std::size_t line_of_offset(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    return 1 + static_cast<std::size_t>(
                   std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

namespace {

/// NaN and Infinity are what other tools write for non-finite numbers, and JSON has neither; a
/// user seeing only "malformed JSON" would look for a missing comma.
bool non_finite_literal_at(std::string_view text, std::size_t offset) {
    const std::size_t from = offset > 12 ? offset - 12 : 0;
    const std::string_view near = text.substr(from, offset + 4 - from);
    for (std::string_view word : {"NaN", "nan", "Infinity", "inf"}) {
        if (near.find(word) != std::string_view::npos) {
            return true;
        }
    }
    return false;
}

} // namespace

nlohmann::json parse_json_text(std::string_view text, std::string_view source) {
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        throw_input(std::string(source) + ":" + std::to_string(line_of_offset(text, e.byte)) +
                    ": malformed JSON" +
                    (non_finite_literal_at(text, e.byte)
                         ? " (NaN and Infinity are not JSON numbers)"
                         : ""));
    } catch (const nlohmann::json::out_of_range& e) {
        // Number overflow (1e999): rejected rather than read as inf. nlohmann names the number
        // ("number overflow parsing '1e999'") but not where it is.
        const std::string what = e.what();
        const auto open = what.find("parsing '");
        const auto close = what.rfind('\'');
        if (open != std::string::npos && close > open + 9) {
            const std::string number = what.substr(open + 9, close - open - 9);
            const auto at = text.find(number);
            throw_input(std::string(source) +
                        (at == std::string_view::npos
                             ? std::string()
                             : ":" + std::to_string(line_of_offset(text, at))) +
                        ": number " + number + " is out of range (not a finite double)");
        }
        throw_input(std::string(source) + ": invalid JSON value (" + what + ")");
    } catch (const nlohmann::json::exception& e) {
        throw_input(std::string(source) + ": invalid JSON value (" + e.what() + ")");
    }
}

nlohmann::json read_json_file(const std::string& path) {
    return parse_json_text(read_text_file(path), path);
}

} // namespace quadface
