// Query parameters of the frame endpoints: each is checked here, so that the handlers see only
// valid values and every bad request gets one line that names the parameter.
#include "serve.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string_view>

namespace quadface::serve {

namespace {

constexpr std::size_t max_name_length = 64;

constexpr std::array<std::string_view, 12> known_parameters{
    "head", "expr", "t", "expr2", "t2", "yaw", "pitch", "path", "size", "session", "frames", "fps"};

std::string shown(std::string_view value) {
    // Messages are one line: control characters of a hostile value never reach the reply.
    std::string out = "'";
    for (char c : value.substr(0, max_name_length)) {
        out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
    }
    if (value.size() > max_name_length) {
        out += "...";
    }
    return out + "'";
}

/// Plain decimal only: [+-]digits[.digits][e[+-]digits]. strtod alone also takes hex floats,
/// "inf", "nan", leading blanks, and stops at an embedded NUL (t=1%00abc read as 1).
bool is_decimal(const std::string& text) {
    std::size_t i = 0;
    auto digits = [&] {
        const std::size_t from = i;
        while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
            ++i;
        }
        return i - from;
    };
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
        ++i;
    }
    std::size_t mantissa = digits();
    if (i < text.size() && text[i] == '.') {
        ++i;
        mantissa += digits();
    }
    if (mantissa == 0) {
        return false;
    }
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        ++i;
        if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
            ++i;
        }
        if (digits() == 0) {
            return false;
        }
    }
    return i == text.size();
}

double number(const std::string& name, const std::string& text, double min, double max) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", min, max);
    if (!is_decimal(text)) {
        throw_usage(name + ": " + shown(text) + " is not a decimal number");
    }
    errno = 0;
    const double value = std::strtod(text.c_str(), nullptr);
    if (errno == ERANGE) {
        // Too large is beyond any range here; too small (1e-400) has no double either.
        throw_usage(name + ": " + shown(text) + " is out of range " + range +
                    (std::fabs(value) < 1.0 ? " (too small to represent)" : ""));
    }
    if (value < min || value > max) {
        throw_usage(name + ": " + text + " is out of range " + range);
    }
    return value;
}

std::uint32_t integer(const std::string& name, const std::string& text, std::uint32_t min,
                      std::uint32_t max) {
    const bool digits =
        !text.empty() && text.size() <= 9 &&
        std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits) {
        throw_usage(name + ": " + shown(text) + " is not a whole number");
    }
    const auto value = static_cast<std::uint32_t>(std::stoul(text));
    if (value < min || value > max) {
        throw_usage(name + ": " + text + " is out of range [" + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    }
    return value;
}

std::string name_value(const std::string& name, const std::string& text, bool allow_empty) {
    if (text.empty() && !allow_empty) {
        throw_usage(name + ": empty value");
    }
    if (text.size() > max_name_length) {
        throw_usage(name + ": longer than " + std::to_string(max_name_length) + " characters");
    }
    const bool ok = std::all_of(text.begin(), text.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-' || c == '.';
    });
    if (!ok) {
        throw_usage(name + ": " + shown(text) + " may use only letters, digits, '_', '-', '.'");
    }
    return text;
}

} // namespace

FrameParams parse_frame_params(const Query& query) {
    FrameParams p;
    std::set<std::string> seen;
    for (const auto& [name, value] : query) {
        if (std::find(known_parameters.begin(), known_parameters.end(), name) ==
            known_parameters.end()) {
            std::string known;
            for (auto k : known_parameters) {
                known += (known.empty() ? "" : ", ") + std::string(k);
            }
            throw_usage("unknown parameter " + shown(name) + " (known: " + known + ")");
        }
        if (!seen.insert(name).second) {
            throw_usage(name + ": given more than once");
        }
        if (name == "head") {
            p.head = name_value(name, value, false);
        } else if (name == "expr") {
            p.expr = name_value(name, value, false);
        } else if (name == "t") {
            p.t = number(name, value, 0.0, 2.0);
        } else if (name == "expr2") {
            p.expr2 = name_value(name, value, true);
        } else if (name == "t2") {
            p.t2 = number(name, value, 0.0, 2.0);
        } else if (name == "yaw") {
            p.yaw_deg = number(name, value, -180.0, 180.0);
        } else if (name == "pitch") {
            p.pitch_deg = number(name, value, -60.0, 60.0);
        } else if (name == "path") {
            if (value == "fdt") {
                p.path = DeformPath::Fdt;
            } else if (value == "fap") {
                p.path = DeformPath::Fap;
            } else {
                throw_usage("path: " + shown(value) + " is not fdt or fap");
            }
        } else if (name == "size") {
            p.size = integer(name, value, 64, 1024);
        } else if (name == "session") {
            p.session = name_value(name, value, false);
        } else if (name == "frames") {
            p.frames = integer(name, value, 1, 250);
        } else if (name == "fps") {
            p.fps = number(name, value, 1.0, 120.0);
        }
    }
    return p;
}

} // namespace quadface::serve
