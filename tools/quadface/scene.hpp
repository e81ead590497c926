#pragma once
// What every rendering job loads: the head asset, the FDT library, and a Renderer on the chosen
// device. Options are shared so that job files use the same keys for every job type.
#include "cli.hpp"

#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/renderer.hpp"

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
/// A turntable passes "head": face framing centres the face, which swings out of a profile view.
std::unique_ptr<Renderer> make_scene_renderer(const HeadAsset& head, const Args& args,
                                              std::string_view default_framing = "face");

} // namespace quadface::cli
