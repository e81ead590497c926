#include "quadface/compression.hpp"

#include "concurrency/thread_pool.hpp"
#include "quadface/error.hpp"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace quadface {
namespace {

constexpr std::uint32_t comp_index_mask =
    0x7fffffffu; // bit 31 flags a fan start (fan_adjacency.hpp)
constexpr std::uint32_t comp_fan_start = 0x80000000u;

glm::vec3 rest_point(std::span<const float> p, std::size_t v) {
    return {p[v * 4], p[v * 4 + 1], p[v * 4 + 2]};
}

// Any orthonormal basis of the plane normal to n: the measure does not depend on which.
std::pair<glm::dvec3, glm::dvec3> compression_tangents(glm::dvec3 n) {
    const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 t1 = glm::normalize(glm::cross(helper, n));
    return {t1, glm::cross(n, t1)};
}

// Inverse of the symmetric 3×3 normal matrix; false when the ring's directions do not determine
// a 2-D strain (fewer than three distinct directions, or nearly so). det / trace³ is 1/32 for
// directions spread evenly round the ring and 0.023 for a triangulated grid; below 3e-3 (a tenth
// of even) the fit overshoots: on ICT's glabella in the smile such rings reported 0.38-1.0
// (1.0 is a full collapse) where no edge shortened by more than 21 %, and each drew a wrinkle
// smudge among neighbours at 0.1-0.2. Such a vertex reports no compression (was: below 1e-6).
bool invert_normal_matrix(const std::array<double, 9>& m, std::array<double, 9>& inv) {
    const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
                 c02 = m[3] * m[7] - m[4] * m[6];
    const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    const double trace = m[0] + m[4] + m[8];
    if (!(std::abs(det) > 3e-3 * trace * trace * trace))
        return false;
    const double s = 1.0 / det;
    inv = {c00 * s, (m[2] * m[7] - m[1] * m[8]) * s, (m[1] * m[5] - m[2] * m[4]) * s,
           c01 * s, (m[0] * m[8] - m[2] * m[6]) * s, (m[2] * m[3] - m[0] * m[5]) * s,
           c02 * s, (m[1] * m[6] - m[0] * m[7]) * s, (m[0] * m[4] - m[1] * m[3]) * s};
    return true;
}

} // namespace

CompressionRest build_compression_rest(std::span<const std::uint32_t> offsets,
                                       std::span<const std::uint32_t> entries,
                                       std::span<const float> rest_positions) {
    if (offsets.empty() || rest_positions.size() != (offsets.size() - 1) * 4 ||
        offsets.back() != entries.size())
        throw_usage("build_compression_rest: offsets, entries and positions disagree");
    const std::size_t n = offsets.size() - 1;
    CompressionRest out;
    out.entries.assign(entries.size() * 4, 0.0f);
    out.tangents.assign(n * 8, 0.0f);
    std::vector<std::uint32_t> seen;
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3 pv = rest_point(rest_positions, v);
        // The neutral normal, summed over the fans' triangles as normals.comp does.
        glm::dvec3 sum(0.0), prev(0.0);
        for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
            const std::uint32_t u = entries[e] & comp_index_mask;
            if (u >= n)
                throw_usage("build_compression_rest: a neighbour index is out of range");
            const glm::dvec3 q = glm::dvec3(rest_point(rest_positions, u) - pv);
            if ((entries[e] & comp_fan_start) == 0)
                sum += glm::cross(prev, q);
            prev = q;
        }
        if (!(glm::dot(sum, sum) > 1e-30))
            continue; // no triangle: no plane, the vertex reports no compression
        const auto [t1, t2] = compression_tangents(glm::normalize(sum));
        for (int c = 0; c < 3; ++c) {
            out.tangents[v * 8 + static_cast<std::size_t>(c)] = static_cast<float>(t1[c]);
            out.tangents[v * 8 + 4 + static_cast<std::size_t>(c)] = static_cast<float>(t2[c]);
        }
        // The least-squares system over the distinct neighbours.
        std::array<double, 9> m{};
        seen.clear();
        std::vector<std::array<double, 3>> rows(offsets[v + 1] - offsets[v]);
        for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
            const std::uint32_t u = entries[e] & comp_index_mask;
            // L² in float exactly as the kernels form |e'|², so a neutral copy cancels to zero.
            const glm::vec3 q = rest_point(rest_positions, u) - pv;
            out.entries[e * 4 + 3] = q.x * q.x + q.y * q.y + q.z * q.z;
            auto& r = rows[e - offsets[v]];
            r = {0.0, 0.0, 0.0};
            if (std::find(seen.begin(), seen.end(), u) != seen.end())
                continue;
            seen.push_back(u);
            const double a = glm::dot(glm::dvec3(q), t1);
            const double b = glm::dot(glm::dvec3(q), t2);
            const double len = std::sqrt(a * a + b * b);
            if (!(len > 1e-12))
                continue;
            r = {(a / len) * (a / len), 2.0 * (a / len) * (b / len), (b / len) * (b / len)};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    m[static_cast<std::size_t>(i * 3 + j)] +=
                        r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(j)];
        }
        std::array<double, 9> inv{};
        if (!invert_normal_matrix(m, inv))
            continue;
        for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
            const auto& r = rows[e - offsets[v]];
            const double l2 = out.entries[e * 4 + 3];
            if (!(l2 > 0.0))
                continue;
            for (std::size_t i = 0; i < 3; ++i)
                out.entries[e * 4 + i] = static_cast<float>(
                    (inv[i * 3] * r[0] + inv[i * 3 + 1] * r[1] + inv[i * 3 + 2] * r[2]) /
                    (2.0 * l2));
        }
    }
    return out;
}

