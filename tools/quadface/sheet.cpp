// `quadface sheet`: a labelled grid of expressions (rows) by intensity, Whissell word or
// Plutchik blend (columns), in one image. The README's main job.
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/affect.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/image_io.hpp"
#include "quadface/jobs.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace quadface::cli {
namespace {

int run_sheet(const Args& args) {
    if (!args.positional().empty()) {
        throw_usage("unexpected argument '" + args.positional().front() + "'");
    }
    const std::string output = args.get_or("output", "");
    if (output.empty()) {
        throw_usage("-o FILE is required (png, exr, tif or jpg)");
    }
    const int modes = int(args.has("words")) + int(args.has("blends"));
    if (modes > 1 || (modes == 1 && args.has("t") && args.has("words"))) {
        throw_usage("give at most one of --t, --words and --blends for the columns");
    }
    // Everything about the arguments is checked before the head is loaded.
    SheetSpec spec;
    if (auto family = args.get("words")) {
        const auto table = read_whissell_file(scene_expression_files(args).whissell);
        spec = sheet_by_words(table, *family);
    } else if (auto dyads = args.get("blends")) {
        const auto table = read_plutchik_file(scene_expression_files(args).plutchik);
        const double t = args.get_double("t", 1.0, 0.0, 10.0);
        spec = sheet_by_blends(table, parse_name_list(*dyads, "--blends"), t);
    } else {
        const auto rows = args.has("rows") ? parse_name_list(*args.get("rows"), "--rows")
                                           : default_sheet_rows();
        const auto ts = args.has("t") ? parse_number_list(*args.get("t"), "--t", 0.0, 10.0)
                                      : std::vector<double>{0.25, 0.5, 0.75, 1.0, 1.25};
        spec = sheet_by_intensity(rows, ts);
    }
    const std::string view = args.get_or("view", "front");
    if (view == "front") {
        spec.yaw_deg = 0.0;
    } else if (view == "three-quarter") {
        spec.yaw_deg = 30.0;
    } else {
        throw_usage("--view: '" + view + "' is not front or three-quarter");
    }
    spec.yaw_deg = args.get_double("yaw", spec.yaw_deg, -180.0, 180.0);
    spec.pitch_deg = args.get_double("pitch", 0.0, -89.0, 89.0);
    spec.tile = static_cast<std::uint32_t>(args.get_int("tile", 256, 16, 4096));
    spec.layout.pad = static_cast<int>(args.get_int("pad", 16, 0, 512));
    spec.layout.label.size = static_cast<int>(args.get_int("label-size", 20, 6, 200));
    spec.title = args.get_or("title", "");
    check_image_extension(output);
    check_output_path(output);
    ImageWriteOptions write_options;
    write_options.png_compression = static_cast<int>(args.get_int("png-level", 1, 0, 9));

    std::vector<std::string> names;
    for (const auto& cell : spec.cells) {
        for (const auto& part : cell) {
            names.push_back(part.expression);
        }
    }
    const RenderSetup setup = open_render_setup(args, names);
    const ImageRGBA8 sheet = render_sheet(*setup.renderer, setup.library, spec);
    write_image(output, sheet, write_options);
    const double seconds = setup.seconds();
    char line[512];
    std::snprintf(line, sizeof line, "sheet: %zux%zu heads -> %s (%dx%d) in %.2f s",
                  spec.row_labels.size(), spec.column_labels.size(), output.c_str(), sheet.width,
                  sheet.height, seconds);
    print_report(args,
                 {{"command", "sheet"},
                  {"output", output},
                  {"width", sheet.width},
                  {"height", sheet.height},
                  {"rows", spec.row_labels},
                  {"columns", spec.column_labels},
                  {"head", setup.head.name},
                  {"device", setup.renderer->device_description()},
                  {"backend", backend_name(setup.renderer->backend())}, // issue 16: resolved
                  {"seconds", seconds}},
                 line);
    return 0;
}

const Registrar sheet_command{Command{
    "sheet",
    "render a labelled expression sheet: expressions x intensities, words or blends",
    "quadface sheet -o sheet.png [--rows neutral,smile,...] [--t 0.25,0.5,...] "
    "[--words anger | --blends awe,...] [--view front|three-quarter]",
    scene_options({
        {"output", true, "the sheet image (png, exr, tif or jpg)"},
        {"rows", true, "expressions, one row each (default neutral and the paper's six)"},
        {"t", true, "intensities, one column each (default 0.25,0.5,0.75,1,1.25); with "
                    "--blends the blend's intensity"},
        {"words", true, "columns: the Whissell words of this expression, t = a_I/a_E"},
        {"blends", true, "columns: these Plutchik dyads as two-expression blends"},
        {"whissell", true, "Whissell table (default scenes/affect/whissell.json)"},
        {"plutchik", true, "Plutchik table (default scenes/affect/plutchik.json)"},
        {"view", true, "front (default) or three-quarter (yaw 30)"},
        {"yaw", true, "camera yaw in degrees (overrides --view)"},
        {"pitch", true, "camera pitch in degrees"},
        {"tile", true, "pixels per head (default 256)"},
        {"pad", true, "pixels between tiles (default 16)"},
        {"label-size", true, "label text height in pixels (default 20)"},
        {"title", true, "a title line above the sheet (empty: none)", false, true},
        {"png-level", true, "PNG zlib level 0-9 (default 1)"},
    }),
    run_sheet,
}};

} // namespace
} // namespace quadface::cli
