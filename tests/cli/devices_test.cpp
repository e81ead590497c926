// `quadface devices` as a user runs it, with and without a Vulkan driver.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/wait.h>

namespace {

using Result = quadface::cli_test::CliResult;

Result run(const std::string& env, const std::string& args) {
    return quadface::cli_test::run_quadface(args, env);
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
