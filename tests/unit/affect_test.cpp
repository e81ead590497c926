#include "quadface/affect.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

using namespace quadface;
using nlohmann::json;

namespace {

const std::string affect_dir = std::string(QUADFACE_SOURCE_DIR) + "/scenes/affect/";

std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "accepted; expected an error containing '" << needle << "'";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("test.json", 0), 0u) << what;
        EXPECT_NE(what.find(needle), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

} // namespace

TEST(Whissell, ShippedTableHasThePapersAngerWordsConfirmed) {
    const WhissellTable table = read_whissell_file(affect_dir + "whissell.json");
    const WhissellWord& angry = table.at("angry");
    EXPECT_EQ(angry.expression, "anger");
    EXPECT_EQ(angry.activation, 4.2);
    EXPECT_EQ(angry.evaluation, 2.7);
    EXPECT_TRUE(angry.archetype);
    EXPECT_TRUE(angry.confirmed);
    EXPECT_EQ(table.at("hostile").evaluation, 1.7);
    EXPECT_EQ(table.at("Furious").activation, 5.6); // lookups ignore case
    // Every family has its archetype; the ASAP-derived ones are marked unconfirmed.
    for (std::string_view expression : affect_expressions) {
        const WhissellWord& a = table.archetype(expression);
        EXPECT_EQ(table.intensity(a.word), 1.0) << expression;
        if (expression != "anger") {
            EXPECT_FALSE(a.confirmed) << a.word;
            EXPECT_FALSE(a.evaluation.has_value()) << a.word;
        }
    }
    EXPECT_EQ(table.archetype("surprise").activation, 6.5);
}

