// Local compression of the deformed skin against neutral (issue 15, expression wrinkles), run by
// normals.comp inside its fan loop. CPU twin and the maths: engine/include/quadface/compression.hpp
// (compute_compression_cpu, compression_from_strain); keep the two in step.
//   u_comp_entry   RGBA32F, 1 per fan entry   g_k (xyz) and L_k² (w), neutral data built at load
//   u_comp_tangent RGBA32F, 2 per vertex      t1, t2 of the neutral tangent plane
//   out_compression SSBO vec4, heads × N      (d, c): most compressed direction and 1 − stretch
const float COMPRESSION_DEAD_ZONE = 0.005; // quadface::compression_dead_zone

// Storage texel buffers read with imageLoad (issue 16: cheaper than texelFetch on lavapipe).
layout(set = 0, binding = 4, rgba32f) uniform readonly imageBuffer u_comp_entry;
layout(set = 0, binding = 5, rgba32f) uniform readonly imageBuffer u_comp_tangent;
layout(set = 0, binding = 6) writeonly buffer Compression { vec4 out_compression[]; };

// One fan entry's term of the strain: q is the deformed edge from the vertex to the neighbour.
vec3 compression_term(vec4 entry, vec3 q) {
    float delta = (q.x * q.x + q.y * q.y + q.z * q.z) - entry.w;
    return entry.xyz * delta;
}

vec4 compression_from_strain(vec3 strain, uint v) {
    float e0 = strain.x, e1 = strain.y, e2 = strain.z;
    float mean = 0.5 * (e0 + e2), hd = 0.5 * (e0 - e2);
    float lambda = mean - sqrt(hd * hd + e1 * e1);
    float c = 1.0 - sqrt(max(1.0 + 2.0 * lambda, 0.0));
    if (!(c >= COMPRESSION_DEAD_ZONE)) return vec4(0.0);
    vec2 a = vec2(e1, lambda - e0), b = vec2(lambda - e2, e1);
    vec2 w = dot(b, b) > dot(a, a) ? b : a;
    if (!(dot(w, w) > 1e-30)) w = vec2(1.0, 0.0);
    vec3 t1 = imageLoad(u_comp_tangent, int(2u * v)).xyz;
    vec3 t2 = imageLoad(u_comp_tangent, int(2u * v + 1u)).xyz;
    vec3 d = w.x * t1 + w.y * t2;
    return vec4(d * (1.0 / sqrt(dot(d, d))), c);
}
