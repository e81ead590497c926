#pragma once
// Line-oriented text formats (.fap streams, iBUG .pts landmarks) read as numbered lines of
// white-space separated tokens, so that every error can name its physical line.
#include <cstddef>
#include <string_view>
#include <vector>

namespace quadface {

struct TokenLine {
    std::size_t number; ///< 1-based physical line
    std::vector<std::string_view> tokens;
};

/// The white space between tokens: space, tab, CR, VT, FF.
bool is_token_space(char c);

/// The non-empty lines of `text` split at white space (space, tab, CR, VT, FF). A token that starts
/// with `comment` ends its line (none when `comment` is '\0'). The views point into `text`.
std::vector<TokenLine> token_lines(std::string_view text, char comment = '\0');

/// The number of physical lines: one more than the newlines (the last may be empty).
std::size_t physical_line_count(std::string_view text);

} // namespace quadface
