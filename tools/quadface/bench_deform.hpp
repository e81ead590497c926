#pragma once
// The deformation section of `quadface bench` (issue 6): vertex-heads per second of the Vulkan
// deform.comp dispatch, the head-vectorised CPU kernel and the scalar CPU reference, each beside
// this machine's compute and bandwidth floors measured in the same run.
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/head.hpp"
#include "quadface/machine_floors.hpp"
#include "quadface/renderer.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace quadface::cli {

struct DeformBenchOptions {
    std::vector<std::size_t> head_counts;
    int repeats = 5;
    bool human = true; ///< print a table to stdout as rows complete
};

/// The middle value (the upper one of an even count); 0 for none.
double bench_median(std::vector<double> values);

/// `count` heads cycling through the library's expressions at seeded random intensities
/// 0.2-1.2, as FDTs or (fap_path) as the FAPs fdt_to_fap makes of them.
std::vector<HeadInstance> make_bench_heads(std::size_t count, bool fap_path,
                                           const FdtLibrary& library, const NeutralFace& neutral);

/// Prints the table header for deform_bench rows.
void print_deform_header();

/// Measures the FDT and FAP paths of `head` at every head count, appending one JSON object per
/// (path, head count) to `rows`. The Vulkan number is deform.comp's own timestamp span (the
/// first frame of each case, which pays lavapipe's JIT, is a warm-up), median of `repeats`.
void deform_bench(const HeadAsset& head, const FdtLibrary& library, Renderer& renderer,
                  const MachineFloors& floors, const DeformBenchOptions& options,
                  nlohmann::json& rows);

} // namespace quadface::cli
