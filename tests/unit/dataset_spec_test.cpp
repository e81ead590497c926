// Dataset specs (issue 19): parse errors name file:line, draws are deterministic per (seed, k)
// and independent of which other samples are drawn, balanced choices are exactly balanced.
#include "quadface/dataset.hpp"
#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <map>

namespace qf = quadface;

namespace {

std::string error_of(const std::string& text) {
    try {
        (void)qf::parse_dataset_spec(text, "spec.json");
    } catch (const qf::Error& e) {
        return e.what();
    }
    return "";
}

const char* full_spec = R"({
  "schema": "quadface.dataset",
  "version": 1,
  "count": 700,
  "seed": 5,
  "expression": {"choice": ["neutral", "smile", "sad", "fear", "surprise", "anger", "disgust"],
                 "balanced": true},
  "t": {"uniform": [0.2, 1.2]},
  "yaw": {"normal": [0, 20], "range": [-60, 60]},
  "pitch": [-10, 0, 10],
  "roll": 0,
  "light": {"choice": ["soft", "three-point"], "weights": [3, 1]},
  "size": {"choice": [128, [256, 192]]}
})";

} // namespace

TEST(DatasetSpec, ReadsEveryDistribution) {
    const qf::DatasetSpec spec = qf::parse_dataset_spec(full_spec, "spec.json");
    EXPECT_EQ(spec.count, 700u);
    EXPECT_EQ(spec.seed, 5u);
    EXPECT_TRUE(spec.expression.balanced);
    EXPECT_EQ(spec.expression.values.size(), 7u);
    EXPECT_EQ(spec.t.kind, qf::NumberDistribution::Kind::Uniform);
    EXPECT_EQ(spec.yaw.kind, qf::NumberDistribution::Kind::Normal);
    EXPECT_EQ(spec.yaw.hi, 60.0);
    ASSERT_EQ(spec.size.values.size(), 2u);
    EXPECT_EQ(spec.size.values[0], (std::pair<std::uint32_t, std::uint32_t>{128, 128}));
    EXPECT_EQ(spec.size.values[1], (std::pair<std::uint32_t, std::uint32_t>{256, 192}));
}

TEST(DatasetSpec, ErrorsNameFileAndLine) {
    EXPECT_EQ(error_of("{\n\"count\": 10,\n\"colour\": 1\n}"),
              "spec.json:3: colour is an unknown key (known: count, seed, expression, t, yaw, pitch, "
              "roll, light, look, size, identity, head, fdt, schema, version, description)");
    EXPECT_NE(error_of("{\n\"count\": -4\n}").find("spec.json:2: count is -4: negative, must be at least 1"),
              std::string::npos);
    EXPECT_NE(error_of("{\n\"count\": 0\n}").find("spec.json:2: count is 0, must be at least 1"), std::string::npos);
    EXPECT_NE(error_of("{\"seed\": 1}").find("spec.json:1: count is missing"), std::string::npos);
    EXPECT_NE(error_of("{\n\"count\": 3,\n\n\"t\": {\"uniform\": [1, 0.5]}\n}")
                  .find("spec.json:4: t.uniform has its high below its low"),
              std::string::npos);
    EXPECT_NE(error_of("{\"count\": 3, \"t\": -1}").find("spec.json:1: t is -1, out of range [0, 10]"),
              std::string::npos);
    EXPECT_NE(error_of("{\"count\": 3, \"size\": 8}").find("spec.json:1: size is 8, must be at least 16"),
              std::string::npos);
    EXPECT_NE(error_of("{\"count\": 3, \"expression\": {\"choice\": []}}").find("empty"),
              std::string::npos);
    EXPECT_NE(error_of("{\"count\": 3, \"expression\": {\"choice\": [\"a\", \"b\"], "
                       "\"weights\": [1]}}")
                  .find("1 weights for 2 values"),
              std::string::npos);
    EXPECT_NE(error_of("{\"count\": 3,").find("spec.json:1"), std::string::npos);
    // Paths name the element (the shared reader's form): the third identity is the bad one.
    EXPECT_NE(error_of("{\"count\": 3,\n\"identity\": {\"choice\": [1, 2,\n \"every\"]}}")
                  .find("spec.json:2: identity.choice[2] must be an identity index or \"mix\""),
              std::string::npos);
}

TEST(DatasetSpec, DrawsAreDeterministicPerSample) {
    const qf::DatasetSpec spec = qf::parse_dataset_spec(full_spec, "spec.json");
    // Drawing k alone, or after others, gives the same sample: shards draw only their own k.
    const qf::DatasetSample alone = qf::draw_sample(spec, 123);
    for (std::uint64_t k = 0; k < 123; ++k) (void)qf::draw_sample(spec, k);
    const qf::DatasetSample again = qf::draw_sample(spec, 123);
    EXPECT_EQ(alone.expression, again.expression);
    EXPECT_EQ(alone.t, again.t);
    EXPECT_EQ(alone.yaw, again.yaw);
    EXPECT_EQ(alone.light, again.light);
    std::map<std::string, int> expressions;
    std::map<std::string, int> lights;
    double t_min = 10, t_max = -1, yaw_min = 1e9, yaw_max = -1e9;
    for (std::uint64_t k = 0; k < spec.count; ++k) {
        const auto s = qf::draw_sample(spec, k);
        ++expressions[s.expression];
        ++lights[s.light];
        t_min = std::min(t_min, s.t), t_max = std::max(t_max, s.t);
        yaw_min = std::min(yaw_min, s.yaw), yaw_max = std::max(yaw_max, s.yaw);
        EXPECT_TRUE(s.pitch == -10 || s.pitch == 0 || s.pitch == 10);
        EXPECT_TRUE(s.width == 128 || (s.width == 256 && s.height == 192));
    }
    for (const auto& [name, n] : expressions) EXPECT_EQ(n, 100) << name; // balanced
    EXPECT_NEAR(lights["soft"] / 700.0, 0.75, 0.06);
    EXPECT_GE(t_min, 0.2);
    EXPECT_LT(t_max, 1.2);
    EXPECT_LT(t_min, 0.25);
    EXPECT_GT(t_max, 1.15);
    EXPECT_GE(yaw_min, -60.0);
    EXPECT_LE(yaw_max, 60.0);
    EXPECT_LT(yaw_min, -30.0);
    // Another seed gives another dataset.
    qf::DatasetSpec other = spec;
    other.seed = 6;
    int same = 0;
    for (std::uint64_t k = 0; k < 50; ++k) {
        same += qf::draw_sample(other, k).t == qf::draw_sample(spec, k).t ? 1 : 0;
    }
    EXPECT_EQ(same, 0);
}

TEST(DatasetSpec, SampleNamesArePaddedForTheCount) {
    EXPECT_EQ(qf::sample_digits(10), 6u);
    EXPECT_EQ(qf::sample_digits(1'000'000), 6u);
    EXPECT_EQ(qf::sample_digits(1'000'001), 7u);
    EXPECT_EQ(qf::sample_name(42, 6), "000042");
}
