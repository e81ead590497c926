#include "quadface/error.hpp"
#include "quadface/fdt.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace quadface;

namespace {

Fdt random_fdt(unsigned seed, const std::string& name) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-0.3, 0.3);
    Fdt fdt;
    fdt.expression = name;
    for (auto& map : fdt.regions) {
        for (std::size_t c = 0; c < 12; ++c) {
            map.coefficient(c) += d(rng);
        }
    }
    return fdt;
}

} // namespace

TEST(QuadraticMap, IdentityLeavesPointsUnchanged) {
    const QuadraticMap id = QuadraticMap::identity();
    const glm::dvec2 p{0.37, -1.25};
    EXPECT_EQ(id.apply(p), p);
}

TEST(QuadraticMap, EvaluatesEveryMonomialWithItsCoefficient) {
    QuadraticMap m;
    m.a = {1, 2, 3, 4, 5, 6};
    m.b = {-1, -2, -3, -4, -5, -6};
    const glm::dvec2 p{2.0, 3.0};
    // x' = 1*4 + 2*6 + 3*9 + 4*2 + 5*3 + 6 = 72
    EXPECT_DOUBLE_EQ(m.apply(p).x, 72.0);
    EXPECT_DOUBLE_EQ(m.apply(p).y, -72.0);
}

TEST(QuadraticMap, SpanApplyMatchesPointwise) {
    const Fdt fdt = random_fdt(1, "x");
    std::vector<glm::dvec2> in{{0, 0}, {1, 2}, {-0.5, 0.25}};
    std::vector<glm::dvec2> out(in.size());
    apply_map(fdt.regions[3], in, out);
    for (std::size_t i = 0; i < in.size(); ++i) {
        EXPECT_EQ(out[i], fdt.regions[3].apply(in[i]));
    }
}

TEST(Regions, NamesRoundTripAndMirror) {
    for (std::size_t i = 0; i < region_count; ++i) {
        const Region r = region_at(i);
        EXPECT_EQ(region_from_name(region_name(r)), r);
        EXPECT_EQ(mirror_region(mirror_region(r)), r);
    }
    EXPECT_EQ(mirror_region(Region::CheekLeft), Region::CheekRight);
    EXPECT_EQ(mirror_region(Region::UpperLip), Region::UpperLip);
    EXPECT_FALSE(region_from_name("ear_left").has_value());
}

TEST(Interpolate, ZeroIsExactlyNeutralAndOneIsExactlyTheExpression) {
    const Fdt smile = random_fdt(7, "smile");
    const Fdt at0 = interpolate(smile, 0.0);
    const Fdt at1 = interpolate(smile, 1.0);
    for (std::size_t r = 0; r < region_count; ++r) {
        EXPECT_EQ(at0.regions[r], QuadraticMap::identity());
        EXPECT_EQ(at1.regions[r], smile.regions[r]);
    }
}

TEST(Interpolate, IsLinearAndExtrapolatesPastOne) {
    const Fdt e = random_fdt(3, "e");
    const Fdt half = interpolate(e, 0.5);
    const Fdt over = interpolate(e, 1.5);
    const Fdt n = Fdt::neutral();
    for (std::size_t r = 0; r < region_count; ++r) {
        for (std::size_t c = 0; c < 12; ++c) {
            const double nc = n.regions[r].coefficient(c), ec = e.regions[r].coefficient(c);
            EXPECT_NEAR(half.regions[r].coefficient(c), 0.5 * (nc + ec), 1e-15);
            EXPECT_NEAR(over.regions[r].coefficient(c), nc + 1.5 * (ec - nc), 1e-14);
        }
    }
}

TEST(Interpolate, RejectsNegativeAndNonFiniteT) {
    const Fdt e = random_fdt(3, "e");
    EXPECT_THROW(interpolate(e, -0.1), Error);
    EXPECT_THROW(interpolate(e, std::numeric_limits<double>::quiet_NaN()), Error);
    EXPECT_THROW(interpolate(e, std::numeric_limits<double>::infinity()), Error);
}

