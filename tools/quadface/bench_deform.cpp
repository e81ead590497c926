// The deformation section of `quadface bench` (see bench_deform.hpp).
#include "bench_deform.hpp"

#include "quadface/deform.hpp"
#include "quadface/fdt_to_fap.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>

namespace quadface::cli {
namespace {

using Clock = std::chrono::steady_clock;

// ---- Work per vertex-head, counted from the kernels (deform.comp, deform_cpu_simd) -------------
// Only the per-head work counts: the face-frame transform and the monomials are per vertex and
// amortised over the heads. A term is counted only where the vertex has a non-zero weight, since
// both kernels skip the others (so this is the work the math needs, not what a dense loop does):
//   FDT   per non-zero region slot: 2 coordinates × 6 multiply-adds + the weight's 2 = 28 FLOP;
//         once per vertex with any region: back to model space, 3 × 2 multiply-adds = 12 FLOP
//   FAP   per non-zero FAP slot: 3 multiply-adds = 6 FLOP
//   rigid jaw (jaw weight ≠ 0) and head (head weight ≠ 0): 3×4 affine (9 multiply-adds = 18)
//         + blend (3 subtractions + 3 multiply-adds = 9) = 27 FLOP; eyeballs: the affine, 18 FLOP
// Bytes: the 16-byte output position is the only stream that grows with heads × vertices; the
// per-vertex inputs (96 B) are read once per chunk of heads and the per-head block (2 KiB) stays
// in cache, so 16 B per vertex-head is the traffic floor.
constexpr double flop_region = 28, flop_to_model = 12, flop_fap_slot = 6;
constexpr double flop_blended_rotation = 27, flop_eye_rotation = 18;
constexpr double bytes_per_vertex_head = 16;

constexpr unsigned stage_fdt = 1, stage_fap = 2, stage_rigid = 4;

// The stages a set of packed head blocks uses (as the renderer picks its pipeline).
unsigned stages_of(std::span<const float> params) {
    unsigned stages = 0;
    for (std::size_t h = 0; h < params.size() / head_param_floats; ++h) {
        const float* b = &params[h * head_param_floats];
        for (std::size_t i = param_fdt_texel * 4; i < param_fap_texel * 4; ++i)
            if (b[i] != 0.0f)
                stages |= stage_fdt;
        for (std::size_t i = param_fap_texel * 4; i < param_rigid_texel * 4; ++i)
            if (b[i] != 0.0f)
                stages |= stage_fap;
        for (std::size_t i = 0; i < 48; ++i)
            if (b[param_rigid_texel * 4 + i] != ((i % 12) % 5 == 0 ? 1.0f : 0.0f))
                stages |= stage_rigid;
    }
    return stages;
}

// Mean FLOPs per vertex-head of the stages used (see the counts above).
double flop_per_vertex_head(const DeformMesh& mesh, unsigned stages) {
    double total = 0.0;
    for (std::size_t v = 0; v < mesh.vertex_count; ++v) {
        const float* w = &mesh.weights[v * 16];
        const std::uint32_t part = mesh.indices[v * 4 + 3];
        if (stages & stage_fdt) {
            int regions = 0;
            for (int j = 0; j < 4; ++j)
                regions += w[j] != 0.0f;
            if (regions > 0)
                total += flop_region * regions + flop_to_model;
        }
        if (stages & stage_fap) {
            for (int k = 0; k < 8; ++k)
                total += w[4 + k] != 0.0f ? flop_fap_slot : 0.0;
        }
        if (stages & stage_rigid) {
            if (w[12] != 0.0f)
                total += flop_blended_rotation;
            if (w[13] != 0.0f)
                total += flop_blended_rotation;
            if (part == static_cast<std::uint32_t>(Part::EyeLeft) ||
                part == static_cast<std::uint32_t>(Part::EyeRight))
                total += flop_eye_rotation;
        }
    }
    return total / static_cast<double>(std::max<std::size_t>(1, mesh.vertex_count));
}

// Median wall time of `repeats` calls after one warm-up call.
template <typename Fn> double median_ms(int repeats, Fn fn) {
    fn();
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
        const auto start = Clock::now();
        fn();
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    }
    return bench_median(ms);
}

} // namespace

double bench_median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0 : values[values.size() / 2];
}

std::vector<HeadInstance> make_bench_heads(std::size_t count, bool fap_path,
                                           const FdtLibrary& library, const NeutralFace& neutral) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> t(0.2, 1.2);
    const auto names = library.names();
    std::vector<HeadInstance> heads(count);
    for (std::size_t h = 0; h < count; ++h) {
        const Fdt expression = interpolate(library.at(names[h % names.size()]), t(rng));
        if (fap_path)
            heads[h].faps = fdt_to_fap(expression, neutral);
        else
            heads[h].fdt = expression;
    }
    return heads;
}

void print_deform_header() {
    std::printf("%-10s %-4s %5s %6s | %9s %6s %6s | %9s | %9s %6s %6s | %9s | %7s\n", "head",
                "path", "heads", "FLOP", "deform", "%comp", "%bw", "normals", "cpu simd", "%comp",
                "%bw", "cpu ref", "gpu/cpu");
    std::printf("%-10s %-4s %5s %6s | %9s %6s %6s | %9s | %9s %6s %6s | %9s | %7s\n", "", "", "",
                "/v·h", "M v·h/s", "floor", "floor", "M v·h/s", "M v·h/s", "floor", "floor",
                "M v·h/s", "");
    std::fflush(stdout);
}

