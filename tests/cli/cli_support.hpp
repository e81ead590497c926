#pragma once
// What every CLI test does: run the quadface binary the build made, as a user would from a
// shell, and look at its exit code and what it printed.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace quadface::cli_test {

struct CliResult {
    int code = -1;   ///< exit status; -1 when the process did not exit normally
    std::string out; ///< stdout and stderr together, in the order written
};

/// Runs a shell command line and collects what it writes to stdout.
inline CliResult run_shell(const std::string& command) {
    CliResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
        return result;
    }
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
        result.out += buffer.data();
    }
    const int status = ::pclose(pipe);
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

/// Runs `<env> quadface <args> 2>&1` through the shell; `env` is a prefix such as
/// "VK_ICD_FILENAMES=/nonexistent" (empty for none).
inline CliResult run_quadface(const std::string& args, const std::string& env = "") {
    return run_shell((env.empty() ? "" : env + " ") + std::string(QUADFACE_BINARY) + " " + args +
                     " 2>&1");
}

/// Runs `quadface <args>` with stderr discarded: `out` is only what goes to stdout (a --json
/// report, parsed whole).
inline CliResult run_quadface_stdout(const std::string& args) {
    return run_shell(std::string(QUADFACE_BINARY) + " " + args + " 2>/dev/null");
}

/// An empty directory of this test process's own under the system temp directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("quadface_cli_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// $QUADFACE_TEST_HEAD, else the embedded default head the build imports.
inline std::string test_head() {
    const char* head = std::getenv("QUADFACE_TEST_HEAD");
    return head != nullptr && *head != '\0' ? head : QUADFACE_MAKEHUMAN_HEAD;
}

/// The whole file, as bytes ("" when it cannot be read).
inline std::string read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every regular file under `dir`: relative path -> contents.
inline std::map<std::string, std::string> read_tree(const std::filesystem::path& dir) {
    std::map<std::string, std::string> out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) {
            out[std::filesystem::relative(e.path(), dir).string()] = read_bytes(e.path());
        }
    }
    return out;
}

} // namespace quadface::cli_test
