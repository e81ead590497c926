#version 450
#extension GL_GOOGLE_include_directive : require
#include "quadface/gpu_layout.h" // generated from cmake/GpuLayout.cmake, shared with deform.hpp
// Deformation of many heads (DESIGN.md "GPU"); the CPU twin is engine/src/deform/deform.cpp and the
// math is described in engine/include/quadface/deform.hpp.
//
// Data layout (every input is a uniform texel buffer: on lavapipe texelFetch runs ~5x faster than
// SSBO loads, reference/lavapipe.md §3a):
//   u_pos      RGBA32F, N texels         neutral position xyz, w: FDT slide depth (issue 15,
//                                        quadface/fdt_slide.hpp)
//   u_weights  RGBA32F, 4N texels        [4v+0] region weights, [4v+1..2] FAP weights 0-7,
//                                        [4v+3] (jaw weight, head weight, FDT slide axis xy:
//                                        quadface/fdt_slide.hpp)
//   u_ids      RGBA32UI, N texels        x: 4 region ids (u8 each), y, z: FAP ids 0-3, 4-7
//                                        (u8 each, 0xff = none), w: part (quadface::Part)
//   u_params   RGBA32F, 128 texels/head  [0, 48) 16 regions × 3: displacement-map coefficients
//                                        [48, 116) 68 FAP displacements (model space); lid FAPs
//                                        19-22: eyeball centre xyz, turn w (deform.hpp)
//                                        [116, 128) jaw, left eye, right eye, head: 3x4 rows
//                                        [128, 136) identity coefficients (issue 19)
//   u_identity RGBA32F, IDENTITY_SLOTS·N   the identity basis, vertex-major: [v·S + 0] the mean
//                                        offset, [v·S + k] component k (xyz); a 1-texel dummy
//                                        when the head has no basis
//   (u_params is a storage texel buffer read with imageLoad, see below)
//   out_pos    SSBO vec4, head-major     out_pos[h·N + v] for the heads of this batch
// One invocation handles one vertex for HEADS_PER_INVOCATION heads (workgroup y picks the
// chunk), so the per-vertex data is fetched once per chunk and only the small per-head block is
// fetched per head.
//
// What makes it fast on lavapipe (docs/performance-deform.md has the variants and numbers):
// - The stages a batch does not use are compiled out (USE_FDT, USE_FAP, USE_RIGID: the renderer
//   picks the pipeline from the batch's parameters; an unused stage is exactly zero/identity).
// - No divergent control flow inside a head: an absent region or FAP (id 0xff) has weight 0, so
//   its id is clamped to a valid one and the zero weight cancels it.
// - The only branches test per-vertex weights. Neighbouring vertices share them (face vs. scalp,
//   jaw, eyes), so whole subgroups skip the fetches, which is where the time goes.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint HEAD_PARAM_TEXELS = QF_HEAD_PARAM_TEXELS;
layout(constant_id = 2) const uint HEADS_PER_INVOCATION = 8;
layout(constant_id = 3) const bool USE_FDT = true;
layout(constant_id = 4) const bool USE_FAP = true;
layout(constant_id = 5) const bool USE_RIGID = true;
// The dispatch's vertices all have exactly this many non-zero region slots, first in the vertex's
// slots (render/gpu_mesh.cpp orders them so at load): no test per slot, no work for empty ones.
layout(constant_id = 6) const uint FDT_SLOTS = 4;
// Issue 19: texels of the identity basis per vertex (a multiple of 4); 0 compiles the identity
// stage out, which is what every batch without an identity gets.
layout(constant_id = 7) const uint IDENTITY_SLOTS = 0;
// The dispatch's vertices all have at most FAP_SLOTS (0, 2, 4 or 7) non-zero displacement FAP
// slots, first among slots 0-6, and a FAP in slot 7 exactly when FAP_LAST (render/gpu_mesh.cpp
// orders them so at load): only those slots are read (an empty one has weight 0). 7 and true
// are the whole FAP stage, as for ungrouped vertices.
layout(constant_id = 8) const uint FAP_SLOTS = 7;
layout(constant_id = 9) const bool FAP_LAST = true;

