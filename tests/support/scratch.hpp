#pragma once
// A scratch folder of the test process's own: names carry the pid, so tests run in parallel
// (ctest -j, or several checkouts on one machine) never share one.
#include <filesystem>
#include <string>

#include <unistd.h>

namespace quadface::testing {

/// An empty directory `quadface_<name>_<pid>` under the system temp directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("quadface_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace quadface::testing
