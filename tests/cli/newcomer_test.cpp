// What a new user runs into first (issue 13): `info` on the embedded head, output folders that do
// not exist yet, and a .fap stream without a header line.
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace quadface::cli_test {
namespace {

namespace fs = std::filesystem;

// The commands run without $QUADFACE_HEAD, so that the embedded default is what they fall back to.
const std::string no_head_env = "env -u QUADFACE_HEAD";

std::size_t lines_of(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Newcomer, InfoWithoutAHeadDescribesTheEmbeddedOne) {
    const CliResult plain = run_quadface("info", no_head_env);
    ASSERT_EQ(plain.code, 0) << plain.out;
    const CliResult named = run_quadface("info " + std::string(QUADFACE_MAKEHUMAN_HEAD));
    ASSERT_EQ(named.code, 0) << named.out;
    EXPECT_EQ(plain.out, named.out) << "info with no argument is info on the embedded head";
    EXPECT_NE(plain.out.find("head makehuman"), std::string::npos) << plain.out;

    const CliResult json = run_shell(no_head_env + " " + QUADFACE_BINARY + " info --json");
    ASSERT_EQ(json.code, 0) << json.out;
    const auto report = nlohmann::json::parse(json.out);
    EXPECT_EQ(report["head"], "makehuman");
    EXPECT_TRUE(fs::equivalent(report["directory"].get<std::string>(), QUADFACE_MAKEHUMAN_HEAD));
    EXPECT_GT(report["vertices"].get<long>(), 1000);
    EXPECT_EQ(report["fdp"]["required_present"], report["fdp"]["required"]);

    // --head and $QUADFACE_HEAD pick the head as they do for every other command.
    const std::string bare = fresh_dir("info_env").string();
    const CliResult env = run_quadface("info", "QUADFACE_HEAD=" + bare);
    EXPECT_EQ(env.code, 2) << env.out;
    EXPECT_NE(env.out.find(bare + "/head.json"), std::string::npos) << env.out;
    const CliResult flag = run_quadface("info --head " + bare, no_head_env);
    EXPECT_EQ(flag.code, 2) << flag.out;
    EXPECT_NE(flag.out.find(bare + "/head.json"), std::string::npos) << flag.out;

    const CliResult two = run_quadface("info a b");
    EXPECT_EQ(two.code, 2) << two.out;
    EXPECT_NE(two.out.find("at most one head directory"), std::string::npos) << two.out;
    const CliResult both = run_quadface("info a --head b");
    EXPECT_EQ(both.code, 2) << both.out;
    EXPECT_NE(both.out.find("not both"), std::string::npos) << both.out;
    fs::remove_all(bare);
}

// Headerless (SEMAINE) stream: a mask line first. Two frames moving FAP 3 (open_jaw).
std::string headerless_stream() {
    std::string mask;
    for (int f = 1; f <= 68; ++f) {
        mask += f == 3 ? "1 " : "0 ";
    }
    mask.pop_back();
    return mask + "\n0 200\n" + mask + "\n1 400\n";
}

TEST(Newcomer, MissingOutputFoldersAreCreated) {
    const fs::path dir = fresh_dir("mkdirs");
    const std::string d = dir.string();
    { std::ofstream(dir / "clip.fap") << headerless_stream(); }
    struct Case {
        std::string args;
        std::vector<fs::path> files;
    };
    const std::vector<Case> cases = {
        {"render --expression smile --size 64x64 -o " + d + "/r/a/b/smile.png",
         {dir / "r/a/b/smile.png"}},
        {"play " + d + "/clip.fap --width 48 -o " + d + "/p/f_####.png --values " + d +
             "/v/x/values.json",
         {dir / "p/f_0001.png", dir / "p/f_0002.png", dir / "v/x/values.json"}},
        {"turntable --frame-count 2 --width 48 -o " + d + "/t/deep/t_##.png --video " + d +
             "/video/t.mp4 --fps 2",
         {dir / "t/deep/t_01.png", dir / "t/deep/t_02.png", dir / "video/t.mp4"}},
        {"sheet --rows smile --t 1 --tile 48 -o " + d + "/s/sheet.png", {dir / "s/sheet.png"}},
        {"crowd --count 2 --tile 32 -o " + d + "/c/1/2/crowd.png", {dir / "c/1/2/crowd.png"}},
        {"fap smile -o " + d + "/f/smile.fap", {dir / "f/smile.fap"}},
        {"info --overlay " + d + "/o/overlay.png --overlay-size 200", {dir / "o/overlay.png"}},
    };
    for (const auto& c : cases) {
        const CliResult r = run_quadface(c.args + " --quiet", no_head_env);
        EXPECT_EQ(r.code, 0) << c.args << "\n" << r.out;
        for (const auto& file : c.files) {
            EXPECT_TRUE(fs::is_regular_file(file)) << c.args << ": no " << file;
            EXPECT_GT(fs::file_size(file), 0u) << file;
        }
    }
    // Only finished files: no temporary or probe file is left in any folder made.
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
        EXPECT_EQ(entry.path().string().find("probe"), std::string::npos) << entry.path();
    }
    fs::remove_all(dir);
}

TEST(Newcomer, ARunThatFailsOnBadInputCreatesNoFolder) {
    const fs::path dir = fresh_dir("mkdirs_bad");
    const std::string d = dir.string();
    { std::ofstream(dir / "broken.fap") << "2.1 x 25 1\n1 0 1\n"; }
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render --expression grumpy -o " + d + "/new1/x.png", "grumpy"},
        {"render --size 0x0 -o " + d + "/new2/x.png", "--size"},
        {"play " + d + "/broken.fap -o " + d + "/new3/f_####.png", "broken.fap"},
        {"play " + d + "/missing.fap --video " + d + "/new4/v.mp4", "missing.fap"},
        {"turntable --frames 5-1 -o " + d + "/new5/t_####.png", "backwards"},
        {"turntable -o " + d + "/new6/t_####.gifx", "extension"},
        {"sheet --t 0.5,,1 -o " + d + "/new7/s.png", "--t"},
        {"crowd --count 0 -o " + d + "/new8/c.png", "--count"},
        {"fap grumpy -o " + d + "/new9/x.fap", "grumpy"},
        {"info --overlay " + d + "/new10/o.xyz", "o.xyz"},
    };
    for (const auto& [args, expected] : cases) {
        const CliResult r = run_quadface(args, no_head_env);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
        EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
        EXPECT_EQ(lines_of(r.out), 1u) << args << "\n" << r.out;
    }
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(dir)) {
        left.push_back(entry.path().filename().string());
    }
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"broken.fap"})) << "a failed run made a folder";
    fs::remove_all(dir);
}

