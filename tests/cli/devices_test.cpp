// `quadface devices` as a user runs it, with and without a Vulkan driver.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
    int code = -1;
    std::string out; ///< stdout and stderr together
};

Result run(const std::string& env, const std::string& args) {
    Result r;
    const std::string command = env + " " + std::string(QUADFACE_BINARY) + " " + args + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr)
        r.out += buffer.data();
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

} // namespace

TEST(DevicesCli, NoDriverExitsThreeNamingThePackage) {
    const Result r = run("env VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent",
                         "devices");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("mesa-vulkan-drivers"), std::string::npos) << r.out;
}

TEST(DevicesCli, ListsTheDefaultDeviceAsJson) {
    const Result r = run("", "devices --json");
    const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
    if (r.code == 3 && allow && std::strcmp(allow, "1") == 0) GTEST_SKIP() << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("\"preferred\": true"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"api_version\""), std::string::npos) << r.out;
}
