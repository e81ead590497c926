#include "quadface/job_plan.hpp"

#include "quadface/error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace quadface {

namespace {

bool finite(double v) { return std::isfinite(v); }

std::string text(double v) { return format_number(v); }

} // namespace

std::string format_number(double value) {
    char buffer[32];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
        if (std::strtod(buffer, nullptr) == value) {
            break;
        }
    }
    return buffer;
}

void validate(const TurntableSpec& spec) {
    if (spec.frame_count < 1 || spec.frame_count > 1'000'000) {
        throw_usage("frame count: " + std::to_string(spec.frame_count) +
                    " is out of range [1, 1000000]");
    }
    for (double t : {spec.peak_t, spec.t_from, spec.t_to}) {
        if (!finite(t) || t < 0.0 || t > 10.0) {
            throw_usage("intensity " + text(t) + " is out of range [0, 10]");
        }
    }
    for (double a : {spec.yaw_from, spec.yaw_to, spec.pitch}) {
        if (!finite(a) || std::abs(a) > 3600.0) {
            throw_usage("angle " + text(a) + " is out of range [-3600, 3600] degrees");
        }
    }
    if (std::abs(spec.pitch) > 89.0) {
        throw_usage("pitch: " + text(spec.pitch) + " is out of range [-89, 89] degrees");
    }
}

TurntableKey turntable_key(const TurntableSpec& spec, long long index) {
    const auto n = static_cast<double>(spec.frame_count);
    const auto i = static_cast<double>(index);
    // s in [0, 1], hitting both ends (a single frame sits at the start).
    const double s = spec.frame_count > 1 ? i / (n - 1.0) : 0.0;
    TurntableKey key;
    switch (spec.motion) {
    case TurntableMotion::Pulse:
        key.t = spec.peak_t * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * s));
        break;
    case TurntableMotion::Sweep:
        key.t = spec.t_from + (spec.t_to - spec.t_from) * s;
        break;
    case TurntableMotion::Hold:
        key.t = spec.peak_t;
        break;
    }
    key.t = std::max(0.0, key.t); // cos rounding must not give -1e-17
    const double span = spec.yaw_to - spec.yaw_from;
    const bool loop = std::abs(std::abs(span) - 360.0) < 1e-9;
    key.yaw_deg = spec.yaw_from + span * (loop ? i / n : s);
    key.pitch_deg = spec.pitch;
    return key;
}

void validate(const CrowdSpec& spec) {
    if (spec.count < 1 || spec.count > 4096) {
        throw_usage("count: " + std::to_string(spec.count) + " is out of range [1, 4096]");
    }
    if (spec.expressions.empty()) {
        throw_usage("no expressions to choose from");
    }
    if (!finite(spec.t_min) || !finite(spec.t_max) || spec.t_min < 0.0 ||
        spec.t_max < spec.t_min || spec.t_max > 10.0) {
        throw_usage("intensity range " + text(spec.t_min) + ".." + text(spec.t_max) +
                    " is invalid (need 0 <= min <= max <= 10)");
    }
    if (!finite(spec.yaw_jitter) || !finite(spec.pitch_jitter) || spec.yaw_jitter < 0.0 ||
        spec.yaw_jitter > 90.0 || spec.pitch_jitter < 0.0 || spec.pitch_jitter > 45.0) {
        throw_usage("jitter out of range (yaw 0..90, pitch 0..45 degrees)");
    }
}

namespace {

// splitmix64: tiny, well-mixed and identical everywhere.
struct SplitMix {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; } // [0, 1)
};

} // namespace

std::vector<CrowdHead> plan_crowd(const CrowdSpec& spec) {
    validate(spec);
    SplitMix rng{spec.seed};
    std::vector<CrowdHead> heads;
    heads.reserve(spec.count);
    const std::size_t kinds = spec.expressions.size();
    for (std::size_t i = 0; i < spec.count; ++i) {
        CrowdHead head;
        // Every expression appears before any repeats, then at random.
        const std::size_t pick =
            i < kinds ? i : static_cast<std::size_t>(rng.unit() * static_cast<double>(kinds));
        head.expression = spec.expressions[std::min(pick, kinds - 1)];
        head.t = spec.t_min + (spec.t_max - spec.t_min) * rng.unit();
        head.yaw_deg = spec.yaw_jitter * (2.0 * rng.unit() - 1.0);
        head.pitch_deg = spec.pitch_jitter * (2.0 * rng.unit() - 1.0);
        heads.push_back(std::move(head));
    }
    // Issue 19: people and skins from a stream of their own, so a crowd without them draws as
    // before.
    SplitMix looks{spec.identity_seed ^ 0x5be0cd19137e2179ULL};
    for (std::size_t i = 0; i < heads.size(); ++i) {
        if (spec.identities > 0) heads[i].person = static_cast<int>(i % spec.identities);
        if (!spec.skins.empty())
            heads[i].skin = static_cast<int>(
                std::min(spec.skins.size() - 1,
                         static_cast<std::size_t>(looks.unit() * double(spec.skins.size()))));
    }
    return heads;
}

std::uint32_t crowd_columns(std::size_t count) {
    const auto c = static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(count))));
    return std::max(1u, c);
}

std::vector<double> parse_number_list(std::string_view list, std::string_view what, double min,
                                      double max) {
    std::vector<double> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = list.find(',', start);
        const std::string item(list.substr(start, comma == std::string_view::npos
                                                      ? std::string_view::npos
                                                      : comma - start));
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || end == nullptr || *end != '\0' || !finite(v)) {
            throw_usage(std::string(what) + ": '" + item + "' in '" + std::string(list) +
                        "' is not a finite number");
        }
        if (v < min || v > max) {
            throw_usage(std::string(what) + ": " + item + " is out of range [" + text(min) +
                        ", " + text(max) + "]");
        }
        out.push_back(v);
        if (comma == std::string_view::npos) {
            return out;
        }
        start = comma + 1;
    }
}

std::vector<std::string> parse_name_list(std::string_view list, std::string_view what) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = list.find(',', start);
        std::string item(list.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (item.empty()) {
            throw_usage(std::string(what) + ": empty name in '" + std::string(list) + "'");
        }
        out.push_back(std::move(item));
        if (comma == std::string_view::npos) {
            return out;
        }
        start = comma + 1;
    }
}

} // namespace quadface
