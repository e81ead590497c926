#pragma once
// The identity stage of the deform pass (issue 19): the CPU twin of deform.comp's
// identity_offset, the same float sums in the same order.
#include "quadface/deform.hpp"

namespace quadface::deform_detail {

/// True when head block `hp` asks for a person (slot 0, the mean's weight, is non-zero) and the
/// mesh has a basis: only then does the stage run.
inline bool uses_identity(const DeformMesh& mesh, const float* hp) {
    return !mesh.identity.empty() && hp[param_identity_texel * 4] != 0.0f;
}

/// Adds vertex v's identity offset for head block `hp` to p.
inline void identity_offset(const DeformMesh& mesh, std::size_t v, const float* hp, float p[3]) {
    const float* c = hp + param_identity_texel * 4;
    const float* row = &mesh.identity[v * identity_slots * 4];
    float d[3] = {0.0f, 0.0f, 0.0f};
    for (std::size_t k = 0; k < identity_slots; ++k)
        for (int i = 0; i < 3; ++i) d[i] += c[k] * row[k * 4 + static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) p[i] += d[i];
}

} // namespace quadface::deform_detail
