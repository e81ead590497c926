// Expression wrinkles, fragment side (issue 15): furrows along the level lines of the site's
// coordinate s, i.e. across the squeeze, as a bump on the normal plus a little darkening at
// their floors. The profile is f(φ) = ((1 + cos φ) / 2)⁴, φ = k s + phase: narrow floors at
// φ = 2πn, broad ridges between (folded skin). Both scale with the strength a; off the sites,
// or uncompressed, a is exactly 0 and nothing changes.
layout(location = 5) in vec4 v_wrinkle_across;
layout(location = 6) in vec4 v_wrinkle_shape;
layout(location = 7) in float v_wrinkle_a;

const float WRINKLE_MAX_SLOPE = 0.8862233; // max over φ of 2 sin φ ((1 + cos φ) / 2)³

// Tilts the view-space unit normal n and darkens albedo where the skin folds.
vec3 wrinkle_shade(vec3 n, inout vec3 albedo) {
    float a = v_wrinkle_a;
    if (!(a > 1e-6)) return n;
    float phi = v_wrinkle_shape.x * v_wrinkle_across.w + v_wrinkle_shape.y;
    float h = 0.5 + 0.5 * cos(phi);
    float h3 = h * h * h;
    // The height is −f: the normal leans along +across where f falls (df/dφ < 0), scaled to ±1.
    float slope = -2.0 * sin(phi) * h3 / WRINKLE_MAX_SLOPE;
    vec3 across = v_wrinkle_across.xyz - n * dot(n, v_wrinkle_across.xyz);
    albedo *= 1.0 - v_wrinkle_shape.w * a * h3 * h;
    return normalize(n + v_wrinkle_shape.z * a * slope * across);
}