const uint FDT_TEXEL = QF_PARAM_FDT_TEXEL;
const uint FAP_TEXEL = QF_PARAM_FAP_TEXEL;
const uint RIGID_TEXEL = QF_PARAM_RIGID_TEXEL;
const uint IDENTITY_TEXEL = QF_PARAM_IDENTITY_TEXEL;
const uint PART_EYE_LEFT = QF_PART_EYE_LEFT;
const uint PART_EYE_RIGHT = QF_PART_EYE_RIGHT;

layout(set = 0, binding = 0) uniform samplerBuffer u_pos;
layout(set = 0, binding = 1) uniform samplerBuffer u_weights;
layout(set = 0, binding = 2) uniform usamplerBuffer u_ids;
// The head blocks through imageLoad: lavapipe turns a texelFetch at a per-lane address into a
// ~46-instruction gather call, an imageLoad into far less (issue 16).
layout(set = 0, binding = 3, rgba32f) uniform readonly imageBuffer u_params;
layout(set = 0, binding = 4) writeonly buffer Deformed { vec4 out_pos[]; };
layout(set = 0, binding = 5) uniform samplerBuffer u_identity;

layout(push_constant) uniform Push {
    vec4 frame_origin; // xyz origin, w = scale (model units per face unit)
    vec4 frame_x;
    vec4 frame_y;
    vec4 frame_z;
    vec4 globe[2];     // left, right eyeball: face-frame centre xyz, sclera radius w (face units)
    uint vertex_count;
    uint head_count;   // heads in this batch
    uint param_first;  // first head of the batch in u_params
    uint vertex_first; // this dispatch's vertices: [vertex_first, vertex_end)
    uint vertex_end;
} pc;

vec4 head_texel(uint i) { return imageLoad(u_params, int(i)); }

vec3 apply_rows(uint base, vec3 p) {
    vec4 hp = vec4(p, 1.0);
    return vec3(dot(head_texel(base), hp),
                dot(head_texel(base + 1u), hp),
                dot(head_texel(base + 2u), hp));
}

// Region r's displacement map at the monomials m2 = (xx, xy, yy), m1 = (x, y, 1).
vec2 region(uint base, uint r, vec3 m2, vec3 m1) {
    vec4 c0 = head_texel(base + FDT_TEXEL + 3u * r);
    vec4 c1 = head_texel(base + FDT_TEXEL + 3u * r + 1u);
    vec4 c2 = head_texel(base + FDT_TEXEL + 3u * r + 2u);
    return vec2(dot(c0.xyz, m2) + dot(vec3(c0.w, c1.xy), m1),
                dot(vec3(c1.zw, c2.x), m2) + dot(c2.yzw, m1));
}

vec3 fap(uint base, uint f) { return head_texel(base + f).xyz; }

// ---- FAP stage (issue 14; the CPU twin is deform_cpu and turn_lid in deform.cpp) ----------
// Slots 0-6 are displacements. Slot 7 is a displacement too, or, for the lid FAPs 19-22 (ids
// 18-21), a turn about the eyeball centre held in the lid's texel xyz by weight × texel.w radians
// around the face frame's x axis: the lid slides over the eye and meets the other lid.
vec3 lid_turn(vec3 p, vec4 lid, float weight) {
    float angle = weight * lid.w;
    vec3 q = p - lid.xyz;
    float qy = dot(q, pc.frame_y.xyz), qz = dot(q, pc.frame_z.xyz);
    float c = cos(angle) - 1.0, s = sin(angle);
    return p + (qy * c - qz * s) * pc.frame_y.xyz + (qy * s + qz * c) * pc.frame_z.xyz;
}

// Slot 7, the only one where a lid FAP (19-22) may sit: a lid turns about the eyeball, any other
// FAP there is a displacement like slots 0-6.
vec3 fap_last_slot(uint fb0, vec3 p, float weight, uint f) {
    vec4 last = head_texel(fb0 + f);
    if (f >= 18u && f <= 21u) return lid_turn(p, last, weight);
    return p + weight * last.xyz;
}
vec3 fap_stage(uint fb0, vec3 p, vec4 fw0, vec4 fw1, uvec4 fa, uvec4 fb) {
    p += fw0.x * fap(fb0, fa.x) + fw0.y * fap(fb0, fa.y) + fw0.z * fap(fb0, fa.z) +
         fw0.w * fap(fb0, fa.w) + fw1.x * fap(fb0, fb.x) + fw1.y * fap(fb0, fb.y) +
         fw1.z * fap(fb0, fb.z);
    return fap_last_slot(fb0, p, fw1.w, fb.w);
}
// ---- end of the FAP stage -------------------------------------------------------------------

