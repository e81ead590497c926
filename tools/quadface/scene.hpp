#pragma once
// The command line's side of the application layer's scene (quadface/scene.hpp): which head,
// FDT library, affect tables and device the flags name, and a Renderer on that device. Options
// are shared so that job files use the same keys for every job type.
#include "cli.hpp"

#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/render_setup.hpp"
#include "quadface/renderer.hpp"
#include "quadface/scene.hpp"

#include "quadface/error.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <string_view>

namespace quadface::cli {

/// --head DIR, --fdt PATH, --device N|NAME, --backend gpu|cpu.
std::vector<OptionSpec> scene_options(std::vector<OptionSpec> options);

/// --look painted|grey, --light soft|three-point, --framing face|head (issue 9).
std::vector<OptionSpec> look_options(std::vector<OptionSpec> options);
/// Reads the look_options into `options`; Error(Usage) for values that are none of those.
/// `default_framing` ("face" or "head") applies when --framing is not given.
void apply_look_options(const Args& args, RendererOptions& options,
                        std::string_view default_framing = "face");

/// --head, else $QUADFACE_HEAD, else the embedded default head the build imports
/// (<build>/heads/makehuman).
/// Error(Input) telling how to make one when there is none.
HeadAsset load_scene_head(const Args& args);
/// The directory load_scene_head reads, checked to be a directory.
std::string scene_head_dir(const Args& args);
/// The expression data the flags name: --fdt (a file or a directory of FDT files), else
/// scenes/fdt when it holds FDTs, else none (only "neutral" is then known); --whissell /
/// --plutchik where the command has them, else scenes/affect/whissell.json and plutchik.json.
ExpressionFiles scene_expression_files(const Args& args);
/// The library of scene_expression_files (empty when none).
FdtLibrary load_scene_library(const Args& args);
/// The library with the affect tables.
Expressions load_scene_expressions(const Args& args);
/// --backend gpu|cpu (default gpu); Error(Usage) otherwise.
DeformBackend scene_backend(const Args& args);
/// Runs `make` (something that opens the --device: a Renderer, the server). The engine names a
/// device that matches nothing; the command line adds its flag.
template <typename Make>
auto on_device_flag(const Args& args, Make&& make) -> decltype(make()) {
    try {
        return make();
    } catch (const Error& e) {
        if (e.kind() == ErrorKind::Usage && args.has("device")) {
            throw Error(e.kind(), "--device " + std::string(e.what()));
        }
        throw;
    }
}

/// A turntable passes "head": face framing centres the face, which swings out of a profile view.
std::unique_ptr<Renderer> make_scene_renderer(const HeadAsset& head, const Args& args,
                                              std::string_view default_framing = "face");

/// The application layer's render setup (quadface/render_setup.hpp) of the head and FDTs the flags
/// name, every name of `expressions` checked before the renderer opens on the --device.
RenderSetup open_render_setup(const Args& args, const std::vector<std::string>& expressions,
                              std::string_view default_framing = "face");

/// The end of a command: `report` on stdout with --json, else `line` on stderr unless --quiet.
void print_report(const Args& args, const nlohmann::json& report, const std::string& line);

} // namespace quadface::cli
