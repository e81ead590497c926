// `quadface job JOB.json` as a user runs it: exit codes and file:line messages.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using quadface::cli_test::CliResult;
using Result = CliResult;

Result run(const std::string& args) { return quadface::cli_test::run_quadface(args); }

fs::path write_job(const std::string& name, const std::string& text) {
    const fs::path dir =
        fs::temp_directory_path() / ("quadface_cli_job_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path path = dir / name;
    std::ofstream(path) << text;
    return path;
}

} // namespace

TEST(JobCli, MissingJobFileIsBadInput) {
    const Result r = run("job /nonexistent/quadface-job.json");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("/nonexistent/quadface-job.json"), std::string::npos) << r.out;
}

TEST(JobCli, NotAJobFileIsUsage) {
    const Result r = run("job scene.txt");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("JOB.json"), std::string::npos) << r.out;
}

TEST(JobCli, UnknownJobTypeNamesFileAndLine) {
    const fs::path job =
        write_job("unknown.json", "{\n  \"version\": 1,\n  \"command\": \"movie\"\n}\n");
    const Result r = run("job " + job.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find(job.string() + ":3: unknown job type 'movie'"), std::string::npos)
        << r.out;
}

TEST(JobCli, MalformedJsonNamesTheLine) {
    const fs::path job = write_job("bad.json", "{\n  \"command\": \"x\",\n  \"a\": [1, 2\n}\n");
    const Result r = run("job " + job.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find(job.string() + ":4: malformed JSON"), std::string::npos) << r.out;
}

TEST(JobCli, AJobCannotStartTheJobRunner) {
    const fs::path job = write_job("self.json", "{\"command\": \"job\"}");
    const Result r = run("job " + job.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find(":1: unknown job type 'job'"), std::string::npos) << r.out;
}
