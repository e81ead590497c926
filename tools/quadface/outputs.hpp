#pragma once
// Options and reporting shared by the multi-frame jobs (turntable, play, crowd): the frame
// pattern, --frames, --video, progress on stderr and the --json summary on stdout.
#include "cli.hpp"

#include "quadface/mpeg4.hpp"
#include "quadface/progress.hpp"
#include "quadface/sequence.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace quadface::cli {

/// -o/--output PATTERN, --frames RANGE, --video FILE, --fps, --crf, --png-level, --encode-threads.
std::vector<OptionSpec> sequence_options(std::vector<OptionSpec> options);

/// The frames to render: --frames (each within [first, first + count - 1]) or all of them.
std::vector<long long> selected_frames(const Args& args, long long first, long long count);

/// The outputs from the options; `default_fps` is the job's own rate (a .fap stream's).
/// Checked before anything renders: Error(Usage) when neither -o nor --video is given or the
/// pattern has no frame placeholder; the name of `first_frame` must have an image extension and
/// a writable folder, and the video a known container and a writable folder.
SequenceOutput sequence_output(const Args& args, double default_fps, long long first_frame);

/// Bar on a terminal, lines otherwise, nothing with --quiet.
Progress make_progress(const Args& args, std::size_t total, const std::string& what);

/// {"command", "frames", "seconds", "fps", "files", "video"} plus `extra`, printed when --json.
void print_summary(const Args& args, const std::string& command, const SequenceReport& report,
                   const nlohmann::json& extra = nlohmann::json::object());

/// One frame's FAP values as `quadface fap --values` and `quadface play --values` write them.
struct NumberedFapFrame {
    long long frame = 0; ///< 1-based, as in --frames
    FapFrame faps;
};

/// Writes {"fps": F, "frames": [{"frame": N, "faps": {"3": 120, ...}}, ...]} (only the FAPs
/// present in each frame's mask) to `path` atomically. The two commands write the same format
/// so that a stream can be checked to play back to the values it was written with.
void write_fap_values(const std::string& path, double fps,
                      const std::vector<NumberedFapFrame>& frames);

} // namespace quadface::cli
