#include "quadface/atomic_file.hpp"

#include "quadface/error.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <fcntl.h>
#include <unistd.h>

namespace quadface {
namespace fs = std::filesystem;

namespace {

fs::path temporary_sibling(const fs::path& path) {
    static std::atomic<unsigned> counter{0};
    fs::path temp = path;
    temp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return temp;
}

} // namespace

void check_output_path(const fs::path& path) {
    std::error_code ec;
    if (path.empty()) {
        throw Error(ErrorKind::Output, "output path is empty");
    }
    if (fs::is_directory(path, ec)) {
        throw Error(ErrorKind::Output, path.string() + ": output path is a directory");
    }
    // Missing folders are made when the first file is written (create_output_parent), as batch
    // renderers do; here only the nearest folder that exists must be one and take new entries.
    // Nothing is created yet, so a run that fails on bad input before rendering leaves nothing.
    fs::path dir = path.parent_path();
    if (dir.empty()) {
        dir = ".";
    }
    fs::path existing = dir;
    while (!fs::exists(fs::symlink_status(existing, ec))) {
        const fs::path up = existing.parent_path();
        if (up.empty() || up == existing) {
            existing = "."; // a relative path whose first folder is missing
            break;
        }
        existing = up;
    }
    if (!fs::is_directory(existing, ec)) {
        throw Error(ErrorKind::Output, path.string() + ": " + existing.string() +
                                           " is not a directory, so the output cannot go under it");
    }
    if (::access(existing.c_str(), W_OK) != 0) {
        throw Error(ErrorKind::Output,
                    path.string() + ": output directory " + existing.string() + " is not writable");
    }
    // access() says yes to root for every directory, /proc and read-only mounts included; only
    // creating a file tells, and it must be known before minutes of rendering, not after.
    const fs::path probe =
        existing == dir ? temporary_sibling(path) : temporary_sibling(existing / ".quadface-probe");
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
        const int error = errno;
        throw Error(ErrorKind::Output, path.string() + ": cannot create files in output directory " +
                                           existing.string() + ": " + std::strerror(error));
    }
    ::close(fd);
    ::unlink(probe.c_str());
}

void create_output_parent(const fs::path& path) {
    const fs::path dir = path.parent_path();
    if (dir.empty()) {
        return;
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    // Another encoder thread may have made it meanwhile: what counts is that it is there now.
    if (!fs::is_directory(dir)) {
        throw Error(ErrorKind::Output, path.string() + ": cannot create output directory " +
                                           dir.string() + ": " + ec.message());
    }
}

void write_atomically_via(const fs::path& path,
                          const std::function<void(const fs::path&)>& write) {
    check_output_path(path);
    create_output_parent(path);
    const fs::path temp = temporary_sibling(path);
    try {
        write(temp);
    } catch (...) {
        std::error_code ec;
        fs::remove(temp, ec);
        throw;
    }
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw Error(ErrorKind::Output, path.string() + ": cannot rename into place: " + ec.message());
    }
}

void write_file_atomically(const fs::path& path, std::string_view contents) {
    write_atomically_via(path, [&](const fs::path& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error(ErrorKind::Output,
                        path.string() + ": cannot create file: " + std::strerror(errno));
        }
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
        out.flush();
        if (!out) {
            throw Error(ErrorKind::Output, path.string() + ": write failed");
        }
    });
}

std::string read_text_file(const fs::path& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        throw_input(path.string() + ": is a directory, expected a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw_input(path.string() + ": cannot open file: " + std::strerror(errno));
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) {
        throw_input(path.string() + ": read failed");
    }
    return buffer.str();
}

} // namespace quadface
