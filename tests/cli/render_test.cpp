// `quadface render` as a user runs it: bad input is exit 2 with a message, a real render writes
// the file.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Result = quadface::cli_test::CliResult;

Result run(const std::string& args) { return quadface::cli_test::run_quadface("render " + args); }

fs::path temp_dir() {
    const fs::path dir = fs::temp_directory_path() / ("quadface_cli_render_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

const std::string head = QUADFACE_MAKEHUMAN_HEAD;

} // namespace

TEST(RenderCli, BadInputIsExitTwoNamingTheProblem) {
    const std::string out = (temp_dir() / "x.png").string();
    auto r = run("--head " + head);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("-o/--output"), std::string::npos) << r.out;
    r = run("scene.txt -o " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("'scene.txt'"), std::string::npos) << r.out;
    r = run("--head /nonexistent/head -o " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("/nonexistent/head"), std::string::npos) << r.out;
    r = run("--head " + head + " -o " + out + " --size 12by12");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
    r = run("--head " + head + " -o " + out + " --backend fpga");
    EXPECT_EQ(r.code, 2);
    r = run("--head " + head + " -o " + (temp_dir() / "x.bmpx").string());
    EXPECT_EQ(r.code, 2);
    r = run("--head " + head + " -o " + out + " --t nan");
    EXPECT_EQ(r.code, 2);
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, NoDeviceIsExitThree) {
    const std::string out = (temp_dir() / "none.png").string();
    const Result r = quadface::cli_test::run_quadface(
        "render --head " + head + " -o " + out + " --size 64x64",
        "env VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent");
    const std::string& text = r.out;
    EXPECT_EQ(r.code, 3) << text;
    EXPECT_NE(text.find("mesa-vulkan-drivers"), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, RendersTheDefaultHead) {
    const fs::path out = temp_dir() / "neutral.png";
    fs::remove(out);
    const auto r = run("--head " + head + " -o " + out.string() + " --size 96x96 --yaw 20 --quiet");
    const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
    if (r.code == 3 && allow && std::strcmp(allow, "1") == 0) GTEST_SKIP() << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_TRUE(fs::exists(out));
    EXPECT_GT(fs::file_size(out), 1000u);
}

// Issue 5: `quadface render JOB.json` runs the job the file describes, with the file's options.
TEST(RenderCli, RunsAJobFile) {
    const fs::path dir = quadface::cli_test::fresh_dir("render_job");
    const fs::path sheet = dir / "sheet.png";
    const fs::path job = dir / "sheet.json";
    std::ofstream(job) << "{\n  \"version\": 1,\n  \"command\": \"sheet\",\n  \"output\": \""
                       << sheet.string()
                       << "\",\n  \"rows\": [\"neutral\", \"smile\"],\n  \"t\": [1.0],\n"
                          "  \"tile\": 64,\n  \"head\": \""
                       << head << "\",\n  \"quiet\": true\n}\n";
    const Result r = run(job.string());
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_TRUE(fs::exists(sheet));
    EXPECT_GT(fs::file_size(sheet), 1000u);

    // The file's own mistakes are named with file:line, and nothing is written.
    fs::remove(sheet);
    std::ofstream(job) << "{\n  \"command\": \"sheet\",\n  \"output\": \"" << sheet.string()
                       << "\",\n  \"tile\": \"big\"\n}\n";
    const Result bad = run(job.string());
    EXPECT_EQ(bad.code, 2) << bad.out;
    EXPECT_NE(bad.out.find(job.string() + ":4:"), std::string::npos) << bad.out;
    EXPECT_FALSE(fs::exists(sheet));
}
