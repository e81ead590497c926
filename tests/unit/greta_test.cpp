#include "quadface/error.hpp"
#include "quadface/greta.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace quadface;

namespace {

const std::string data = std::string(QUADFACE_SOURCE_DIR) + "/scenes/expressions/";

GretaLibrary library() {
    return load_greta_library(data + "greta-aulibrary.json", data + "greta-facelibrary.json");
}

} // namespace

TEST(Greta, JoyMatchesTheVectorDerivedInTheReference) {
    // shared/reference/expressions.md §2.2, "joy": derived there by hand from the same rule.
    const FapFrame joy = greta_expression_faps(library(), "smile");
    const std::map<int, double> expected{
        {4, -74},  {5, 104}, {6, 80},   {7, 101},  {8, -50},  {9, -46},  {10, 130}, {11, 138},
        {12, 156}, {13, 130}, {21, 100}, {22, 100}, {39, -50}, {40, -50}, {41, 400}, {42, 400},
        {51, 33},  {52, 89}, {53, 150}, {54, 150}, {57, 176}, {58, 189}, {59, 300}, {60, 300}};
    for (int fap = 1; fap <= static_cast<int>(fap_count); ++fap) {
        auto it = expected.find(fap);
        EXPECT_EQ(joy.has(fap), it != expected.end()) << "FAP " << fap;
        if (it != expected.end()) {
            EXPECT_DOUBLE_EQ(joy.get(fap), it->second) << "FAP " << fap;
        }
    }
}

TEST(Greta, AngerScalesByIntensityAndSumsOppositeSigns) {
    // AU4 at 0.8 gives F31 -156; AU7 at 0.3 gives F19 +39 and AU5 at 0.3 gives F19 -135: -96.
    const FapFrame anger = greta_expression_faps(library(), "anger");
    EXPECT_DOUBLE_EQ(anger.get(31), -156.0);
    EXPECT_DOUBLE_EQ(anger.get(19), -96.0);
    EXPECT_DOUBLE_EQ(anger.get(21), 195.0);
}

TEST(Greta, ReportsActionUnitsItDoesNotDefine) {
    std::vector<int> undefined;
    greta_expression_faps(library(), "disgust", &undefined);
    EXPECT_EQ(undefined, std::vector<int>{9});
}

TEST(Greta, UnknownExpressionAndBadFilesAreClearErrors) {
    EXPECT_THROW(greta_expression_faps(library(), "contempt"), Error);
    const auto dir = std::filesystem::temp_directory_path() /
                     ("quadface_greta_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto bad = (dir / "au.json").string();
    std::ofstream(bad) << R"({"schema":"quadface.greta-aulibrary","version":1,
        "action_units":{"12":{"faps":{"99":3}}}})";
    try {
        load_greta_library(bad, data + "greta-facelibrary.json");
        FAIL() << "accepted FAP 99";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("au.json:2: action_units.12.faps.99 is not a number in [1, 68]"),
                  std::string::npos)
            << e.what();
    }
    std::filesystem::remove_all(dir);
}

TEST(Greta, AddedAu9WrinklesTheNoseAndNeverReplacesGretasOwnAus) {
    GretaLibrary greta = library();
    add_action_units(greta, data + "au-faps-added.json");
    std::vector<int> undefined;
    const FapFrame disgust = combine_action_units(greta, {{9, 1.0}}, &undefined);
    EXPECT_TRUE(undefined.empty());
    // Fig. 3's AU9 rules: the nose tip and the upper lip go up, the nostrils out.
    EXPECT_GT(disgust.get(63), 0.0);
    EXPECT_LT(disgust.get(4), 0.0);
    EXPECT_GT(disgust.get(61), 0.0);
    EXPECT_GT(disgust.get(62), 0.0);
    // Adding the same file again would redefine AU9: refused, naming the AU.
    try {
        add_action_units(greta, data + "au-faps-added.json");
        FAIL() << "AU9 added twice";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("au-faps-added.json:6: action_units.9 is already defined (AU9)"),
                  std::string::npos)
            << e.what();
    }
}
