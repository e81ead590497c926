// MPEG-4 ASCII FAP streams. Layout and dialects: ../shared/reference/mpeg4.md §4 (Greta GC
// FAPData.cpp / GJ FAPFileWriter.java, Xface FapFile.cpp, SEMAINE example2.fap).
//
// Reader policy (tolerant where real files differ, strict where a file is simply broken):
// - '#' starts a comment: a whole line, or the rest of a line from a token that begins with '#'.
//   Blank lines, CRLF line ends, tabs and runs of spaces are accepted anywhere.
// - Header "<version> <name> <fps> <frames>": version is a decimal like "2.1"; the name may contain
//   spaces (Xface writes Windows paths), so it is everything between the version and the last two
//   fields. A stream whose first line is already a mask line (SEMAINE) is headerless: 25 fps, the
//   frame count is what the file holds.
// - Mask lines have 68 flags (standard, Xface) or 69 (Greta writes an extra trailing slot, which
//   must then be 0: there is no FAP 69).
// - Values lines: the frame number, then per masked-in FAP its value. FAP 1 (viseme) takes 4
//   numbers (standard) or 1 (Greta); FAP 2 (expression) 6 or 1. The total count decides which form
//   is meant (the four combinations give distinct counts). FAPs 1 and 2 are validated and dropped:
//   FapFrame carries one number per FAP and the renderer does not play visemes or expression codes.
// - Low-level values are numbers in FAP units; decimals are accepted (Xface reads them with atof),
//   NaN, infinities and magnitudes above max_fap_magnitude are not.
// - Frame numbers are integers that increase by exactly one (the first may be any non-negative
//   number: Greta writes absolute frame numbers); the header's frame count must match.
#include "quadface/fap_stream.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include "io/token_lines.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace quadface {

namespace {

// Largest accepted |value|: 1000 FAPU0 (a thousand mouth widths), or 10 rad for angle FAPs. The
// largest values in the sample streams of reference/mpeg4.md §6.3 are about 4e3; eye-yaw ranges
// reach 1.5e5. Anything beyond this is a corrupt file, not an animation.
constexpr double max_fap_magnitude = 1.0e6;
constexpr double max_fps = 1000.0;
constexpr long long max_frame_number = 1'000'000'000;
constexpr int viseme_fap = 1;
constexpr int expression_fap = 2;

using Line = TokenLine;

std::string shown_token(std::string_view token) {
    constexpr std::size_t max_shown = 24;
    if (token.size() > max_shown) {
        return "'" + std::string(token.substr(0, max_shown)) + "...'";
    }
    return "'" + std::string(token) + "'";
}

class FapReader {
public:
    explicit FapReader(std::string_view source) : source_(source) {}

    [[noreturn]] void fail(std::size_t line, const std::string& problem) const {
        throw_input(std::string(source_) + ":" + std::to_string(line) + ": " + problem);
    }

    std::optional<double> number(std::string_view token) const {
        double value = 0;
        const char* first = token.data();
        const char* last = token.data() + token.size();
        if (first != last && *first == '+') {
            ++first;
        }
        const auto [ptr, ec] = std::from_chars(first, last, value);
        if (ptr != last || first == last) {
            return std::nullopt;
        }
        if (ec == std::errc::result_out_of_range) {
            // 1e400 and the like: report it as out of range, not as malformed.
            return std::numeric_limits<double>::max();
        }
        if (ec != std::errc()) {
            return std::nullopt;
        }
        return value;
    }

    long long integer(std::string_view token, std::size_t line, const std::string& what) const {
        long long value = 0;
        const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (ec == std::errc::result_out_of_range) {
            fail(line, what + " " + shown_token(token) + " is out of range");
        }
        if (ec != std::errc() || ptr != token.data() + token.size() || token.empty()) {
            fail(line, what + " " + shown_token(token) + " is not an integer");
        }
        return value;
    }

    double fap_value(std::string_view token, std::size_t line, const std::string& what) const {
        const auto value = number(token);
        if (!value) {
            fail(line, what + ": " + shown_token(token) + " is not a number");
        }
        if (!std::isfinite(*value)) {
            fail(line, what + ": " + shown_token(token) + " is not finite");
        }
        if (std::fabs(*value) > max_fap_magnitude) {
            fail(line, what + ": " + shown_token(token) + " is out of range (|value| <= 1e6)");
        }
        return *value;
    }

    static bool is_mask_line(const Line& line) {
        if (line.tokens.size() != fap_count && line.tokens.size() != fap_count + 1) {
            return false;
        }
        for (const auto token : line.tokens) {
            if (token != "0" && token != "1") {
                return false;
            }
        }
        return true;
    }

