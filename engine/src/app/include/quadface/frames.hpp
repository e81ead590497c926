#pragma once
// Frame-numbered output names and frame ranges (reference/style.md §3 "Frame-number patterns").
//
// Patterns: a run of '#' is replaced by the frame number, one digit per '#' (Blender's rule, not
// OIIO's "# = 4 digits"): "turn_####.png" -> "turn_0007.png". printf style is accepted too:
// "%04d" (zero padded to 4), "%d" (no padding); "%%" is a literal '%'. Numbers wider than the
// padding are written in full. A pattern holds at most one placeholder.
//
// Ranges (OIIO syntax): "1-120", "1-120x2" (every 2nd), "7", and comma lists of those:
// "1-120x2,200". Frames are >= 0; reversed ranges ("5-1"), duplicates, empty items and numbers
// past max_frame_number are errors.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

inline constexpr long long max_frame_number = 9'999'999;
inline constexpr std::size_t max_frames_in_range = 1'000'000;

class FramePattern {
public:
    /// Parses `pattern`; more than one placeholder, or a malformed '%' directive, is Error(Usage)
    /// naming the pattern.
    explicit FramePattern(std::string_view pattern);

    bool has_placeholder() const { return has_placeholder_; }
    /// Digits of zero padding (0 for "%d").
    int width() const { return width_; }
    const std::string& text() const { return text_; }

    /// The file name of `frame` (>= 0). Without a placeholder, the literal text ('%%' unescaped).
    std::string resolve(long long frame) const;

    /// The same pattern in printf/ffmpeg form ("turn_%04d.png"), with literal '%' as "%%".
    std::string printf_form() const;

    /// For outputs that are sequences: a pattern without a placeholder is Error(Usage) naming the
    /// pattern and the option (`what`, e.g. "-o").
    void require_placeholder(std::string_view what) const;

private:
    std::string text_;
    std::string prefix_;
    std::string suffix_;
    int width_ = 0;
    bool has_placeholder_ = false;
};

/// Parses a frame range; Error(Usage) naming the text and the problem.
std::vector<long long> parse_frame_range(std::string_view text);

} // namespace quadface
