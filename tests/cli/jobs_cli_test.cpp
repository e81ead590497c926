// sheet, turntable, play and crowd as a user runs them. Argument errors are checked before any
// head is loaded, so they run everywhere; rendering tests use the build's default head (or
// $QUADFACE_TEST_HEAD) and a Vulkan device.
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Result = quadface::cli_test::CliResult;
using quadface::cli_test::fresh_dir;
using quadface::cli_test::test_head;

Result run(const std::string& args, const std::string& env = "") {
    return quadface::cli_test::run_quadface(args, env);
}



} // namespace

TEST(JobsCli, BadArgumentsFailBeforeRenderingAndLeaveNothing) {
    const auto dir = fresh_dir("badargs");
    const std::string d = dir.string();
    std::ofstream(dir / "a_file") << "x"; // no folder can be made under it
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"turntable -o " + d + "/t.png", "####"},                    // no placeholder
        {"turntable -o " + d + "/t_##_##.png", "more than one"},     // two placeholders
        {"turntable -o " + d + "/t_####.png --frames 5-1", "backwards"},
        {"turntable -o " + d + "/t_####.png --frames -3", ">= 0"},
        {"turntable -o " + d + "/t_####.png --frame-count 10 --frames 1-11", "outside"},
        {"turntable -o " + d + "/t_####.gifx", "extension"},
        {"turntable -o " + d + "/a_file/t_####.png", "is not a directory"},
        {"turntable --video " + d + "/t.avi", "video extension"},
        {"turntable", "no output"},
        {"turntable -o " + d + "/t_####.png --motion spin", "--motion"},
        {"sheet", "-o FILE"},
        {"sheet -o " + d + "/s.png --t 0.5,,1", "--t"},
        {"sheet -o " + d + "/s.png --view side", "--view"},
        {"sheet -o " + d + "/s.png --words anger --t 1", "at most one"},
        {"crowd -o " + d + "/c.png --count 0", "--count"},
        {"crowd -o " + d + "/c.png --t-min 2 --t-max 1", "intensity range"},
        {"play", "FAP stream"},
        {"play " + d + "/missing.fap -o " + d + "/p_####.png", "missing.fap"},
    };
    for (const auto& [args, expected] : cases) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
        EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
    }
    fs::remove(dir / "a_file");
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(JobsCli, MissingFfmpegIsAClearErrorBeforeAnyFrame) {
    const auto dir = fresh_dir("noffmpeg");
    // A PATH without ffmpeg: only the folder of the test's own empty dir.
    const Result r = run("turntable -o " + dir.string() + "/t_####.png --video " +
                             dir.string() + "/t.mp4",
                         "PATH=" + dir.string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("ffmpeg not found: install the ffmpeg package"), std::string::npos)
        << r.out;
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(JobsCli, ExampleJobFilesAreValid) {
    // Every example in scenes/jobs parses against its command's options; a bad key would fail
    // with file:line before anything runs. Running them needs a head, so only the
    // validation step is checked here: a missing head is the first error a valid job can hit.
    // The examples are whatever the folder holds, and together they show every job command.
    const fs::path jobs = fs::path(QUADFACE_SOURCE_DIR) / "scenes" / "jobs";
    std::set<std::string> commands;
    for (const auto& entry : fs::directory_iterator(jobs)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        const std::string name = entry.path().filename().string();
        std::ifstream in(entry.path());
        commands.insert(nlohmann::json::parse(in).at("command").get<std::string>());
        const auto dir = fresh_dir("example_" + name);
        const Result r = run("job " + entry.path().string(),
                             "cd " + dir.string() + " && QUADFACE_HEAD=" + dir.string() +
                                 "/no-head");
        EXPECT_EQ(r.code, 2) << name << "\n" << r.out;
        EXPECT_EQ(r.out.find("unknown key"), std::string::npos) << name << "\n" << r.out;
        EXPECT_TRUE(r.out.find("no-head") != std::string::npos ||
                    r.out.find("smile.fap") != std::string::npos)
            << name << "\n" << r.out;
        fs::remove_all(dir);
    }
    EXPECT_EQ(commands, (std::set<std::string>{"crowd", "play", "sheet", "turntable"}))
        << "an example job file per job command";
}

TEST(JobsCli, JobFileValueErrorsNameTheLine) {
    const auto dir = fresh_dir("jobline");
    const fs::path job = dir / "bad.json";
    std::ofstream(job) << "{\n  \"command\": \"turntable\",\n  \"output\": \"t_####.png\",\n"
                          "  \"frame_count\": \"many\"\n}\n";
    const Result r = run("job " + job.string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(job.string() + ":4: --frame-count: 'many' is not an integer"),
              std::string::npos)
        << r.out;
    fs::remove_all(dir);
}

TEST(JobsCli, TurntableFramesFollowThePatternAndVideoAppears) {
    const std::string head = test_head();
    ASSERT_TRUE(fs::exists(fs::path(head) / "head.json")) << head << " holds no head asset";
    const auto dir = fresh_dir("turn");
    const Result r = run("turntable --head " + head + " --expression neutral --frame-count 6 "
                         "--width 64 -o " + dir.string() + "/t_%03d.png --frames 2-6x2 --video " +
                         dir.string() + "/t.mp4 --fps 12 --json --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
    for (const char* name : {"t_002.png", "t_004.png", "t_006.png", "t.mp4"}) {
        EXPECT_TRUE(fs::exists(dir / name)) << name << "\n" << r.out;
    }
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
        ++entries;
    }
    EXPECT_EQ(entries, 4u);
    const auto json = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    EXPECT_EQ(json["frames"], 3);
    fs::remove_all(dir);
}