TEST(Whissell, IntensityIsTheActivationRatioOfThePaper) {
    const WhissellTable table = read_whissell_file(affect_dir + "whissell.json");
    EXPECT_DOUBLE_EQ(table.intensity("hostile"), 4.0 / 4.2);
    EXPECT_DOUBLE_EQ(table.intensity("furious"), 5.6 / 4.2);
    EXPECT_DOUBLE_EQ(table.intensity("angry"), 1.0);
    // Furious exaggerates (t > 1), hostile is a milder anger (t < 1).
    EXPECT_GT(table.intensity("furious"), 1.0);
    EXPECT_LT(table.intensity("hostile"), 1.0);
    try {
        table.intensity("serene");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_NE(std::string(e.what()).find("serene"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("hostile"), std::string::npos);
    }
}

TEST(Whissell, MalformedFilesNameTheFileAndTheField) {
    const json good = json::parse(read(affect_dir + "whissell.json"));
    auto with = [&](const std::function<void(json&)>& edit) {
        json doc = good;
        edit(doc);
        return doc.dump();
    };
    auto parse = [](const std::string& text) {
        return [text] { whissell_from_json(text, "test.json"); };
    };
    expect_input_error(parse("{"), "malformed JSON");
    expect_input_error(parse(with([](json& d) { d["schema"] = "x"; })), "schema");
    expect_input_error(parse(with([](json& d) { d["version"] = 2; })), "version");
    expect_input_error(parse(with([](json& d) { d["extra"] = 1; })), "extra");
    expect_input_error(parse(with([](json& d) { d["words"][1]["activation"] = 9.0; })),
                       "words[1].activation");
    expect_input_error(parse(with([](json& d) { d["words"][1]["activation"] = "4"; })),
                       "words[1].activation");
    expect_input_error(parse(with([](json& d) { d["words"][1].erase("activation"); })),
                       "words[1].activation is missing");
    expect_input_error(parse(with([](json& d) { d["words"][2]["evaluation"] = 0.5; })),
                       "words[2].evaluation");
    expect_input_error(parse(with([](json& d) { d["words"][0]["expression"] = "joy"; })),
                       "words[0].expression");
    expect_input_error(parse(with([](json& d) { d["words"][0]["source"] = "wiki"; })),
                       "words[0].source");
    expect_input_error(parse(with([](json& d) { d["words"][0]["confirmed"] = "yes"; })),
                       "words[0].confirmed");
    expect_input_error(parse(with([](json& d) { d["words"][0]["colour"] = "red"; })),
                       "words[0].colour");
    expect_input_error(parse(with([](json& d) { d["words"][1]["word"] = "angry"; })),
                       "appears twice");
    expect_input_error(parse(with([](json& d) { d["words"][1]["archetype"] = true; })),
                       "archetype");
    expect_input_error(parse(with([](json& d) { d["words"][0]["word"] = "Angry"; })),
                       "lower-case");
    expect_input_error([] { read_whissell_file("test.json.missing"); }, "test.json.missing");
}

TEST(Plutchik, AweIsFearPlusSurpriseAtHalfWeightsEach) {
    const PlutchikTable table = read_plutchik_file(affect_dir + "plutchik.json");
    EXPECT_EQ(table.dyads().size(), 24u);
    EXPECT_EQ(table.resolve("awe"), (std::vector<BlendPart>{{"fear", 0.5}, {"surprise", 0.5}}));
    EXPECT_EQ(table.resolve("alarm", 1.6),
              (std::vector<BlendPart>{{"fear", 0.8}, {"surprise", 0.8}}));
    EXPECT_EQ(table.resolve("remorse"), (std::vector<BlendPart>{{"sad", 0.5}, {"disgust", 0.5}}));
    EXPECT_EQ(table.resolve("Contempt"),
              (std::vector<BlendPart>{{"disgust", 0.5}, {"anger", 0.5}}));
    EXPECT_EQ(table.resolve("pride"), (std::vector<BlendPart>{{"anger", 0.5}, {"smile", 0.5}}));
    // The 13 dyads of expressions.md §5 that the six expressions can show.
    EXPECT_EQ(table.resolvable().size(), 13u);
}

TEST(Plutchik, ResolvedWeightsDriveTheFdtBlend) {
    const PlutchikTable table = read_plutchik_file(affect_dir + "plutchik.json");
    FdtLibrary library;
    Fdt fear = Fdt::neutral(), surprise = Fdt::neutral();
    fear.expression = "fear";
    surprise.expression = "surprise";
    fear.map(Region::BrowLeft).b[5] = 0.02;
    surprise.map(Region::BrowLeft).b[5] = 0.06;
    library.add(fear);
    library.add(surprise);
    std::vector<WeightedFdt> parts;
    for (const BlendPart& p : table.resolve("awe")) {
        parts.push_back({&library.at(p.expression), p.weight});
    }
    // Half of each: the brow rises by the mean of the two expressions' rises.
    EXPECT_NEAR(blend(parts).map(Region::BrowLeft).b[5], 0.04, 1e-15);
}

TEST(Plutchik, UnknownOrInexpressibleDyadsAreUsageErrors) {
    const PlutchikTable table = read_plutchik_file(affect_dir + "plutchik.json");
    for (const auto& [name, needle] :
         std::vector<std::pair<std::string, std::string>>{{"love", "trust"},
                                                          {"optimism", "anticipation"},
                                                          {"bliss", "unknown Plutchik dyad"}}) {
        try {
            table.resolve(name);
            ADD_FAILURE() << name;
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Usage);
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(table.resolve("awe", -1.0), Error);
    EXPECT_FALSE(table.expression_of("trust").has_value());
    EXPECT_EQ(table.expression_of("joy"), "smile");
}

TEST(Plutchik, MalformedFilesNameTheFileAndTheField) {
    const json good = json::parse(read(affect_dir + "plutchik.json"));
    auto with = [&](const std::function<void(json&)>& edit) {
        json doc = good;
        edit(doc);
        const std::string text = doc.dump();
        return [text] { plutchik_from_json(text, "test.json"); };
    };
    expect_input_error(with([](json& d) { d["emotions"].erase("trust"); }), "emotions.trust");
    expect_input_error(with([](json& d) { d["emotions"]["joy"] = "happy"; }), "emotions.joy");
    expect_input_error(with([](json& d) { d["emotions"]["hope"] = nullptr; }), "emotions.hope");
    expect_input_error(with([](json& d) { d["dyads"][2]["emotions"] = {"fear"}; }),
                       "dyads[2].emotions");
    expect_input_error(with([](json& d) { d["dyads"][2]["emotions"] = {"fear", "anger"}; }),
                       "opposites");
    expect_input_error(with([](json& d) { d["dyads"][2]["emotions"] = {"fear", "awe"}; }),
                       "dyads[2].emotions");
    expect_input_error(with([](json& d) { d["dyads"][2]["kind"] = "quaternary"; }),
                       "dyads[2].kind");
    expect_input_error(with([](json& d) { d["dyads"][3]["name"] = "awe"; }), "used twice");
    expect_input_error(with([](json& d) { d["dyads"][3]["source"] = "nowhere"; }),
                       "dyads[3].source");
    expect_input_error(with([](json& d) { d["dyads"][3]["weight"] = 1; }), "dyads[3].weight");
}
