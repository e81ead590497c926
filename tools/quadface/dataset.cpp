// `quadface dataset SPEC.json -o DIR [--shard I/N] [--force]` and `quadface dataset --merge DIR`:
// labelled expression datasets (issue 19; engine/src/app/dataset*.cpp does the work).
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/dataset.hpp"
#include "quadface/error.hpp"
#include "quadface/facs_prototypes.hpp"
#include "quadface/interrupt.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <unistd.h>

namespace quadface::cli {
namespace {
namespace fs = std::filesystem;

std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    if (slash == std::string::npos) {
        throw_usage("--shard: '" + text + "' is not I/N (e.g. 0/4)");
    }
    const long long i = parse_int(text.substr(0, slash), "--shard");
    const long long n = parse_int(text.substr(slash + 1), "--shard");
    if (n < 1) {
        throw_usage("--shard " + text + ": N must be at least 1");
    }
    if (i < 0 || i >= n) {
        throw_usage("--shard " + text + ": I must be in 0 .. N-1");
    }
    return {static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(n)};
}

int run_merge(const Args& args) {
    const std::string dir = *args.get("merge");
    merge_dataset(dir);
    print_report(args, {{"command", "dataset"}, {"merged", dir}},
                 "dataset: merged " + dir + " (manifest.jsonl, landmarks.csv)");
    return 0;
}

int run_dataset_command(const Args& args) {
    if (args.has("merge")) {
        if (!args.positional().empty() || args.has("output") || args.has("shard")) {
            throw_usage("--merge DIR takes no spec, -o or --shard");
        }
        return run_merge(args);
    }
    if (args.positional().size() != 1) {
        throw_usage("expected one SPEC.json (or --merge DIR)");
    }
    if (args.has("look") || args.has("light")) {
        throw_usage("--look/--light: the spec's \"look\" and \"light\" set them per sample");
    }
    const std::string output = args.get_or("output", "");
    if (output.empty()) {
        throw_usage("-o DIR is required (the dataset folder)");
    }
    const DatasetSpec spec = read_dataset_spec(args.positional().front());
    DatasetRun run;
    run.dir = output;
    if (auto shard = args.get("shard")) {
        std::tie(run.shard_index, run.shard_count) = parse_shard(*shard);
    }
    run.force = args.has("force");
    check_dataset_run(spec, run);

    // The spec's head and FDT library unless the flags name others.
    std::vector<std::string> argv;
    for (const char* key : {"head", "fdt", "device", "backend", "framing", "samples", "aa"}) {
        if (auto v = args.get(key)) {
            argv.insert(argv.end(), {std::string("--") + key, *v});
        } else if (std::string_view(key) == "head" && !spec.head.empty()) {
            argv.insert(argv.end(), {"--head", spec.head});
        } else if (std::string_view(key) == "fdt" && !spec.fdt.empty()) {
            argv.insert(argv.end(), {"--fdt", spec.fdt});
        }
    }
    argv.push_back("--quiet");
    const Args scene_args(argv, with_common_options(scene_options({})));
    const SceneHead head = make_scene_head(load_scene_head(scene_args));
    const Expressions expressions = load_scene_expressions(scene_args);
    check_dataset_names(spec, expressions, head.asset.identity, head.name);
    FacsPrototypes facs;
    const std::string facs_path = data_dir() + "/expressions/facs-prototypes.json";
    if (fs::is_regular_file(facs_path)) {
        facs = load_facs_prototypes(facs_path);
    }
    const IdentityRig people(head.asset); // issue 19
    LabelContext context{&head, &expressions, facs.empty() ? nullptr : &facs, 6, &people};

    std::map<std::string, std::unique_ptr<Renderer>> renderers;
    const bool talk = !args.has("quiet") && !args.has("json");
    const RendererFor renderer_for = [&](const std::string& look,
                                         const std::string& light) -> Renderer& {
        auto& slot = renderers[look + "/" + light];
        if (!slot) {
            std::vector<std::string> options = argv;
            options.insert(options.end(), {"--look", look, "--light", light});
            const Args with_look(options, with_common_options(scene_options({})));
            slot = make_scene_renderer(head.asset, with_look);
            if (talk && renderers.size() == 1) {
                std::fprintf(stderr, "device: %s\n", slot->device_description().c_str());
            }
        }
        return *slot;
    };
    const bool terminal = talk && ::isatty(2) != 0;
    if (terminal) {
        run.progress = [](std::uint64_t done, std::uint64_t total) {
            std::fprintf(stderr, "\rdataset: %llu/%llu", static_cast<unsigned long long>(done),
                         static_cast<unsigned long long>(total));
        };
    }
    install_interrupt_handler();
    const auto start = std::chrono::steady_clock::now();
    const DatasetResult result = run_dataset(spec, run, context, renderer_for);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (terminal) std::fputc('\n', stderr);
    char line[512];
    std::snprintf(line, sizeof line,
                  "dataset: shard %llu/%llu: %llu rendered, %llu already complete, in %.2f s "
                  "(%.1f samples/s)%s",
                  static_cast<unsigned long long>(run.shard_index),
                  static_cast<unsigned long long>(run.shard_count),
                  static_cast<unsigned long long>(result.rendered),
                  static_cast<unsigned long long>(result.skipped), seconds,
                  seconds > 0 ? static_cast<double>(result.rendered) / seconds : 0.0,
                  result.merged ? "; manifest written"
                                : "; merge with 'quadface dataset --merge DIR' when all are done");
    print_report(args,
                 {{"command", "dataset"},
                  {"output", output},
                  {"shard", {run.shard_index, run.shard_count}},
                  {"rendered", result.rendered},
                  {"skipped", result.skipped},
                  {"samples", result.shard_samples},
                  {"merged", result.merged},
                  {"seconds", seconds}},
                 line);
    return 0;
}

const Registrar dataset_command{Command{
    "dataset",
    "render a labelled expression dataset from a spec (images, labels, manifest, landmarks)",
    "quadface dataset SPEC.json -o DIR [--shard I/N] [--force] | quadface dataset --merge DIR",
    scene_options({
        {"output", true, "the dataset folder"},
        {"shard", true, "I/N: render only the samples k = I (mod N)"},
        {"merge", true, "DIR: write the manifest and landmark CSV of a complete sharded dataset"},
        {"force", false, "allow a dataset of more than 10^7 files"},
    }),
    run_dataset_command,
}};

} // namespace
} // namespace quadface::cli