void compression_from_strain(const float strain[3], const float* t1, const float* t2,
                             float out[4]) {
    const float e0 = strain[0], e1 = strain[1], e2 = strain[2];
    const float mean = 0.5f * (e0 + e2), hd = 0.5f * (e0 - e2);
    const float lambda = mean - std::sqrt(hd * hd + e1 * e1);
    const float c = 1.0f - std::sqrt(std::max(1.0f + 2.0f * lambda, 0.0f));
    out[0] = out[1] = out[2] = out[3] = 0.0f;
    if (!(c >= compression_dead_zone))
        return;
    // (E − λI) v = 0: v is normal to either row; take the better conditioned one.
    float vx = e1, vy = lambda - e0;
    const float bx = lambda - e2, by = e1;
    if (bx * bx + by * by > vx * vx + vy * vy) {
        vx = bx;
        vy = by;
    }
    if (!(vx * vx + vy * vy > 1e-30f)) {
        vx = 1.0f; // isotropic: every direction is the most compressed
        vy = 0.0f;
    }
    const float d[3] = {vx * t1[0] + vy * t2[0], vx * t1[1] + vy * t2[1], vx * t1[2] + vy * t2[2]};
    const float inv = 1.0f / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    out[0] = d[0] * inv;
    out[1] = d[1] * inv;
    out[2] = d[2] * inv;
    out[3] = c;
}

void compute_compression_cpu(std::span<const std::uint32_t> offsets,
                             std::span<const std::uint32_t> entries, const CompressionRest& rest,
                             std::size_t head_count, std::span<const float> positions,
                             std::span<float> out, unsigned threads) {
    if (offsets.empty())
        throw_usage("compute_compression_cpu: no vertices");
    const std::size_t n = offsets.size() - 1;
    if (rest.entries.size() != entries.size() * 4 || rest.tangents.size() != n * 8)
        throw_usage("compute_compression_cpu: the rest data does not match the neighbour list");
    if (positions.size() != head_count * n * 4 || out.size() != positions.size())
        throw_usage("compute_compression_cpu: positions and out must hold heads × vertices × 4");
    ThreadPool::shared().parallel_for(head_count * n, threads, 2048, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t h = i / n, v = i % n;
            const float* base = &positions[h * n * 4];
            const float* pv = base + v * 4;
            float strain[3] = {0.0f, 0.0f, 0.0f};
            for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
                const float* pu = base + std::size_t{entries[e] & comp_index_mask} * 4;
                const float q[3] = {pu[0] - pv[0], pu[1] - pv[1], pu[2] - pv[2]};
                const float* g = &rest.entries[std::size_t{e} * 4];
                const float delta = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) - g[3];
                strain[0] += g[0] * delta;
                strain[1] += g[1] * delta;
                strain[2] += g[2] * delta;
            }
            compression_from_strain(strain, &rest.tangents[v * 8], &rest.tangents[v * 8 + 4],
                                    &out[i * 4]);
        }
    });
}

} // namespace quadface
