// quadface info / import as a user runs them.
#include "cli_support.hpp"

#include "quadface/image_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using quadface::cli_test::CliResult;

CliResult run(const std::string& args) { return quadface::cli_test::run_quadface(args); }

const fs::path default_head = fs::path(QUADFACE_BINARY).parent_path() / "heads" / "makehuman";

TEST(HeadCli, InfoPrintsCountsFapusAndCoverage) {
    const CliResult r = run("info " + default_head.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("vertices"), std::string::npos);
    EXPECT_NE(r.out.find("MW0"), std::string::npos);
    EXPECT_NE(r.out.find("required 77/77"), std::string::npos) << r.out;

    const CliResult j = run("info " + default_head.string() + " --json");
    ASSERT_EQ(j.code, 0) << j.out;
    const auto doc = nlohmann::json::parse(j.out);
    EXPECT_GT(doc["vertices"].get<int>(), 4500);
    EXPECT_GT(doc["fapu"]["MW0"].get<double>(), doc["fapu"]["MNS0"].get<double>());
    EXPECT_EQ(doc["fdp"]["missing_required"].size(), 0u);
}

TEST(HeadCli, OverlayDrawsEveryFeaturePointOnTheHead) {
    const fs::path out =
        fs::temp_directory_path() / ("quadface-overlay-test-" + std::to_string(::getpid()) + ".png");
    fs::remove(out);
    const CliResult r = run("info " + default_head.string() + " --overlay " + out.string() +
                      " --overlay-size 300");
    ASSERT_EQ(r.code, 0) << r.out;
    // A front and a profile view side by side, each --overlay-size square.
    const quadface::ImageRGBA8 image = quadface::read_image(out);
    ASSERT_EQ(image.width, 600);
    ASSERT_EQ(image.height, 300);
    // The feature points are the red dots (230, 20, 20): the front view shows one per FDP of the
    // head (dots may merge where points lie close, as the lip contours do), none in the corners.
    auto red = [&](int x, int y) {
        const std::uint8_t* p = image.pixel(x, y);
        return p[0] == 230 && p[1] == 20 && p[2] == 20;
    };
    int red_front = 0, red_profile = 0;
    for (int y = 0; y < 300; ++y) {
        for (int x = 0; x < 600; ++x) {
            (x < 300 ? red_front : red_profile) += red(x, y) ? 1 : 0;
        }
    }
    const auto head = nlohmann::json::parse(
        quadface::cli_test::run_quadface_stdout("info " + default_head.string() + " --json").out);
    const int fdps = head["fdp"]["present"].get<int>();
    EXPECT_GT(red_front, fdps * 29 / 4) << "about 29 pixels per dot, " << fdps << " FDPs";
    EXPECT_GT(red_profile, 0);
    EXPECT_LT(red_profile, red_front) << "the profile shows one side's points";
    for (const auto& [x, y] : {std::pair{2, 298}, std::pair{297, 298}, std::pair{302, 298}}) {
        EXPECT_FALSE(red(x, y)) << x << "," << y;
    }
    fs::remove(out);
}

TEST(HeadCli, BadFdpFileIsExitTwoNamingThePoint) {
    const fs::path dir = quadface::cli_test::fresh_dir("fdp");
    fs::create_directories(dir);
    auto doc = nlohmann::json::parse(
        std::ifstream(std::string(QUADFACE_SOURCE_DIR) + "/scenes/heads/makehuman/fdp.json"));
    doc["fdp"].erase("9.15");
    std::ofstream(dir / "fdp.json") << doc.dump();
    const CliResult r = run("import makehuman -o " + (dir / "out").string() + " --fdp " +
                      (dir / "fdp.json").string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("9.15"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out" / "head.json"));
}

TEST(HeadCli, InfoOnAMissingHeadIsExitTwo) {
    const CliResult r = run("info /nonexistent/head");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("/nonexistent/head"), std::string::npos) << r.out;
}

} // namespace
