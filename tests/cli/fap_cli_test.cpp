// `quadface fap`: a stream for an expression, a Whissell word and a blend, read back as text.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

namespace fs = std::filesystem;

namespace {

int run(const std::string& arguments, std::string* err = nullptr) {
    const fs::path err_file = fs::temp_directory_path() / ("qf-fap-err-" + std::to_string(::getpid()));
    const std::string command = std::string(QUADFACE_BINARY) + " " + arguments + " --head " +
                                QUADFACE_MAKEHUMAN_HEAD + " 2>" + err_file.string();
    const int status = std::system(command.c_str());
    if (err != nullptr) {
        std::ifstream in(err_file);
        std::stringstream ss;
        ss << in.rdbuf();
        *err = ss.str();
    }
    fs::remove(err_file);
    return WEXITSTATUS(status);
}

struct Stream {
    std::string header;
    std::vector<std::vector<int>> masks;
    std::vector<std::vector<long>> values;
};

Stream read_stream(const fs::path& path) {
    Stream s;
    std::ifstream in(path);
    std::getline(in, s.header);
    std::string mask_line, values_line;
    while (std::getline(in, mask_line) && std::getline(in, values_line)) {
        std::istringstream m(mask_line), v(values_line);
        s.masks.emplace_back();
        for (int flag; m >> flag;) s.masks.back().push_back(flag);
        s.values.emplace_back();
        for (long value; v >> value;) s.values.back().push_back(value);
    }
    return s;
}

/// The value of FAP `fap` (1-based) in frame `f`, 0 when masked out.
long fap_value(const Stream& s, std::size_t f, int fap) {
    std::size_t column = 1; // after the frame number
    for (int i = 1; i < fap; ++i) column += static_cast<std::size_t>(s.masks[f][i - 1]);
    return s.masks[f][fap - 1] ? s.values[f][column] : 0;
}

class FapCli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("quadface-fap-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

} // namespace

TEST_F(FapCli, SmileRisesHoldsAndReturnsWithLipCornersUp) {
    const fs::path out = dir_ / "smile.fap";
    ASSERT_EQ(run("fap smile -o " + out.string() + " --fps 25 --duration 2 --quiet"), 0);
    const Stream s = read_stream(out);
    EXPECT_EQ(s.header.rfind("2.1 smile 25 50", 0), 0u) << s.header;
    ASSERT_EQ(s.masks.size(), 50u);
    for (const auto& mask : s.masks) ASSERT_EQ(mask.size(), 68u);
    // Frame 0 is neutral; the apex (frame 25) raises both outer lip corners (FAPs 59, 60) and
    // stretches them outwards (53, 54); the last frame has nearly returned.
    EXPECT_EQ(fap_value(s, 0, 59), 0);
    EXPECT_GT(fap_value(s, 25, 59), 20);
    EXPECT_GT(fap_value(s, 25, 60), 20);
    EXPECT_GT(fap_value(s, 25, 53), 0);
    EXPECT_GT(fap_value(s, 25, 54), 0);
    EXPECT_LT(std::abs(fap_value(s, 49, 59)), fap_value(s, 25, 59) / 10 + 1);
}

TEST_F(FapCli, WhissellWordScalesTheApexByActivation) {
    const fs::path angry = dir_ / "angry.fap", furious = dir_ / "furious.fap";
    ASSERT_EQ(run("fap anger -o " + angry.string() + " --quiet"), 0);
    ASSERT_EQ(run("fap furious -o " + furious.string() + " --quiet"), 0);
    const Stream a = read_stream(angry), f = read_stream(furious);
    // furious: t = 5.6 / 4.2 = 1.33 of anger's (paper Table I); FAP 31 lowers the inner brow.
    const double ratio = static_cast<double>(fap_value(f, 25, 31)) /
                         static_cast<double>(fap_value(a, 25, 31));
    EXPECT_NEAR(ratio, 5.6 / 4.2, 0.05);
}

TEST_F(FapCli, BadInputIsOneLineAndLeavesNoFile) {
    const fs::path out = dir_ / "x.fap";
    std::string err;
    EXPECT_EQ(run("fap grumpy -o " + out.string(), &err), 2);
    EXPECT_NE(err.find("'grumpy' is not an expression"), std::string::npos) << err;
    EXPECT_EQ(run("fap smile --t -1 -o " + out.string(), &err), 2);
    EXPECT_EQ(run("fap smile --t nan -o " + out.string(), &err), 2);
    // A folder cannot be made under a file (missing folders are made, issue 13).
    std::ofstream(dir_ / "a_file") << "x";
    EXPECT_EQ(run("fap smile -o " + (dir_ / "a_file" / "missing" / "x.fap").string(), &err), 2);
    EXPECT_NE(err.find("is not a directory"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
    EXPECT_FALSE(fs::exists(out));
}

namespace {

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

} // namespace

// Issue 5: a stream written by `quadface fap` plays back to the same per-frame FAP values. The
// writer's values come from its own computation, the player's from parsing the file, so this
// catches quantisation, masks, frame numbering and frame-rate errors between the two.
TEST_F(FapCli, PlayRendersEachFrameWithTheValuesItWasWrittenWith) {
    const fs::path stream = dir_ / "happy.fap", written = dir_ / "written.json",
                   played = dir_ / "played.json";
    ASSERT_EQ(run("fap smile --fps 10 --duration 1 -o " + stream.string() + " --values " +
                  written.string() + " --quiet"),
              0);
    std::string err;
    ASSERT_EQ(run("play " + stream.string() + " -o " + (dir_ / "f_####.png").string() +
                      " --width 32 --values " + played.string(),
                  &err),
              0)
        << err;
    const auto w = read_json(written), p = read_json(played);
    EXPECT_EQ(w["fps"].get<double>(), 10.0);
    EXPECT_EQ(p["fps"].get<double>(), 10.0);
    ASSERT_EQ(w["frames"].size(), 10u);
    ASSERT_EQ(p["frames"].size(), 10u);
    // What the head cannot show is left out, and said once on stderr; everything else plays
    // with exactly the written value.
    const auto ignored_line = err.find("cannot show FAP");
    const std::string ignored =
        ignored_line == std::string::npos ? "" : err.substr(ignored_line, err.find('\n', ignored_line) - ignored_line);
    EXPECT_EQ(err.find("cannot show FAP", ignored_line + 1), std::string::npos) << err;
    std::size_t moving_frames = 0;
    for (std::size_t f = 0; f < 10; ++f) {
        EXPECT_EQ(p["frames"][f]["frame"].get<int>(), static_cast<int>(f) + 1);
        const auto& played_faps = p["frames"][f]["faps"];
        const auto& written_faps = w["frames"][f]["faps"];
        for (const auto& [number, value] : written_faps.items()) {
            if (played_faps.contains(number)) {
                EXPECT_EQ(played_faps[number], value) << "FAP " << number << ", frame " << f + 1;
            } else {
                EXPECT_NE(ignored.find(" " + number + " "), std::string::npos)
                    << "FAP " << number << " dropped without being reported: " << err;
            }
        }
        EXPECT_LE(played_faps.size(), written_faps.size());
        EXPECT_GE(played_faps.size(), written_faps.size() - 2);
        moving_frames += written_faps.value("59", 0.0) > 10.0 ? 1 : 0;
        char name[16];
        std::snprintf(name, sizeof name, "f_%04zu.png", f + 1);
        EXPECT_TRUE(fs::exists(dir_ / name)) << name;
    }
    EXPECT_GE(moving_frames, 5u) << "the smile's lip corner (FAP 59) should rise in the clip";

    // A frame range plays exactly those frames of the stream.
    ASSERT_EQ(run("play " + stream.string() + " -o " + (dir_ / "r_####.png").string() +
                  " --width 32 --frames 4-6 --values " + played.string() + " --quiet"),
              0);
    const auto range = read_json(played);
    ASSERT_EQ(range["frames"].size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(range["frames"][i]["frame"].get<int>(), static_cast<int>(i) + 4);
        EXPECT_EQ(range["frames"][i]["faps"], p["frames"][i + 3]["faps"]);
    }
}
