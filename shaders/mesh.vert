#version 450
#extension GL_GOOGLE_include_directive : require
#include "quadface/gpu_layout.h" // generated from cmake/GpuLayout.cmake
// Vertex pulling: position and normal of vertex gl_VertexIndex of head `head_base / N` come from
// the deformed buffers (texel views); the index buffer is the mesh's, shared by every head.
layout(set = 0, binding = 0) uniform samplerBuffer u_deformed; // heads × N, RGBA32F
layout(set = 0, binding = 1) uniform samplerBuffer u_normals;  // heads × N, RGBA32F
layout(set = 0, binding = 2) uniform samplerBuffer u_rest;     // N, neutral positions
layout(set = 0, binding = 3) uniform usamplerBuffer u_ids;     // N, .w = part
layout(set = 0, binding = 4) uniform samplerBuffer u_albedo;   // N linear RGB, or 1 unused texel
layout(set = 0, binding = 5) uniform Asset {
    vec4 eye_centre[2]; // rest-pose eyeball centres (model space)
    vec4 face_z;        // the face's forward axis
    vec4 eye_radius;    // x: iris edge cosine, y: pupil edge cosine
    vec4 light_dir[3];  // (mesh.frag) view space, towards the light; w: wrap
    vec4 light_colour[3];
    vec4 ambient;       // w: specular scale
    uvec4 look;         // x: 1 painted, 0 grey
} asset;

layout(push_constant) uniform Push {
    mat4 view;
    vec4 proj;  // x: focal x, y: focal y (already negated for Vulkan's y-down), z: A, w: B
    uvec4 info; // x: first element of this head in the deformed buffers, y: has albedo,
                // z: skin tint (issue 19)
} pc;

layout(location = 0) out vec3 v_pos;     // view space
layout(location = 1) out vec3 v_normal;  // view space
layout(location = 2) out vec3 v_albedo;
layout(location = 3) flat out uint v_part;
layout(location = 4) out vec2 v_eye;     // x: iris amount, y: pupil amount
#include "wrinkle_vertex.glsl" // issue 15: bindings 6-7, locations 5-8

void main() {
    int i = int(pc.info.x) + gl_VertexIndex;
    vec3 p = texelFetch(u_deformed, i).xyz;
    vec3 n = texelFetch(u_normals, i).xyz;
    uint part = texelFetch(u_ids, gl_VertexIndex).w;
    vec4 vp = pc.view * vec4(p, 1.0);
    v_pos = vp.xyz;
    v_normal = mat3(pc.view) * n;
    v_albedo = pc.info.y != 0u ? texelFetch(u_albedo, gl_VertexIndex).rgb : vec3(-1.0);
    // Issue 19: a crowd's skin tone, 10 bits a channel of tint × 128 in info.z (0 = as
    // painted; mesh_pass.hpp pack_skin_tints); skin only.
    if (pc.info.z != 0u && pc.info.y != 0u && part == QF_PART_SKIN)
        v_albedo *= vec3(uvec3(pc.info.z, pc.info.z >> 10u, pc.info.z >> 20u) & 1023u) / 128.0;
    v_part = part;
    v_eye = vec2(0.0);
    wrinkle_vertex(i, gl_VertexIndex, mat3(pc.view)); // issue 15
    if (part == QF_PART_EYE_LEFT || part == QF_PART_EYE_RIGHT) {
        // The iris is the front cap of the eyeball in the rest pose; it then turns with the eye.
        vec3 rest = texelFetch(u_rest, gl_VertexIndex).xyz;
        float c = dot(normalize(rest - asset.eye_centre[part - 1u].xyz), asset.face_z.xyz);
        v_eye = vec2(smoothstep(asset.eye_radius.x - 0.02, asset.eye_radius.x, c),
                     smoothstep(asset.eye_radius.y - 0.01, asset.eye_radius.y, c));
    }
    gl_Position = vec4(pc.proj.x * vp.x, pc.proj.y * vp.y, pc.proj.z * vp.z + pc.proj.w, -vp.z);
}