    std::vector<bool> mask(const Line& line) const {
        const std::size_t n = line.tokens.size();
        if (n != fap_count && n != fap_count + 1) {
            fail(line.number, "mask line has " + std::to_string(n) +
                                  " flags, expected 68 (or 69, Greta's dialect)");
        }
        std::vector<bool> flags(fap_count, false);
        for (std::size_t i = 0; i < n; ++i) {
            const auto token = line.tokens[i];
            if (token != "0" && token != "1") {
                fail(line.number, "mask flag " + std::to_string(i + 1) + " is " +
                                      shown_token(token) + ", expected 0 or 1");
            }
            if (i < fap_count) {
                flags[i] = token == "1";
            } else if (token == "1") {
                fail(line.number, "mask flag 69 is set, but there is no FAP 69");
            }
        }
        return flags;
    }

    void header(const Line& line, FapStream& stream, std::optional<long long>& frames) const {
        const auto& t = line.tokens;
        const auto version = t[0];
        const bool version_ok = version.find('.') != std::string_view::npos && number(version) &&
                                std::isfinite(*number(version)) && version[0] != '-' &&
                                version[0] != '+';
        if (!version_ok || t.size() < 4) {
            fail(line.number, "missing header: expected '2.1 <name> <fps> <frames>' "
                              "(or a mask line of 68 flags), found " +
                                  std::to_string(t.size()) + " field(s) starting with " +
                                  shown_token(version));
        }
        std::string name;
        for (std::size_t i = 1; i + 2 < t.size(); ++i) {
            if (!name.empty()) {
                name += ' ';
            }
            name += t[i];
        }
        stream.name = name;
        const auto fps_token = t[t.size() - 2];
        const auto fps = number(fps_token);
        if (!fps || !std::isfinite(*fps)) {
            fail(line.number, "header fps " + shown_token(fps_token) + " is not a number");
        }
        if (*fps <= 0.0 || *fps > max_fps) {
            fail(line.number,
                 "header fps " + shown_token(fps_token) + " is out of range (0, 1000]");
        }
        stream.fps = *fps;
        const long long count = integer(t.back(), line.number, "header frame count");
        if (count < 0 || count > max_frame_number) {
            fail(line.number, "header frame count " + shown_token(t.back()) + " is out of range");
        }
        frames = count;
    }

    FapFrame values(const Line& line, const std::vector<bool>& flags,
                    std::optional<long long>& previous_frame) const {
        const auto& t = line.tokens;
        const long long frame_number = integer(t[0], line.number, "frame number");
        if (frame_number < 0 || frame_number > max_frame_number) {
            fail(line.number, "frame number " + shown_token(t[0]) + " is out of range");
        }
        if (previous_frame && frame_number != *previous_frame + 1) {
            fail(line.number, "frame number " + std::to_string(frame_number) + " follows " +
                                  std::to_string(*previous_frame) +
                                  " (frames must be numbered consecutively)");
        }
        previous_frame = frame_number;

        std::size_t low_level = 0;
        for (std::size_t i = expression_fap; i < fap_count; ++i) {
            low_level += flags[i] ? 1 : 0;
        }
        const bool viseme = flags[viseme_fap - 1];
        const bool expression = flags[expression_fap - 1];
        const std::size_t found = t.size() - 1;
        // The forms of FAP 1 (4 or 1 numbers) and FAP 2 (6 or 1) give distinct totals.
        std::size_t viseme_count = 0;
        std::size_t expression_count = 0;
        bool matched = false;
        for (const std::size_t v :
             viseme ? std::array<std::size_t, 2>{4, 1} : std::array<std::size_t, 2>{0, 0}) {
            for (const std::size_t e :
                 expression ? std::array<std::size_t, 2>{6, 1} : std::array<std::size_t, 2>{0, 0}) {
                if (!matched && low_level + v + e == found) {
                    viseme_count = v;
                    expression_count = e;
                    matched = true;
                }
            }
        }
        if (!matched) {
            std::string expected =
                std::to_string(low_level + (viseme ? 4 : 0) + (expression ? 6 : 0));
            if (viseme || expression) {
                expected += " (FAP 1 takes 4 numbers or 1, FAP 2 takes 6 or 1)";
            }
            fail(line.number, "frame " + std::to_string(frame_number) + " has " +
                                  std::to_string(found) +
                                  " value(s) after the frame number, "
                                  "its mask line asks for " +
                                  expected);
        }
        FapFrame frame;
        std::size_t next = 1;
        for (std::size_t k = 0; k < viseme_count + expression_count; ++k) {
            const int fap = k < viseme_count ? viseme_fap : expression_fap;
            const auto token = t[next++];
            const long long code = integer(token, line.number, "FAP " + std::to_string(fap));
            if (code < 0 || code > 255) {
                fail(line.number, "FAP " + std::to_string(fap) + " field " + shown_token(token) +
                                      " is out of range 0..255");
            }
        }
        for (std::size_t i = expression_fap; i < fap_count; ++i) {
            if (!flags[i]) {
                continue;
            }
            const auto token = t[next++];
            frame.value[i] = fap_value(token, line.number, "FAP " + std::to_string(i + 1));
            frame.mask.set(i);
        }
        return frame;
    }

private:
    std::string_view source_;
};

std::string fap_number(double value) {
    if (value == std::floor(value) && std::fabs(value) < 1e15) {
        return std::to_string(static_cast<long long>(value));
    }
    std::array<char, 32> buffer{};
    const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return ec == std::errc() ? std::string(buffer.data(), ptr) : std::to_string(value);
}

} // namespace

