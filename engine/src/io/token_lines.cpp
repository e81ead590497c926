#include "io/token_lines.hpp"

#include <algorithm>

namespace quadface {

bool is_token_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::vector<TokenLine> token_lines(std::string_view text, char comment) {
    std::vector<TokenLine> lines;
    std::size_t number = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) {
            end = text.size();
        }
        ++number;
        const std::string_view raw = text.substr(pos, end - pos);
        TokenLine line{number, {}};
        std::size_t i = 0;
        while (i < raw.size()) {
            while (i < raw.size() && is_token_space(raw[i])) {
                ++i;
            }
            if (i >= raw.size() || (comment != '\0' && raw[i] == comment)) {
                break;
            }
            const std::size_t start = i;
            while (i < raw.size() && !is_token_space(raw[i])) {
                ++i;
            }
            line.tokens.push_back(raw.substr(start, i - start));
        }
        if (!line.tokens.empty()) {
            lines.push_back(std::move(line));
        }
        if (end == text.size()) {
            break;
        }
        pos = end + 1;
    }
    return lines;
}

std::size_t physical_line_count(std::string_view text) {
    return 1 + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

} // namespace quadface
