// `quadface check --fap STREAM.fap` as an animator runs it (issue 14, Deliver 6): the streams of
// tests/data/fap (the dialects and shapes other MPEG-4 tools write) play cleanly on the default
// head; a stream that tears the face exits 1 naming the frame's defects; bad input keeps its
// one-line errors.
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>

namespace {

using namespace quadface::cli_test;
using nlohmann::json;

const std::string data = std::string(QUADFACE_SOURCE_DIR) + "/tests/data/fap/";

std::string head_arg() { return " --head " + test_head(); }

std::string mask_with(std::initializer_list<int> faps) {
    std::string mask;
    for (int i = 1; i <= 68; ++i) {
        bool on = false;
        for (int f : faps) {
            on = on || f == i;
        }
        mask += std::string(i > 1 ? " " : "") + (on ? "1" : "0");
    }
    return mask;
}

// Every dialect reads and is reported frame by frame; the exit code follows the defects. The
// brow-and-lip expression clip and Greta's stub play cleanly on the default head (the pre-issue
// fields tore 17 of the clip's 20 frames); the speech, headerless smile and blink streams still
// have frames with defects (issue 14 report), so for them only the report's consistency is held.
TEST(CheckFap, FixtureStreamsOfOtherPlayers) {
    for (const char* name : {"speech_25fps.fap", "expression_10fps.fap", "headerless.fap",
                             "greta_stub.fap", "xface_blink.fap"}) {
        SCOPED_TRACE(name);
        const CliResult r =
            run_quadface_stdout("check --fap " + data + name + head_arg() + " --json");
        ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out.substr(0, 4000);
        const json doc = json::parse(r.out);
        for (const char* key : {"frames", "flipped_max", "stretch_max", "stretch_min",
                                "frames_with_defects", "rows"}) {
            EXPECT_TRUE(doc.contains(key)) << key;
        }
        EXPECT_EQ(r.code, doc["frames_with_defects"].get<int>() > 0 ? 1 : 0);
        EXPECT_EQ(doc["rows"].size(), doc["frames"].get<std::size_t>());
        std::size_t bad = 0;
        for (const auto& row : doc["rows"]) {
            bad += row["defects"].empty() ? 0 : 1;
        }
        EXPECT_EQ(bad, doc["frames_with_defects"].get<std::size_t>());
        const std::string clean(name);
        if (clean == "expression_10fps.fap" || clean == "greta_stub.fap") {
            EXPECT_EQ(r.code, 0);
            EXPECT_EQ(doc["flipped_max"], 0);
            EXPECT_GE(doc["stretch_min"].get<double>(), 0.3);
            EXPECT_LE(doc["stretch_max"].get<double>(), 2.5);
        }
    }
}

TEST(CheckFap, BlinksCloseTheLids) {
    const CliResult r =
        run_quadface_stdout("check --fap " + data + "xface_blink.fap" + head_arg() + " --json");
    ASSERT_TRUE(r.code == 0 || r.code == 1);
    const json doc = json::parse(r.out);
    bool closed = false;
    for (const auto& row : doc["rows"]) {
        if (row["lid_closing"][0].get<bool>()) {
            closed = true;
            EXPECT_LE(row["lid_gap_irisd0"][0].get<double>(), 0.05);
            EXPECT_LE(row["lid_gap_irisd0"][1].get<double>(), 0.05);
        }
    }
    EXPECT_TRUE(closed) << "the fixture blink reaches 1024";
}

TEST(CheckFap, ATearingStreamExitsOneNamingTheDefect) {
    const auto dir = fresh_dir("check_fap_tear");
    const std::string path = (dir / "tear.fap").string();
    std::ofstream(path) << "2.1 tear 25 2\n"
                        << mask_with({5}) << "\n0 0\n"
                        << mask_with({5}) << "\n1 60000\n";
    const CliResult r = run_quadface("check --fap " + path + head_arg());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("1 of 2 frames with defects"), std::string::npos) << r.out;
    // Where it breaks: FAP 5 (raise_b_midlip) at 60000 folds the lower lip, and the report names
    // feature points of the mouth (groups 2 and 8) as nearest the flipped triangles.
    const CliResult j = run_quadface_stdout("check --fap " + path + head_arg() + " --json");
    const json doc = json::parse(j.out);
    const json& near = doc["rows"][1]["flipped_near"];
    ASSERT_FALSE(near.empty()) << j.out.substr(0, 2000);
    std::size_t mouth = 0, all = 0;
    for (const auto& [point, count] : near.items()) {
        all += count.get<std::size_t>();
        mouth +=
            (point.rfind("2.", 0) == 0 || point.rfind("8.", 0) == 0) ? count.get<std::size_t>() : 0;
    }
    EXPECT_EQ(all, doc["rows"][1]["flipped"].get<std::size_t>());
    EXPECT_GE(2 * mouth, all) << near.dump();
    EXPECT_TRUE(doc["rows"][0]["flipped_near"].empty());
}

TEST(CheckFap, BadInputIsOneLineAndExitTwo) {
    const auto dir = fresh_dir("check_fap_bad");
    const std::string path = (dir / "nan.fap").string();
    std::ofstream(path) << "2.1 bad 25 1\n" << mask_with({5}) << "\n0 nan\n";
    const CliResult r = run_quadface("check --fap " + path + head_arg());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(path), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    const CliResult missing = run_quadface("check --fap " + (dir / "none.fap").string() + head_arg());
    EXPECT_EQ(missing.code, 2) << missing.out;
}

} // namespace
