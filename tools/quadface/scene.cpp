#include "scene.hpp"

#include "quadface/error.hpp"
#include "quadface/jobs.hpp"

#include <cstdlib>
#include <filesystem>

namespace quadface::cli {
namespace fs = std::filesystem;

std::vector<OptionSpec> scene_options(std::vector<OptionSpec> options) {
    options.push_back({"head", true,
                       "head directory made by 'quadface import' (default $QUADFACE_HEAD, else the "
                       "embedded MakeHuman head of the build)"});
    options.push_back({"fdt", true, "FDT file or directory of FDT files (default scenes/fdt)"});
    options.push_back({"device", true, "Vulkan device: index or part of its name"});
    options.push_back({"backend", true, "deformation on the gpu (default) or the cpu"});
    return options;
}

HeadAsset load_scene_head(const Args& args) {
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
    return load_head(dir);
}

FdtLibrary load_scene_library(const Args& args) {
    if (auto given = args.get("fdt")) {
        return load_fdt_library(*given);
    }
    const std::string dir = data_dir() + "/fdt";
    if (fs::is_directory(dir)) {
        return load_fdt_library(dir);
    }
    return {};
}

std::unique_ptr<Renderer> make_scene_renderer(const HeadAsset& head, const Args& args) {
    RendererOptions options;
    options.device = args.get_or("device", "");
    const std::string backend = args.get_or("backend", "gpu");
    if (backend == "gpu") {
        options.backend = DeformBackend::Gpu;
    } else if (backend == "cpu") {
        options.backend = DeformBackend::Cpu;
    } else {
        throw_usage("--backend: '" + backend + "' is not gpu or cpu");
    }
    options.fap_axes = fap_axes_for(head);
    auto renderer = std::make_unique<Renderer>(head, options);
    if (!args.has("quiet") && !args.has("json")) {
        std::fprintf(stderr, "device: %s\n", renderer->device_description().c_str());
    }
    return renderer;
}

} // namespace quadface::cli
