// `quadface render` as a user runs it: bad input is exit 2 with a message, a real render writes
// the file.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct Result {
    int code = -1;
    std::string out;
};

Result run(const std::string& args) {
    Result r;
    const std::string command = std::string(QUADFACE_BINARY) + " render " + args + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr)
        r.out += buffer.data();
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

fs::path temp_dir() {
    const fs::path dir = fs::temp_directory_path() / ("quadface_cli_render_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

const std::string head = QUADFACE_MAKEHUMAN_HEAD;

} // namespace

TEST(RenderCli, BadInputIsExitTwoNamingTheProblem) {
    const std::string out = (temp_dir() / "x.png").string();
    auto r = run("-o " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("--head"), std::string::npos) << r.out;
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
    const std::string command = "env VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent " +
                                std::string(QUADFACE_BINARY) + " render --head " + head + " -o " +
                                out + " --size 64x64 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string text;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr)
        text += buffer.data();
    const int status = ::pclose(pipe);
    EXPECT_EQ(WEXITSTATUS(status), 3) << text;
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
