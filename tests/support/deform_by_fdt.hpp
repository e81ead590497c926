#pragma once
// A head's neutral mesh deformed by one FDT through the CPU reference deformer (no FAPs), for
// tests that compare deformations vertex by vertex.
#include "quadface/deform.hpp"
#include "quadface/fdt.hpp"
#include "quadface/head.hpp"

#include <glm/vec3.hpp>

#include <vector>

namespace quadface::testing {

/// Model-space positions, one per vertex of `head`.
inline std::vector<glm::dvec3> deform_by_fdt(const HeadAsset& head, const Fdt& fdt) {
    const DeformMesh mesh = make_deform_mesh(head);
    std::vector<float> params(head_param_floats);
    pack_head_params(mesh, fdt, FapFrame{}, {}, params);
    std::vector<float> out(head.mesh.vertex_count() * 4);
    deform_cpu(mesh, params, out, 0);
    std::vector<glm::dvec3> positions(head.mesh.vertex_count());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        positions[v] = {out[4 * v], out[4 * v + 1], out[4 * v + 2]};
    }
    return positions;
}

} // namespace quadface::testing
