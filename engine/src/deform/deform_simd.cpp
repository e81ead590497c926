// The head-vectorised CPU deformer (deform_cpu_simd in quadface/deform.hpp): deform_cpu's math
// with one SIMD lane per head. Vectorising across vertices needs gathers of per-head coefficients
// (each vertex has its own regions and FAPs) and measured slower than scalar code on these
// machines; across heads every per-vertex value is one broadcast and every per-head coefficient a
// contiguous vector load (reference/lavapipe.md §3b: 320-500 M vertex-heads/s on 2 cores).
//
// This file is built with -ffp-contract=fast (engine/CMakeLists.txt): the multiply-adds fuse,
// which is why results differ from deform_cpu by rounding only.
#include "quadface/deform.hpp"

#include "quadface/error.hpp"

#include "concurrency/thread_pool.hpp"
#include "deform/globe_stage.hpp"
#include "deform/identity_stage.hpp"

#include <cstring>
#include <memory>
#include <utility>
#include <vector>

namespace quadface {

namespace {

// Heads per block: one register of floats of the instruction set the kernel runs on (16 for
// AVX-512, 8 for AVX2, 4 for baseline SSE). A block wider than the registers is emulated: on an
// AVX2-only machine the 16-lane kernel built every broadcast through the stack and ran at a
// third of the 8-lane one (issue 16).
// (Specialisations, not an alias template: GCC drops vector_size from a dependent alias.)
template <std::size_t L> struct VecType;
template <> struct VecType<4> { typedef float type __attribute__((vector_size(16))); };
template <> struct VecType<8> { typedef float type __attribute__((vector_size(32))); };
template <> struct VecType<16> { typedef float type __attribute__((vector_size(64))); };
template <std::size_t L> using VecOf = typename VecType<L>::type;

constexpr std::size_t fdt_vecs = region_count * 12;
constexpr std::size_t fap_vecs = fap_count * 3;
constexpr std::size_t rigid_vecs = 48;

// The parameters of up to 16 heads, transposed so that lane l holds head first + l. Lanes past
// the last head repeat it (their results are never stored), so the "used" flags stay exact.
// Aligned explicitly: in a TU built for baseline x86-64 GCC gives the 64-byte vector type only
// 16-byte alignment, while the AVX clones load it with aligned 32/64-byte moves.
template <std::size_t L> struct alignas(64) Block {
    static constexpr std::size_t lanes = L;
    using Vec = VecOf<L>;
    Vec fdt[fdt_vecs];     // region r, coefficient c (deform.hpp order) at r * 12 + c
    Vec fap[fap_vecs];     // FAP i, model-space xyz at i * 3 + c
    Vec rigid[rigid_vecs]; // jaw, left eye, right eye, head: 3 rows of 4 each
    Vec lid_turn[4];       // FAPs 19-22: the turn of a weight-1 vertex (texel w)
    std::size_t first = 0, count = 0;
    bool region_used[region_count]{}; // some lane has a non-zero coefficient
    bool fap_used[fap_count]{};       // some lane has a non-zero displacement
    bool rigid_used[4]{};             // some lane's matrix is not the identity
};

template <std::size_t L>
void fill_block(std::span<const float> params, std::size_t first, std::size_t count, Block<L>& b) {
    constexpr std::size_t lanes = L;
    b.first = first;
    b.count = count;
    for (std::size_t l = 0; l < lanes; ++l) {
        const float* p = &params[(first + std::min(l, count - 1)) * head_param_floats];
        for (std::size_t r = 0; r < region_count; ++r) {
            for (std::size_t c = 0; c < 12; ++c) {
                const float value = p[(param_fdt_texel + r * 3) * 4 + c];
                b.fdt[r * 12 + c][l] = value;
                b.region_used[r] = b.region_used[r] || value != 0.0f;
            }
        }
        for (std::size_t f = 0; f < fap_count; ++f) {
            for (std::size_t c = 0; c < 3; ++c) {
                const float value = p[(param_fap_texel + f) * 4 + c];
                b.fap[f * 3 + c][l] = value;
                b.fap_used[f] = b.fap_used[f] || value != 0.0f;
            }
        }
        for (std::size_t i = 0; i < 4; ++i)
            b.lid_turn[i][l] = p[(param_fap_texel + 18 + i) * 4 + 3];
        for (std::size_t m = 0; m < 4; ++m) {
            for (std::size_t i = 0; i < 12; ++i) {
                const float value = p[param_rigid_texel * 4 + m * 12 + i];
                b.rigid[m * 12 + i][l] = value;
                const float identity = (i % 5 == 0) ? 1.0f : 0.0f;
                b.rigid_used[m] = b.rigid_used[m] || value != identity;
            }
        }
    }
}

// q = M p for a block of 3×4 row-major matrices.
template <typename Vec>
[[gnu::always_inline]] inline void apply_rows(const Vec* m, const Vec& x, const Vec& y,
                                              const Vec& z, Vec& qx, Vec& qy, Vec& qz) {
    qx = m[0] * x + m[1] * y + m[2] * z + m[3];
    qy = m[4] * x + m[5] * y + m[6] * z + m[7];
    qz = m[8] * x + m[9] * y + m[10] * z + m[11];
}

using Vec4 = float __attribute__((vector_size(4 * sizeof(float))));

// The 128-bit group g of a block vector (a constant after unrolling: one extract per group).
template <std::size_t L>
[[gnu::always_inline]] inline Vec4 group4(const VecOf<L>& v, std::size_t g) {
    if constexpr (L == 4) {
        return v;
    } else if constexpr (L == 8) {
        if (g == 0)
            return __builtin_shufflevector(v, v, 0, 1, 2, 3);
        return __builtin_shufflevector(v, v, 4, 5, 6, 7);
    } else {
        switch (g) {
        case 0:
            return __builtin_shufflevector(v, v, 0, 1, 2, 3);
        case 1:
            return __builtin_shufflevector(v, v, 4, 5, 6, 7);
        case 2:
            return __builtin_shufflevector(v, v, 8, 9, 10, 11);
        default:
            return __builtin_shufflevector(v, v, 12, 13, 14, 15);
        }
    }
}

// One 4-lane shuffle pattern (indices 0-3 pick from a, 4-7 from b) applied in every 128-bit
// group of a block vector, so the 4×4 transpose below is written once for every block width
// (__builtin_shufflevector: GCC 12+ and clang).
template <std::size_t L> constexpr int group_lane(int pattern, std::size_t group) {
    return pattern < 4 ? static_cast<int>(4 * group) + pattern
                       : static_cast<int>(L + 4 * group) + pattern - 4;
}
// Results leave through a reference: returning a 32/64-byte vector from a function in this
// baseline-x86-64 TU is an ABI warning (-Wpsabi), even always inlined.
template <std::size_t L, int P0, int P1, int P2, int P3, std::size_t... I>
[[gnu::always_inline]] inline void shuffle_groups(const VecOf<L>& a, const VecOf<L>& b,
                                                  VecOf<L>& out, std::index_sequence<I...>) {
    constexpr int pattern[4] = {P0, P1, P2, P3};
    out = __builtin_shufflevector(a, b, group_lane<L>(pattern[I % 4], I / 4)...);
}
template <std::size_t L, int P0, int P1, int P2, int P3>
[[gnu::always_inline]] inline void shuffle_groups(const VecOf<L>& a, const VecOf<L>& b,
                                                  VecOf<L>& out) {
    shuffle_groups<L, P0, P1, P2, P3>(a, b, out, std::make_index_sequence<L>{});
}

// Writes lane l's (x, y, z, 1) to out[((first + l)·N + v)·4]: a 4×4 transpose per group of four
// lanes, then one 16-byte store per head.
template <std::size_t L>
[[gnu::always_inline]] inline void
store_lanes(const VecOf<L>& x, const VecOf<L>& y, const VecOf<L>& z, std::size_t first,
            std::size_t count, std::size_t n, std::size_t v, float* out) {
    static_assert(L == 4 || L == 8 || L == 16);
    using Vec = VecOf<L>;
    const Vec one = Vec{} + 1.0f;
    // unpacklo/hi of (x, y) and (z, 1), then the pairs of those: rows[k] = lanes 4g + k.
    Vec xy_lo, xy_hi, z1_lo, z1_hi, rows[4];
    shuffle_groups<L, 0, 4, 1, 5>(x, y, xy_lo);
    shuffle_groups<L, 2, 6, 3, 7>(x, y, xy_hi);
    shuffle_groups<L, 0, 4, 1, 5>(z, one, z1_lo);
    shuffle_groups<L, 2, 6, 3, 7>(z, one, z1_hi);
    shuffle_groups<L, 0, 1, 4, 5>(xy_lo, z1_lo, rows[0]);
    shuffle_groups<L, 2, 3, 6, 7>(xy_lo, z1_lo, rows[1]);
    shuffle_groups<L, 0, 1, 4, 5>(xy_hi, z1_hi, rows[2]);
    shuffle_groups<L, 2, 3, 6, 7>(xy_hi, z1_hi, rows[3]);
    // rows[k] holds, in its 4-float group g, the output of lane 4g + k. Each group leaves as one
    // vector (an extract, not four scalar moves through the stack).
    for (std::size_t g = 0; g < L / 4; ++g) {
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t lane = 4 * g + k;
            if (lane >= count)
                return;
            const Vec4 v4 = group4<L>(rows[k], g);
            std::memcpy(out + ((first + lane) * n + v) * 4, &v4, sizeof v4);
        }
    }
}

template <std::size_t L> struct Job {
    const DeformMesh* mesh;
    const Block<L>* blocks;
    std::size_t block_count;
    float* out;
};

// Every block over vertices [begin, end). Inlined into one function per instruction set below.
template <std::size_t L>
[[gnu::always_inline]] inline void deform_range(const Job<L>& job, std::size_t begin,
                                                std::size_t end) {
    using Vec = VecOf<L>;
    const DeformMesh& mesh = *job.mesh;
    const std::size_t n = mesh.vertex_count;
    const float* fr = mesh.frame.data();
    const float inv_scale = 1.0f / fr[3];
    const float s = fr[3];
    const float sx[3] = {s * fr[4], s * fr[5], s * fr[6]};
    const float sy[3] = {s * fr[8], s * fr[9], s * fr[10]};
    const float sz[3] = {s * fr[12], s * fr[13], s * fr[14]};
    constexpr auto eye_left = static_cast<std::uint32_t>(Part::EyeLeft);
    constexpr auto eye_right = static_cast<std::uint32_t>(Part::EyeRight);
    for (std::size_t bi = 0; bi < job.block_count; ++bi) {
        const Block<L>& b = job.blocks[bi];
        for (std::size_t v = begin; v < end; ++v) {
            const float* p0 = &mesh.positions[v * 4];
            const float* w = &mesh.weights[v * 16];
            const std::uint32_t* id = &mesh.indices[v * 4];
            Vec x = Vec{} + p0[0], y = Vec{} + p0[1], z = Vec{} + p0[2];

            // FDT: Σ_j w_j · map_j(x, y) with the weight folded into the 6 monomials, so each
            // region costs 12 fused multiply-adds per head.
            const float rel[3] = {p0[0] - fr[0], p0[1] - fr[1], p0[2] - fr[2]};
            const float fx = (rel[0] * fr[4] + rel[1] * fr[5] + rel[2] * fr[6]) * inv_scale;
            const float fy = (rel[0] * fr[8] + rel[1] * fr[9] + rel[2] * fr[10]) * inv_scale;
            Vec dx{}, dy{};
            bool moved = false;
            for (unsigned j = 0; j < 4; ++j) {
                const std::uint32_t r = (id[0] >> (8 * j)) & 0xffu;
                if (r == 0xffu || w[j] == 0.0f || !b.region_used[r])
                    continue;
                const float m[6] = {w[j] * fx * fx, w[j] * fx * fy, w[j] * fy * fy,
                                    w[j] * fx,      w[j] * fy,      w[j]};
                const Vec* c = &b.fdt[r * 12];
                dx += m[0] * c[0] + m[1] * c[1] + m[2] * c[2] + m[3] * c[3] + m[4] * c[4] +
                      m[5] * c[5];
                dy += m[0] * c[6] + m[1] * c[7] + m[2] * c[8] + m[3] * c[9] + m[4] * c[10] +
                      m[5] * c[11];
                moved = true;
            }
            if (moved) {
                Vec dz{};
                if (w[14] != 0.0f || w[15] != 0.0f) { // deform_cpu's slide (fdt_slide.hpp)
                    const Vec along = dx * w[14] + dy * w[15];
                    dx -= along * w[14];
                    dy -= along * w[15];
                    dz = -along * p0[3];
                }
                // deform_cpu's eyeball constraint, per lane: few vertices lie on an eyeball.
                const float fz = (rel[0] * fr[12] + rel[1] * fr[13] + rel[2] * fr[14]) * inv_scale;
                const deform_detail::GlobeContact globe =
                    deform_detail::globe_contact(mesh.globes.data(), fx, fy, fz, id[3]);
                if (globe.keep2 > 0.0f) {
                    for (std::size_t l = 0; l < b.count; ++l) {
                        if (dx[l] != 0.0f || dy[l] != 0.0f)
                            dz[l] += deform_detail::globe_lift(globe, fx + dx[l], fy + dy[l],
                                                               fz + dz[l]);
                    }
                }
                x += dz * sz[0];
                y += dz * sz[1];
                z += dz * sz[2];
                x += dx * sx[0] + dy * sy[0];
                y += dx * sx[1] + dy * sy[1];
                z += dx * sx[2] + dy * sy[2];
            }

            // FAP displacements; a lid FAP in the last slot is a turn (deform_cpu's turn_lid,
            // per lane: few vertices are lids).
            for (unsigned k = 0; k < 8; ++k) {
                const std::uint32_t f = (id[1 + k / 4] >> (8 * (k % 4))) & 0xffu;
                const float wk = w[4 + k];
                if (f == 0xffu || wk == 0.0f || !b.fap_used[f])
                    continue;
                const Vec* d = &b.fap[f * 3];
                if (k == 7 && is_lid_fap(static_cast<int>(f) + 1)) {
                    for (std::size_t l = 0; l < b.count; ++l) {
                        const float lid[4] = {d[0][l], d[1][l], d[2][l], b.lid_turn[f - 18][l]};
                        float q[3] = {x[l], y[l], z[l]};
                        turn_lid(fr, lid, wk, q);
                        x[l] = q[0];
                        y[l] = q[1];
                        z[l] = q[2];
                    }
                    continue;
                }
                x += wk * d[0];
                y += wk * d[1];
                z += wk * d[2];
            }

            // Rigid parts: an identity rotation is skipped (it would give p exactly).
            Vec qx, qy, qz;
            if (w[12] != 0.0f && b.rigid_used[0]) {
                apply_rows(&b.rigid[0], x, y, z, qx, qy, qz);
                x += w[12] * (qx - x);
                y += w[12] * (qy - y);
                z += w[12] * (qz - z);
            }
            const std::uint32_t part = id[3];
            if ((part == eye_left && b.rigid_used[1]) || (part == eye_right && b.rigid_used[2])) {
                apply_rows(&b.rigid[part == eye_left ? 12 : 24], x, y, z, qx, qy, qz);
                x = qx;
                y = qy;
                z = qz;
            }
            if (w[13] != 0.0f && b.rigid_used[3]) {
                apply_rows(&b.rigid[36], x, y, z, qx, qy, qz);
                x += w[13] * (qx - x);
                y += w[13] * (qy - y);
                z += w[13] * (qz - z);
            }
            store_lanes<L>(x, y, z, b.first, b.count, n, v, job.out);
        }
    }
}

// One copy of the kernel per instruction set, chosen at run time.
#if defined(__x86_64__) || defined(__i386__)
#define QUADFACE_X86 1
[[gnu::target("avx512f,avx512vl,avx512dq,avx2,fma")]] void
deform_range_avx512(const Job<16>& job, std::size_t begin, std::size_t end) {
    deform_range<16>(job, begin, end);
}
[[gnu::target("avx2,fma")]] void deform_range_avx2(const Job<8>& job, std::size_t begin,
                                                   std::size_t end) {
    deform_range<8>(job, begin, end);
}
#endif
void deform_range_portable(const Job<4>& job, std::size_t begin, std::size_t end) {
    deform_range<4>(job, begin, end);
}

// Every head of `params` in blocks of L lanes, over the pool.
template <std::size_t L>
void run_blocks(const DeformMesh& mesh, std::span<const float> params, std::span<float> out,
                std::size_t heads, unsigned threads,
                void (*range)(const Job<L>&, std::size_t, std::size_t)) {
    const std::size_t block_count = (heads + L - 1) / L;
    std::vector<Block<L>> blocks(block_count);
    for (std::size_t i = 0; i < block_count; ++i)
        fill_block<L>(params, i * L, std::min(L, heads - i * L), blocks[i]);
    const Job<L> job{&mesh, blocks.data(), block_count, out.data()};
    // A range per ~16k vertex-heads at least: below that, waking a pool worker (5-10 µs) costs
    // more than it saves.
    const std::size_t min_vertices = std::max<std::size_t>(1, 16384 / heads);
    ThreadPool::shared().parallel_for(
        mesh.vertex_count, threads, min_vertices,
        [&](std::size_t begin, std::size_t end) { range(job, begin, end); });
}

bool supported(SimdLevel level) {
    switch (level) {
    case SimdLevel::Auto:
    case SimdLevel::Portable:
        return true;
#ifdef QUADFACE_X86
    case SimdLevel::Avx512:
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512dq");
    case SimdLevel::Avx2:
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    case SimdLevel::Avx512:
    case SimdLevel::Avx2:
        return false;
#endif
    }
    return false;
}

} // namespace

