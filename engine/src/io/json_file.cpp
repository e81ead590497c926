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

nlohmann::json parse_json_text(std::string_view text, std::string_view source) {
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        throw_input(std::string(source) + ":" + std::to_string(line_of_offset(text, e.byte)) +
                    ": malformed JSON");
    } catch (const nlohmann::json::exception& e) {
        // Number overflow (1e999) and similar: reject rather than accept inf.
        throw_input(std::string(source) + ": invalid JSON value (" + e.what() + ")");
    }
}

nlohmann::json read_json_file(const std::string& path) {
    return parse_json_text(read_text_file(path), path);
}

} // namespace quadface
