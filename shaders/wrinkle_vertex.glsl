// Expression wrinkles, vertex side (issue 15): the compression of this head's vertex (normals
// pass, compression.glsl) on its wrinkle site (head/wrinkle_sites.hpp) becomes a strength a:
// the site's mask × a ramp of the compression × a ramp of how well the squeeze lines up with
// the direction across the site's furrows. Where a vertex has no site or no compression, a is
// exactly 0 and mesh.frag shades as it always did.
layout(set = 0, binding = 6) uniform samplerBuffer u_wrinkle_sites; // N × 3 texels
layout(set = 0, binding = 7) uniform samplerBuffer u_compression;   // heads × N: (d, c)
layout(location = 5) out vec4 v_wrinkle_across; // view space direction across the furrows, s
layout(location = 6) out vec4 v_wrinkle_shape;  // k, phase, slope, darkening
layout(location = 7) out float v_wrinkle_a;

// Compression (1 − stretch) where lines start to show and where they are at full depth. The
// FDT library's expressions shorten the skin of their own sites by 20-45 % on average (anger's
// glabella, surprise's forehead, disgust's nose, smile's eye corners) and other expressions'
// sites by under 12 % (smile's glabella and forehead, surprise's nasolabial fold).
const float WRINKLE_ONSET = 0.12;
const float WRINKLE_FULL = 0.35;

void wrinkle_vertex(int element, int vertex, mat3 to_view) {
    vec4 across = texelFetch(u_wrinkle_sites, 3 * vertex);
    vec4 comp = texelFetch(u_compression, element);
    vec2 mask_gate = texelFetch(u_wrinkle_sites, 3 * vertex + 2).xy;
    // A gated site folds only when squeezed across its furrows (|cos| 0.7 to 0.9: 45° to 25°).
    float aligned = smoothstep(0.7, 0.9, abs(dot(comp.xyz, across.xyz)));
    v_wrinkle_a = mask_gate.x * smoothstep(WRINKLE_ONSET, WRINKLE_FULL, comp.w) *
                  mix(1.0, aligned, mask_gate.y);
    v_wrinkle_across = vec4(to_view * across.xyz, across.w);
    v_wrinkle_shape = texelFetch(u_wrinkle_sites, 3 * vertex + 1);
}