SimdLevel best_simd_level() {
    static const SimdLevel best = supported(SimdLevel::Avx512) ? SimdLevel::Avx512
                                  : supported(SimdLevel::Avx2) ? SimdLevel::Avx2
                                                               : SimdLevel::Portable;
    return best;
}

const char* simd_level_name(SimdLevel level) {
    switch (level) {
    case SimdLevel::Auto:
        return simd_level_name(best_simd_level());
    case SimdLevel::Avx512:
        return "avx512";
    case SimdLevel::Avx2:
        return "avx2";
    case SimdLevel::Portable:
        return "portable";
    }
    return "?";
}

void deform_cpu_simd(const DeformMesh& mesh, std::span<const float> params, std::span<float> out,
                     unsigned threads, SimdLevel level) {
    const std::size_t n = mesh.vertex_count;
    if (params.size() % head_param_floats != 0)
        throw_usage("deform_cpu_simd: params must hold a whole number of head blocks");
    const std::size_t heads = params.size() / head_param_floats;
    if (out.size() != heads * n * 4)
        throw_usage("deform_cpu_simd: out must hold heads × vertices × 4");
    if (mesh.positions.size() != n * 4 || mesh.weights.size() != n * 16 ||
        mesh.indices.size() != n * 4)
        throw_usage("deform_cpu_simd: the mesh arrays do not match its vertex count");
    if (!supported(level))
        throw_usage(std::string("deform_cpu_simd: this CPU cannot run the ") +
                    simd_level_name(level) + " kernel");
    if (heads == 0 || n == 0)
        return;
    if (level == SimdLevel::Auto)
        level = best_simd_level();
    // Issue 19: people (the identity stage) run on the scalar twin; the vectorised kernel's
    // lanes share one neutral per vertex.
    for (std::size_t h = 0; h < heads; ++h)
        if (deform_detail::uses_identity(mesh, &params[h * head_param_floats]))
            return deform_cpu(mesh, params, out, threads);

#ifdef QUADFACE_X86
    if (level == SimdLevel::Avx512)
        return run_blocks<16>(mesh, params, out, heads, threads, deform_range_avx512);
    if (level == SimdLevel::Avx2)
        return run_blocks<8>(mesh, params, out, heads, threads, deform_range_avx2);
#endif
    run_blocks<4>(mesh, params, out, heads, threads, deform_range_portable);
}

} // namespace quadface
