#version 450
// Vertex normals of the deformed heads, by gathering each vertex's incident triangles from a CSR
// adjacency built at load (no float atomics; deterministic). CPU twin: compute_normals_cpu.
//   u_offsets  R32UI, N+1 texels     incident triangles of v: entries offsets[v] .. offsets[v+1]-1
//   u_others   RG32UI, 1 per entry   the triangle's other two vertices (b, c) in winding order
//   u_deformed RGBA32F, heads × N    the output of deform.comp (a texel view of its buffer)
//   out_normal SSBO vec4, heads × N  unit normal, w = 0
layout(local_size_x_id = 0) in;

layout(set = 0, binding = 0) uniform usamplerBuffer u_offsets;
layout(set = 0, binding = 1) uniform usamplerBuffer u_others;
layout(set = 0, binding = 2) uniform samplerBuffer u_deformed;
layout(set = 0, binding = 3) writeonly buffer Normals { vec4 out_normal[]; };

layout(push_constant) uniform Push {
    uint vertex_count;
    uint head_count;
} pc;

void main() {
    uint v = gl_GlobalInvocationID.x;
    uint h = gl_WorkGroupID.y;
    if (v >= pc.vertex_count || h >= pc.head_count) return;
    int base = int(h * pc.vertex_count);
    vec3 pv = texelFetch(u_deformed, base + int(v)).xyz;
    uint begin = texelFetch(u_offsets, int(v)).x;
    uint end = texelFetch(u_offsets, int(v) + 1).x;
    vec3 sum = vec3(0.0);
    for (uint e = begin; e < end; ++e) {
        uvec2 bc = texelFetch(u_others, int(e)).xy;
        vec3 u = texelFetch(u_deformed, base + int(bc.x)).xyz - pv;
        vec3 w = texelFetch(u_deformed, base + int(bc.y)).xyz - pv;
        sum += vec3(u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x);
    }
    float len2 = dot(sum, sum);
    vec3 n = len2 > 1e-30 ? sum * (1.0 / sqrt(len2)) : vec3(0.0, 0.0, 1.0);
    out_normal[uint(base) + v] = vec4(n, 0.0);
}
