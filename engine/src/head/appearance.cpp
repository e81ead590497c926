// Procedural albedo from the feature points (quadface/appearance.hpp). Every feature is a soft
// distance field in the face frame's x/y plane (ES0 units), gated by depth so that it paints
// only the front surface it belongs to: curves for the brows and the lash line, closed contours
// for the lips, the angle about the eyeball centre for sclera, iris and pupil.
#include "quadface/appearance.hpp"

#include "quadface/error.hpp"

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace quadface {

namespace {

// Linear-RGB albedos chosen by eye on renders of both heads under the default light (issue 9);
// the skin tones step from light to dark in roughly equal perceived lightness.
constexpr std::array<ColourPreset, 4> skins{{
    {"light", {0.78f, 0.56f, 0.46f}},
    {"medium", {0.62f, 0.41f, 0.31f}},
    {"tan", {0.46f, 0.28f, 0.18f}},
    {"dark", {0.22f, 0.12f, 0.075f}},
}};
constexpr std::array<ColourPreset, 4> irises{{
    {"brown", {0.11f, 0.055f, 0.022f}},
    {"hazel", {0.20f, 0.14f, 0.05f}},
    {"blue", {0.10f, 0.20f, 0.34f}},
    {"grey", {0.22f, 0.25f, 0.27f}},
}};

constexpr glm::vec3 sclera{0.72f, 0.70f, 0.66f};
constexpr glm::vec3 pupil{0.008f, 0.008f, 0.009f};
constexpr glm::vec3 teeth{0.78f, 0.74f, 0.64f};
constexpr glm::vec3 tongue{0.50f, 0.17f, 0.17f};
constexpr glm::vec3 mouth{0.26f, 0.07f, 0.07f};
constexpr glm::vec3 lashes{0.025f, 0.018f, 0.015f};
constexpr glm::vec3 lip_factor{0.86f, 0.50f, 0.52f}; // lips: the skin, redder and darker

glm::vec3 find_preset(std::span<const ColourPreset> presets, std::string_view name,
                      std::string_view what) {
    std::string known;
    for (const auto& p : presets) {
        if (p.name == name)
            return p.linear;
        known += (known.empty() ? "" : ", ") + std::string(p.name);
    }
    throw_usage("unknown " + std::string(what) + " '" + std::string(name) + "' (known: " + known +
                ")");
}

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// A curve sampled densely: x/y in the face frame, z the depth of the surface it lies on.
struct Curve {
    std::vector<glm::vec3> p;
    std::vector<float> s; // arc length, normalised to 0..1
};

// Catmull-Rom through the control points (the ends are repeated), so that three FDPs give a
// rounded arch rather than a kinked polyline.
Curve sample_curve(const std::vector<glm::vec3>& ctrl, bool closed, int per_segment = 16) {
    Curve c;
    const int n = static_cast<int>(ctrl.size());
    auto at = [&](int i) {
        if (closed)
            return ctrl[static_cast<std::size_t>(((i % n) + n) % n)];
        return ctrl[static_cast<std::size_t>(std::clamp(i, 0, n - 1))];
    };
    const int segments = closed ? n : n - 1;
    for (int i = 0; i < segments; ++i) {
        const glm::vec3 p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
        for (int k = 0; k < per_segment; ++k) {
            const float t = static_cast<float>(k) / static_cast<float>(per_segment);
            const float t2 = t * t, t3 = t2 * t;
            c.p.push_back(0.5f * ((2.0f * p1) + (-p0 + p2) * t +
                                  (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * t2 +
                                  (-p0 + 3.0f * p1 - 3.0f * p2 + p3) * t3));
        }
    }
    c.p.push_back(closed ? c.p.front() : ctrl.back());
    c.s.assign(c.p.size(), 0.0f);
    for (std::size_t i = 1; i < c.p.size(); ++i)
        c.s[i] = c.s[i - 1] + glm::length(glm::vec2(c.p[i] - c.p[i - 1]));
    const float total = std::max(c.s.back(), 1e-6f);
    for (auto& s : c.s)
        s /= total;
    return c;
}

struct Nearest {
    float distance = std::numeric_limits<float>::max(); // in x/y
    float s = 0.0f;                                     // along the curve, 0..1
    float z = 0.0f;                                     // the curve's depth there
};

// How far q lies beyond the curve's first point, along the curve's direction there (> 0 past
// the end): brows end squarely at 4.1/4.2 instead of in round caps that meet over the nose.
float beyond_start(const Curve& c, glm::vec2 q) {
    const glm::vec2 a(c.p[0]), b(c.p[1]);
    const glm::vec2 d = a - b;
    const float len = glm::length(d);
    return len > 0.0f ? glm::dot(q - a, d / len) : 0.0f;
}

Nearest nearest_on(const Curve& c, glm::vec2 q) {
    Nearest best;
    for (std::size_t i = 0; i + 1 < c.p.size(); ++i) {
        const glm::vec2 a(c.p[i]), b(c.p[i + 1]);
        const glm::vec2 ab = b - a;
        const float len2 = glm::dot(ab, ab);
        const float t = len2 > 0.0f ? std::clamp(glm::dot(q - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
        const float d = glm::length(q - (a + t * ab));
        if (d < best.distance) {
            best.distance = d;
            best.s = c.s[i] + t * (c.s[i + 1] - c.s[i]);
            best.z = c.p[i].z + t * (c.p[i + 1].z - c.p[i].z);
        }
    }
    return best;
}

// Even-odd rule on the sampled closed curve.
bool inside(const Curve& c, glm::vec2 q) {
    bool in = false;
    for (std::size_t i = 0, j = c.p.size() - 1; i < c.p.size(); j = i++) {
        const glm::vec2 a(c.p[i]), b(c.p[j]);
        if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    return in;
}

float signed_distance(const Curve& closed, glm::vec2 q) {
    const float d = nearest_on(closed, q).distance;
    return inside(closed, q) ? -d : d;
}

float polygon_area(const Curve& c) {
    float a = 0.0f;
    for (std::size_t i = 0, j = c.p.size() - 1; i < c.p.size(); j = i++)
        a += c.p[j].x * c.p[i].y - c.p[i].x * c.p[j].y;
    return 0.5f * std::abs(a);
}

} // namespace

std::span<const ColourPreset> skin_presets() {
    return skins;
}
std::span<const ColourPreset> iris_presets() {
    return irises;
}
glm::vec3 skin_preset(std::string_view name) {
    return find_preset(skins, name, "skin tone");
}
glm::vec3 iris_preset(std::string_view name) {
    return find_preset(irises, name, "iris colour");
}

namespace {

/// Mean length of the edges at each vertex, in face units: on a coarse mesh a narrow band must
/// still reach a row of vertices, or it breaks into dots, so its soft edge is widened to it.
std::vector<float> mean_edge_length(const HeadAsset& head) {
    const HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    std::vector<float> edge_sum(n, 0.0f);
    std::vector<int> edge_count(n, 0);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const auto a = mesh.indices[t + static_cast<std::size_t>(k)];
            const auto b = mesh.indices[t + static_cast<std::size_t>((k + 1) % 3)];
            const float len = glm::length(mesh.positions[a] - mesh.positions[b]) /
                              static_cast<float>(head.frame.scale);
            edge_sum[a] += len;
            edge_sum[b] += len;
            ++edge_count[a];
            ++edge_count[b];
        }
    std::vector<float> spacing(n, 0.0f);
    for (std::size_t v = 0; v < n; ++v)
        if (edge_count[v] > 0)
            spacing[v] = edge_sum[v] / static_cast<float>(edge_count[v]);
    return spacing;
}

/// The painted features of the skin, as curves through the FDPs in the face frame.
struct FaceFeatures {
    std::array<Curve, 2> brows;
    std::array<Curve, 2> lids;
    Curve lip_outer;
    Curve lip_inner;
    bool mouth_open = false;
    float lip_back = 0.0f;
    std::array<std::array<float, 2>, 2> corner_y{}; ///< eye corners' y, per eye
};

FaceFeatures face_features(const HeadAsset& head, std::string_view source) {
    auto point = [&](const char* name) {
        const FdpId id = *FdpId::parse(name);
        const auto it = head.fdp_positions.find(id);
        if (it == head.fdp_positions.end())
            throw_input(std::string(source) + ": FDP " + name + " is needed to paint the face");
        return glm::vec3(head.frame.to_face(it->second));
    };
    auto curve = [&](std::initializer_list<const char*> names, bool closed, glm::vec3 offset) {
        std::vector<glm::vec3> ctrl;
        for (const char* name : names)
            ctrl.push_back(point(name) + offset);
        return sample_curve(ctrl, closed);
    };
    FaceFeatures features;
    const glm::vec3 drop{0.0f, -BrowBand{}.drop, 0.0f};
    features.brows = {curve({"4.1", "4.3", "4.5"}, false, drop),
                      curve({"4.2", "4.4", "4.6"}, false, drop)};
    // The lash line sits on the upper lid margin, a hair above it.
    const glm::vec3 lift{0.0f, 0.012f, 0.0f};
    features.lids = {curve({"3.11", "3.1", "3.7"}, false, lift),
                     curve({"3.8", "3.2", "3.12"}, false, lift)};
    features.lip_outer =
        curve({"8.3", "8.5", "8.10", "8.1", "8.9", "8.6", "8.4", "8.8", "8.2", "8.7"}, true, {});
    features.lip_inner =
        curve({"2.4", "2.6", "2.2", "2.7", "2.5", "2.9", "2.3", "2.8"}, true, {});
    features.mouth_open = polygon_area(features.lip_inner) > 1e-3f;
    features.lip_back = std::min(point("8.3").z, point("8.4").z) - 0.12f;
    features.corner_y = {
        {{point("3.7").y, point("3.11").y}, {point("3.8").y, point("3.12").y}}};
    return features;
}

glm::vec3 eye_colour(glm::vec3 from_centre, glm::vec3 forward, glm::vec3 iris) {
    const float len = glm::length(from_centre);
    const float cosine = len > 0.0f ? glm::dot(from_centre / len, forward) : -1.0f;
    // A darker limbal ring at the iris edge is much of what makes an iris read at a small size.
    const float rim = smoothstep(iris_edge_cosine, iris_edge_cosine + 0.05f, cosine);
    const glm::vec3 iris_here = iris * (0.45f + 0.55f * rim);
    glm::vec3 out = sclera;
    out = glm::mix(out, iris_here, smoothstep(iris_edge_cosine - 0.015f, iris_edge_cosine, cosine));
    out = glm::mix(out, pupil, smoothstep(pupil_edge_cosine - 0.008f, pupil_edge_cosine, cosine));
    return out;
}

/// Skin at face-frame point `f`: inner mouth, lips, brows and (where the mesh has no lash
/// geometry) the lash line over `skin`; `spacing` is the mesh's edge length there.
glm::vec3 skin_colour(const FaceFeatures& features, const AppearanceOptions& options,
                      glm::vec3 skin, bool has_lashes, glm::vec3 f, float spacing) {
    glm::vec3 out = skin;
    const glm::vec2 q(f);
    // Heads whose mouth cavity is skin (MakeHuman): behind the lips it is the inner mouth.
    if (f.z <= features.lip_back && f.z > features.lip_back - 0.6f) {
        const float cavity =
            1.0f - smoothstep(0.0f, 0.03f, signed_distance(features.lip_outer, q));
        if (cavity > 0.0f)
            return glm::mix(out, mouth, cavity);
    }
    // Lips: inside the outer contour and outside the inner one, on the front of the mouth.
    if (f.z > features.lip_back) {
        float lip = 1.0f - smoothstep(-0.012f, 0.012f, signed_distance(features.lip_outer, q));
        if (features.mouth_open)
            lip *= smoothstep(-0.008f, 0.008f, signed_distance(features.lip_inner, q));
        out = glm::mix(out, skin * lip_factor, options.lip_tint * lip);
    }

    // Brows: a band that thins towards the tail and fades in at the inner end.
    const BrowBand brow;
    float brow_amount = 0.0f;
    for (const Curve& b : features.brows) {
        const Nearest near = nearest_on(b, q);
        if (std::abs(f.z - near.z) > 0.25f)
            continue;
        const float half = std::max(
            brow.half_width_inner + (brow.half_width_outer - brow.half_width_inner) * near.s,
            0.6f * spacing);
        const float density = (0.75f + 0.25f * smoothstep(0.0f, 0.25f, near.s)) *
                              (1.0f - 0.3f * smoothstep(0.6f, 1.0f, near.s));
        const float inner_end = 1.0f - smoothstep(-0.01f, 0.03f, beyond_start(b, q));
        brow_amount = std::max(brow_amount, density * inner_end *
                                                (1.0f - smoothstep(0.5f * half, half,
                                                                   near.distance)));
    }
    out = glm::mix(out, options.brow, options.brow_density * brow_amount);

    if (!has_lashes) {
        float lash = 0.0f;
        for (const Curve& l : features.lids) {
            const Nearest near = nearest_on(l, q);
            if (std::abs(f.z - near.z) > 0.12f)
                continue;
            // It thickens towards the outer corner (s = 1), as real lashes do.
            const float half = std::max(0.014f + 0.016f * near.s, 0.6f * spacing);
            lash = std::max(lash, (0.5f + 0.5f * smoothstep(0.0f, 0.4f, near.s)) *
                                      (1.0f - smoothstep(0.4f * half, half, near.distance)));
        }
        out = glm::mix(out, options.brow, options.lash_line * lash);
    }
    return out;
}

// Hair cards drawn opaque paint their whole area in the lash colour, so a closed lid, where the
// lid turn swings the cards down in front of the lower lid, showed a solid black band. Real lashes
// are dense at the root and sparse towards the tips, where the skin behind shows through: the
// upper cards fade from the lash colour at the lid margin to the colour of the lid skin they
// grow from, by their distance from that skin.
void fade_lash_tips(const HeadAsset& head, std::span<const glm::vec3> face_positions,
                    std::span<const float> lid_y, std::vector<glm::vec3>& albedo) {
    constexpr float lash_length = 0.12f; // ES0: ICT's upper cards reach 0.15 from the lid skin
    constexpr float near_eye = 0.45f;    // ES0: skin beyond this from an eye grows no lashes
    const HeadMesh& mesh = head.mesh;
    std::array<glm::vec3, 2> eye{};
    for (std::size_t side = 0; side < 2; ++side)
        eye[side] = glm::vec3(head.frame.to_face(glm::dvec3(head.rigid.eye_centre[side])));
    std::vector<std::uint32_t> lid_skin;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        const glm::vec3& f = face_positions[v];
        if (mesh.parts[v] == Part::Skin &&
            std::min(glm::distance(f, eye[0]), glm::distance(f, eye[1])) < near_eye)
            lid_skin.push_back(v);
    }
    if (lid_skin.empty())
        return;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const glm::vec3& f = face_positions[v];
        if (mesh.parts[v] != Part::Eyelashes || f.y < lid_y[f.x > 0.0f ? 0 : 1])
            continue;
        float nearest = std::numeric_limits<float>::max();
        std::uint32_t root = lid_skin.front();
        for (std::uint32_t u : lid_skin) {
            const float d = glm::distance(f, face_positions[u]);
            if (d < nearest) {
                nearest = d;
                root = u;
            }
        }
        const float tip = smoothstep(0.1f, 0.75f, nearest / lash_length);
        albedo[v] = glm::mix(lashes, albedo[root], tip);
    }
}

} // namespace

void paint_albedo(HeadAsset& head, const AppearanceOptions& options, std::string_view source) {
    const glm::vec3 skin = skin_preset(options.skin);
    const glm::vec3 iris = iris_preset(options.iris);
    HeadMesh& mesh = head.mesh;
    const std::size_t n = mesh.vertex_count();
    if (mesh.parts.size() != n)
        throw_input(std::string(source) + ": the mesh has no part labels");
    const FaceFeatures features = face_features(head, source);
    const std::vector<float> spacing = mean_edge_length(head);
    const bool has_lashes =
        std::find(mesh.parts.begin(), mesh.parts.end(), Part::Eyelashes) != mesh.parts.end();
    const glm::vec3 forward = glm::normalize(glm::vec3(head.frame.z_axis));
    const std::array<glm::vec3, 2> eye_centre{head.rigid.eye_centre[0], head.rigid.eye_centre[1]};

    std::vector<glm::vec3> face_positions(n);
    for (std::size_t v = 0; v < n; ++v)
        face_positions[v] = glm::vec3(head.frame.to_face(glm::dvec3(mesh.positions[v])));
    std::array<float, 2> lid_y{};
    for (std::size_t side = 0; side < 2; ++side)
        lid_y[side] = 0.5f * (features.corner_y[side][0] + features.corner_y[side][1]);

    mesh.albedo.assign(n, skin);
    for (std::size_t v = 0; v < n; ++v) {
        const Part part = mesh.parts[v];
        glm::vec3& out = mesh.albedo[v];
        const glm::vec3& f = face_positions[v];
        switch (part) {
        case Part::EyeLeft:
        case Part::EyeRight:
            out = eye_colour(mesh.positions[v] - eye_centre[part == Part::EyeLeft ? 0 : 1],
                             forward, iris);
            break;
        case Part::Teeth:
        case Part::TeethLower:
            out = teeth;
            break;
        case Part::Tongue:
            out = tongue;
            break;
        case Part::MouthSocket:
            out = mouth;
            break;
        case Part::Eyelashes: {
            // Lash strips are hair cards drawn opaque: the upper ones read as a lash line (their
            // tips fade below), the lower ones would be a heavy dark crescent under the eye, so
            // they mostly take the skin's colour.
            out = f.y >= lid_y[f.x > 0.0f ? 0 : 1] ? lashes : glm::mix(skin, lashes, 0.35f);
            break;
        }
        case Part::Hidden:
            break;
        case Part::Skin:
            out = skin_colour(features, options, skin, has_lashes, f, spacing[v]);
            break;
        }
    }
    fade_lash_tips(head, face_positions, lid_y, mesh.albedo);
}

} // namespace quadface