// The FAP stage of a slot group (FAP_SLOTS, FAP_LAST; issue 16): the same terms as fap_stage,
// without the empty slots' fetches.
vec3 fap_group(uint fb0, vec3 p, vec4 fw0, vec4 fw1, uvec4 fa, uvec4 fb) {
    if (FAP_SLOTS == 7u && FAP_LAST) return fap_stage(fb0, p, fw0, fw1, fa, fb);
    float w[7] = float[7](fw0.x, fw0.y, fw0.z, fw0.w, fw1.x, fw1.y, fw1.z);
    uint id[7] = uint[7](fa.x, fa.y, fa.z, fa.w, fb.x, fb.y, fb.z);
    vec3 d = vec3(0.0);
    for (uint j = 0u; j < FAP_SLOTS; ++j) d += w[j] * fap(fb0, id[j]);
    p += d;
    if (!FAP_LAST) return p;
    return fap_last_slot(fb0, p, fw1.w, fb.w);
}

// ---- eyeball constraint of the FDT stage (the CPU twin is deform/globe_stage.hpp) -----------
// Lid skin the maps would move into an eyeball is lifted forwards onto it (x, y as mapped).
const float GLOBE_GAP = 0.02;
const uint PART_SKIN = QF_PART_SKIN;

// The vertex's nearer eyeball at neutral face-frame f0: (centre, squared distance to keep), w = 0
// where the constraint does not apply.
vec4 globe_contact(vec3 f0, uint part) {
    if (part != PART_SKIN) return vec4(0.0);
    vec2 a = f0.xy - pc.globe[0].xy, b = f0.xy - pc.globe[1].xy;
    vec4 e = dot(b, b) < dot(a, a) ? pc.globe[1] : pc.globe[0];
    vec3 q = f0 - e.xyz;
    float r2 = dot(q, q);
    if (!(e.w > 0.0) || !(q.z > 0.0) || r2 < e.w * e.w) return vec4(0.0);
    float keep = min(sqrt(r2), e.w + GLOBE_GAP);
    return vec4(e.xyz, keep * keep);
}

// The depth to add at deformed face-frame f so that it keeps its distance; 0 where it does.
float globe_lift(vec4 g, vec3 f) {
    vec2 q = f.xy - g.xy;
    float rho2 = dot(q, q);
    if (!(rho2 < g.w)) return 0.0;
    return max(sqrt(g.w - rho2) - (f.z - g.z), 0.0);
}
// ---- end of the eyeball constraint ------------------------------------------------------------

// ---- identity stage (issue 19; the CPU twin is identity_offset in deform/identity_stage.hpp) --
// The person's neutral: the generic neutral plus the basis mean (weight c0, 1 for a person) and
// Σ c_k · component_k. A head whose c0 is 0 is the generic neutral and skips the stage; the
// branch is uniform (every lane of an invocation handles the same heads).
vec3 identity_offset(uint base, uint v) {
    vec3 d = vec3(0.0);
    uint row = v * IDENTITY_SLOTS;
    for (uint k = 0u; k < IDENTITY_SLOTS; k += 4u) {
        vec4 c = head_texel(base + IDENTITY_TEXEL + k / 4u);
        d += c.x * texelFetch(u_identity, int(row + k)).xyz;
        d += c.y * texelFetch(u_identity, int(row + k + 1u)).xyz;
        d += c.z * texelFetch(u_identity, int(row + k + 2u)).xyz;
        d += c.w * texelFetch(u_identity, int(row + k + 3u)).xyz;
    }
    return d;
}
// ---- end of the identity stage --------------------------------------------------------------

