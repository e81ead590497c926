#pragma once
// Video through ffmpeg run as a subprocess: raw RGBA frames go down a pipe to libx264 (yuv420p,
// so every player opens it). Piping raw frames skips the per-frame PNG encode that dominates on
// lavapipe (reference/lavapipe.md §6). The video is written to a temporary name and renamed when
// ffmpeg succeeds, so a failed or interrupted run leaves no half video.
#include "quadface/image_io.hpp"

#include <filesystem>
#include <string>
#include <sys/types.h>

namespace quadface {

struct VideoOptions {
    double fps = 30.0;
    int crf = 20;                      ///< x264 quality, 0..51 (lower is better)
    std::string preset = "veryfast";   ///< x264 preset; ~2x faster than medium, same quality class
};

/// Full path of `program` found on $PATH, or empty.
std::string find_on_path(const std::string& program);

/// Checks the video output before any frame is rendered: extension .mp4, .mov or .mkv
/// (Error(Usage)), writable directory (Error(Output)), ffmpeg on $PATH (Error(Usage):
/// "ffmpeg not found: install the ffmpeg package").
void check_video_output(const std::filesystem::path& path);

class VideoWriter {
public:
    /// Starts ffmpeg. Width and height are those of every frame (odd sizes are padded by one
    /// black row/column, as yuv420p needs even sizes).
    VideoWriter(std::filesystem::path path, int width, int height, VideoOptions options = {});
    ~VideoWriter(); ///< without finish(): stops ffmpeg and removes the temporary file
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Sends one frame; its size must match. Error(Runtime) with ffmpeg's last message if it died.
    void write_frame(const ImageRGBA8& frame);
    /// Closes the stream, waits for ffmpeg and renames the video into place.
    void finish();
    /// Stops ffmpeg and removes the temporary file. Does not throw.
    void abort() noexcept;

    std::size_t frames_written() const { return frames_; }

private:
    [[noreturn]] void fail(const std::string& problem);
    std::string ffmpeg_log_tail() const;

    std::filesystem::path path_;
    std::filesystem::path temp_;
    std::filesystem::path log_;
    int width_;
    int height_;
    int fd_ = -1;
    pid_t pid_ = -1;
    std::size_t frames_ = 0;
};

} // namespace quadface
