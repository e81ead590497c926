#pragma once
// Issue 19: a small made-up identity basis for any head, so the identity stage can be tested
// without the ICT archive: smooth offsets (a wider or narrower face, a longer or shorter one, a
// rounder profile) of up to about a third of ES0.
#include "quadface/head.hpp"

#include <cmath>
#include <random>

namespace quadface::testing {

inline void add_synthetic_identity(HeadAsset& head, std::size_t components = 5,
                                   std::uint32_t seed = 7) {
    const std::size_t n = head.mesh.vertex_count();
    IdentityBasis& b = head.identity;
    b = IdentityBasis{};
    b.components = components;
    b.mean.assign(3 * n, 0.0f);
    b.basis.assign(components * 3 * n, 0.0f);
    const glm::dvec3 o = head.frame.origin;
    const double s = head.frame.scale > 0 ? head.frame.scale : 1.0;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec3 p = (glm::dvec3(head.mesh.positions[v]) - o) / s;
        // The mean: a slightly longer face.
        b.mean[3 * v + 1] = static_cast<float>(0.02 * s * p.y);
        for (std::size_t k = 0; k < components; ++k) {
            float* c = &b.basis[k * 3 * n + 3 * v];
            const double phase = 0.7 * double(k);
            c[0] = static_cast<float>(0.06 * s * p.x * std::cos(phase + 0.5 * p.y));
            c[1] = static_cast<float>(0.04 * s * p.y * std::sin(phase + 0.4 * p.x + 1.0));
            c[2] = static_cast<float>(0.03 * s * std::cos(phase + p.x + p.y));
        }
    }
    b.lo.assign(components, -2.0f);
    b.hi.assign(components, 2.0f);
    for (int i = 0; i < 4; ++i) {
        std::vector<float> person(components);
        for (auto& c : person) c = static_cast<float>(1.5 * u(rng));
        b.people.push_back(person);
    }
    b.explained = 1.0;
    b.max_error = 0.0;
}

} // namespace quadface::testing
