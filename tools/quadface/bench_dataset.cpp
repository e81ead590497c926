#include "bench_dataset.hpp"
#include "scene.hpp"

#include "quadface/dataset.hpp"
#include "quadface/facs_prototypes.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <unistd.h>

namespace quadface::cli {
namespace fs = std::filesystem;

void dataset_bench(const Args& args, const HeadAsset& head, std::uint64_t samples, bool human,
                   nlohmann::json& report) {
    // The example spec's distributions (scenes/datasets/balanced-six.json), one light: what a
    // user's dataset costs per sample, not the cost of building a second renderer.
    const std::string spec_text = R"({"count": )" + std::to_string(samples) + R"(, "seed": 19,
        "expression": {"choice": ["neutral", "smile", "sad", "fear", "surprise", "anger",
                                  "disgust"], "balanced": true},
        "t": {"uniform": [0.4, 1.2]}, "yaw": {"normal": [0, 20], "range": [-60, 60]},
        "pitch": {"normal": [0, 7], "range": [-20, 20]}, "roll": {"normal": [0, 5]},
        "size": 256})";
    const DatasetSpec spec = parse_dataset_spec(spec_text, "bench dataset spec");
    const Expressions expressions = load_scene_expressions(args);
    check_dataset_names(spec, expressions, IdentityBasis{}, head.name);
    const SceneHead scene_head = make_scene_head(head);
    FacsPrototypes facs;
    const std::string facs_path = data_dir() + "/expressions/facs-prototypes.json";
    if (fs::is_regular_file(facs_path)) facs = load_facs_prototypes(facs_path);
    const LabelContext context{&scene_head, &expressions, facs.empty() ? nullptr : &facs, 6};
    std::unique_ptr<Renderer> renderer = make_scene_renderer(head, args);
    const RendererFor renderer_for = [&](const std::string&, const std::string&) -> Renderer& {
        return *renderer;
    };
    const fs::path dir =
        fs::temp_directory_path() / ("quadface-bench-dataset-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    DatasetRun run;
    // Warm-up: lavapipe compiles its pipelines at the first frame of each tile size.
    DatasetSpec warm = parse_dataset_spec(R"({"count": 16, "size": 256})", "bench warm-up");
    run.dir = dir / "warm";
    (void)run_dataset(warm, run, context, renderer_for);
    run.dir = dir / "timed";
    const auto start = std::chrono::steady_clock::now();
    const DatasetResult result = run_dataset(spec, run, context, renderer_for);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::error_code ec;
    fs::remove_all(dir, ec);
    const double rate = static_cast<double>(result.rendered) / seconds;
    report["dataset"] = nlohmann::json::array();
    report["dataset"].push_back({{"samples", result.rendered},
                                 {"size", 256},
                                 {"seconds", seconds},
                                 {"samples_per_s", rate},
                                 {"device", renderer->device_description()},
                                 {"backend", backend_name(renderer->backend())}});
    if (human) {
        std::printf("\ndataset %llu samples at 256x256, labels and merge included: %.2f s, "
                    "%.2f samples/s\n",
                    static_cast<unsigned long long>(result.rendered), seconds, rate);
        std::fflush(stdout);
    }
}

} // namespace quadface::cli
