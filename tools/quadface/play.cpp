// `quadface play IN.fap`: renders an MPEG-4 FAP stream at its own frame rate to an image
// sequence and/or a video. FAPs the head cannot show are reported once and left out.
#include "cli.hpp"
#include "outputs.hpp"
#include "scene.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/interrupt.hpp"
#include "quadface/jobs.hpp"

#include <cstdio>

namespace quadface::cli {
namespace {

int run_play(const Args& args) {
    if (args.positional().size() != 1) {
        throw_usage("expected one FAP stream (IN.fap)");
    }
    const std::string& input = args.positional().front();
    const FapStream stream = read_fap_stream(input);
    if (stream.frames.empty()) {
        throw_input(input + ": the stream has no frames");
    }
    if (stream.fps_assumed && !args.has("quiet")) {
        // A headerless stream (SEMAINE's) gives no rate: 25 fps is a guess the user should know.
        std::fprintf(stderr, "play: %s has no header line; its frame rate is assumed to be %g fps\n",
                     input.c_str(), stream.fps);
    }
    const auto width = static_cast<std::uint32_t>(args.get_int("width", 512, 16, 8192));
    const auto height = static_cast<std::uint32_t>(args.get_int("height", width, 16, 8192));
    const double yaw = args.get_double("yaw", 0.0, -180.0, 180.0);
    const double pitch = args.get_double("pitch", 0.0, -89.0, 89.0);
    const auto count = static_cast<long long>(stream.frames.size());
    const auto frames = selected_frames(args, 1, count);
    const SequenceOutput output = sequence_output(args, stream.fps, frames.front());
    const auto values_path = args.get("values");
    if (values_path) {
        check_output_path(*values_path);
    }

    const HeadAsset head = load_scene_head(args);
    const std::vector<int> dropped = unshowable_faps(head, stream);
    if (!dropped.empty() && !args.has("quiet")) {
        std::string names;
        for (int number : dropped) {
            names += (names.empty() ? "" : ", ") + std::to_string(number) + " " +
                     std::string(fap_info(number).name);
        }
        std::fprintf(stderr, "play: head '%s' cannot show FAP%s %s; %s ignored\n",
                     head.name.c_str(), dropped.size() > 1 ? "s" : "", names.c_str(),
                     dropped.size() > 1 ? "they are" : "it is");
    }
    // The values each frame is rendered with, after the unshowable FAPs are dropped.
    std::vector<NumberedFapFrame> played;
    played.reserve(frames.size());
    for (const long long frame : frames) {
        played.push_back(
            {frame, without_faps(stream.frames[static_cast<std::size_t>(frame - 1)], dropped)});
    }
    auto renderer = make_scene_renderer(head, args);
    install_interrupt_handler();
    Progress progress = make_progress(args, frames.size(), "play");
    const auto report = write_sequence(
        frames, output,
        [&](long long, std::size_t index) {
            HeadInstance instance;
            instance.faps = played[index].faps;
            instance.yaw_deg = yaw;
            instance.pitch_deg = pitch;
            return renderer->render(std::span(&instance, 1), {width, height, 1});
        },
        &progress);
    if (values_path) {
        write_fap_values(*values_path, stream.fps, played);
    }
    print_summary(args, "play", report,
                  {{"input", input},
                   {"stream_fps", stream.fps},
                   {"fps_assumed", stream.fps_assumed},
                   {"ignored_faps", dropped}});
    return 0;
}

const Registrar play_command{Command{
    "play",
    "render an MPEG-4 FAP stream (.fap) at its own frame rate to images or a video",
    "quadface play IN.fap -o frame_####.png | --video out.mp4 [--frames 1-100]",
    scene_options(sequence_options({
        {"width", true, "frame width in pixels (default 512)"},
        {"height", true, "frame height in pixels (default = width)"},
        {"yaw", true, "camera yaw, degrees"},
        {"pitch", true, "camera pitch, degrees"},
        {"values", true, "also write the FAP values each frame was rendered with as JSON "
                         "(the format of quadface fap --values)"},
    })),
    run_play,
}};

} // namespace
} // namespace quadface::cli
