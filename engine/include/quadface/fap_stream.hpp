#pragma once
// MPEG-4 ASCII FAP streams (.fap): a header line, then per frame a mask line (68 flags) and a
// values line (frame number, then one integer per masked-in FAP). Tolerant reader for the Greta
// and Xface dialects (reference/mpeg4.md §4); strict writer.
#include "quadface/mpeg4.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace quadface {

struct FapStream {
    std::string name = "quadface"; ///< header name field
    double fps = 25.0;
    /// True when the stream had no header line (SEMAINE's files): `fps` is then the assumed 25,
    /// not a rate the file gave, and a player should say so.
    bool fps_assumed = false;
    std::vector<FapFrame> frames;  ///< values are integers in FAP units
};

/// Parses a stream; `source` names the file. Malformed input -> Error(Input) "file:line: problem".
FapStream parse_fap_stream(std::string_view text, std::string_view source);
FapStream read_fap_stream(const std::string& path);
/// Strict writer: "2.1 name fps frame_count" header, 68-flag mask lines, integer values.
std::string format_fap_stream(const FapStream& stream);
void write_fap_stream(const std::string& path, const FapStream& stream); ///< atomic
}
