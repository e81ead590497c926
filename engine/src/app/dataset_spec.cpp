// Dataset specs (docs/formats.md "Dataset specs") and the per-sample draw.
#include "quadface/dataset.hpp"

#include "io/json_reader.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/identity.hpp"
#include "quadface/job_file.hpp"
#include "quadface/job_plan.hpp"

#include <cmath>
#include <set>

namespace quadface {
namespace {

using nlohmann::json;

const std::set<std::string, std::less<>> known_keys{
    "schema", "version", "description", "count", "seed", "head", "fdt", "expression", "t",
    "yaw", "pitch", "roll", "light", "look", "size", "identity"};

struct Reader {
    const DatasetSpec& spec;
    [[noreturn]] void fail(std::string_view key, const std::string& problem) const {
        throw_input(spec.at(key, std::string(key) + ": " + problem));
    }
};

double finite_number(const Reader& r, std::string_view key, const json& v) {
    if (!v.is_number()) {
        r.fail(key, std::string("expected a number, got ") + v.type_name());
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
        r.fail(key, "not a finite number");
    }
    return d;
}

/// {"choice": [...], "weights": [...], "balanced": bool}, or a bare value / list (a choice).
template <typename T, typename Item>
Choice<T> read_choice(const Reader& r, std::string_view key, const json& v, Item&& item) {
    Choice<T> out;
    const json* values = &v;
    if (v.is_object()) {
        for (const auto& [name, _] : v.items()) {
            if (name != "choice" && name != "weights" && name != "balanced") {
                r.fail(key, "unknown field '" + name + "' (choice, weights, balanced)");
            }
        }
        if (!v.contains("choice")) {
            r.fail(key, "expected {\"choice\": [...]}");
        }
        values = &v.at("choice");
        if (v.contains("balanced")) {
            if (!v.at("balanced").is_boolean()) {
                r.fail(key, "balanced: expected true or false");
            }
            out.balanced = v.at("balanced").get<bool>();
        }
        if (v.contains("weights")) {
            const json& w = v.at("weights");
            if (!w.is_array()) {
                r.fail(key, "weights: expected a list of numbers");
            }
            double sum = 0.0;
            for (const auto& x : w) {
                const double d = finite_number(r, key, x);
                if (d < 0.0) {
                    r.fail(key, "weights: a weight is negative");
                }
                out.weights.push_back(d);
                sum += d;
            }
            if (!(sum > 0.0)) {
                r.fail(key, "weights: they must not all be zero");
            }
        }
    }
    // A bare [w, h] is one size; lists of sizes are written {"choice": [...]}.
    const bool bare_size = std::is_same_v<T, std::pair<std::uint32_t, std::uint32_t>> &&
                           !v.is_object() && v.is_array() && v.size() == 2 && v[0].is_number();
    if (values->is_array() && !bare_size) {
        for (const auto& x : *values) {
            out.values.push_back(item(x));
        }
    } else {
        out.values.push_back(item(*values));
    }
    if (out.values.empty()) {
        r.fail(key, "the choice is empty");
    }
    if (!out.weights.empty() && out.weights.size() != out.values.size()) {
        r.fail(key, "weights: " + std::to_string(out.weights.size()) + " weights for " +
                        std::to_string(out.values.size()) + " values");
    }
    return out;
}

NumberDistribution read_number(const Reader& r, std::string_view key, const json& v, double min,
                               double max) {
    auto in_range = [&](double d) {
        if (d < min || d > max) {
            r.fail(key, "value " + format_number(d) + " is out of range [" + format_number(min) +
                            ", " + format_number(max) + "]");
        }
        return d;
    };
    NumberDistribution out;
    if (v.is_object() && (v.contains("uniform") || v.contains("normal"))) {
        const bool uniform = v.contains("uniform");
        for (const auto& [name, _] : v.items()) {
            if (name != "uniform" && name != "normal" && name != "range") {
                r.fail(key, "unknown field '" + name + "' (uniform, normal, range)");
            }
        }
        if (v.contains("uniform") && v.contains("normal")) {
            r.fail(key, "give uniform or normal, not both");
        }
        const json& pair = v.at(uniform ? "uniform" : "normal");
        if (!pair.is_array() || pair.size() != 2) {
            r.fail(key, uniform ? "uniform: expected [low, high]" : "normal: expected [mean, sd]");
        }
        out.kind = uniform ? NumberDistribution::Kind::Uniform : NumberDistribution::Kind::Normal;
        out.a = finite_number(r, key, pair[0]);
        out.b = finite_number(r, key, pair[1]);
        if (uniform) {
            in_range(out.a), in_range(out.b);
            if (out.b < out.a) {
                r.fail(key, "uniform: high is below low");
            }
            out.lo = out.a, out.hi = out.b;
        } else {
            in_range(out.a);
            if (out.b < 0.0) {
                r.fail(key, "normal: the sd is negative");
            }
            out.lo = min, out.hi = max;
        }
        if (v.contains("range")) {
            const json& range = v.at("range");
            if (!range.is_array() || range.size() != 2) {
                r.fail(key, "range: expected [low, high]");
            }
            out.lo = in_range(finite_number(r, key, range[0]));
            out.hi = in_range(finite_number(r, key, range[1]));
            if (out.hi < out.lo) {
                r.fail(key, "range: high is below low");
            }
        }
        return out;
    }
    out.choice = read_choice<double>(r, key, v, [&](const json& x) {
        return in_range(finite_number(r, key, x));
    });
    return out;
}

std::string read_name(const Reader& r, std::string_view key, const json& v) {
    if (!v.is_string() || v.get<std::string>().empty()) {
        r.fail(key, std::string("expected a name, got ") + v.type_name());
    }
    return v.get<std::string>();
}

std::uint64_t read_count(const Reader& r, std::string_view key, const json& v, std::uint64_t min) {
    if (!v.is_number_integer()) {
        r.fail(key, std::string("expected a whole number, got ") +
                        (v.is_number() ? "a fraction" : v.type_name()));
    }
    if (v.is_number_unsigned()) {
        const auto n = v.get<std::uint64_t>();
        if (n < min) {
            r.fail(key, "must be at least " + std::to_string(min));
        }
        return n;
    }
    const auto n = v.get<std::int64_t>();
    if (n < static_cast<std::int64_t>(min)) {
        r.fail(key, std::to_string(n) + " is negative" +
                        (min > 0 ? std::string(" or zero: must be at least ") + std::to_string(min)
                                 : std::string()));
    }
    return static_cast<std::uint64_t>(n);
}

// ---- the generator: splitmix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014), one stream per (seed, sample, parameter). ----------------------

std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

struct Stream {
    std::uint64_t state;
    Stream(std::uint64_t seed, std::uint64_t k, std::uint64_t field)
        : state(mix(mix(mix(seed) ^ k) ^ field)) {}
    double uniform() { // [0, 1), 53 bits
        state = mix(state);
        return static_cast<double>(state >> 11) * 0x1.0p-53;
    }
};

template <typename T> const T& draw(const Choice<T>& c, std::uint64_t k, Stream s) {
    if (c.balanced || c.values.size() == 1) {
        return c.values[k % c.values.size()];
    }
    if (c.weights.empty()) {
        const auto i = static_cast<std::size_t>(s.uniform() * static_cast<double>(c.values.size()));
        return c.values[std::min(i, c.values.size() - 1)];
    }
    double total = 0.0;
    for (double w : c.weights) {
        total += w;
    }
    double u = s.uniform() * total;
    for (std::size_t i = 0; i < c.values.size(); ++i) {
        if (u < c.weights[i]) {
            return c.values[i];
        }
        u -= c.weights[i];
    }
    return c.values.back();
}

double draw(const NumberDistribution& d, std::uint64_t k, Stream s) {
    switch (d.kind) {
    case NumberDistribution::Kind::Choice:
        return draw(d.choice, k, s);
    case NumberDistribution::Kind::Uniform:
        return d.a + (d.b - d.a) * s.uniform();
    case NumberDistribution::Kind::Normal: {
        // Box-Muller; 1 - u keeps the log finite.
        const double u1 = 1.0 - s.uniform();
        const double u2 = s.uniform();
        const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        return std::clamp(d.a + d.b * z, d.lo, d.hi);
    }
    }
    return 0.0;
}

} // namespace

std::string DatasetSpec::at(std::string_view key, const std::string& message) const {
    const auto it = key_lines.find(key);
    return source + ":" + std::to_string(it != key_lines.end() ? it->second : 1) + ": " + message;
}

DatasetSpec parse_dataset_spec(std::string_view text, std::string_view source) {
    DatasetSpec spec;
    spec.source = std::string(source);
    // The shared reader: malformed JSON and keys given twice are refused with their line.
    const JsonDocument document = JsonDocument::parse(text, spec.source);
    const json& doc = document.root().json();
    if (!doc.is_object()) {
        throw_input(spec.source + ":1: a dataset spec is a JSON object");
    }
    for (const auto& [key, value] : doc.items()) {
        spec.key_lines.emplace(key, std::max<std::size_t>(1, document.line_of(key)));
    }
    const Reader r{spec};
    for (const auto& [key, _] : doc.items()) {
        if (!known_keys.contains(key)) {
            r.fail(key, "unknown key (known: count, seed, expression, t, yaw, pitch, roll, light, "
                        "look, size, identity, head, fdt, schema, version, description)");
        }
    }
    if (doc.contains("schema") && doc.at("schema") != "quadface.dataset") {
        r.fail("schema", "expected \"quadface.dataset\"");
    }
    if (doc.contains("version") && doc.at("version") != 1) {
        r.fail("version", "only version 1 is known");
    }
    if (!doc.contains("count")) {
        throw_input(spec.source + ":1: count: missing (the number of samples)");
    }
    spec.count = read_count(r, "count", doc.at("count"), 1);
    if (doc.contains("seed")) {
        spec.seed = read_count(r, "seed", doc.at("seed"), 0);
    }
    auto name = [&](std::string_view key) {
        return [&r, key](const json& x) { return read_name(r, key, x); };
    };
    if (doc.contains("head")) spec.head = read_name(r, "head", doc.at("head"));
    if (doc.contains("fdt")) spec.fdt = read_name(r, "fdt", doc.at("fdt"));
    if (doc.contains("expression")) {
        spec.expression = read_choice<std::string>(r, "expression", doc.at("expression"),
                                                   name("expression"));
    }
    if (doc.contains("t")) spec.t = read_number(r, "t", doc.at("t"), 0.0, 10.0);
    else spec.t.choice.values = {1.0};
    if (doc.contains("yaw")) spec.yaw = read_number(r, "yaw", doc.at("yaw"), -180.0, 180.0);
    if (doc.contains("pitch")) spec.pitch = read_number(r, "pitch", doc.at("pitch"), -89.0, 89.0);
    if (doc.contains("roll")) spec.roll = read_number(r, "roll", doc.at("roll"), -90.0, 90.0);
    if (doc.contains("light")) {
        spec.light = read_choice<std::string>(r, "light", doc.at("light"), name("light"));
    }
    if (doc.contains("look")) {
        spec.look = read_choice<std::string>(r, "look", doc.at("look"), name("look"));
    }
    if (doc.contains("size")) {
        spec.size = read_choice<std::pair<std::uint32_t, std::uint32_t>>(
            r, "size", doc.at("size"), [&](const json& x) {
                // 256 (square) or [width, height]
                auto side = [&](const json& n) {
                    const auto v = read_count(r, "size", n, 16);
                    if (v > 4096) r.fail("size", std::to_string(v) + " is over 4096 pixels");
                    return static_cast<std::uint32_t>(v);
                };
                if (x.is_array()) {
                    if (x.size() != 2) r.fail("size", "expected 256 or [width, height]");
                    return std::pair{side(x[0]), side(x[1])};
                }
                const auto s = side(x);
                return std::pair{s, s};
            });
    }
    if (doc.contains("identity")) {
        spec.identity = read_choice<int>(r, "identity", doc.at("identity"), [&](const json& x) {
            if (x.is_string()) { // issue 19: a random person within the basis' range
                if (x.get<std::string>() != "mix")
                    r.fail("identity", "expected an identity index or \"mix\", got \"" +
                                           x.get<std::string>() + "\"");
                return identity_mix;
            }
            return static_cast<int>(std::min<std::uint64_t>(read_count(r, "identity", x, 0),
                                                            1u << 30));
        });
    }
    spec.canonical = doc;
    spec.canonical.erase("description");
    return spec;
}

DatasetSpec read_dataset_spec(const std::string& path) {
    return parse_dataset_spec(read_text_file(path), path);
}

void check_dataset_names(const DatasetSpec& spec, const Expressions& expressions,
                         const IdentityBasis& basis, std::string_view head_name) {
    const std::size_t identity_count = basis.empty() ? 1 : basis.people.size();
    for (const auto& name : spec.expression.values) {
        try {
            expressions.require(expressions.resolve(name, 1.0).parts);
        } catch (const Error& e) {
            throw_usage(spec.at("expression", std::string("expression: ") + e.what()));
        }
    }
    for (const auto& light : spec.light.values) {
        if (!light_rig_from_name(light)) {
            throw_usage(spec.at("light", "light: '" + light + "' is not soft or three-point"));
        }
    }
    for (const auto& look : spec.look.values) {
        if (!look_from_name(look)) {
            throw_usage(spec.at("look", "look: '" + look + "' is not painted or grey"));
        }
    }
    for (int identity : spec.identity.values) {
        if (basis.empty() && identity != 0)
            throw_usage(spec.at(
                "identity", "identity: no identity " +
                                (identity == identity_mix ? std::string("mix")
                                                          : std::to_string(identity)) +
                                " (head '" + std::string(head_name) +
                                "' has no identity basis: one face, identity 0; 'quadface import "
                                "ict --identities' gives people)"));
        if (identity == identity_mix) continue;
        if (identity < 0 || static_cast<std::size_t>(identity) >= identity_count) {
            throw_usage(spec.at("identity", "identity: no identity " + std::to_string(identity) +
                                                " (the head has " +
                                                std::to_string(identity_count) +
                                                (identity_count == 1 ? ": only 0, its own face)"
                                                                     : ": 0 .. " +
                                                     std::to_string(identity_count - 1) + ")")));
        }
    }
}

DatasetSample draw_sample(const DatasetSpec& spec, std::uint64_t k) {
    // Each parameter has its own stream, so adding one to the spec format later leaves the
    // others' draws as they were.
    DatasetSample s;
    s.k = k;
    s.expression = draw(spec.expression, k, Stream(spec.seed, k, 1));
    s.t = draw(spec.t, k, Stream(spec.seed, k, 2));
    s.yaw = draw(spec.yaw, k, Stream(spec.seed, k, 3));
    s.pitch = draw(spec.pitch, k, Stream(spec.seed, k, 4));
    s.roll = draw(spec.roll, k, Stream(spec.seed, k, 5));
    s.light = draw(spec.light, k, Stream(spec.seed, k, 6));
    s.look = draw(spec.look, k, Stream(spec.seed, k, 7));
    const auto& size = draw(spec.size, k, Stream(spec.seed, k, 8));
    s.width = size.first;
    s.height = size.second;
    s.identity = draw(spec.identity, k, Stream(spec.seed, k, 9));
    s.identity_seed = Stream(spec.seed, k, 10).state;
    return s;
}

HeadInstance sample_instance(const DatasetSample& sample, const Expressions& expressions,
                             const IdentityBasis& basis) {
    HeadInstance head;
    if (!basis.empty()) // issue 19: the person
        head.identity = sample.identity == identity_mix
                            ? random_identity(basis, sample.identity_seed)
                            : identity_of(basis, sample.identity);
    head.fdt = expressions.blend(expressions.resolve(sample.expression, sample.t).parts);
    head.yaw_deg = sample.yaw;
    head.pitch_deg = sample.pitch;
    if (sample.roll != 0.0) {
        head.faps.set(50, sample.roll * 3.141592653589793 / 180.0 / 1e-5);
    }
    return head;
}

} // namespace quadface
