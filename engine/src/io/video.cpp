#include "quadface/video.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "extension.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <sstream>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace quadface {
namespace fs = std::filesystem;

namespace {

/// ffmpeg's muxer name for the extension; the temporary name has no usable extension.
std::string muxer_for(const fs::path& path) {
    const std::string ext = detail::lower_extension(path);
    if (ext == ".mp4") {
        return "mp4";
    }
    if (ext == ".mov") {
        return "mov";
    }
    if (ext == ".mkv") {
        return "matroska";
    }
    throw_usage(path.string() + ": unknown video extension '" + ext + "' (use .mp4, .mov or .mkv)");
}

std::string format_fps(double fps) {
    std::ostringstream out;
    out.precision(10);
    out << fps;
    return out.str();
}

} // namespace

std::string find_on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (path == nullptr) {
        return {};
    }
    std::string_view rest(path);
    while (true) {
        const std::size_t colon = rest.find(':');
        std::string dir(rest.substr(0, colon));
        if (dir.empty()) {
            dir = ".";
        }
        const std::string candidate = dir + "/" + program;
        if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) {
            return candidate;
        }
        if (colon == std::string_view::npos) {
            return {};
        }
        rest = rest.substr(colon + 1);
    }
}

void check_video_output(const fs::path& path) {
    (void)muxer_for(path);
    check_output_path(path);
    if (find_on_path("ffmpeg").empty()) {
        throw_usage("ffmpeg not found: install the ffmpeg package (needed for " + path.string() +
                    ")");
    }
}

VideoWriter::VideoWriter(fs::path path, int width, int height, VideoOptions options)
    : path_(std::move(path)), width_(width), height_(height) {
    if (width <= 0 || height <= 0) {
        throw_usage(path_.string() + ": video frame size " + std::to_string(width) + "x" +
                    std::to_string(height) + " is empty");
    }
    if (!(options.fps > 0.0) || options.fps > 1000.0) {
        throw_usage(path_.string() + ": fps " + format_fps(options.fps) +
                    " is out of range (0, 1000]");
    }
    if (options.crf < 0 || options.crf > 51) {
        throw_usage(path_.string() + ": crf " + std::to_string(options.crf) +
                    " is out of range [0, 51]");
    }
    const std::string muxer = muxer_for(path_);
    check_video_output(path_);
    const std::string ffmpeg = find_on_path("ffmpeg");
    create_output_parent(path_); // only now that a first frame exists (atomic_file.hpp)
    temp_ = path_;
    temp_ += ".tmp-" + std::to_string(::getpid());
    // The log lives outside the output folder, so that folder only ever holds finished files
    // and our own temporary video.
    static std::atomic<unsigned> counter{0};
    log_ = fs::temp_directory_path() /
           ("quadface-ffmpeg-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
            ".log");

    std::vector<std::string> args = {
        ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
        "-f", "rawvideo", "-pix_fmt", "rgba", "-s",
        std::to_string(width) + "x" + std::to_string(height), "-framerate",
        format_fps(options.fps), "-i", "pipe:0",
        // yuv420p needs even sizes; pad odd ones with one black row/column.
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", options.preset,
        "-crf", std::to_string(options.crf), "-pix_fmt", "yuv420p"};
    if (muxer != "matroska") {
        args.insert(args.end(), {"-movflags", "+faststart"}); // playable while downloading
    }
    args.insert(args.end(), {"-f", muxer, temp_.string()});
    std::vector<char*> argv;
    for (const auto& a : args) {
        argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);

    // A socket rather than a pipe: send(MSG_NOSIGNAL) reports a dead ffmpeg as EPIPE instead of
    // killing us with SIGPIPE, without touching the process's signal dispositions.
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
        throw Error(ErrorKind::Runtime, std::string("cannot create pipe to ffmpeg: ") +
                                            std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    // Its own process group: Ctrl-C reaches only us, and we decide what happens to the video.
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    const int rc = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(fds[1]);
    if (rc != 0) {
        ::close(fds[0]);
        pid_ = -1;
        std::error_code ec;
        fs::remove(log_, ec);
        throw Error(ErrorKind::Runtime, "cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    fd_ = fds[0];
}

VideoWriter::~VideoWriter() { abort(); }

std::string VideoWriter::ffmpeg_log_tail() const {
    std::ifstream in(log_);
    std::string line;
    std::string last;
    while (std::getline(in, line)) {
        if (!line.empty()) {
            last = line;
        }
    }
    return last.empty() ? "no message" : last;
}

void VideoWriter::fail(const std::string& problem) {
    const std::string tail = ffmpeg_log_tail();
    abort();
    throw Error(ErrorKind::Runtime, path_.string() + ": " + problem + " (ffmpeg: " + tail + ")");
}

void VideoWriter::write_frame(const ImageRGBA8& frame) {
    if (fd_ < 0) {
        throw Error(ErrorKind::Runtime, path_.string() + ": video is already closed");
    }
    if (frame.width != width_ || frame.height != height_ ||
        frame.pixels.size() != static_cast<std::size_t>(width_) *
                                   static_cast<std::size_t>(height_) * 4) {
        throw Error(ErrorKind::Runtime, path_.string() + ": frame is " +
                                            std::to_string(frame.width) + "x" +
                                            std::to_string(frame.height) + ", the video is " +
                                            std::to_string(width_) + "x" + std::to_string(height_));
    }
    const std::uint8_t* data = frame.pixels.data();
    std::size_t left = frame.pixels.size();
    while (left > 0) {
        const ssize_t n = ::send(fd_, data, left, MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            fail("ffmpeg stopped reading frames");
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    ++frames_;
}

void VideoWriter::finish() {
    if (fd_ < 0) {
        throw Error(ErrorKind::Runtime, path_.string() + ": video is already closed");
    }
    ::close(fd_);
    fd_ = -1;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fail("ffmpeg failed" + (WIFEXITED(status)
                                    ? " with exit code " + std::to_string(WEXITSTATUS(status))
                                    : std::string(" (killed by a signal)")));
    }
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) {
        abort();
        throw Error(ErrorKind::Output, path_.string() + ": cannot rename into place: " +
                                           ec.message());
    }
    fs::remove(log_, ec);
}

void VideoWriter::abort() noexcept {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    if (pid_ > 0) {
        ::kill(pid_, SIGTERM);
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        pid_ = -1;
    }
    std::error_code ec;
    fs::remove(temp_, ec);
    fs::remove(log_, ec);
}

} // namespace quadface
