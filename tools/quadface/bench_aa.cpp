#include "bench_aa.hpp"

#include "bench_deform.hpp"
#include "scene.hpp"

#include "quadface/renderer.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace quadface::cli {
namespace {

struct Setting {
    const char* aa;
    unsigned samples;
    bool edge_aa;
};

// Per pixel, the largest channel difference.
int channel_diff(const ImageRGBA8& a, const ImageRGBA8& b, std::size_t pixel) {
    int d = 0;
    for (std::size_t c = 0; c < 3; ++c)
        d = std::max(d, std::abs(int(a.pixels[pixel * 4 + c]) - int(b.pixels[pixel * 4 + c])));
    return d;
}

} // namespace

void aa_bench(const Args& args, const HeadAsset& head, const FdtLibrary& library,
              const NeutralFace& neutral, bool quick, int repeats, bool human,
              nlohmann::json& report) {
    const std::array<Setting, 3> settings{Setting{"off", 1, false}, Setting{"edge", 1, true},
                                          Setting{"msaa", 4, false}};
    const std::size_t count = quick ? 16 : 64;
    const std::uint32_t tile = quick ? 128 : 256, columns = quick ? 4 : 8;
    const auto heads = make_bench_heads(count, false, library, neutral);
    const FrameLayout layout{tile, tile, columns};
    std::array<std::unique_ptr<Renderer>, 3> renderers;
    std::array<ImageRGBA8, 3> images;
    for (std::size_t k = 0; k < settings.size(); ++k) {
        RendererOptions options;
        options.device = args.get_or("device", "");
        options.fap_axes = standard_fap_axes(head.fapu);
        apply_look_options(args, options);
        options.samples = settings[k].samples;
        options.edge_aa = settings[k].edge_aa;
        options.backend = scene_backend(args);
        renderers[k] = std::make_unique<Renderer>(head, options);
        images[k] = renderers[k]->render(heads, layout); // warm-up: JIT and allocations
    }
    // Interleaved: every round renders A, B, C once; the cost ratios are taken per round.
    std::array<std::vector<double>, 3> raster, aa, readback, device, cost;
    for (int r = 0; r < repeats; ++r) {
        std::array<FrameStats, 3> stats;
        for (std::size_t k = 0; k < settings.size(); ++k) {
            images[k] = renderers[k]->render(heads, layout, &stats[k]);
            raster[k].push_back(stats[k].raster_ms);
            aa[k].push_back(stats[k].aa_ms);
            readback[k].push_back(stats[k].readback_ms);
            device[k].push_back(stats[k].gpu_ms);
        }
        for (std::size_t k = 0; k < settings.size(); ++k)
            cost[k].push_back((stats[k].raster_ms + stats[k].aa_ms) / stats[0].raster_ms);
    }
    // Quality: on the pixels where 1x and 4x differ by more than 8/255 (the aliased edges), each
    // setting's mean largest-channel distance from the 4x image.
    const std::size_t pixels = images[2].pixels.size() / 4;
    std::size_t edges = 0;
    std::array<double, 3> on_edges{};
    std::array<std::size_t, 3> off_pixels{};
    for (std::size_t i = 0; i < pixels; ++i) {
        const bool edge = channel_diff(images[0], images[2], i) > 8;
        edges += edge ? 1 : 0;
        for (std::size_t k = 0; k < settings.size(); ++k) {
            const int d = channel_diff(images[k], images[2], i);
            off_pixels[k] += d > 8 ? 1 : 0;
            if (edge)
                on_edges[k] += d;
        }
    }
    report["antialiasing"] = nlohmann::json::array();
    if (human)
        std::printf("\nantialiasing, %zu heads %ux%u, interleaved x%d (device ms, medians; cost = "
                    "(raster + aa) / 1x raster, per round):\n%-6s %9s %8s %9s %9s %7s %12s %12s\n",
                    count, columns * tile, tile * static_cast<std::uint32_t>(count / columns),
                    repeats, "aa", "raster", "aa", "readback", "device", "cost", "edge dist",
                    "px off 4x");
    for (std::size_t k = 0; k < settings.size(); ++k) {
        const double dist = edges ? on_edges[k] / static_cast<double>(edges) : 0.0;
        report["antialiasing"].push_back({{"aa", settings[k].aa},
                                          {"samples", settings[k].samples},
                                          {"heads", count},
                                          {"raster_ms", bench_median(raster[k])},
                                          {"aa_ms", bench_median(aa[k])},
                                          {"readback_ms", bench_median(readback[k])},
                                          {"device_ms", bench_median(device[k])},
                                          {"cost_vs_1x", bench_median(cost[k])},
                                          {"edge_pixels", edges},
                                          {"mean_edge_diff_vs_msaa", dist},
                                          {"pixels_off_vs_msaa", off_pixels[k]},
                                          {"device", renderers[k]->device_description()}});
        if (human)
            std::printf("%-6s %9.1f %8.1f %9.2f %9.1f %7.2f %12.2f %12zu\n", settings[k].aa,
                        bench_median(raster[k]), bench_median(aa[k]), bench_median(readback[k]),
                        bench_median(device[k]), bench_median(cost[k]), dist, off_pixels[k]);
    }
    if (human)
        std::printf("(edge dist: mean largest-channel distance from 4x over the %zu pixels where "
                    "1x and 4x differ by > 8/255; px off 4x: pixels > 8/255 from 4x)\n",
                    edges);
}

} // namespace quadface::cli