void deform_bench(const HeadAsset& head, const FdtLibrary& library, Renderer& renderer,
                  const MachineFloors& floors, const DeformBenchOptions& options,
                  nlohmann::json& rows) {
    const NeutralFace neutral = make_neutral_face(head);
    const DeformMesh mesh = make_deform_mesh(head);
    const auto axes = standard_fap_axes(head.fapu);
    const std::size_t vertices = mesh.vertex_count;
    for (const bool fap_path : {false, true}) {
        for (const std::size_t count : options.head_counts) {
            const auto heads = make_bench_heads(count, fap_path, library, neutral);
            std::vector<float> params(count * head_param_floats);
            for (std::size_t h = 0; h < count; ++h)
                pack_head_params(
                    mesh, heads[h].fdt, heads[h].faps, axes,
                    std::span<float>(params).subspan(h * head_param_floats, head_param_floats));
            const unsigned stages = stages_of(params);
            const double flop = flop_per_vertex_head(mesh, stages);

            // deform.comp's own timestamp span, from frames with tiny tiles so the raster costs
            // little; the first frame pays lavapipe's JIT of this stage variant: a warm-up.
            const auto columns = static_cast<std::uint32_t>(std::min<std::size_t>(count, 64));
            const FrameLayout tiny{16, 16, columns};
            renderer.render(heads, tiny);
            std::vector<double> gpu_ms, normals_ms;
            for (int r = 0; r < options.repeats; ++r) {
                FrameStats stats;
                renderer.render(heads, tiny, &stats);
                gpu_ms.push_back(stats.deform_ms);
                normals_ms.push_back(stats.normals_ms);
            }
            std::vector<float> out(count * vertices * 4);
            const double simd_ms =
                median_ms(options.repeats, [&] { deform_cpu_simd(mesh, params, out); });
            const double ref_ms =
                median_ms(options.repeats, [&] { deform_cpu(mesh, params, out); });

            const double work = static_cast<double>(count * vertices);
            const double gpu_rate = work / (bench_median(gpu_ms) / 1e3);
            const double normals_rate = work / (bench_median(normals_ms) / 1e3);
            const double simd_rate = work / (simd_ms / 1e3);
            const double ref_rate = work / (ref_ms / 1e3);
            const double compute_floor = flop > 0 ? floors.fma_gflop_per_s * 1e9 / flop : 0.0;
            const double bandwidth_floor = floors.triad_gb_per_s * 1e9 / bytes_per_vertex_head;
            auto fraction = [](double rate, double of) { return of > 0 ? rate / of : 0.0; };
            const double floor =
                compute_floor > 0 ? std::min(compute_floor, bandwidth_floor) : bandwidth_floor;
            rows.push_back(
                {{"head", head.name},
                 {"vertices", vertices},
                 {"path", fap_path ? "fap" : "fdt"},
                 {"heads", count},
                 {"stages",
                  {{"fdt", (stages & stage_fdt) != 0},
                   {"fap", (stages & stage_fap) != 0},
                   {"rigid", (stages & stage_rigid) != 0}}},
                 {"vulkan_device", renderer.device_description()},
                 {"vulkan_backend", backend_name(renderer.backend())},
                 {"cpu_device",
                  "host CPU, " + std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                      " threads"},
                 {"vulkan_vertex_heads_per_s", gpu_rate},
                 {"vulkan_normals_vertex_heads_per_s", normals_rate},
                 {"vulkan_normals_fraction_of_bandwidth_floor",
                  fraction(normals_rate, bandwidth_floor)},
                 {"cpu_vertex_heads_per_s", simd_rate},
                 {"cpu_simd_vertex_heads_per_s", simd_rate},
                 {"cpu_simd_isa", simd_level_name(SimdLevel::Auto)},
                 {"cpu_reference_vertex_heads_per_s", ref_rate},
                 {"vulkan_over_cpu", gpu_rate / simd_rate},
                 {"flop_per_vertex_head", flop},
                 {"bytes_per_vertex_head", bytes_per_vertex_head},
                 {"compute_floor_vertex_heads_per_s", compute_floor},
                 {"bandwidth_floor_vertex_heads_per_s", bandwidth_floor},
                 {"floor_vertex_heads_per_s", floor},
                 {"vulkan_fraction_of_floor", fraction(gpu_rate, floor)},
                 {"vulkan_fraction_of_compute_floor", fraction(gpu_rate, compute_floor)},
                 {"vulkan_fraction_of_bandwidth_floor", fraction(gpu_rate, bandwidth_floor)},
                 {"cpu_simd_fraction_of_compute_floor", fraction(simd_rate, compute_floor)},
                 {"cpu_simd_fraction_of_bandwidth_floor", fraction(simd_rate, bandwidth_floor)},
                 {"cpu_reference_fraction_of_compute_floor", fraction(ref_rate, compute_floor)}});
            if (options.human) {
                std::printf(
                    "%-10.10s %-4s %5zu %6.1f | %9.1f %5.1f%% %5.1f%% | %9.1f | %9.1f %5.1f%% "
                    "%5.1f%% | %9.1f | %7.2f\n",
                    head.name.c_str(), fap_path ? "fap" : "fdt", count, flop, gpu_rate / 1e6,
                    100 * fraction(gpu_rate, compute_floor),
                    100 * fraction(gpu_rate, bandwidth_floor), normals_rate / 1e6, simd_rate / 1e6,
                    100 * fraction(simd_rate, compute_floor),
                    100 * fraction(simd_rate, bandwidth_floor), ref_rate / 1e6,
                    gpu_rate / simd_rate);
                std::fflush(stdout);
            }
        }
    }
}

} // namespace quadface::cli
