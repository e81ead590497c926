#pragma once
// The single-image setup every rendering command shares (issue 17): the head and the FDT library
// with the command's expressions checked, then a Renderer. The front end makes the Renderer (on
// the device it was asked for, naming its own flag in the device's errors alone) after
// load_render_setup, so that a bad file or an unknown expression fails before the device opens.
// Timed from the start of loading for the summary line.
#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/renderer.hpp"

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace quadface {

/// Where the head and the FDTs lie, and the expressions the command will ask for.
struct RenderRequest {
    std::string head_dir;
    std::string fdt_path; ///< a file or a directory of FDTs; "" = no library (only neutral)
    std::vector<std::string> expressions;
};

struct RenderSetup {
    HeadAsset head;
    FdtLibrary library;
    std::unique_ptr<Renderer> renderer; ///< null until the front end opens it on its device
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    /// Since the start of loading.
    double seconds() const;
};

/// The head and the library, every expression of the request checked: Error(Input) naming the file
/// for a bad head or FDT, Error(Usage) listing the library's names for an expression it lacks.
RenderSetup load_render_setup(const RenderRequest& request);

} // namespace quadface
