#include "quadface/frames.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <charconv>

namespace quadface {

namespace {

std::string unescape_percent(std::string_view text) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        out += text[i];
        if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') {
            ++i;
        }
    }
    return out;
}

std::string escape_percent(std::string_view text) {
    std::string out;
    for (char c : text) {
        out += c;
        if (c == '%') {
            out += '%';
        }
    }
    return out;
}

[[noreturn]] void bad_pattern(std::string_view pattern, const std::string& problem) {
    throw_usage("frame pattern '" + std::string(pattern) + "': " + problem);
}

} // namespace

FramePattern::FramePattern(std::string_view pattern) : text_(pattern) {
    // Positions in the raw text of the placeholder: [begin, end).
    std::size_t begin = std::string_view::npos;
    std::size_t end = 0;
    auto claim = [&](std::size_t b, std::size_t e) {
        if (has_placeholder_) {
            bad_pattern(pattern, "more than one frame-number placeholder ('#' run or '%d')");
        }
        has_placeholder_ = true;
        begin = b;
        end = e;
    };
    for (std::size_t i = 0; i < pattern.size();) {
        const char c = pattern[i];
        if (c == '#') {
            std::size_t j = i;
            while (j < pattern.size() && pattern[j] == '#') {
                ++j;
            }
            claim(i, j);
            width_ = static_cast<int>(j - i);
            i = j;
        } else if (c == '%') {
            if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
                i += 2;
                continue;
            }
            std::size_t j = i + 1;
            bool zero = j < pattern.size() && pattern[j] == '0';
            if (zero) {
                ++j;
            }
            const std::size_t digits_begin = j;
            while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') {
                ++j;
            }
            if (j >= pattern.size() || pattern[j] != 'd') {
                bad_pattern(pattern, "'%' must start %d, %0Nd or %% (a literal '%')");
            }
            int width = 0;
            if (j > digits_begin) {
                if (j - digits_begin > 2) {
                    bad_pattern(pattern, "padding wider than 99 digits");
                }
                std::from_chars(pattern.data() + digits_begin, pattern.data() + j, width);
            }
            if (!zero && width != 0) {
                // "%4d" pads with spaces in printf; spaces in file names help nobody.
                bad_pattern(pattern, "use %0" + std::to_string(width) + "d (zero padding)");
            }
            claim(i, j + 1);
            width_ = width;
            i = j + 1;
        } else {
            ++i;
        }
    }
    if (width_ > 18) {
        bad_pattern(pattern, "padding wider than 18 digits");
    }
    if (has_placeholder_) {
        prefix_ = unescape_percent(pattern.substr(0, begin));
        suffix_ = unescape_percent(pattern.substr(end));
    } else {
        prefix_ = unescape_percent(pattern);
    }
}

std::string FramePattern::resolve(long long frame) const {
    if (!has_placeholder_) {
        return prefix_;
    }
    if (frame < 0) {
        throw_usage("frame number " + std::to_string(frame) + " is negative");
    }
    std::string digits = std::to_string(frame);
    if (digits.size() < static_cast<std::size_t>(width_)) {
        digits.insert(0, static_cast<std::size_t>(width_) - digits.size(), '0');
    }
    return prefix_ + digits + suffix_;
}

std::string FramePattern::printf_form() const {
    if (!has_placeholder_) {
        return escape_percent(prefix_);
    }
    const std::string directive = width_ > 0 ? "%0" + std::to_string(width_) + "d" : "%d";
    return escape_percent(prefix_) + directive + escape_percent(suffix_);
}

void FramePattern::require_placeholder(std::string_view what) const {
    if (!has_placeholder_) {
        throw_usage(std::string(what) + " '" + text_ +
                    "' names one file but the job writes a sequence: add a frame-number "
                    "placeholder such as #### or %04d");
    }
}

namespace {

// 'item', built by appending: GCC 12 at -O3 reports a false -Wrestrict overlap for
// "'" + std::string(item) (GCC bug 105329).
std::string quoted(std::string_view item) {
    std::string q(1, '\'');
    q += item;
    q += '\'';
    return q;
}

[[noreturn]] void bad_range(std::string_view text, const std::string& problem) {
    throw_usage("frame range '" + std::string(text) + "': " + problem);
}

long long parse_frame_number(std::string_view whole, std::string_view item, std::string_view part) {
    if (part.empty()) {
        bad_range(whole, quoted(item) + " is missing a number");
    }
    if (part.front() == '-' || part.front() == '+') {
        bad_range(whole, quoted(item) + ": frame numbers are >= 0");
    }
    long long value = 0;
    auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec == std::errc::result_out_of_range ||
        (ec == std::errc() && ptr == part.data() + part.size() && value > max_frame_number)) {
        bad_range(whole, "'" + std::string(part) + "' is larger than the largest frame number " +
                             std::to_string(max_frame_number));
    }
    if (ec != std::errc() || ptr != part.data() + part.size()) {
        bad_range(whole, quoted(item) + " is not a frame, a range a-b or a-bxstep");
    }
    return value;
}

} // namespace

std::vector<long long> parse_frame_range(std::string_view text) {
    if (text.empty()) {
        bad_range(text, "empty");
    }
    std::vector<long long> frames;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t comma = text.find(',', start);
        if (comma == std::string_view::npos) {
            comma = text.size();
        }
        const std::string_view item = text.substr(start, comma - start);
        if (item.empty()) {
            bad_range(text, "empty item between commas");
        }
        long long first = 0;
        long long last = 0;
        long long step = 1;
        // A leading '-' is a negative number, never a range separator.
        const std::size_t dash = item.find('-', 1);
        if (dash == std::string_view::npos) {
            first = last = parse_frame_number(text, item, item);
        } else {
            first = parse_frame_number(text, item, item.substr(0, dash));
            std::string_view rest = item.substr(dash + 1);
            const std::size_t x = rest.find('x');
            if (x != std::string_view::npos) {
                step = parse_frame_number(text, item, rest.substr(x + 1));
                rest = rest.substr(0, x);
                if (step < 1) {
                    bad_range(text, quoted(item) + ": the step must be >= 1");
                }
            }
            last = parse_frame_number(text, item, rest);
            if (last < first) {
                bad_range(text,
                          quoted(item) + " runs backwards (reversed ranges are not supported)");
            }
        }
        if (frames.size() + static_cast<std::size_t>((last - first) / step + 1) >
            max_frames_in_range) {
            bad_range(text, "more than " + std::to_string(max_frames_in_range) + " frames");
        }
        for (long long f = first; f <= last; f += step) {
            frames.push_back(f);
        }
        start = comma + 1;
        if (comma == text.size()) {
            break;
        }
    }
    // A bitmap over the frames' span (at most max_frame_number bits, 1.25 MB), not a set or a
    // sort: a million-frame range costs one pass.
    const auto [lowest, highest] = std::minmax_element(frames.begin(), frames.end());
    std::vector<bool> listed(static_cast<std::size_t>(*highest - *lowest) + 1);
    for (long long f : frames) {
        auto slot = listed[static_cast<std::size_t>(f - *lowest)];
        if (slot) {
            bad_range(text, "frame " + std::to_string(f) + " is listed twice");
        }
        slot = true;
    }
    return frames;
}

} // namespace quadface
