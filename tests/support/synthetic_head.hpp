#pragma once
// Synthetic HeadAssets for tests: a UV sphere "head" (radius 1, face looking along +z) with two
// eyeball spheres, generated region weights, FAP influences, jaw and head weights. Not a face: it
// exercises every path of the deformers with known geometry.
#include "quadface/deform.hpp"
#include "quadface/head.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace quadface::testing {

inline void add_sphere(HeadMesh& mesh, glm::vec3 centre, float radius, int rings, int segments,
                       Part part) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const float pi = 3.14159265358979f;
    for (int i = 0; i <= rings; ++i) {
        const float theta = pi * static_cast<float>(i) / static_cast<float>(rings); // from +y
        for (int j = 0; j <= segments; ++j) {
            const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(segments);
            // phi = 0 points at -z (the seam is at the back), pi at the face (+z).
            const glm::vec3 n(-std::sin(theta) * std::sin(phi), std::cos(theta),
                              -std::sin(theta) * std::cos(phi));
            mesh.positions.push_back(centre + radius * n);
            mesh.normals.push_back(n);
            mesh.parts.push_back(part);
        }
    }
    const auto row = static_cast<std::uint32_t>(segments + 1);
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rings); ++i) {
        for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(segments); ++j) {
            const std::uint32_t a = base + i * row + j, b = a + row, c = b + 1, d = a + 1;
            // Counter-clockwise seen from outside.
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {a, b, d});
            if (i + 1 != static_cast<std::uint32_t>(rings))
                mesh.indices.insert(mesh.indices.end(), {d, b, c});
        }
    }
}

struct SyntheticOptions {
    int rings = 24;
    int segments = 32;
    std::uint32_t seed = 1;
    float jitter = 0.0f; ///< random radial noise on the skin, for "random meshes"
};

inline HeadAsset make_synthetic_head(const SyntheticOptions& o = {}) {
    HeadAsset head;
    head.name = "synthetic";
    add_sphere(head.mesh, {0, 0, 0}, 1.0f, o.rings, o.segments, Part::Skin);
    const std::size_t skin = head.mesh.positions.size();
    const glm::vec3 eye_l(0.3f, 0.25f, 0.82f), eye_r(-0.3f, 0.25f, 0.82f);
    add_sphere(head.mesh, eye_l, 0.16f, 8, 12, Part::EyeLeft);
    add_sphere(head.mesh, eye_r, 0.16f, 8, 12, Part::EyeRight);
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    if (o.jitter > 0.0f) {
        for (std::size_t v = 0; v < skin; ++v)
            head.mesh.positions[v] *= 1.0f + o.jitter * (uni(rng) - 0.5f);
    }
    const std::size_t n = head.mesh.positions.size();

    head.fdp_positions[FdpId{3, 5}] = glm::dvec3(eye_l) + glm::dvec3(0, 0, 0.16);
    head.fdp_positions[FdpId{3, 6}] = glm::dvec3(eye_r) + glm::dvec3(0, 0, 0.16);
    head.fdp_positions[FdpId{2, 1}] = {0.0, -0.85, 0.5};
    head.fdp_positions[FdpId{7, 1}] = {0.0, -0.9, -0.2};
    head.frame.origin = {0.0, 0.25, 0.98};
    head.frame.scale = 0.6;
    head.fapu = Fapu{0.05, 0.6, 0.4, 0.35, 0.5};
    head.rigid.jaw_pivot = {0.0, -0.1, -0.3};
    head.rigid.eye_centre[0] = eye_l;
    head.rigid.eye_centre[1] = eye_r;
    head.rigid.head_pivot = {0.0, -0.9, -0.2};

    // Region weights: a soft nearest-centre assignment of front skin vertices to a 4×4 grid of
    // region centres in the face plane (top 4, normalised), zero on the back of the sphere.
    head.regions.resize(n);
    head.influences.resize(n);
    head.rigid.jaw_weight.assign(n, 0.0f);
    head.rigid.head_weight.assign(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3 p = head.mesh.positions[v];
        const bool is_skin = v < skin;
        if (is_skin && p.z > 0.1f) {
            std::array<std::pair<float, std::uint8_t>, region_count> d{};
            for (std::uint8_t r = 0; r < region_count; ++r) {
                const float cx = -0.75f + 0.5f * static_cast<float>(r % 4);
                const float cy = 0.75f - 0.5f * static_cast<float>(r / 4);
                const float dist2 = (p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy);
                d[r] = {std::exp(-dist2 / 0.08f), r};
            }
            std::partial_sort(d.begin(), d.begin() + 4, d.end(),
                              [](auto a, auto b) { return a.first > b.first; });
            const float fade = std::min(1.0f, (p.z - 0.1f) / 0.3f);
            float sum = 0.0f;
            for (int j = 0; j < 4; ++j) sum += d[static_cast<std::size_t>(j)].first;
            for (std::size_t j = 0; j < 4; ++j) {
                head.regions[v].region[j] = d[j].second;
                head.regions[v].weight[j] = fade * d[j].first / sum;
            }
            // FAP influences: 8 distinct FAPs with random weights in [0, 1).
            std::array<std::uint8_t, fap_count> ids{};
            for (std::size_t i = 0; i < fap_count; ++i) ids[i] = static_cast<std::uint8_t>(i);
            for (std::size_t k = 0; k < max_faps_per_vertex; ++k) {
                std::swap(ids[k], ids[k + rng() % (fap_count - k)]);
                head.influences[v].fap[k] = ids[k];
                head.influences[v].weight[k] = fade * uni(rng);
            }
        }
        if (is_skin && p.y < -0.3f && p.z > 0.0f)
            head.rigid.jaw_weight[v] = std::min(1.0f, (-0.3f - p.y) / 0.3f);
        head.rigid.head_weight[v] = std::clamp((p.y + 0.8f) / 0.6f, 0.0f, 1.0f);
    }
    return head;
}

/// The frame's FAP axes for tests: every FAP moves along a fixed, generated unit direction by ES0/1024.
inline std::vector<FapAxis> synthetic_fap_axes(double unit) {
    std::vector<FapAxis> axes(fap_count);
    for (std::size_t i = 0; i < fap_count; ++i) {
        const double a = 0.37 * static_cast<double>(i), b = 0.11 * static_cast<double>(i);
        axes[i].direction = glm::normalize(glm::dvec3(std::cos(a), std::sin(a), 0.3 * std::cos(b)));
        axes[i].unit = unit;
    }
    return axes;
}

/// A random FDT near the identity (coefficients perturbed by up to ±amplitude).
inline Fdt random_fdt(std::mt19937& rng, double amplitude) {
    std::uniform_real_distribution<double> d(-amplitude, amplitude);
    Fdt fdt = Fdt::neutral();
    fdt.expression = "random";
    for (auto& m : fdt.regions)
        for (std::size_t c = 0; c < 12; ++c) m.coefficient(c) += d(rng);
    return fdt;
}

} // namespace quadface::testing
