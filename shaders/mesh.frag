#version 450
// Blinn-Phong with per-part materials and a three-point light rig fixed to the camera (key from
// the upper left, fill from the right, rim from behind). Output is linear; the sRGB attachment
// encodes it.
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_albedo;
layout(location = 3) flat in uint v_part;
layout(location = 4) in vec2 v_eye;
layout(location = 0) out vec4 o_color;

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

const vec3 light_dir[3] = vec3[3](vec3(-0.55, 0.55, 0.63), vec3(0.75, 0.10, 0.65),
                                  vec3(0.20, 0.60, -0.77));
const vec3 light_colour[3] = vec3[3](vec3(1.00, 0.96, 0.90), vec3(0.30, 0.33, 0.38),
                                     vec3(0.55, 0.55, 0.60));
const vec3 ambient = vec3(0.07, 0.07, 0.08);

void main() {
    Material m = materials[min(v_part, 8u)];
    vec3 albedo = v_albedo.r >= 0.0 && v_part == 0u ? v_albedo : m.albedo;
    if (v_part == 1u || v_part == 2u) {
        albedo = mix(albedo, iris_colour, v_eye.x);
        albedo = mix(albedo, pupil_colour, v_eye.y);
    }
    vec3 n = normalize(v_normal);
    vec3 view_dir = normalize(-v_pos);
    if (dot(n, view_dir) < 0.0) n = normalize(n - 1.01 * dot(n, view_dir) * view_dir);
    vec3 colour = ambient * albedo;
    for (int i = 0; i < 3; ++i) {
        vec3 l = normalize(light_dir[i]);
        float ndl = max(dot(n, l), 0.0);
        vec3 h = normalize(l + view_dir);
        float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), m.shininess) : 0.0;
        colour += light_colour[i] * (albedo * ndl + m.specular * spec);
    }
    o_color = vec4(colour, 1.0);
}
