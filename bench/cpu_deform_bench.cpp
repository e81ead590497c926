// Google Benchmark of the CPU deformers: the scalar reference deform_cpu and the head-vectorised
// deform_cpu_simd, on the build's default (MakeHuman) head with the scenes/fdt expressions at
// random intensities, FDT path and FAP path (FDT -> FAP, as `quadface bench` does).
// items_per_second = vertex-heads per second. Every benchmark first checks the fast kernel
// against the reference on its own inputs (1e-5 of the head's size), so a wrong kernel cannot
// report a speed.
//
//   ./build/quadface_cpu_bench [--benchmark_filter=simd] [--benchmark_repetitions=3]
//   QUADFACE_BENCH_HEAD=/path/to/head ./build/quadface_cpu_bench   (another head, e.g. ICT)
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/head.hpp"

#include <benchmark/benchmark.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <random>

namespace qf = quadface;

namespace {

struct Scene {
    qf::HeadAsset head;
    qf::DeformMesh mesh;
    qf::FdtLibrary library;
    qf::NeutralFace neutral;
    std::vector<qf::FapAxis> axes;
    double size = 1.0; // bounding-box diagonal, for the tolerance
};

const Scene& scene() {
    static const std::unique_ptr<Scene> s = [] {
        auto out = std::make_unique<Scene>();
        const char* dir = std::getenv("QUADFACE_BENCH_HEAD");
        out->head = qf::load_head(dir ? dir : QUADFACE_MAKEHUMAN_HEAD);
        out->mesh = qf::make_deform_mesh(out->head);
        out->library = qf::load_fdt_library(QUADFACE_SOURCE_DIR "/scenes/fdt");
        out->neutral = qf::make_neutral_face(out->head);
        out->axes = qf::standard_fap_axes(out->head.fapu);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const auto& p : out->head.mesh.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        out->size = static_cast<double>(glm::length(hi - lo));
        return out;
    }();
    return *s;
}

// The parameter blocks of `heads` heads (cached: FDT -> FAP costs more than a deformation).
const std::vector<float>& params(std::size_t heads, bool fap_path) {
    static std::map<std::pair<std::size_t, bool>, std::vector<float>> cache;
    auto& p = cache[{heads, fap_path}];
    if (!p.empty()) return p;
    const Scene& s = scene();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> t(0.2, 1.2);
    const auto names = s.library.names();
    p.resize(heads * qf::head_param_floats);
    for (std::size_t h = 0; h < heads; ++h) {
        const qf::Fdt expression = qf::interpolate(s.library.at(names[h % names.size()]), t(rng));
        const auto slot = std::span(p).subspan(h * qf::head_param_floats, qf::head_param_floats);
        if (fap_path)
            qf::pack_head_params(s.mesh, qf::Fdt::neutral(), qf::fdt_to_fap(expression, s.neutral),
                                 s.axes, slot);
        else
            qf::pack_head_params(s.mesh, expression, qf::FapFrame{}, s.axes, slot);
    }
    return p;
}

void check_against_reference(benchmark::State& state, std::span<const float> p, std::size_t heads) {
    const Scene& s = scene();
    std::vector<float> ref(heads * s.mesh.vertex_count * 4), fast(ref.size());
    qf::deform_cpu(s.mesh, p, ref);
    qf::deform_cpu_simd(s.mesh, p, fast);
    double diff = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i)
        diff = std::max(diff, std::abs(double(ref[i]) - double(fast[i])));
    if (diff > 1e-5 * s.size) state.SkipWithError("deform_cpu_simd differs from deform_cpu");
}

template <bool Simd> void deform(benchmark::State& state) {
    const auto heads = static_cast<std::size_t>(state.range(0));
    const bool fap_path = state.range(1) != 0;
    const auto threads = static_cast<unsigned>(state.range(2));
    const Scene& s = scene();
    const auto& p = params(heads, fap_path);
    if constexpr (Simd) check_against_reference(state, p, heads);
    std::vector<float> out(heads * s.mesh.vertex_count * 4);
    for (auto _ : state) {
        if constexpr (Simd)
            qf::deform_cpu_simd(s.mesh, p, out, threads);
        else
            qf::deform_cpu(s.mesh, p, out, threads);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(heads * s.mesh.vertex_count));
    state.SetLabel(std::string(Simd ? qf::simd_level_name(qf::SimdLevel::Auto) : "scalar") +
                   ", " + std::to_string(s.mesh.vertex_count) + " vertices");
}

// threads 0 = every core (what `--backend cpu` uses), 1 = one core.
BENCHMARK(deform<false>)
    ->Name("reference")
    ->ArgNames({"heads", "fap", "threads"})
    ->ArgsProduct({{1, 16, 64, 256}, {0, 1}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(deform<true>)
    ->Name("simd")
    ->ArgNames({"heads", "fap", "threads"})
    ->ArgsProduct({{1, 16, 64, 256, 1024}, {0, 1}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    try {
        (void)scene();
    } catch (const qf::Error& e) {
        std::cerr << "quadface_cpu_bench: " << e.what() << "\n";
        return 2;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