TEST(Blend, OneExpressionBlendEqualsIntensityForm) {
    const Fdt e = random_fdt(11, "fear");
    for (double t : {0.0, 0.3, 1.0, 1.7}) {
        const WeightedFdt part{&e, t};
        const Fdt blended = blend(std::span<const WeightedFdt>(&part, 1));
        const Fdt interpolated = interpolate(e, t);
        for (std::size_t r = 0; r < region_count; ++r) {
            EXPECT_EQ(blended.regions[r], interpolated.regions[r]) << "t=" << t;
        }
    }
}

TEST(Blend, AddsDisplacementFields) {
    const Fdt fear = random_fdt(5, "fear");
    const Fdt surprise = random_fdt(6, "surprise");
    const std::vector<WeightedFdt> parts{{&fear, 0.6}, {&surprise, 0.8}};
    const Fdt awe = blend(parts);
    EXPECT_EQ(awe.expression, "fear+surprise");
    const glm::dvec2 p{0.2, -0.4};
    for (std::size_t r = 0; r < region_count; ++r) {
        const glm::dvec2 expected = p + 0.6 * (fear.regions[r].apply(p) - p) +
                                    0.8 * (surprise.regions[r].apply(p) - p);
        const glm::dvec2 got = awe.regions[r].apply(p);
        EXPECT_NEAR(got.x, expected.x, 1e-12);
        EXPECT_NEAR(got.y, expected.y, 1e-12);
    }
}

TEST(FdtJson, RoundTripIsLossless) {
    Fdt e = random_fdt(9, "disgust");
    e.provenance["method"] = "test";
    const Fdt back = fdt_from_json(fdt_to_json(e), "mem.json");
    EXPECT_EQ(back.expression, e.expression);
    EXPECT_EQ(back.provenance, e.provenance);
    for (std::size_t r = 0; r < region_count; ++r) {
        EXPECT_EQ(back.regions[r], e.regions[r]);
    }
}

namespace {

std::string error_of(const std::string& text) {
    try {
        fdt_from_json(text, "bad.json");
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        return e.what();
    }
    return "";
}

std::string valid_json() { return fdt_to_json(random_fdt(2, "smile")); }

} // namespace

TEST(FdtJson, ErrorsNameTheFileAndTheField) {
    using nlohmann::json;
    const json valid = json::parse(valid_json());
    auto with = [&](auto edit) {
        json doc = valid;
        edit(doc);
        return error_of(doc.dump());
    };
    EXPECT_NE(error_of("{\n\"schema\": ").find("bad.json:2: malformed JSON"), std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"]["jaw"] = d["regions"]["chin"]; })
                  .find("bad.json:1: regions.jaw is an unknown region"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"].erase("chin"); }).find("regions.chin is missing"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"]["nose"].erase("b3"); })
                  .find("regions.nose.b3 is missing"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"]["nose"]["a1"] = "NaN"; })
                  .find("regions.nose.a1 must be a number"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"]["nose"]["a1"] = nullptr; })
                  .find("regions.nose.a1 must be a number"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["regions"]["nose"]["b7"] = 0; }).find("regions.nose.b7 is an unknown coefficient"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["version"] = 9; }).find("version 9 is not supported"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["expression"] = 3; }).find("expression must be a non-empty string"),
              std::string::npos);
    EXPECT_NE(with([](json& d) { d["colour"] = 3; }).find("bad.json:1: colour is an unknown key"),
              std::string::npos);
    // 1e999 overflows to inf in the parser: rejected, not silently accepted.
    std::string huge = valid.dump();
    huge.replace(huge.find("\"a1\":") + 5, 1, "1e999,\"zz\":0");
    EXPECT_FALSE(error_of(huge).empty());
}
