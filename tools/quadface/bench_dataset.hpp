#pragma once
// The dataset row of `quadface bench` (issue 19): samples per second of `quadface dataset` at
// 256², labels included (render, depth-buffer visibility, label JSON, PNG encode and the atomic
// writes), on the scene head with the bench's backend.
#include "cli.hpp"

#include "quadface/head.hpp"

#include <nlohmann/json.hpp>

namespace quadface::cli {

/// Runs a warm-up dataset, then `samples` timed ones into a scratch folder (removed after), and
/// appends {"samples", "size", "seconds", "samples_per_s", "device", "backend"} to `report`.
void dataset_bench(const Args& args, const HeadAsset& head, std::uint64_t samples, bool human,
                   nlohmann::json& report);

} // namespace quadface::cli
