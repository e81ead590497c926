#pragma once
// The command line's side of the application layer's scene (quadface/scene.hpp): which head,
// FDT library, affect tables and device the flags name, and a Renderer on that device. Options
// are shared so that job files use the same keys for every job type.
#include "cli.hpp"

#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/renderer.hpp"
#include "quadface/scene.hpp"

#include "quadface/error.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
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
/// --fdt (a file or a directory of FDT files), else scenes/fdt when it exists, else empty (only
/// "neutral" is then known).
FdtLibrary load_scene_library(const Args& args);
/// load_scene_library with the affect tables: --whissell / --plutchik where the command has them,
/// else scenes/affect/whissell.json and plutchik.json.
Expressions load_scene_expressions(const Args& args);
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

/// What a rendering command sets up before its first frame: the head, the FDT library and a
/// Renderer on the device the flags name, timed from the start of loading.
struct RenderSetup {
    HeadAsset head;
    FdtLibrary library;
    std::unique_ptr<Renderer> renderer;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    double seconds() const;
};

/// Loads the head and the library, checks that every name of `expressions` has an FDT (so an
/// unknown name fails before the device is opened), then makes the renderer.
RenderSetup open_render_setup(const Args& args, const std::vector<std::string>& expressions,
                              std::string_view default_framing = "face");

/// The end of a command: `report` on stdout with --json, else `line` on stderr unless --quiet.
void print_report(const Args& args, const nlohmann::json& report, const std::string& line);

} // namespace quadface::cli
