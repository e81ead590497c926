// `quadface serve` as a user starts it: bad options and assets exit 2 naming the problem, no
// device exits 3, and --bench renders frames and reports their latency.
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

TEST(ServeCli, BadOptionsExitTwoNamingThem) {
    Result r = run("", "serve --port 70000");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("--port: 70000 is out of range"), std::string::npos) << r.out;
    r = run("", "serve --head /nonexistent/head");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("/nonexistent/head"), std::string::npos) << r.out;
    r = run("", "serve --fdt /nonexistent/fdt");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("/nonexistent/fdt"), std::string::npos) << r.out;
    r = run("", "serve extra");
    EXPECT_EQ(r.code, 2) << r.out;
}

TEST(ServeCli, NoDeviceExitsThree) {
    const Result r = run("env VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent",
                         "serve --port 0");
    EXPECT_EQ(r.code, 3) << r.out;
}

TEST(ServeCli, BenchReportsTheFrameLatencyAsJson) {
    const Result r = run("", "serve --bench 3 --size 64 --json --quiet");
    const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
    if (r.code == 3 && allow && std::strcmp(allow, "1") == 0) GTEST_SKIP() << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("\"median_ms\""), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"frames\": 3"), std::string::npos) << r.out;
}
