#version 450
#extension GL_GOOGLE_include_directive : require // issue 15: compression.glsl
// Vertex normals of the deformed heads, by gathering each vertex's incident triangles as fans of
// neighbours built at load (render/fan_adjacency.hpp; no float atomics; deterministic). CPU twin:
// compute_normals_cpu (the same area-weighted sum over the same triangles, in another order).
//   u_offsets  R32UI, N+1 texels     fan entries of v: offsets[v] .. offsets[v+1]-1
//   u_fans     R32UI, 1 per entry    neighbour index; bit 31 starts a fan: u0 u1 … uk stands
//                                    for the triangles (v, u0, u1) … (v, uk-1, uk)
//   u_deformed RGBA32F, heads × N    the output of deform.comp (a texel view of its buffer)
// Every input is a storage texel buffer read with imageLoad: on lavapipe a texelFetch at a
// per-lane address is a ~46-instruction gather call, an imageLoad far less (issue 16, as for
// deform.comp's head blocks); the fans still read each neighbour once.
//   out_normal SSBO vec4, heads × N  unit normal, w = 0
//   u_still    RGBA32F, N texels     the neutral normal, w = 1 where no vertex of the fan has a
//                                    region weight, 3 where none has a FAP, jaw or eyeball weight
//                                    either (render/fan_adjacency.hpp still_fan_normals)
// One invocation handles one vertex for HEADS_PER_INVOCATION heads (the renderer uses 4: the
// adjacency read once for all four; within the noise of 1 at load 9, docs/performance.md).
// Still fans (issue 16): in a batch that runs the FDT stage alone (pc.still_fans = 1), a fan
// without region weights is exactly at rest, so its normal is the neutral one and its compression
// 0; those vertices (~40 % of MakeHuman, away from every region) store them and skip the fan. In a
// batch without a head turn or identity (2), the same holds for fans without any region, FAP, jaw
// or eyeball weight (12 % of MakeHuman: the scalp, neck and ears). On lavapipe the fan loop's
// arithmetic alone costs as much as all of deform.comp (docs/performance.md), so skipped work is
// the one large saving left; a face pass + gather measured slower (docs/performance.md).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint HEADS_PER_INVOCATION = 8;
const uint FAN_START = 0x80000000u;

layout(set = 0, binding = 0, r32ui) uniform readonly uimageBuffer u_offsets;
layout(set = 0, binding = 1, r32ui) uniform readonly uimageBuffer u_fans;
layout(set = 0, binding = 2, rgba32f) uniform readonly imageBuffer u_deformed;
layout(set = 0, binding = 3) writeonly buffer Normals { vec4 out_normal[]; };
#include "compression.glsl" // issue 15 (wrinkles): bindings 4-6, the compression beside the normal
layout(set = 0, binding = 7, rgba32f) uniform readonly imageBuffer u_still;

layout(push_constant) uniform Push {
    uint vertex_count;
    uint head_count;
    uint still_fans; // 1: the batch runs the FDT stage alone; 2: no head turn or identity
} pc;

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertex_count) return;
    uint first = gl_WorkGroupID.y * HEADS_PER_INVOCATION;
    uint heads = min(HEADS_PER_INVOCATION, pc.head_count - first);
    if (pc.still_fans != 0u) {
        vec4 still = imageLoad(u_still, int(v));
        if ((uint(still.w) & pc.still_fans) != 0u) {
            for (uint i = 0u; i < heads; ++i) {
                out_normal[(first + i) * pc.vertex_count + v] = vec4(still.xyz, 0.0);
                out_compression[(first + i) * pc.vertex_count + v] = vec4(0.0); // at rest
            }
            return;
        }
    }
    uint begin = imageLoad(u_offsets, int(v)).x;
    uint end = imageLoad(u_offsets, int(v) + 1).x;
    vec3 pv[HEADS_PER_INVOCATION];
    vec3 prev[HEADS_PER_INVOCATION];
    vec3 sum[HEADS_PER_INVOCATION];
    vec3 strain[HEADS_PER_INVOCATION]; // wrinkles (compression.glsl)
    for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) {
        uint h = min(first + i, pc.head_count - 1u); // a short chunk repeats its last head
        pv[i] = imageLoad(u_deformed, int(h * pc.vertex_count + v)).xyz;
        prev[i] = vec3(0.0);
        sum[i] = vec3(0.0);
        strain[i] = vec3(0.0); // wrinkles
    }
    for (uint e = begin; e < end; ++e) {
        uint word = imageLoad(u_fans, int(e)).x;
        bool starts = (word & FAN_START) != 0u;
        int u = int(word & ~FAN_START);
        vec4 comp_entry = imageLoad(u_comp_entry, int(e)); // wrinkles
        // A fan's first neighbour adds no triangle: with prev = 0 its cross product is exactly 0.
        // Every lane starts a fan in the first round and few later, so this block is mostly
        // skipped and the sum needs no per-lane select (llvmpipe runs both sides of a branch).
        if (starts)
            for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) prev[i] = vec3(0.0);
        for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) {
            // No test per head inside the loop: a chunk short of heads computes its last head
            // again (not stored), which costs less than masking every head's terms.
            int row = int(min(first + i, pc.head_count - 1u) * pc.vertex_count);
            vec3 q = imageLoad(u_deformed, row + u).xyz - pv[i];
            vec3 a = prev[i];
            sum[i] += vec3(a.y * q.z - a.z * q.y, a.z * q.x - a.x * q.z, a.x * q.y - a.y * q.x);
            prev[i] = q;
            strain[i] += compression_term(comp_entry, q); // wrinkles
        }
    }
    for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) {
        if (i >= heads) break;
        float len2 = dot(sum[i], sum[i]);
        vec3 n = len2 > 1e-30 ? sum[i] * (1.0 / sqrt(len2)) : vec3(0.0, 0.0, 1.0);
        out_normal[(first + i) * pc.vertex_count + v] = vec4(n, 0.0);
        out_compression[(first + i) * pc.vertex_count + v] = compression_from_strain(strain[i], v);
    }
}
