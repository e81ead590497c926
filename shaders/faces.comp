#version 450
// Issue 16: each triangle's area-weighted normal and squared edge lengths, once per triangle and
// head, for normals.comp's face gather (render/face_gather.hpp; CPU twin face_data_cpu).
//   u_tris     RGBA32UI, 1 per face    the triangle's corners (device vertices), w unused
//   u_deformed RGBA32F, heads × N      deform.comp's output
//   out_face   SSBO vec4, 2 per face   the rest faces' neutral data (uploaded at load, never
//              written here), then per head and face: cross(b − a, c − a) and the squared edge
//              lengths (e0 = |b − a|², e1 = |c − b|², e2 = |a − c|²)
// A batch that runs the FDT stage alone starts at face_first = rest_faces: those faces have no
// vertex with a region weight, so they are exactly at rest (normals.comp reads their neutral data).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint HEADS_PER_INVOCATION = 4;

layout(set = 0, binding = 0, rgba32ui) uniform readonly uimageBuffer u_tris;
layout(set = 0, binding = 1, rgba32f) uniform readonly imageBuffer u_deformed;
layout(set = 0, binding = 2) writeonly buffer Faces { vec4 out_face[]; };

layout(push_constant) uniform Push {
    uint vertex_count;
    uint head_count;
    uint face_count;
    uint face_first;
    uint rest_faces;
} pc;

float length2(vec3 q) { return q.x * q.x + q.y * q.y + q.z * q.z; }

void main() {
    uint f = pc.face_first + gl_GlobalInvocationID.x;
    if (f >= pc.face_count) return;
    uint first = gl_WorkGroupID.y * HEADS_PER_INVOCATION;
    uint heads = min(HEADS_PER_INVOCATION, pc.head_count - first);
    uvec4 t = imageLoad(u_tris, int(f));
    for (uint i = 0u; i < HEADS_PER_INVOCATION; ++i) {
        if (i >= heads) break;
        int row = int((first + i) * pc.vertex_count);
        vec3 a = imageLoad(u_deformed, row + int(t.x)).xyz;
        vec3 b = imageLoad(u_deformed, row + int(t.y)).xyz;
        vec3 c = imageLoad(u_deformed, row + int(t.z)).xyz;
        vec3 ab = b - a, ac = c - a;
        uint out_index = 2u * (pc.rest_faces + (first + i) * pc.face_count + f);
        out_face[out_index] = vec4(ab.y * ac.z - ab.z * ac.y, ab.z * ac.x - ab.x * ac.z,
                                   ab.x * ac.y - ab.y * ac.x, 0.0);
        out_face[out_index + 1u] = vec4(length2(ab), length2(c - b), length2(a - c), 0.0);
    }
}
