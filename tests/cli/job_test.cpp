// `quadface job JOB.json` as a user runs it: exit codes and file:line messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct Result {
    int code = -1;
    std::string out; ///< stdout and stderr together
};

Result run(const std::string& args) {
    Result r;
    const std::string command = std::string(QUADFACE_BINARY) + " " + args + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
        return r;
    }
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
        r.out += buffer.data();
    }
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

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
