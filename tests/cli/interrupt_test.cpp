// Ctrl-C during a long job (issue 7): a turntable far too long to finish is interrupted once its
// first frames exist, the way a terminal does it (SIGINT to the whole foreground process group).
// It must exit 130 with one clear line on stderr and leave only complete, readable frames,
// numbered without gaps from the first, and no temporary file; an interrupted --video leaves no
// video at all. Uses the build's default head and a Vulkan device (lavapipe in CI).
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <zlib.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using quadface::cli_test::fresh_dir;
using quadface::cli_test::test_head;
using namespace std::chrono_literals;

namespace {

/// Starts quadface in a process group of its own (as a shell starts a foreground job), stderr
/// to `err`, stdout and stdin to /dev/null.
pid_t start(const std::vector<std::string>& args, const fs::path& err) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::setpgid(0, 0);
        const int null = ::open("/dev/null", O_RDWR);
        const int log = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(null, 0);
        ::dup2(null, 1);
        ::dup2(log, 2);
        std::vector<char*> argv{const_cast<char*>(QUADFACE_BINARY)};
        for (const auto& a : args) {
            argv.push_back(const_cast<char*>(a.c_str()));
        }
        argv.push_back(nullptr);
        ::execv(QUADFACE_BINARY, argv.data());
        ::_exit(127);
    }
    ::setpgid(pid, pid); // also here: whichever of the two runs first
    return pid;
}

/// Waits up to `limit` for the child; kills its group and returns -1 when it does not end.
int wait_for(pid_t pid, std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r == pid) {
            return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
        }
        std::this_thread::sleep_for(10ms);
    }
    ::kill(-pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return -1;
}

/// Polls until `ready()` or `limit` passes (or the child has already ended).
template <class F> bool poll_until(pid_t pid, std::chrono::seconds limit, F ready) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
        if (ready()) {
            return true;
        }
        siginfo_t info{};
        if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
            info.si_pid == pid) {
            return false; // ended (failed) before it got there; wait_for collects it
        }
        std::this_thread::sleep_for(5ms);
    }
    return false;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
    return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

/// "" when `bytes` is a complete PNG of width x height (every chunk's CRC right, IEND last, the
/// image data inflating to exactly one filtered scanline per row); else what is wrong.
std::string png_problem(const std::string& bytes, std::uint32_t width, std::uint32_t height) {
    static const std::string signature = "\x89PNG\r\n\x1a\n";
    if (bytes.compare(0, signature.size(), signature) != 0) {
        return "no PNG signature";
    }
    std::size_t at = signature.size();
    std::string idat;
    std::uint32_t channels = 0;
    bool ended = false;
    while (at + 12 <= bytes.size() && !ended) {
        const std::uint32_t length = be32(bytes, at);
        if (at + 12 + length > bytes.size()) {
            return "chunk at " + std::to_string(at) + " runs past the end (truncated)";
        }
        const std::string type = bytes.substr(at + 4, 4);
        const auto* p = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
        if (crc32(0, p, 4 + length) != be32(bytes, at + 8 + length)) {
            return "bad CRC in " + type;
        }
        if (type == "IHDR") {
            if (be32(bytes, at + 8) != width || be32(bytes, at + 12) != height) {
                return "wrong size";
            }
            const int depth = std::uint8_t(bytes[at + 16]);
            const int colour = std::uint8_t(bytes[at + 17]);
            channels = colour == 6 ? 4 : colour == 2 ? 3 : colour == 0 ? 1 : colour == 4 ? 2 : 0;
            if (depth != 8 || channels == 0) {
                return "unexpected pixel format";
            }
        } else if (type == "IDAT") {
            idat += bytes.substr(at + 8, length);
        } else if (type == "IEND") {
            ended = true;
        }
        at += 12 + length;
    }
    if (!ended || at != bytes.size()) {
        return "no IEND at the end";
    }
    const std::size_t expected = std::size_t(height) * (1 + std::size_t(width) * channels);
    std::vector<Bytef> pixels(expected + 1);
    uLongf size = static_cast<uLongf>(pixels.size());
    if (uncompress(pixels.data(), &size, reinterpret_cast<const Bytef*>(idat.data()),
                   static_cast<uLong>(idat.size())) != Z_OK) {
        return "image data does not inflate";
    }
    return size == expected ? "" : "image data has the wrong length";
}

std::string one_line_of(const fs::path& err) {
    std::string text = read_bytes(err);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << "one line:\n" << text;
    return text;
}

// Waits until `first_frames` exists (frames appear only by rename, so it and every frame before
// it are complete), then presses Ctrl-C: SIGINT to the job's process group. The job must exit
// 130 with one "interrupted" line.
void interrupt_once_written(pid_t pid, const fs::path& first_frames, const fs::path& err) {
    const bool started = poll_until(pid, 180s, [&] { return fs::exists(first_frames); });
    ASSERT_TRUE(started) << read_bytes(err);
    ::kill(-pid, SIGINT);
    const int code = wait_for(pid, 120s);
    EXPECT_EQ(code, 130) << read_bytes(err);
    const std::string message = one_line_of(err);
    EXPECT_EQ(message.rfind("quadface turntable: interrupted", 0), 0u) << message;
}

} // namespace

TEST(Interrupt, TurntableLeavesOnlyCompleteFramesInOrder) {
    const auto dir = fresh_dir("interrupt_frames");
    const fs::path err = dir.parent_path() / (dir.filename().string() + ".err");
    // 100000 frames: minutes of rendering even on a fast GPU, so the run is surely cut short.
    const pid_t pid = start({"turntable", "--head", test_head(), "--frame-count",
                             "100000", "--width", "48", "--height", "40", "-o",
                             (dir / "t_####.png").string(), "--quiet"},
                            err);
    interrupt_once_written(pid, dir / "t_0003.png", err);
    if (HasFatalFailure()) return;

    const std::regex frame_name(R"(t_(\d{4})\.png)");
    std::vector<int> numbers;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        std::smatch m;
        ASSERT_TRUE(std::regex_match(name, m, frame_name)) << "left behind: " << name;
        numbers.push_back(std::stoi(m[1]));
        EXPECT_EQ(png_problem(read_bytes(e.path()), 48, 40), "") << name;
    }
    std::sort(numbers.begin(), numbers.end());
    ASSERT_GE(numbers.size(), 3u);
    EXPECT_LT(numbers.size(), 100000u) << "the run was not interrupted";
    for (std::size_t i = 0; i < numbers.size(); ++i) {
        EXPECT_EQ(numbers[i], static_cast<int>(i) + 1) << "frames are numbered without gaps";
    }
    fs::remove_all(dir);
    fs::remove(err);
}

TEST(Interrupt, VideoIsNotLeftHalfWritten) {
    const auto dir = fresh_dir("interrupt_video");
    const fs::path err = dir.parent_path() / (dir.filename().string() + ".err");
    const pid_t pid = start({"turntable", "--head", test_head(), "--frame-count",
                             "100000", "--width", "48", "-o", (dir / "t_####.png").string(),
                             "--video", (dir / "t.mp4").string(), "--quiet"},
                            err);
    // Once frames are on disk ffmpeg has been fed them too: its temporary video exists.
    interrupt_once_written(pid, dir / "t_0005.png", err);
    if (HasFatalFailure()) return;
    std::size_t frames = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(std::regex_match(name, std::regex(R"(t_\d{4}\.png)")))
            << "left behind: " << name;
        ++frames;
    }
    EXPECT_GE(frames, 5u);
    EXPECT_FALSE(fs::exists(dir / "t.mp4"));
    fs::remove_all(dir);
    fs::remove(err);
}
