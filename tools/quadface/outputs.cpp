#include "outputs.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/frames.hpp"
#include "quadface/image_io.hpp"
#include "quadface/video.hpp"

#include <cstdio>
#include <iostream>

namespace quadface::cli {

std::vector<OptionSpec> sequence_options(std::vector<OptionSpec> options) {
    options.push_back({"output", true,
                       "image sequence pattern: #### = one digit per # (Blender's rule), or "
                       "%04d; png, exr, tif or jpg"});
    options.push_back({"frames", true, "frames to render: 1-120, 1-120x2,200, 7 (default all)"});
    options.push_back({"video", true, "also (or only) write a video through ffmpeg: .mp4/.mov/.mkv"});
    options.push_back({"fps", true, "frame rate of the video"});
    options.push_back({"crf", true, "x264 quality 0-51, lower is better (default 20)"});
    options.push_back({"png-level", true, "PNG zlib level 0-9 (default 1: fast)"});
    options.push_back({"encode-threads", true, "image encoder threads (default cores - 1)"});
    return options;
}

std::vector<long long> selected_frames(const Args& args, long long first, long long count) {
    const long long last = first + count - 1;
    auto text = args.get("frames");
    if (!text) {
        std::vector<long long> all;
        for (long long f = first; f <= last; ++f) {
            all.push_back(f);
        }
        return all;
    }
    std::vector<long long> frames = parse_frame_range(*text);
    for (long long f : frames) {
        if (f < first || f > last) {
            throw_usage("--frames: frame " + std::to_string(f) + " is outside this job's frames " +
                        std::to_string(first) + "-" + std::to_string(last));
        }
    }
    return frames;
}

SequenceOutput sequence_output(const Args& args, double default_fps, long long first_frame) {
    SequenceOutput out;
    if (auto pattern = args.get("output")) {
        out.images = FramePattern(*pattern);
    }
    if (auto video = args.get("video")) {
        out.video = *video;
    }
    if (!out.images && !out.video) {
        throw_usage("no output: give -o name_####.png (an image sequence) or --video out.mp4");
    }
    out.video_options.fps = args.get_double("fps", default_fps, 0.001, 1000.0);
    out.video_options.crf = static_cast<int>(args.get_int("crf", 20, 0, 51));
    out.image_options.png_compression = static_cast<int>(args.get_int("png-level", 1, 0, 9));
    out.encode_threads = static_cast<unsigned>(args.get_int("encode-threads", 0, 0, 64));
    if (out.images) {
        out.images->require_placeholder("-o");
        check_image_extension(out.images->resolve(first_frame));
        check_output_path(out.images->resolve(first_frame));
    }
    if (out.video) {
        check_video_output(*out.video);
    }
    return out;
}

Progress make_progress(const Args& args, std::size_t total, const std::string& what) {
    return Progress(total, what, progress_mode_for(stderr, args.has("quiet")), stderr);
}

void print_summary(const Args& args, const std::string& command, const SequenceReport& report,
                   const nlohmann::json& extra) {
    if (!args.has("json")) {
        if (!args.has("quiet")) {
            std::fprintf(stderr, "%s: %zu frames in %.2f s", command.c_str(), report.frames,
                         report.seconds);
            if (!report.files.empty()) {
                std::fprintf(stderr, ", %s .. %s", report.files.front().c_str(),
                             report.files.back().c_str());
            }
            if (!report.video.empty()) {
                std::fprintf(stderr, ", video %s", report.video.c_str());
            }
            std::fprintf(stderr, "\n");
        }
        return;
    }
    nlohmann::json summary = {
        {"command", command},
        {"frames", report.frames},
        {"seconds", report.seconds},
        {"fps", report.seconds > 0.0 ? static_cast<double>(report.frames) / report.seconds : 0.0},
        {"files", report.files},
        {"video", report.video.empty() ? nlohmann::json(nullptr) : nlohmann::json(report.video)},
    };
    for (const auto& [key, value] : extra.items()) {
        summary[key] = value;
    }
    std::cout << summary.dump(2) << "\n";
}

void write_fap_values(const std::string& path, double fps,
                      const std::vector<NumberedFapFrame>& frames) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& numbered : frames) {
        nlohmann::json faps = nlohmann::json::object();
        for (int number = 1; number <= static_cast<int>(fap_count); ++number) {
            if (numbered.faps.has(number)) {
                // + 0.0 turns a rounded -0 into 0: both are the .fap file's "0".
                faps[std::to_string(number)] = numbered.faps.get(number) + 0.0;
            }
        }
        list.push_back({{"frame", numbered.frame}, {"faps", std::move(faps)}});
    }
    write_file_atomically(path, nlohmann::json{{"fps", fps}, {"frames", std::move(list)}}.dump(1) +
                                    "\n");
}

} // namespace quadface::cli
