// quadface bench: deformation throughput (vertex-heads per second) of the Vulkan path and the
// CPU reference, raster and encode cost, each beside the floors of this machine measured in the
// same run (these machines are shared and noisy: compare ratios measured together).
#include "bench_deform.hpp"
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/image_io.hpp"
#include "quadface/machine_floors.hpp"
#include "quadface/renderer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>

#include <unistd.h>

namespace quadface::cli {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0 : values[values.size() / 2];
}

std::vector<HeadInstance> make_heads(std::size_t count, bool fap_path, const FdtLibrary& library,
                                     const NeutralFace& neutral) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> t(0.2, 1.2);
    const auto names = library.names();
    std::vector<HeadInstance> heads(count);
    for (std::size_t h = 0; h < count; ++h) {
        const Fdt expression = interpolate(library.at(names[h % names.size()]), t(rng));
        if (fap_path) {
            heads[h].faps = fdt_to_fap(expression, neutral);
        } else {
            heads[h].fdt = expression;
        }
    }
    return heads;
}

int run_bench(const Args& args) {
    const bool quick = args.has("quick");
    std::vector<std::size_t> head_counts = quick ? std::vector<std::size_t>{1, 16}
                                                 : std::vector<std::size_t>{1, 16, 64, 256, 1024};
    if (auto list = args.get("heads")) {
        head_counts.clear();
        std::size_t start = 0;
        while (start <= list->size()) {
            const auto end = std::min(list->find(',', start), list->size());
            head_counts.push_back(static_cast<std::size_t>(
                std::clamp(parse_int(list->substr(start, end - start), "--heads"), 1LL, 4096LL)));
            start = end + 1;
        }
    }
    const int repeats = static_cast<int>(args.get_int("repeats", quick ? 2 : 5, 1, 100));
    const bool human = !args.has("json") && !args.has("quiet");

    const HeadAsset head = load_scene_head(args);
    const FdtLibrary library = load_scene_library(args);
    if (library.size() == 0) {
        throw_input("bench needs an FDT library (scenes/fdt or --fdt)");
    }
    const NeutralFace neutral = make_neutral_face(head);
    const std::size_t vertices = head.mesh.vertex_count();
    auto renderer = make_scene_renderer(head, args);

    nlohmann::json report;
    report["device"] = renderer->device_description();
    report["head"] = {{"name", head.name}, {"vertices", vertices},
                      {"triangles", head.mesh.triangle_count()}};
    const MachineFloors floors =
        measure_machine_floors(quick ? (32u << 20) : (256u << 20), 0, quick ? 2 : 5);
    report["floors"] = {{"threads", floors.threads},
                        {"triad_gb_per_s", floors.triad_gb_per_s},
                        {"fma_gflop_per_s", floors.fma_gflop_per_s},
                        {"fma_vector_bits", floors.fma_vector_bits}};
    if (human) {
        std::printf("device: %s\nhead: %s, %zu vertices\nfloors: triad %.1f GB/s, fp32 FMA %.0f "
                    "GFLOP/s (%d-bit, %u threads)\n\n",
                    renderer->device_description().c_str(), head.name.c_str(), vertices,
                    floors.triad_gb_per_s, floors.fma_gflop_per_s, floors.fma_vector_bits,
                    floors.threads);
        print_deform_header();
    }

    // Deformation throughput (bench_deform.cpp): the scene head, then ICT when --ict names an
    // imported ICT head (`quadface import ict -o DIR`).
    report["deform"] = nlohmann::json::array();
    const DeformBenchOptions deform_options{head_counts, repeats, human};
    deform_bench(head, library, *renderer, floors, deform_options, report["deform"]);
    if (auto ict_dir = args.get("ict")) {
        const HeadAsset ict = load_head(*ict_dir);
        auto ict_renderer = make_scene_renderer(ict, args);
        deform_bench(ict, library, *ict_renderer, floors, deform_options, report["deform"]);
    }

    // Raster: one head at 1024² and 64 heads tiled into 2048² (quick: 256² and 16 at 512²).
    struct RasterCase {
        std::size_t heads;
        std::uint32_t tile, columns;
    };
    const std::vector<RasterCase> raster_cases =
        quick ? std::vector<RasterCase>{{1, 256, 1}, {16, 128, 4}}
              : std::vector<RasterCase>{{1, 1024, 1}, {64, 256, 8}};
    report["raster"] = nlohmann::json::array();
    ImageRGBA8 sample;
    for (const auto& c : raster_cases) {
        const auto heads = make_heads(c.heads, false, library, neutral);
        const FrameLayout layout{c.tile, c.tile, c.columns};
        sample = renderer->render(heads, layout);
        std::vector<double> wall;
        for (int r = 0; r < repeats; ++r) {
            const auto start = Clock::now();
            sample = renderer->render(heads, layout);
            wall.push_back(ms_since(start));
        }
        report["raster"].push_back({{"heads", c.heads},
                                    {"width", sample.width},
                                    {"height", sample.height},
                                    {"frame_ms", median(wall)}});
        if (human) {
            std::printf("%sraster %zu head(s) %dx%d: %.1f ms per frame\n",
                        &c == &raster_cases.front() ? "\n" : "", c.heads, sample.width,
                        sample.height, median(wall));
        }
    }
    // Encode the last (largest) frame in each format.
    report["encode"] = nlohmann::json::array();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("quadface-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (const char* format : {"png", "exr", "tif", "jpg"}) {
        const auto path = dir / (std::string("frame.") + format);
        std::vector<double> wall;
        for (int r = 0; r < repeats; ++r) {
            const auto start = Clock::now();
            write_image(path, sample);
            wall.push_back(ms_since(start));
        }
        report["encode"].push_back({{"format", format}, {"ms", median(wall)}});
        if (human) {
            std::printf("encode %s %dx%d: %.1f ms\n", format, sample.width, sample.height,
                        median(wall));
        }
    }
    std::filesystem::remove_all(dir);
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
    }
    return 0;
}

const Registrar bench_command{Command{
    "bench",
    "measure deformation throughput, raster and encode cost against this machine's floors",
    "quadface bench [--quick] [--heads 1,16,64,256,1024] [--repeats N] [--json] [--head DIR] "
    "[--ict DIR]",
    scene_options({{"quick", false, "small sizes and few repeats (a smoke test)"},
                   {"heads", true, "head counts to deform (default 1,16,64,256,1024)"},
                   {"repeats", true, "timed repeats per case, median reported (default 5)"},
                   {"ict", true, "also deform this imported ICT head (quadface import ict -o DIR)"}}),
    run_bench}};

} // namespace
} // namespace quadface::cli
