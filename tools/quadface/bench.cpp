// quadface bench: deformation throughput (vertex-heads per second) of the Vulkan path and the
// CPU reference, raster and encode cost, each beside the floors of this machine measured in the
// same run (these machines are shared and noisy: compare ratios measured together).
#include "bench_aa.hpp"
#include "bench_dataset.hpp"
#include "bench_deform.hpp"
#include "bench_identity.hpp"
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/image_io.hpp"
#include "quadface/jobs.hpp"
#include "quadface/machine_floors.hpp"
#include "quadface/renderer.hpp"
#include "quadface/sequence.hpp"
#include "quadface/video.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <string_view>
#include <thread>

#include <unistd.h>

namespace quadface::cli {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// ---- Frame cost: raster, sheet end to end, encode, turntable (issue 6) ----

struct FrameTimes {
    double wall_ms = 0, gpu_ms = 0, deform_ms = 0, normals_ms = 0, raster_ms = 0, readback_ms = 0,
           host_readback_ms = 0, cpu_deform_ms = 0, cpu_normals_ms = 0, aa_ms = 0;
};

// One warm-up frame (lavapipe JIT-compiles shaders and allocates at first use: lavapipe.md §7
// pitfall 9), then the median of `repeats` frames: wall time of submit + wait + readback, and
// the device's own timestamps per stage.
FrameTimes time_frames(Renderer& renderer, const std::vector<HeadInstance>& heads,
                       const FrameLayout& layout, int repeats, ImageRGBA8* last) {
    *last = renderer.render(heads, layout);
    std::vector<double> wall, gpu, deform, normals, raster, readback, host_readback, cpu_deform,
        cpu_normals, aa;
    for (int r = 0; r < repeats; ++r) {
        FrameStats stats;
        const auto start = Clock::now();
        *last = renderer.render(heads, layout, &stats);
        wall.push_back(ms_since(start));
        gpu.push_back(stats.gpu_ms);
        deform.push_back(stats.deform_ms);
        normals.push_back(stats.normals_ms);
        raster.push_back(stats.raster_ms);
        readback.push_back(stats.readback_ms);
        host_readback.push_back(stats.host_readback_ms);
        cpu_deform.push_back(stats.cpu_deform_ms);
        cpu_normals.push_back(stats.cpu_normals_ms);
        aa.push_back(stats.aa_ms);
    }
    return {bench_median(wall),          bench_median(gpu),        bench_median(deform),
            bench_median(normals),       bench_median(raster),     bench_median(readback),
            bench_median(host_readback), bench_median(cpu_deform), bench_median(cpu_normals),
            bench_median(aa)};
}

std::filesystem::path bench_dir() {
    const auto dir =
        std::filesystem::temp_directory_path() / ("quadface-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

void run_frame_benchmarks(const Args& args, const HeadAsset& head, const FdtLibrary& library,
                          const NeutralFace& neutral, bool quick, int repeats, bool human,
                          nlohmann::json& report) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const auto dir = bench_dir();
    struct RemoveDir {
        std::filesystem::path dir;
        ~RemoveDir() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } cleanup{dir};

    // Antialiasing settings, each on its own renderer (the sample count is fixed per pipeline):
    // the default edge filter over 1x, 1x without it and 4x MSAA, with levels of detail (the
    // default), and 1x on the full mesh for comparison.
    struct RenderConfig {
        const char* aa; // edge, off or msaa (the --aa names)
        unsigned samples;
        bool lod;
    };
    std::vector<RenderConfig> configs{
        {"edge", 1, true}, {"off", 1, true}, {"msaa", 4, true}, {"off", 1, false}};
    if (args.has("samples")) {
        const auto samples = static_cast<unsigned>(args.get_int("samples", 4, 1, 4));
        const char* aa = samples == 1 ? "off" : "msaa";
        configs = {{aa, samples, true}, {aa, samples, false}};
    }
    if (quick)
        configs = {{"edge", 1, true}, {"off", 1, false}};
    struct RasterCase {
        std::size_t heads;
        std::uint32_t tile, columns;
    };
    // One head at 1024² and 64 heads tiled 8x8 into 2048² (quick: 256² and 16 at 512²).
    const std::vector<RasterCase> raster_cases =
        quick ? std::vector<RasterCase>{{1, 256, 1}, {16, 128, 4}}
              : std::vector<RasterCase>{{1, 1024, 1}, {64, 256, 8}};
    report["raster"] = nlohmann::json::array();
    report["sheet"] = nlohmann::json::array();
    ImageRGBA8 largest;
    if (human) {
        std::printf("\n%-12s %5s %9s %10s %10s %9s %9s %9s %7s %9s %8s\n", "frame", "heads",
                    "size", "wall ms", "device ms", "deform", "normals", "raster", "aa",
                    "readback", "ms/head");
    }
    std::unique_ptr<Renderer> turntable_renderer;
    for (const auto [aa, samples, lod] : configs) {
        RendererOptions options;
        options.lod = lod;
        options.device = args.get_or("device", "");
        options.fap_axes = standard_fap_axes(head.fapu);
        apply_look_options(args, options);
        options.samples = samples;
        options.edge_aa = std::string_view(aa) == "edge";
        options.backend = scene_backend(args); // auto by default, resolved per renderer
        auto renderer = std::make_unique<Renderer>(head, options);
        const std::string device = renderer->device_description();
        const char* backend = backend_name(renderer->backend());
        if (human)
            std::printf("(%ux, antialiasing %s, %s, deform backend %s on %s)\n", samples, aa,
                        lod ? "levels of detail" : "full mesh", backend, device.c_str());
        for (const auto& c : raster_cases) {
            const auto heads = make_bench_heads(c.heads, false, library, neutral);
            ImageRGBA8 image;
            const FrameTimes t =
                time_frames(*renderer, heads, {c.tile, c.tile, c.columns}, repeats, &image);
            report["raster"].push_back(
                {{"samples", samples},
                 {"aa", aa},
                 {"lod", lod},
                 {"heads", c.heads},
                 {"width", image.width},
                 {"height", image.height},
                 {"frame_ms", t.wall_ms},
                 {"device_ms", t.gpu_ms},
                 {"deform_ms", t.deform_ms},
                 {"normals_ms", t.normals_ms},
                 {"raster_ms", t.raster_ms},
                 {"readback_ms", t.readback_ms},
                 {"aa_ms", t.aa_ms},
                 {"host_readback_ms", t.host_readback_ms},
                 {"cpu_deform_ms", t.cpu_deform_ms},
                 {"cpu_normals_ms", t.cpu_normals_ms},
                 {"raster_ms_per_head", t.raster_ms / static_cast<double>(c.heads)},
                 {"device", device},
                 {"backend", backend}});
            if (human) {
                std::printf(
                    "%-12s %5zu %9s %10.1f %10.1f %9.2f %9.2f %9.1f %7.1f %9.2f %8.2f\n",
                    (std::to_string(samples) + "x " + aa + (lod ? " lod" : "")).c_str(), c.heads,
                    (std::to_string(image.width) + "x" + std::to_string(image.height)).c_str(),
                    t.wall_ms, t.gpu_ms, t.deform_ms + t.cpu_deform_ms,
                    t.normals_ms + t.cpu_normals_ms, t.raster_ms, t.aa_ms,
                    t.readback_ms + t.host_readback_ms, t.raster_ms / static_cast<double>(c.heads));
                std::fflush(stdout);
            }
            if (image.pixels.size() > largest.pixels.size())
                largest = std::move(image);
        }

        // The sheet end to end, as `quadface sheet` makes it: deform + raster + readback of
        // all heads in one frame, cut into tiles, composed with labels, written as level-1 PNG.
        const auto names = library.names();
        const std::size_t side = quick ? 4 : 8;
        std::vector<std::string> rows;
        for (std::size_t r = 0; r < side; ++r)
            rows.push_back(names[r % names.size()]);
        std::vector<double> ts;
        for (std::size_t c = 0; c < side; ++c)
            ts.push_back(0.25 + 0.125 * static_cast<double>(c));
        SheetSpec spec = sheet_by_intensity(rows, ts);
        spec.tile = quick ? 128 : 256;
        const auto sheet_path = dir / "sheet.png";
        (void)render_sheet(*renderer, library, spec); // warm-up
        std::vector<double> render_ms, write_ms, total_ms;
        ImageRGBA8 sheet;
        for (int r = 0; r < repeats; ++r) {
            const auto start = Clock::now();
            sheet = render_sheet(*renderer, library, spec);
            const double rendered = ms_since(start);
            write_image(sheet_path, sheet);
            total_ms.push_back(ms_since(start));
            render_ms.push_back(rendered);
            write_ms.push_back(total_ms.back() - rendered);
        }
        report["sheet"].push_back({{"samples", samples},
                                   {"aa", aa},
                                   {"lod", lod},
                                   {"heads", side * side},
                                   {"tile", spec.tile},
                                   {"width", sheet.width},
                                   {"height", sheet.height},
                                   {"render_compose_ms", bench_median(render_ms)},
                                   {"png_write_ms", bench_median(write_ms)},
                                   {"end_to_end_ms", bench_median(total_ms)},
                                   {"device", device},
                                   {"backend", backend}});
        if (human) {
            std::printf("sheet %ux %s%s %zu heads (%dx%d png level 1): %.1f ms end to end = %.1f "
                        "render+compose + %.1f png\n",
                        samples, aa, lod ? " lod" : "", side * side, sheet.width, sheet.height, bench_median(total_ms),
                        bench_median(render_ms), bench_median(write_ms));
            std::fflush(stdout);
        }
        if (!turntable_renderer)
            turntable_renderer = std::move(renderer); // the default look (the first config)
    }

    // Encoders on the largest raster frame, one thread each.
    report["encode"] = nlohmann::json::array();
    struct Encoder {
        const char* name;
        const char* extension;
        int png_level;
    };
    for (const Encoder e :
         {Encoder{"png-1", "png", 1}, Encoder{"png-6", "png", 6}, Encoder{"exr", "exr", 1},
          Encoder{"tif", "tif", 1}, Encoder{"jpg", "jpg", 1}}) {
        const auto path = dir / (std::string("frame.") + e.extension);
        ImageWriteOptions options;
        options.png_compression = e.png_level;
        std::vector<double> wall;
        for (int r = 0; r < repeats; ++r) {
            const auto start = Clock::now();
            write_image(path, largest, options);
            wall.push_back(ms_since(start));
        }
        const auto bytes = std::filesystem::file_size(path);
        report["encode"].push_back({{"format", e.name},
                                    {"device", "host CPU, 1 thread"},
                                    {"width", largest.width},
                                    {"height", largest.height},
                                    {"ms", bench_median(wall)},
                                    {"bytes", bytes}});
        if (human) {
            std::printf("%sencode %-5s %dx%d: %7.1f ms, %.2f MB\n",
                        e.name == std::string("png-1") ? "\n" : "", e.name, largest.width,
                        largest.height, bench_median(wall), static_cast<double>(bytes) / 1e6);
            std::fflush(stdout);
        }
    }

    // The turntable pipeline: render only (frames rendered ahead, nothing written), encode only
    // (the same frames, one encoder thread), and both through write_sequence as `quadface
    // turntable` runs them. The target is wall <= 1.2 x max(render, encode / cores).
    Renderer& renderer = *turntable_renderer;
    const Fdt& expression = library.at(library.names().front());
    TurntableSpec spec;
    spec.frame_count = quick ? 6 : 36;
    const std::uint32_t size = quick ? 128 : 512;
    std::vector<long long> frames;
    for (long long f = 1; f <= spec.frame_count; ++f)
        frames.push_back(f);
    const double count = static_cast<double>(frames.size());
    {
        TurntableFrames warm(renderer, expression, spec, {1}, 1, size, size);
        (void)warm.image(0);
    }
    report["turntable"] = nlohmann::json::array();
    std::vector<ImageRGBA8> images;
    const bool have_ffmpeg = !find_on_path("ffmpeg").empty();
    for (const char* format : {"png", "mp4"}) {
        const bool video = std::string(format) == "mp4";
        if (video && !have_ffmpeg)
            continue;
        // Each repeat measures all three back to back and gives its own ratio: the load of a
        // shared machine drifts over seconds, so only measurements taken together compare.
        std::vector<double> render_ms, encode_ms, total_ms, ratios;
        for (int r = 0; r < (quick ? 1 : 3); ++r) {
            images.clear();
            auto start = Clock::now();
            {
                TurntableFrames ahead(renderer, expression, spec, frames, 1, size, size);
                for (std::size_t i = 0; i < frames.size(); ++i)
                    images.push_back(ahead.image(i));
            }
            render_ms.push_back(ms_since(start));
            // Encode only: one thread (PNG) or ffmpeg fed as fast as it reads (video).
            start = Clock::now();
            if (video) {
                VideoWriter writer(dir / "encode.mp4", images.front().width, images.front().height);
                for (const auto& image : images)
                    writer.write_frame(image);
                writer.finish();
            } else {
                for (std::size_t i = 0; i < images.size(); ++i)
                    write_image(dir / ("encode_" + std::to_string(i) + ".png"), images[i]);
            }
            encode_ms.push_back(ms_since(start));
            SequenceOutput output;
            if (video) {
                output.video = dir / "turn.mp4";
            } else {
                output.images = FramePattern((dir / "turn_####.png").string());
            }
            start = Clock::now();
            {
                TurntableFrames ahead(renderer, expression, spec, frames, 1, size, size);
                (void)write_sequence(
                    frames, output, [&](long long, std::size_t i) { return ahead.image(i); },
                    nullptr);
            }
            total_ms.push_back(ms_since(start));
            // ffmpeg is multi-threaded itself: its encode-only wall time is already spread
            // over the cores; a PNG encode runs on one core, so divide by the core count.
            const double per_core = video ? encode_ms.back() : encode_ms.back() / cores;
            ratios.push_back(total_ms.back() / std::max(render_ms.back(), per_core));
        }
        const double render_wall = bench_median(render_ms), encode_wall = bench_median(encode_ms);
        const double total = bench_median(total_ms), ratio = bench_median(ratios);
        report["turntable"].push_back({{"format", format},
                                       {"frames", frames.size()},
                                       {"width", size},
                                       {"height", size},
                                       {"cores", cores},
                                       {"render_only_ms_per_frame", render_wall / count},
                                       {"encode_only_ms_per_frame", encode_wall / count},
                                       {"end_to_end_ms_per_frame", total / count},
                                       {"end_to_end_fps", 1e3 * count / total},
                                       {"wall_over_bound", ratio}});
        if (human) {
            std::printf("%sturntable %s %ux%u, %zu frames: %.1f fps end to end (%.1f ms/frame); "
                        "render only %.1f ms/frame, encode only %.1f ms/frame%s; wall / "
                        "max(render, encode%s) = %.2f\n",
                        video ? "" : "\n", format, size, size, frames.size(), 1e3 * count / total,
                        total / count, render_wall / count, encode_wall / count,
                        video ? " (ffmpeg, its own threads)" : " (1 thread)",
                        video ? "" : (" / " + std::to_string(cores) + " cores").c_str(), ratio);
            std::fflush(stdout);
        }
    }
}

int run_bench(const Args& args) {
    const bool quick = args.has("quick");
    std::vector<std::size_t> head_counts =
        quick ? std::vector<std::size_t>{1, 16} : std::vector<std::size_t>{1, 16, 64, 256, 1024};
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
    // The deformation section measures deform.comp and normals.comp themselves, so its renderer
    // uses the GPU backend whatever --backend says (the frame sections follow --backend), and
    // deforms each head count as one batch (up to 1 GiB per buffer; a CPU device's default is
    // 8 MiB, which would split H = 256 into three dispatches of 92 heads).
    auto gpu_renderer = [&](const HeadAsset& h) {
        RendererOptions options;
        options.device = args.get_or("device", "");
        options.fap_axes = standard_fap_axes(h.fapu);
        options.backend = DeformBackend::Gpu;
        options.max_batch_bytes = 1ull << 30;
        return std::make_unique<Renderer>(h, options);
    };
    auto renderer = gpu_renderer(head);

    nlohmann::json report;
    report["device"] = renderer->device_description();
    report["head"] = {
        {"name", head.name}, {"vertices", vertices}, {"triangles", head.mesh.triangle_count()}};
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
    if (!args.has("aa-only"))
        deform_bench(head, library, *renderer, floors, deform_options, report["deform"]);
    if (auto ict_dir = args.get("ict"); ict_dir && !args.has("aa-only")) {
        const HeadAsset ict = load_head(*ict_dir);
        auto ict_renderer = gpu_renderer(ict);
        deform_bench(ict, library, *ict_renderer, floors, deform_options, report["deform"]);
        // Issue 19: the identity stage, when the head has a basis (import ict --identities).
        report["identity"] = nlohmann::json::array();
        identity_bench(ict, library, [&](const HeadAsset& h) { return gpu_renderer(h); },
                       quick ? 16 : 64, repeats, human, report["identity"]);
    }

    // Issue 16: the antialiasing settings side by side, interleaved.
    if (!args.has("deform-only"))
        aa_bench(args, head, library, neutral, quick, repeats, human, report);
    // Frame cost (issue 6): raster, the sheet end to end, encoders and the turntable pipeline.
    if (!args.has("deform-only") && !args.has("aa-only"))
        run_frame_benchmarks(args, head, library, neutral, quick, repeats, human, report);
    // Issue 19: samples per second of `quadface dataset` at 256², labels included.
    if (!args.has("deform-only") && !args.has("aa-only"))
        dataset_bench(args, head, quick ? 16 : 128, human, report);
    // Issue 16: the whole run's peak resident memory (the largest frame and the dataset).
    report["peak_rss_bytes"] = peak_rss_bytes();
    if (human)
        std::printf("\npeak resident memory: %.1f MB\n",
                    static_cast<double>(peak_rss_bytes()) / 1e6);
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
    }
    return 0;
}

const Registrar bench_command{Command{
    "bench", "measure deformation throughput, raster and encode cost against this machine's floors",
    "quadface bench [--quick] [--heads 1,16,64,256,1024] [--repeats N] [--samples 4|2|1] [--json] "
    "[--head DIR] [--ict DIR] [--deform-only | --aa-only]",
    scene_options({{"quick", false, "small sizes and few repeats (a smoke test)"},
                   {"heads", true, "head counts to deform (default 1,16,64,256,1024)"},
                   {"repeats", true, "timed repeats per case, median reported (default 5)"},
                   {"ict", true, "also deform this imported ICT head (quadface import ict -o DIR)"},
                   {"deform-only", false, "only the deformation section (no raster/encode)"},
                   {"aa-only", false,
                    "only the antialiasing section (1x, edge filter and 4x, interleaved)"}}),
    run_bench}};

} // namespace
} // namespace quadface::cli