FapStream parse_fap_stream(std::string_view text, std::string_view source) {
    const FapReader reader(source);
    const std::vector<Line> lines = token_lines(text, '#');
    if (lines.empty()) {
        reader.fail(1, "missing header: the stream is empty");
    }
    FapStream stream;
    std::optional<long long> header_frames;
    std::size_t index = 0;
    std::size_t header_line = 0;
    if (FapReader::is_mask_line(lines[0])) {
        // Headerless (SEMAINE): name the stream after the file; the rate is the default's.
        stream.fps_assumed = true;
        stream.name = std::filesystem::path(std::string(source)).stem().string();
        if (stream.name.empty()) {
            stream.name = "quadface";
        }
    } else {
        reader.header(lines[0], stream, header_frames);
        header_line = lines[0].number;
        index = 1;
    }
    std::optional<long long> previous_frame;
    while (index < lines.size()) {
        const Line& mask_line = lines[index++];
        const std::vector<bool> flags = reader.mask(mask_line);
        if (index >= lines.size()) {
            reader.fail(mask_line.number, "mask line without a values line (file ends)");
        }
        const Line& values_line = lines[index++];
        stream.frames.push_back(reader.values(values_line, flags, previous_frame));
    }
    if (header_frames && static_cast<std::size_t>(*header_frames) != stream.frames.size()) {
        reader.fail(header_line, "header says " + std::to_string(*header_frames) +
                                     " frame(s), the file has " +
                                     std::to_string(stream.frames.size()));
    }
    return stream;
}

FapStream read_fap_stream(const std::string& path) {
    return parse_fap_stream(read_text_file(path), path);
}

std::string format_fap_stream(const FapStream& stream) {
    if (!std::isfinite(stream.fps) || stream.fps <= 0.0 || stream.fps > max_fps) {
        throw_usage("FAP stream '" + stream.name + "': fps " + std::to_string(stream.fps) +
                    " is out of range (0, 1000]");
    }
    // The header name is one token: whitespace would split it, '#' would start a comment.
    std::string name = stream.name.empty() ? std::string("quadface") : stream.name;
    for (char& c : name) {
        if (is_token_space(c) || c == '\n' || c == '#') {
            c = '_';
        }
    }
    std::string out = "2.1 " + name + " " + fap_number(stream.fps) + " " +
                      std::to_string(stream.frames.size()) + "\n";
    for (std::size_t f = 0; f < stream.frames.size(); ++f) {
        const FapFrame& frame = stream.frames[f];
        std::string mask;
        std::string values = std::to_string(f);
        for (std::size_t i = 0; i < fap_count; ++i) {
            // FAPs 1 and 2 (viseme, expression codes) are never written: see the reader.
            const bool on = i >= expression_fap && frame.mask.test(i);
            if (i > 0) {
                mask += ' ';
            }
            mask += on ? '1' : '0';
            if (!on) {
                continue;
            }
            const double v = frame.value[i];
            if (!std::isfinite(v) || std::fabs(v) > max_fap_magnitude) {
                throw_usage("FAP stream '" + stream.name + "' frame " + std::to_string(f) +
                            ": FAP " + std::to_string(i + 1) + " value " + std::to_string(v) +
                            " is not finite or out of range (|value| <= 1e6)");
            }
            values += ' ';
            values += std::to_string(std::llround(v));
        }
        out += mask;
        out += '\n';
        out += values;
        out += '\n';
    }
    return out;
}

void write_fap_stream(const std::string& path, const FapStream& stream) {
    write_file_atomically(path, format_fap_stream(stream));
}

} // namespace quadface
