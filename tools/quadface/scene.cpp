#include "scene.hpp"

#include "quadface/error.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace quadface::cli {
namespace fs = std::filesystem;

std::vector<OptionSpec> scene_options(std::vector<OptionSpec> options) {
    options.push_back({"head", true,
                       "head directory made by 'quadface import' (default $QUADFACE_HEAD, else the "
                       "embedded MakeHuman head of the build)"});
    options.push_back({"fdt", true, "FDT file or directory of FDT files (default scenes/fdt)"});
    options.push_back({"device", true, "Vulkan device: index or part of its name"});
    options.push_back({"backend", true,
                       "deformation: auto (default: the faster on this device, today the gpu "
                       "shaders everywhere), gpu or cpu"});
    return look_options(std::move(options));
}

std::vector<OptionSpec> look_options(std::vector<OptionSpec> options) {
    options.push_back({"look", true,
                       "painted (default: the head's skin, brows, lips and eyes) or grey (clay, "
                       "for judging shape)"});
    options.push_back({"light", true,
                       "soft (default: soft key from the front and above, low fill, mid-grey "
                       "background) or three-point (key, fill and rim on a dark background)"});
    options.push_back({"framing", true,
                       "face (the face ~60% of the tile width; the default except for turntables) or "
                       "head (the whole mesh, orbiting its centre, as turntables in profile want; "
                       "their default)"});
    options.push_back({"aa", true,
                       "antialiasing: edge (default: an edge-directed filter over the 1x image, "
                       "~1.15x its cost on lavapipe), msaa (4 samples per pixel; ~3x the 1x "
                       "raster) or off"});
    options.push_back({"samples", true,
                       "multisample antialiasing instead of --aa: 4, 2 or 1 (off; lavapipe has "
                       "no 2x and draws it as 1x with the edge filter)"});
    options.push_back({"lod", true,
                       "on (default: small tiles draw a simplified mesh, deformed on its own "
                       "vertices) or off (always the full mesh)"});
    return options;
}

void apply_look_options(const Args& args, RendererOptions& options,
                        std::string_view default_framing) {
    const std::string look = args.get_or("look", "painted");
    const auto parsed = look_from_name(look);
    if (!parsed)
        throw_usage("--look: '" + look + "' is not painted or grey");
    options.look = *parsed;
    const std::string light = args.get_or("light", "soft");
    const auto rig = light_rig_from_name(light);
    if (!rig)
        throw_usage("--light: '" + light + "' is not soft or three-point");
    options.light = *rig;
    const std::string framing = args.get_or("framing", std::string(default_framing));
    if (framing != "face" && framing != "head")
        throw_usage("--framing: '" + framing + "' is not face or head");
    options.face_fraction = framing == "face" ? 0.6 : 0.0;
    if (args.has("aa") && args.has("samples"))
        throw_usage("--aa and --samples both choose the antialiasing: give one");
    if (args.has("samples")) {
        const auto samples = args.get_int("samples", 1, 1, 4);
        if (samples == 3)
            throw_usage("--samples: 3 is not 1, 2 or 4");
        options.samples = static_cast<unsigned>(samples);
        options.edge_aa = samples != 1;
    } else {
        const std::string aa = args.get_or("aa", "edge");
        if (aa != "edge" && aa != "msaa" && aa != "off")
            throw_usage("--aa: '" + aa + "' is not edge, msaa or off");
        options.samples = aa == "msaa" ? 4u : 1u;
        options.edge_aa = aa == "edge";
    }
    const std::string lod = args.get_or("lod", "on");
    if (lod != "on" && lod != "off")
        throw_usage("--lod: '" + lod + "' is not on or off");
    options.lod = lod == "on";
}

std::string scene_head_dir(const Args& args) {
    std::string dir;
    if (auto given = args.get("head")) {
        dir = *given;
    } else if (const char* env = std::getenv("QUADFACE_HEAD"); env != nullptr && *env != '\0') {
        dir = env;
    } else {
        // The embedded default: the MakeHuman head the build imports into <build>/heads.
        dir = QUADFACE_DEFAULT_HEAD_DIR;
        if (!fs::exists(fs::path(dir) / "head.json")) {
            throw_input("no head asset in " + dir +
                        ": build the default head (cmake --build build) or make one with "
                        "'quadface import makehuman -o DIR' and pass --head DIR");
        }
    }
    if (!fs::is_directory(dir)) {
        throw_input(dir + ": not a head directory (make one with 'quadface import')");
    }
    return dir;
}

HeadAsset load_scene_head(const Args& args) { return load_head(scene_head_dir(args)); }

namespace {

bool has_json_files(const fs::path& dir) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (entry.path().extension() == ".json") {
            return true;
        }
    }
    return false;
}

} // namespace

ExpressionFiles scene_expression_files(const Args& args) {
    ExpressionFiles files;
    if (auto given = args.get("fdt")) {
        files.fdt = *given;
    } else if (has_json_files(data_dir() + "/fdt")) {
        files.fdt = data_dir() + "/fdt";
    }
    files.whissell = args.get_or("whissell", data_dir() + "/affect/whissell.json");
    files.plutchik = args.get_or("plutchik", data_dir() + "/affect/plutchik.json");
    return files;
}

FdtLibrary load_scene_library(const Args& args) {
    const std::string path = scene_expression_files(args).fdt;
    return path.empty() ? FdtLibrary{} : load_fdt_library(path);
}

Expressions load_scene_expressions(const Args& args) {
    return Expressions::load(scene_expression_files(args));
}

DeformBackend scene_backend(const Args& args) {
    const std::string backend = args.get_or("backend", "auto");
    if (const auto b = backend_from_name(backend)) {
        return *b;
    }
    throw_usage("--backend: '" + backend + "' is not auto, gpu or cpu");
}

std::unique_ptr<Renderer> make_scene_renderer(const HeadAsset& head, const Args& args,
                                              std::string_view default_framing) {
    RendererOptions options;
    options.device = args.get_or("device", "");
    options.backend = scene_backend(args);
    apply_look_options(args, options, default_framing);
    auto renderer =
        on_device_flag(args, [&] { return std::make_unique<Renderer>(head, options); });
    if (!args.has("quiet") && !args.has("json")) {
        std::fprintf(stderr, "device: %s\n", renderer->device_description().c_str());
    }
    return renderer;
}

RenderSetup open_render_setup(const Args& args, const std::vector<std::string>& expressions,
                              std::string_view default_framing) {
    RenderSetup setup =
        load_render_setup({scene_head_dir(args), scene_expression_files(args).fdt, expressions});
    setup.renderer = make_scene_renderer(setup.head, args, default_framing);
    return setup;
}

void print_report(const Args& args, const nlohmann::json& report, const std::string& line) {
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
    } else if (!args.has("quiet")) {
        std::cerr << line << "\n";
    }
}

} // namespace quadface::cli
