// quadface bench: deformation throughput (vertex-heads per second) of the Vulkan path and the
// CPU reference, raster and encode cost, each beside the floors of this machine measured in the
// same run (these machines are shared and noisy: compare ratios measured together).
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

// Work per vertex-head, counted from deform.comp / deform_cpu (stated here so the floor
// fractions can be checked): FDT path = face-frame transform (2 dot products, 10 FLOP) + 3
// monomials (3) + 4 regions × 2 coordinates × 6 multiply-adds (96) + back to model space (9) ;
// FAP path = 8 influences × 3 multiply-adds (48); rigid parts = 3 affine 3×4 transforms and
// blends (3 × 27). Bytes: the 16-byte position streamed out (per-vertex inputs are read once per
// 8 heads and the per-head block stays in cache).
constexpr double flop_fdt = 10 + 3 + 96 + 9;
constexpr double flop_fap = 48;
constexpr double flop_rigid = 81;
constexpr double bytes_out = 16;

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
        std::printf("%-5s %6s %14s %14s %10s %10s\n", "path", "heads", "vulkan M/s", "cpu M/s",
                    "gpu/cpu", "of floor");
        std::fflush(stdout);
    }

    const DeformMesh mesh = make_deform_mesh(head);
    const auto axes = standard_fap_axes(head.fapu);
    report["deform"] = nlohmann::json::array();
    for (const bool fap_path : {false, true}) {
        const double flop = (fap_path ? flop_fap : flop_fdt) + flop_rigid;
        for (const std::size_t count : head_counts) {
            const auto heads = make_heads(count, fap_path, library, neutral);
            // deform.comp's own timestamp span, from a frame with tiny tiles so the raster
            // costs little; the first dispatch pays lavapipe's JIT: warm up, then the median.
            const auto columns = static_cast<std::uint32_t>(std::min<std::size_t>(count, 64));
            const FrameLayout tiny{16, 16, columns};
            renderer->render(heads, tiny);
            std::vector<double> gpu_ms, cpu_ms;
            for (int r = 0; r < repeats; ++r) {
                FrameStats stats;
                renderer->render(heads, tiny, &stats);
                gpu_ms.push_back(stats.deform_ms);
            }
            std::vector<float> params(count * head_param_floats);
            for (std::size_t h = 0; h < count; ++h) {
                pack_head_params(mesh, heads[h].fdt, heads[h].faps, axes,
                                 std::span<float>(params).subspan(h * head_param_floats,
                                                                  head_param_floats));
            }
            std::vector<float> out(count * vertices * 4);
            for (int r = 0; r < repeats; ++r) {
                const auto start = Clock::now();
                deform_cpu(mesh, params, out);
                cpu_ms.push_back(ms_since(start));
            }
            const double work = static_cast<double>(count * vertices);
            const double gpu_rate = work / (median(gpu_ms) / 1e3);
            const double cpu_rate = work / (median(cpu_ms) / 1e3);
            const double compute_floor = floors.fma_gflop_per_s * 1e9 / flop;
            const double bandwidth_floor = floors.triad_gb_per_s * 1e9 / bytes_out;
            const double floor = std::min(compute_floor, bandwidth_floor);
            report["deform"].push_back({{"path", fap_path ? "fap" : "fdt"},
                                        {"heads", count},
                                        {"vulkan_vertex_heads_per_s", gpu_rate},
                                        {"cpu_vertex_heads_per_s", cpu_rate},
                                        {"vulkan_over_cpu", gpu_rate / cpu_rate},
                                        {"floor_vertex_heads_per_s", floor},
                                        {"vulkan_fraction_of_floor", gpu_rate / floor},
                                        {"flop_per_vertex_head", flop},
                                        {"bytes_per_vertex_head", bytes_out}});
            if (human) {
                std::printf("%-5s %6zu %14.1f %14.1f %10.2f %9.1f%%\n", fap_path ? "fap" : "fdt",
                            count, gpu_rate / 1e6, cpu_rate / 1e6, gpu_rate / cpu_rate,
                            100.0 * gpu_rate / floor);
                std::fflush(stdout);
            }
        }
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
    "quadface bench [--quick] [--heads 1,16,64,256,1024] [--repeats N] [--json] [--head DIR]",
    scene_options({{"quick", false, "small sizes and few repeats (a smoke test)"},
                   {"heads", true, "head counts to deform (default 1,16,64,256,1024)"},
                   {"repeats", true, "timed repeats per case, median reported (default 5)"}}),
    run_bench}};

} // namespace
} // namespace quadface::cli
