// `quadface turntable`: one expression coming and going (or swept, or held) while the camera
// orbits; an image sequence named by a frame pattern and/or a video through ffmpeg.
#include "cli.hpp"
#include "outputs.hpp"
#include "scene.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/interrupt.hpp"
#include "quadface/jobs.hpp"

namespace quadface::cli {
namespace {

int run_turntable(const Args& args) {
    if (!args.positional().empty()) {
        throw_usage("unexpected argument '" + args.positional().front() + "'");
    }
    TurntableSpec spec;
    spec.frame_count = args.get_int("frame-count", 120, 1, 1'000'000);
    const std::string motion = args.get_or("motion", "pulse");
    if (motion == "pulse") {
        spec.motion = TurntableMotion::Pulse;
    } else if (motion == "sweep") {
        spec.motion = TurntableMotion::Sweep;
    } else if (motion == "hold") {
        spec.motion = TurntableMotion::Hold;
    } else {
        throw_usage("--motion: '" + motion + "' is not pulse, sweep or hold");
    }
    spec.peak_t = args.get_double("t", 1.0, 0.0, 10.0);
    spec.t_from = args.get_double("t-from", 0.0, 0.0, 10.0);
    spec.t_to = args.get_double("t-to", spec.peak_t, 0.0, 10.0);
    spec.yaw_from = args.get_double("yaw-from", 0.0, -3600.0, 3600.0);
    spec.yaw_to = args.get_double("yaw-to", spec.yaw_from + 360.0, -3600.0, 3600.0);
    spec.pitch = args.get_double("pitch", 0.0, -89.0, 89.0);
    validate(spec);
    const auto width = static_cast<std::uint32_t>(args.get_int("width", 512, 16, 8192));
    const auto height = static_cast<std::uint32_t>(args.get_int("height", width, 16, 8192));
    const std::string expression = args.get_or("expression", "smile");
    // Frames are numbered from 1, as Blender and ffmpeg's image2 muxer number them.
    const auto frames = selected_frames(args, 1, spec.frame_count);
    const SequenceOutput output = sequence_output(args, 30.0, frames.front());

    const RenderSetup setup = open_render_setup(args, {expression}, "head");
    const Fdt& fdt = expression_fdt(setup.library, expression);
    Renderer* renderer = setup.renderer.get();
    if (!args.has("quiet") && !args.has("json") && output.images) {
        std::fprintf(stderr, "turntable: %zu frames -> %s\n", frames.size(),
                     output.images->printf_form().c_str());
    }
    install_interrupt_handler();
    Progress progress = make_progress(args, frames.size(), "turntable");
    // Rendered ahead: the device works on the next frames while this one is encoded.
    TurntableFrames ahead(*renderer, fdt, spec, frames, 1, width, height);
    const auto report = write_sequence(
        frames, output, [&](long long, std::size_t index) { return ahead.image(index); },
        &progress);
    print_summary(args, "turntable", report,
                  {{"expression", expression}, {"width", width}, {"height", height}});
    return 0;
}

const Registrar turntable_command{Command{
    "turntable",
    "render an orbiting camera around an expression as an image sequence or video",
    "quadface turntable [--expression smile] [--frame-count 120] -o turn_####.png "
    "[--video turn.mp4 --fps 30] [--frames 1-120]",
    scene_options(sequence_options({
        {"expression", true, "the expression (default smile)"},
        {"motion", true, "pulse: neutral -> expression -> neutral (default); sweep: t from "
                         "--t-from to --t-to; hold: constant --t"},
        {"t", true, "peak intensity (default 1)"},
        {"t-from", true, "sweep start intensity (default 0)"},
        {"t-to", true, "sweep end intensity (default --t)"},
        {"yaw-from", true, "camera yaw at the first frame, degrees (default 0)"},
        {"yaw-to", true, "camera yaw at the last frame (default yaw-from + 360: a full orbit)"},
        {"pitch", true, "camera pitch, degrees"},
        {"frame-count", true, "frames in the whole turntable, numbered from 1 (default 120)"},
        {"width", true, "frame width in pixels (default 512)"},
        {"height", true, "frame height in pixels (default = width)"},
    })),
    run_turntable,
}};

} // namespace
} // namespace quadface::cli
