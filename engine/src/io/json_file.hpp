#pragma once
// Shared JSON parsing for every file format of the engine: errors become Error(Input) that name
// the file and the line (nlohmann reports byte offsets).
#include <nlohmann/json.hpp>

#include <string_view>

namespace quadface {

/// Parses `text`; `source` names the file in messages ("heads/x/fdp.json:12: malformed JSON").
nlohmann::json parse_json_text(std::string_view text, std::string_view source);

/// Reads and parses a file.
nlohmann::json read_json_file(const std::string& path);

/// The 1-based line of byte `offset` in `text`.
std::size_t line_of_offset(std::string_view text, std::size_t offset);

} // namespace quadface
