#pragma once
// The antialiasing row of `quadface bench` (issue 16): the 64-head 2048² frame at 1x without
// antialiasing, with the edge filter (the default) and at 4x MSAA, interleaved frame by frame
// (A B C A B C ...) so the three see the same load, and each image's distance from the 4x one.
#include "cli.hpp"

#include "quadface/fdt.hpp"
#include "quadface/head.hpp"

#include <nlohmann/json.hpp>

namespace quadface::cli {

/// Appends {"aa", "samples", "raster_ms", "aa_ms", "readback_ms", "device_ms", "cost_vs_1x",
/// "mean_abs_diff_vs_msaa", "pixels_off_vs_msaa"} per setting to `report`.
void aa_bench(const Args& args, const HeadAsset& head, const FdtLibrary& library,
              const NeutralFace& neutral, bool quick, int repeats, bool human,
              nlohmann::json& report);

} // namespace quadface::cli