TEST(Newcomer, OutputPlacesThatCannotBeFoldersAreRefused) {
    const fs::path dir = fresh_dir("mkdirs_refused");
    const std::string d = dir.string();
    {
        std::ofstream(dir / "file") << "x";
        std::ofstream(dir / "clip.fap") << "2.1 clip 25 2\n" << headerless_stream();
    }
    fs::create_directory(dir / "adir.png");
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        // an existing non-directory where a folder should be, directly and further up
        {"render -o " + d + "/file/x.png", {d + "/file/x.png", "is not a directory"}},
        {"sheet -o " + d + "/file/sub/deeper/s.png",
         {d + "/file/sub/deeper/s.png", d + "/file", "is not a directory"}},
        {"turntable -o " + d + "/file/t/t_####.png", {"is not a directory"}},
        {"play " + d + "/clip.fap --video " + d + "/file/v/v.mp4", {"is not a directory"}},
        {"fap smile -o " + d + "/file/f/x.fap", {"is not a directory"}},
        // the output itself is a folder
        {"render -o " + d + "/adir.png", {d + "/adir.png", "is a directory"}},
        // nothing can be created under /proc, not even by root
        {"crowd -o /proc/quadface_test/c.png", {"/proc/quadface_test/c.png", "/proc"}},
    };
    for (const auto& [args, expected] : cases) {
        const CliResult r = run_quadface(args, no_head_env);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
        for (const auto& e : expected) {
            EXPECT_NE(r.out.find(e), std::string::npos) << args << "\n" << r.out;
        }
        EXPECT_EQ(lines_of(r.out), 1u) << args << "\n" << r.out;
    }
    EXPECT_TRUE(fs::is_regular_file(dir / "file"));
    EXPECT_TRUE(fs::is_empty(dir / "adir.png"));
    EXPECT_FALSE(fs::exists("/proc/quadface_test"));
    if (::geteuid() != 0) { // root writes anywhere but /proc
        fs::create_directory(dir / "locked");
        fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
        const CliResult r = run_quadface("render -o " + d + "/locked/new/x.png", no_head_env);
        EXPECT_EQ(r.code, 2) << r.out;
        EXPECT_NE(r.out.find("not writable"), std::string::npos) << r.out;
        EXPECT_FALSE(fs::exists(dir / "locked" / "new"));
    }
    fs::remove_all(dir);
}

TEST(Newcomer, AHeaderlessStreamSaysItsFrameRateIsAssumed) {
    const fs::path dir = fresh_dir("headerless");
    {
        std::ofstream(dir / "semaine.fap") << headerless_stream();
        std::ofstream(dir / "header.fap") << "2.1 clip 10 2\n" << headerless_stream();
    }
    const std::string d = dir.string();
    // stderr alone: the note must be said exactly once, however many frames there are.
    const CliResult note =
        run_shell(std::string(QUADFACE_BINARY) + " play " + d + "/semaine.fap --width 32 -o " + d +
                  "/a_####.png 2>&1 >/dev/null");
    ASSERT_EQ(note.code, 0) << note.out;
    const std::string said = d + "/semaine.fap has no header line; its frame rate is assumed to "
                                 "be 25 fps";
    const auto first = note.out.find(said);
    EXPECT_NE(first, std::string::npos) << note.out;
    EXPECT_EQ(note.out.find(said, first + 1), std::string::npos) << "said more than once";

    const CliResult json =
        run_quadface_stdout("play " + d + "/semaine.fap --width 32 --json -o " + d + "/b_####.png");
    ASSERT_EQ(json.code, 0) << json.out;
    const auto report = nlohmann::json::parse(json.out);
    EXPECT_EQ(report["fps_assumed"], true);
    EXPECT_EQ(report["stream_fps"], 25.0);

    const CliResult quiet =
        run_quadface("play " + d + "/semaine.fap --width 32 --quiet -o " + d + "/c_####.png");
    EXPECT_EQ(quiet.code, 0) << quiet.out;
    EXPECT_EQ(quiet.out, "") << "--quiet says nothing";

    // A stream that gives its rate plays at it without a word about assuming.
    const CliResult given =
        run_quadface("play " + d + "/header.fap --width 32 -o " + d + "/d_####.png");
    ASSERT_EQ(given.code, 0) << given.out;
    EXPECT_EQ(given.out.find("assumed"), std::string::npos) << given.out;
    const auto given_json = nlohmann::json::parse(
        run_quadface_stdout("play " + d + "/header.fap --width 32 --json -o " + d + "/e_####.png")
            .out);
    EXPECT_EQ(given_json["fps_assumed"], false);
    EXPECT_EQ(given_json["stream_fps"], 10.0);
    fs::remove_all(dir);
}

} // namespace
} // namespace quadface::cli_test
