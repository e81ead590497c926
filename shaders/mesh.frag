#version 450
#extension GL_GOOGLE_include_directive : require
#include "quadface/gpu_layout.h" // generated from cmake/GpuLayout.cmake
// Blinn-Phong with per-part materials and a light rig of three directional lights fixed to the
// camera (RendererOptions::light; by default a soft key from the front and above plus a low
// fill). The painted look takes the head's per-vertex albedo for every part; the grey look is
// clay for judging shape. Output is linear; the sRGB attachment encodes it.
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_albedo;
layout(location = 3) flat in uint v_part;
layout(location = 4) in vec2 v_eye;
layout(location = 0) out vec4 o_color;
#include "wrinkle_fragment.glsl" // issue 15: locations 5-8

// Lights with a colour, which the renderer puts first: a loop over unlit slots costs a third of
// the shading on lavapipe for the default two-light rig (docs/performance.md).
layout(constant_id = 0) const int light_count = 3;

layout(set = 0, binding = 5) uniform Asset {
    vec4 eye_centre[2];
    vec4 face_z;
    vec4 eye_radius;
    vec4 light_dir[3];  // view space, towards the light; w: wrap (0 = Lambert)
    vec4 light_colour[3];
    vec4 ambient;       // w: specular scale
    uvec4 look;         // x: 1 painted, 0 grey
} asset;

struct Material {
    vec3 albedo;
    float specular;
    float shininess;
};

// Indexed by quadface::Part: skin, eye L, eye R, teeth, lower teeth, tongue, mouth, lashes, hidden.
const Material materials[9] = Material[9](
    Material(vec3(0.72, 0.50, 0.40), 0.18, 20.0),
    Material(vec3(0.85, 0.84, 0.80), 0.70, 90.0),
    Material(vec3(0.85, 0.84, 0.80), 0.70, 90.0),
    Material(vec3(0.86, 0.84, 0.76), 0.45, 60.0),
    Material(vec3(0.86, 0.84, 0.76), 0.45, 60.0),
    Material(vec3(0.55, 0.20, 0.22), 0.30, 30.0),
    Material(vec3(0.40, 0.12, 0.12), 0.10, 10.0),
    Material(vec3(0.04, 0.03, 0.03), 0.10, 10.0),
    Material(vec3(1.0, 0.0, 1.0), 0.0, 1.0));
const vec3 iris_colour = vec3(0.20, 0.12, 0.06);
const vec3 pupil_colour = vec3(0.01, 0.01, 0.01);
const vec3 clay = vec3(0.50, 0.50, 0.50);

void main() {
    Material m = materials[min(v_part, QF_PART_HIDDEN)];
    bool painted = asset.look.x != 0u;
    bool eye = v_part == QF_PART_EYE_LEFT || v_part == QF_PART_EYE_RIGHT;
    vec3 albedo = m.albedo;
    if (!painted) {
        // Clay: no hue anywhere, but each part keeps its lightness, so teeth still read against
        // the mouth and the sclera against the lids.
        albedo = v_part == QF_PART_SKIN ? clay : vec3(dot(m.albedo, vec3(0.2126, 0.7152, 0.0722)));
    } else if (v_albedo.r >= 0.0) {
        albedo = v_albedo; // painted from the feature points at import (appearance.cpp)
    } else if (eye) {
        albedo = mix(albedo, iris_colour, v_eye.x);
        albedo = mix(albedo, pupil_colour, v_eye.y);
    }
    vec3 n = normalize(v_normal);
    if (v_part == QF_PART_SKIN) n = wrinkle_shade(n, albedo); // issue 15: both looks
    vec3 view_dir = normalize(-v_pos);
    if (dot(n, view_dir) < 0.0) n = normalize(n - 1.01 * dot(n, view_dir) * view_dir);
    vec3 colour = asset.ambient.rgb * albedo;
    for (int i = 0; i < light_count; ++i) {
        vec3 l = asset.light_dir[i].xyz;
        float wrap = asset.light_dir[i].w;
        float ndl = max((dot(n, l) + wrap) / (1.0 + wrap), 0.0);
        vec3 h = normalize(l + view_dir);
        float spec = dot(n, l) > 0.0 ? pow(max(dot(n, h), 0.0), m.shininess) : 0.0;
        colour += asset.light_colour[i].rgb * (albedo * ndl + asset.ambient.w * m.specular * spec);
    }
    o_color = vec4(colour, 1.0);
}
