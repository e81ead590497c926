// quadface fap: writes an MPEG-4 FAP stream for an expression, a Whissell word or a Plutchik
// blend: neutral -> apex -> hold -> release (paper §VI: FDT -> FAP values on the head's FDPs).
#include "cli.hpp"
#include "outputs.hpp"
#include "scene.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/fdt_to_fap.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

namespace quadface::cli {
namespace {

/// Smooth 0 -> 1 -> 1 -> 0 envelope over the clip (smoothstep ramps).
double envelope(double time, double attack, double hold, double release) {
    auto smooth = [](double x) { return x * x * (3.0 - 2.0 * x); };
    if (time < attack) {
        return smooth(time / attack);
    }
    if (time <= attack + hold) {
        return 1.0;
    }
    if (release <= 0.0) {
        return 1.0;
    }
    return smooth(std::max(0.0, 1.0 - (time - attack - hold) / release));
}

int run_fap(const Args& args) {
    if (args.positional().size() != 1) {
        throw_usage("expected one expression, Whissell word or Plutchik dyad");
    }
    const auto output = args.get("output");
    if (!output) {
        throw_usage("-o OUT.fap is required");
    }
    check_output_path(*output);
    const auto values_path = args.get("values");
    if (values_path) {
        check_output_path(*values_path);
    }
    const double t = args.get_double("t", 1.0, 0.0, 10.0);
    const double fps = args.get_double("fps", 25.0, 1.0, 1000.0);
    const double duration = args.get_double("duration", 2.0, 0.04, 3600.0);
    const double attack = args.get_double("attack", 0.25, 0.0, 1.0);
    const double release = args.get_double("release", 0.25, 0.0, 1.0);
    if (attack + release > 1.0) {
        throw_usage("--attack + --release must not exceed 1 (fractions of --duration)");
    }
    const SceneHead head = make_scene_head(load_scene_head(args));
    const Expressions book = load_scene_expressions(args);
    const Resolved target = book.resolve(args.positional()[0], t);
    book.require(target.parts);

    const auto frames = static_cast<std::size_t>(std::llround(duration * fps));
    FapStream stream;
    stream.name = args.positional()[0];
    stream.fps = fps;
    stream.frames.reserve(frames);
    const double attack_s = attack * duration, release_s = release * duration;
    const double hold_s = duration - attack_s - release_s;
    for (std::size_t f = 0; f < frames; ++f) {
        const double time = static_cast<double>(f) / fps;
        const double e = envelope(time, attack_s, hold_s, release_s);
        FapFrame frame = fdt_to_fap(book.blend(target.parts, e), head.neutral);
        for (std::size_t i = 0; i < fap_count; ++i) {
            frame.value[i] = std::round(frame.value[i]);
        }
        stream.frames.push_back(frame);
    }
    write_fap_stream(*output, stream);
    if (values_path) {
        std::vector<NumberedFapFrame> numbered;
        for (std::size_t f = 0; f < stream.frames.size(); ++f) {
            numbered.push_back({static_cast<long long>(f) + 1, stream.frames[f]});
        }
        write_fap_values(*values_path, fps, numbered);
    }

    if (args.has("json")) {
        nlohmann::json report{{"output", *output}, {"frames", frames}, {"fps", fps},
                              {"head", head.name}, {"resolved_as", target.how}};
        for (const auto& part : target.parts) {
            report["apex"].push_back({{"expression", part.expression}, {"t", part.weight}});
        }
        std::cout << report.dump(2) << "\n";
    } else if (!args.has("quiet")) {
        std::cerr << "fap: " << args.positional()[0] << " (" << target.how << "), " << frames
                  << " frames at " << fps << " fps on head '" << head.name << "' -> " << *output
                  << "\n";
    }
    return 0;
}

const Registrar fap_command{Command{
    "fap",
    "write an MPEG-4 FAP stream (.fap) for an expression, a Whissell word or a Plutchik blend",
    "quadface fap EXPRESSION|WORD|DYAD -o OUT.fap [--t 1] [--fps 25] [--duration 2]\n"
    "       [--attack 0.25] [--release 0.25] [--head DIR] [--fdt PATH]\n\n"
    "The clip rises from neutral to the apex over --attack (a fraction of --duration), holds,\n"
    "and returns over --release. FAP values use the standard mapping (displacement along the\n"
    "FAP's direction / FAPU) on the head's neutral feature points.",
    scene_options({{"output", true, "the .fap file to write"},
                   {"t", true, "intensity at the apex (0..10; > 1 exaggerates)"},
                   {"fps", true, "frames per second (default 25)"},
                   {"duration", true, "seconds (default 2)"},
                   {"attack", true, "fraction of the clip spent rising (default 0.25)"},
                   {"release", true, "fraction of the clip spent returning (default 0.25)"},
                   {"values", true, "also write the per-frame FAP values as JSON (the format "
                                    "of quadface play --values)"}}),
    run_fap}};

} // namespace
} // namespace quadface::cli