void main() {
    uint v = pc.vertex_first + gl_GlobalInvocationID.x;
    if (v >= pc.vertex_end) return;
    uint first = gl_WorkGroupID.y * HEADS_PER_INVOCATION;

    vec4 pos = texelFetch(u_pos, int(v));
    vec3 p0 = pos.xyz;
    vec4 rw = texelFetch(u_weights, int(4u * v));
    vec4 fw0 = texelFetch(u_weights, int(4u * v + 1u));
    vec4 fw1 = texelFetch(u_weights, int(4u * v + 2u));
    vec4 rigid_w = texelFetch(u_weights, int(4u * v + 3u));
    uvec4 ids = texelFetch(u_ids, int(v));

    vec3 rel = p0 - pc.frame_origin.xyz;
    float s = pc.frame_origin.w;
    float x = dot(rel, pc.frame_x.xyz) / s;
    float y = dot(rel, pc.frame_y.xyz) / s;
    float z = dot(rel, pc.frame_z.xyz) / s;
    vec3 m2 = vec3(x * x, x * y, y * y);
    vec3 m1 = vec3(x, y, 1.0);
    uvec4 r = min(uvec4(ids.x, ids.x >> 8u, ids.x >> 16u, ids.x >> 24u) & 0xffu, uvec4(15u));
    uvec4 fa = min(uvec4(ids.y, ids.y >> 8u, ids.y >> 16u, ids.y >> 24u) & 0xffu, uvec4(67u));
    uvec4 fb = min(uvec4(ids.z, ids.z >> 8u, ids.z >> 16u, ids.z >> 24u) & 0xffu, uvec4(67u));
    // The face-frame displacement back in model space: p += dx · s·x_axis + dy · s·y_axis.
    vec3 sx = s * pc.frame_x.xyz, sy = s * pc.frame_y.xyz;
    bool has_fap = any(notEqual(fw0, vec4(0.0))) || any(notEqual(fw1, vec4(0.0)));
    bool is_eye = ids.w == PART_EYE_LEFT || ids.w == PART_EYE_RIGHT;
    uint eye_rows = ids.w == PART_EYE_RIGHT ? 6u : 3u;
    vec4 globe = USE_FDT && FDT_SLOTS > 0u ? globe_contact(vec3(x, y, z), ids.w) : vec4(0.0);

    for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) {
        uint h = first + i;
        if (h >= pc.head_count) break;
        uint base = (pc.param_first + h) * HEAD_PARAM_TEXELS;
        vec3 p = p0;
        vec3 hm2 = m2, hm1 = m1;
        float hz = z;
        vec4 hglobe = globe;
        if (IDENTITY_SLOTS > 0u && head_texel(base + IDENTITY_TEXEL).x != 0.0) {
            p += identity_offset(base, v);
            vec3 hrel = p - pc.frame_origin.xyz;
            float hx = dot(hrel, pc.frame_x.xyz) / s, hy = dot(hrel, pc.frame_y.xyz) / s;
            hz = dot(hrel, pc.frame_z.xyz) / s;
            hm2 = vec3(hx * hx, hx * hy, hy * hy);
            hm1 = vec3(hx, hy, 1.0);
            if (USE_FDT && FDT_SLOTS > 0u) hglobe = globe_contact(vec3(hx, hy, hz), ids.w);
        }
        if (USE_FDT && FDT_SLOTS > 0u) {
            vec2 d = vec2(0.0);
            for (uint j = 0u; j < FDT_SLOTS; ++j) d += rw[j] * region(base, r[j], hm2, hm1);
            // Issue 15: oblique forehead skin slides instead of going through the skull.
            float along = dot(d, rigid_w.zw);
            d -= along * rigid_w.zw;
            float dz = -along * pos.w;
            // Lid skin goes over the eyeball, not into it; an unmoved vertex stays exactly put;
            // a person keeps to the head's eyeballs from its own neutral (globe_stage.hpp).
            if (hglobe.w > 0.0 && (d.x != 0.0 || d.y != 0.0))
                dz += globe_lift(hglobe, vec3(hm1.xy + d, hz + dz));
            p += d.x * sx + d.y * sy + dz * (s * pc.frame_z.xyz);
        }
        if (USE_FAP && (FAP_SLOTS > 0u || FAP_LAST) && has_fap) {
            p = fap_group(base + FAP_TEXEL, p, fw0, fw1, fa, fb);
        }
        if (USE_RIGID) {
            uint rigid = base + RIGID_TEXEL;
            if (rigid_w.x != 0.0) p += rigid_w.x * (apply_rows(rigid, p) - p);
            if (is_eye) p = apply_rows(rigid + eye_rows, p);
            if (rigid_w.y != 0.0) p += rigid_w.y * (apply_rows(rigid + 9u, p) - p);
        }
        out_pos[h * pc.vertex_count + v] = vec4(p, 1.0);
    }
}
