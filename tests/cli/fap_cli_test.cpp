// `quadface fap`: a stream for an expression, a Whissell word and a blend, read back as text.
#include <gtest/gtest.h>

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
    EXPECT_EQ(run("fap smile -o " + (dir_ / "missing" / "x.fap").string(), &err), 2);
    EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
    EXPECT_FALSE(fs::exists(out));
}
