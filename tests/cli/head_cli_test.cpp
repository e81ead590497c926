// quadface info / import as a user runs them.
#include "cli_support.hpp"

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

TEST(HeadCli, OverlayIsWritten) {
    const fs::path out = fs::temp_directory_path() / "quadface-overlay-test.png";
    fs::remove(out);
    const CliResult r = run("info " + default_head.string() + " --overlay " + out.string() +
                      " --overlay-size 300");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_GT(fs::file_size(out), 10000u);
}

TEST(HeadCli, BadFdpFileIsExitTwoNamingThePoint) {
    const fs::path dir = fs::temp_directory_path() / "quadface-cli-fdp";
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
