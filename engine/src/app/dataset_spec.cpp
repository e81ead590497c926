// Dataset specs (docs/formats.md "Dataset specs") and the per-sample draw.
#include "quadface/dataset.hpp"

#include "io/json_reader.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/identity.hpp"
#include "quadface/job_file.hpp"
#include "quadface/job_plan.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

namespace quadface {
namespace {

using nlohmann::json;

const std::set<std::string, std::less<>> known_keys{
    "schema", "version", "description", "count", "seed", "head", "fdt", "expression", "t",
    "yaw", "pitch", "roll", "light", "look", "size", "identity"};

// Field reads go through the shared JSON reader: every error is "file:line: path problem".

/// {"choice": [...], "weights": [...], "balanced": bool}, or a bare value / list (a choice).
/// `bare_pair`: a bare [a, b] of numbers is one value (a size), not a choice of two.
template <typename T, typename Item>
Choice<T> read_choice(const JsonField& f, Item&& item, bool bare_pair = false) {
    Choice<T> out;
    std::optional<JsonField> values;
    if (f.json().is_object()) {
        f.only_keys({"choice", "weights", "balanced"});
        values = f.at("choice");
        if (const auto balanced = f.find("balanced")) out.balanced = balanced->boolean();
        if (const auto weights = f.find("weights")) {
            double sum = 0.0;
            for (const JsonField& w : weights->elements()) {
                const double d = w.number();
                if (d < 0.0) w.fail("is negative: a weight is 0 or more");
                out.weights.push_back(d);
                sum += d;
            }
            if (!(sum > 0.0)) weights->fail("are all zero");
        }
    } else {
        values = f;
    }
    const json& v = values->json();
    const bool bare = bare_pair && !f.json().is_object() && v.is_array() && v.size() == 2 &&
                      v[0].is_number();
    if (v.is_array() && !bare) {
        for (const JsonField& x : values->elements()) out.values.push_back(item(x));
    } else {
        out.values.push_back(item(*values));
    }
    if (out.values.empty()) values->fail("is an empty choice");
    if (!out.weights.empty() && out.weights.size() != out.values.size()) {
        f.at("weights").fail("are " + std::to_string(out.weights.size()) + " weights for " +
                             std::to_string(out.values.size()) + " values");
    }
    return out;
}

std::string shortest(double d) { // 10, 0.5, -180
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", d);
    return text;
}

NumberDistribution read_number(const JsonField& f, double min, double max) {
    auto in_range = [&](const JsonField& x) {
        const double d = x.number();
        if (d < min || d > max) {
            x.fail("is " + shortest(d) + ", out of range [" + shortest(min) + ", " +
                   shortest(max) + "]");
        }
        return d;
    };
    NumberDistribution out;
    const json& v = f.json();
    if (v.is_object() && (v.contains("uniform") || v.contains("normal"))) {
        f.only_keys({"uniform", "normal", "range"});
        const bool uniform = v.contains("uniform");
        if (uniform && v.contains("normal")) f.fail("gives uniform and normal: give one");
        const JsonField pair_field = f.at(uniform ? "uniform" : "normal");
        const auto pair = pair_field.elements(2, 2);
        out.kind = uniform ? NumberDistribution::Kind::Uniform : NumberDistribution::Kind::Normal;
        if (uniform) {
            out.a = in_range(pair[0]);
            out.b = in_range(pair[1]);
            if (out.b < out.a) pair_field.fail("has its high below its low");
            out.lo = out.a, out.hi = out.b;
        } else {
            out.a = in_range(pair[0]);
            out.b = pair[1].number();
            if (out.b < 0.0) pair[1].fail("is negative: the sd is 0 or more");
            out.lo = min, out.hi = max;
        }
        if (const auto range_field = f.find("range")) {
            const auto range = range_field->elements(2, 2);
            out.lo = in_range(range[0]);
            out.hi = in_range(range[1]);
            if (out.hi < out.lo) range_field->fail("has its high below its low");
        }
        return out;
    }
    out.choice = read_choice<double>(f, in_range);
    return out;
}

std::string read_name(const JsonField& x) { return x.string(); }

std::uint64_t read_count(const JsonField& x, std::uint64_t min) {
    const json& v = x.json();
    if (!v.is_number_integer()) x.fail(v.is_number() ? "must be a whole number, not a fraction"
                                                     : "must be a whole number");
    if (v.is_number_unsigned()) {
        const auto n = v.get<std::uint64_t>();
        if (n < min) x.fail("is " + std::to_string(n) + ", must be at least " + std::to_string(min));
        return n;
    }
    const auto n = v.get<std::int64_t>();
    if (n < static_cast<std::int64_t>(min)) {
        x.fail("is " + std::to_string(n) + (n < 0 ? ": negative" : "") +
               (min > 0 ? std::string(", must be at least ") + std::to_string(min) : std::string()));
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
    const JsonField root = document.root();
    if (!root.json().is_object()) root.fail("must be an object (a dataset spec)");
    for (const auto& [key, field] : root.members()) {
        spec.key_lines.emplace(key, std::max<std::size_t>(1, document.line_of(key)));
        if (!known_keys.contains(key)) {
            field.fail("is an unknown key (known: count, seed, expression, t, yaw, pitch, roll, "
                       "light, look, size, identity, head, fdt, schema, version, description)");
        }
    }
    if (const auto schema = root.find("schema")) schema->expect_string("quadface.dataset");
    if (const auto version = root.find("version")) version->integer_in(1, 1);
    spec.count = read_count(root.at("count"), 1);
    if (const auto seed = root.find("seed")) spec.seed = read_count(*seed, 0);
    if (const auto head = root.find("head")) spec.head = read_name(*head);
    if (const auto fdt = root.find("fdt")) spec.fdt = read_name(*fdt);
    if (const auto e = root.find("expression")) spec.expression = read_choice<std::string>(*e, read_name);
    if (const auto t = root.find("t")) spec.t = read_number(*t, 0.0, 10.0);
    else spec.t.choice.values = {1.0};
    if (const auto yaw = root.find("yaw")) spec.yaw = read_number(*yaw, -180.0, 180.0);
    if (const auto pitch = root.find("pitch")) spec.pitch = read_number(*pitch, -89.0, 89.0);
    if (const auto roll = root.find("roll")) spec.roll = read_number(*roll, -90.0, 90.0);
    if (const auto light = root.find("light")) spec.light = read_choice<std::string>(*light, read_name);
    if (const auto look = root.find("look")) spec.look = read_choice<std::string>(*look, read_name);
    if (const auto size = root.find("size")) {
        spec.size = read_choice<std::pair<std::uint32_t, std::uint32_t>>(
            *size,
            [](const JsonField& x) {
                // 256 (square) or [width, height]
                auto side = [](const JsonField& n) {
                    const auto v = read_count(n, 16);
                    if (v > 4096) n.fail("is " + std::to_string(v) + ": over 4096 pixels");
                    return static_cast<std::uint32_t>(v);
                };
                if (x.json().is_array()) {
                    const auto wh = x.elements(2, 2);
                    return std::pair{side(wh[0]), side(wh[1])};
                }
                const auto s = side(x);
                return std::pair{s, s};
            },
            true);
    }
    if (const auto identity = root.find("identity")) {
        spec.identity = read_choice<int>(*identity, [](const JsonField& x) {
            if (x.json().is_string()) { // issue 19: a random person within the basis' range
                if (x.json().get<std::string>() != "mix")
                    x.fail("must be an identity index or \"mix\"");
                return identity_mix;
            }
            return static_cast<int>(std::min<std::uint64_t>(read_count(x, 0), 1u << 30));
        });
    }
    spec.canonical = root.json();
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
