// Issue 19: the identity stage's cost in `quadface bench` (bench_identity.hpp).
#include "bench_identity.hpp"
#include "bench_deform.hpp"

#include "quadface/deform.hpp"
#include "quadface/identity.hpp"

#include <chrono>
#include <cstdio>

namespace quadface::cli {

void identity_bench(const HeadAsset& head, const FdtLibrary& library,
                    const RendererFactory& make_renderer, std::size_t count, int repeats,
                    bool human, nlohmann::json& rows) {
    if (head.identity.empty()) return;
    HeadAsset plain = head;
    plain.identity = {};
    const NeutralFace neutral = make_neutral_face(head);
    const auto heads = make_bench_heads(count, false, library, neutral);
    auto people = heads;
    const auto drawn = draw_people(head.identity, count, 19);
    for (std::size_t i = 0; i < count; ++i) people[i].identity = drawn[i];
    const auto columns = static_cast<std::uint32_t>(std::min<std::size_t>(count, 64));
    const FrameLayout tiny{16, 16, columns};
    // deform.comp's timestamp span, median of `repeats` after a warm-up frame (lavapipe's JIT).
    auto gpu_ms = [&](Renderer& r, const std::vector<HeadInstance>& batch) {
        r.render(batch, tiny);
        std::vector<double> ms;
        for (int i = 0; i < repeats; ++i) {
            FrameStats stats;
            r.render(batch, tiny, &stats);
            ms.push_back(stats.deform_ms);
        }
        return bench_median(ms);
    };
    // The CPU reference over the same blocks the renderer packs (its per-person constants).
    auto cpu_ms = [&](const HeadAsset& h, const std::vector<HeadInstance>& batch) {
        const DeformMesh mesh = make_deform_mesh(h);
        const IdentityRig rig(h);
        std::vector<float> params(batch.size() * head_param_floats);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            const auto block = std::span(params).subspan(i * head_param_floats, head_param_floats);
            const PersonShape who = rig.person(batch[i].identity);
            pack_head_params(person_constants(mesh, who), batch[i].fdt, batch[i].faps,
                             standard_fap_axes(who.fapu), block);
            pack_identity(batch[i].identity, block);
        }
        std::vector<float> out(batch.size() * mesh.vertex_count * 4);
        std::vector<double> ms;
        for (int i = 0; i < repeats; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            deform_cpu(mesh, params, out);
            ms.push_back(std::chrono::duration<double, std::milli>(
                             std::chrono::steady_clock::now() - t0).count());
        }
        return bench_median(ms);
    };
    const auto plain_renderer = make_renderer(plain);
    const auto basis_renderer = make_renderer(head);
    const double gpu_plain = gpu_ms(*plain_renderer, heads);
    const double gpu_unused = gpu_ms(*basis_renderer, heads);
    const double gpu_people = gpu_ms(*basis_renderer, people);
    const double cpu_plain = cpu_ms(plain, heads);
    const double cpu_unused = cpu_ms(head, heads);
    const double cpu_people = cpu_ms(head, people);
    rows.push_back({{"head", head.name},
                    {"heads", count},
                    {"components", head.identity.components},
                    {"vulkan_deform_ms_without_basis", gpu_plain},
                    {"vulkan_deform_ms_basis_unused", gpu_unused},
                    {"vulkan_deform_ms_people", gpu_people},
                    {"vulkan_unused_over_without", gpu_unused / gpu_plain},
                    {"vulkan_people_over_without", gpu_people / gpu_plain},
                    {"cpu_reference_ms_without_basis", cpu_plain},
                    {"cpu_reference_ms_basis_unused", cpu_unused},
                    {"cpu_reference_ms_people", cpu_people},
                    {"cpu_unused_over_without", cpu_unused / cpu_plain},
                    {"cpu_people_over_without", cpu_people / cpu_plain}});
    if (human) {
        std::printf("\nidentity stage (%s, %zu heads, %zu components), deform ms: vulkan "
                    "%.2f without basis, %.2f basis unused (%.2fx), %.2f people (%.2fx); cpu ref "
                    "%.1f, %.1f (%.2fx), %.1f (%.2fx)\n",
                    head.name.c_str(), count, head.identity.components, gpu_plain, gpu_unused,
                    gpu_unused / gpu_plain, gpu_people, gpu_people / gpu_plain, cpu_plain,
                    cpu_unused, cpu_unused / cpu_plain, cpu_people, cpu_people / cpu_plain);
        std::fflush(stdout);
    }
}

} // namespace quadface::cli
