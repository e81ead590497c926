#version 450
// Deformation of many heads (DESIGN.md "GPU"); the CPU twin is engine/src/deform/deform.cpp and the
// math is described in engine/include/quadface/deform.hpp.
//
// Data layout (every input is a uniform texel buffer: on lavapipe texelFetch runs ~5x faster than
// SSBO loads, reference/lavapipe.md §3a):
//   u_pos      RGBA32F, N texels         neutral position xyz, 1
//   u_weights  RGBA32F, 4N texels        [4v+0] region weights, [4v+1..2] FAP weights 0-7,
//                                        [4v+3] (jaw weight, head weight, 0, 0)
//   u_ids      RGBA32UI, N texels        x: 4 region ids (u8 each), y, z: FAP ids 0-3, 4-7
//                                        (u8 each, 0xff = none), w: part (quadface::Part)
//   u_params   RGBA32F, 128 texels/head  [0, 48) 16 regions × 3: displacement-map coefficients
//                                        [48, 116) 68 FAP displacements (model space)
//                                        [116, 128) jaw, left eye, right eye, head: 3x4 rows
//   out_pos    SSBO vec4, head-major     out_pos[h·N + v] for the heads of this batch
// One invocation handles one vertex for HEADS_PER_INVOCATION heads (workgroup y picks the
// chunk), so the per-vertex data is fetched once per chunk and only the small per-head block is
// fetched per head.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint HEAD_PARAM_TEXELS = 128;
layout(constant_id = 2) const uint HEADS_PER_INVOCATION = 8;

const uint FDT_TEXEL = 0u;
const uint FAP_TEXEL = 48u;
const uint RIGID_TEXEL = 116u;
const uint PART_EYE_LEFT = 1u;
const uint PART_EYE_RIGHT = 2u;

layout(set = 0, binding = 0) uniform samplerBuffer u_pos;
layout(set = 0, binding = 1) uniform samplerBuffer u_weights;
layout(set = 0, binding = 2) uniform usamplerBuffer u_ids;
layout(set = 0, binding = 3) uniform samplerBuffer u_params;
layout(set = 0, binding = 4) writeonly buffer Deformed { vec4 out_pos[]; };

layout(push_constant) uniform Push {
    vec4 frame_origin; // xyz origin, w = scale (model units per face unit)
    vec4 frame_x;
    vec4 frame_y;
    vec4 frame_z;
    uint vertex_count;
    uint head_count;  // heads in this batch
    uint param_first; // first head of the batch in u_params
} pc;

vec3 apply_rows(uint base, vec3 p) {
    vec4 hp = vec4(p, 1.0);
    return vec3(dot(texelFetch(u_params, int(base)), hp),
                dot(texelFetch(u_params, int(base + 1u)), hp),
                dot(texelFetch(u_params, int(base + 2u)), hp));
}

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertex_count) return;
    uint first = gl_WorkGroupID.y * HEADS_PER_INVOCATION;
    uint last = min(first + HEADS_PER_INVOCATION, pc.head_count);

    vec3 p0 = texelFetch(u_pos, int(v)).xyz;
    vec4 rw = texelFetch(u_weights, int(4u * v));
    vec4 fw0 = texelFetch(u_weights, int(4u * v + 1u));
    vec4 fw1 = texelFetch(u_weights, int(4u * v + 2u));
    vec4 rigid_w = texelFetch(u_weights, int(4u * v + 3u));
    uvec4 ids = texelFetch(u_ids, int(v));

    vec3 rel = p0 - pc.frame_origin.xyz;
    float s = pc.frame_origin.w;
    float inv_s = 1.0 / s;
    float x = dot(rel, pc.frame_x.xyz) * inv_s;
    float y = dot(rel, pc.frame_y.xyz) * inv_s;
    vec3 mono = vec3(x * x, x * y, y * y);
    float fap_w[8] = float[8](fw0.x, fw0.y, fw0.z, fw0.w, fw1.x, fw1.y, fw1.z, fw1.w);

    for (uint h = first; h < last; ++h) {
        uint base = (pc.param_first + h) * HEAD_PARAM_TEXELS;
        vec2 d = vec2(0.0);
        for (uint j = 0u; j < 4u; ++j) {
            uint r = (ids.x >> (8u * j)) & 0xffu;
            if (r == 0xffu) continue;
            vec4 c0 = texelFetch(u_params, int(base + FDT_TEXEL + 3u * r));
            vec4 c1 = texelFetch(u_params, int(base + FDT_TEXEL + 3u * r + 1u));
            vec4 c2 = texelFetch(u_params, int(base + FDT_TEXEL + 3u * r + 2u));
            d.x += rw[j] * (dot(c0.xyz, mono) + c0.w * x + c1.x * y + c1.y);
            d.y += rw[j] * (dot(vec3(c1.zw, c2.x), mono) + c2.y * x + c2.z * y + c2.w);
        }
        vec3 p = p0 + s * (d.x * pc.frame_x.xyz + d.y * pc.frame_y.xyz);
        for (uint k = 0u; k < 8u; ++k) {
            uint f = ((k < 4u ? ids.y : ids.z) >> (8u * (k & 3u))) & 0xffu;
            if (f == 0xffu) continue;
            p += fap_w[k] * texelFetch(u_params, int(base + FAP_TEXEL + f)).xyz;
        }
        uint rigid = base + RIGID_TEXEL;
        p += rigid_w.x * (apply_rows(rigid, p) - p);
        if (ids.w == PART_EYE_LEFT) p = apply_rows(rigid + 3u, p);
        else if (ids.w == PART_EYE_RIGHT) p = apply_rows(rigid + 6u, p);
        p += rigid_w.y * (apply_rows(rigid + 9u, p) - p);
        out_pos[h * pc.vertex_count + v] = vec4(p, 1.0);
    }
}
