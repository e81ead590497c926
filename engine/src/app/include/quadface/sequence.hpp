#pragma once
// The output side of every multi-frame job (turntable, play, crowd sequences): frames rendered
// by a callback go to an image sequence named by a frame pattern (through the encode pool, so
// encoding overlaps rendering) and/or to a video through ffmpeg, with progress, Ctrl-C and the
// guarantee that a failed or interrupted run leaves only complete files (no half image, no
// video at all unless it is complete).
#include "quadface/frames.hpp"
#include "quadface/image_io.hpp"
#include "quadface/progress.hpp"
#include "quadface/video.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace quadface {

struct SequenceOutput {
    std::optional<FramePattern> images; ///< image sequence; must hold a placeholder
    std::optional<std::filesystem::path> video;
    VideoOptions video_options;
    ImageWriteOptions image_options;
    unsigned encode_threads = 0; ///< 0: the pool's default
};

struct SequenceReport {
    std::vector<std::string> files; ///< images written, in frame order
    std::string video;              ///< empty when no video was asked for
    std::size_t frames = 0;
    double seconds = 0.0;
};

/// Renders `frames` (frame numbers, in order) with `render(frame, index)` and writes them.
/// Checks every output up front (pattern, extensions, directories, ffmpeg) so that a bad
/// argument fails before the first frame. Interrupts (interrupt.hpp) are polled between frames;
/// on one, queued images are dropped, the video is discarded and Interrupted is thrown.
/// `progress` may be null.
SequenceReport write_sequence(const std::vector<long long>& frames, const SequenceOutput& output,
                              const std::function<ImageRGBA8(long long frame, std::size_t index)>&
                                  render,
                              Progress* progress);

} // namespace quadface
