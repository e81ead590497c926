// The label of a dataset sample (docs/formats.md "Dataset labels"): what it shows and where its
// feature points landed in the picture.
#include "quadface/dataset.hpp"

#include "quadface/error.hpp"

#include <glm/vec4.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>

namespace quadface {
namespace {

using nlohmann::json;

/// `v` to `decimals` places, as the double nearest that decimal, so the label's shortest
/// round-trip text is the short decimal (1/1000 px is far below what a label needs).
double round_to(double v, int decimals) {
    if (!std::isfinite(v)) return v;
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
    const double r = std::strtod(text, nullptr);
    return r == 0.0 ? 0.0 : r; // no "-0.0"
}

/// The nearest drawn surface at each pixel centre: its view depth (perspective-correct) and part.
struct DepthBuffer {
    std::vector<float> inv_depth; ///< 1 / view depth, 0 where nothing is drawn
    std::vector<std::uint8_t> part;
};

DepthBuffer depth_buffer(const HeadAsset& head, const TileCamera& camera, int width, int height,
                         std::span<const float> deformed) {
    const std::size_t n = head.mesh.vertex_count();
    struct Screen {
        float x, y, inv_w;
        bool ok;
    };
    std::vector<Screen> screen(n);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec4 p = camera.view * glm::vec4(deformed[4 * v], deformed[4 * v + 1],
                                                    deformed[4 * v + 2], 1.0f);
        const float w = -p.z;
        screen[v] = {(camera.fx * p.x / w * 0.5f + 0.5f) * static_cast<float>(width),
                     (camera.fy * p.y / w * 0.5f + 0.5f) * static_cast<float>(height), 1.0f / w,
                     w > 1e-6f};
    }
    auto part_of = [&](std::uint32_t v) {
        return head.mesh.parts.empty() ? Part::Skin : head.mesh.parts[v];
    };
    // Eyelashes are thin strands and hidden helpers are not drawn: neither hides a point.
    auto occludes = [&](std::uint32_t v) {
        const Part p = part_of(v);
        return p != Part::Hidden && p != Part::Eyelashes;
    };
    const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    DepthBuffer out{std::vector<float>(cells, 0.0f), std::vector<std::uint8_t>(cells, 0)};
    const auto& idx = head.mesh.indices;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
        const std::uint32_t ia = idx[t], ib = idx[t + 1], ic = idx[t + 2];
        if (!occludes(ia) || !occludes(ib) || !occludes(ic)) continue;
        const Screen &a = screen[ia], &b = screen[ib], &c = screen[ic];
        if (!a.ok || !b.ok || !c.ok) continue;
        const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (std::abs(area) < 1e-12f) continue;
        const auto part = static_cast<std::uint8_t>(part_of(ia));
        const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
        const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
        const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
        const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
        for (int y = y0; y <= y1; ++y) {
            const float py = static_cast<float>(y) + 0.5f;
            for (int x = x0; x <= x1; ++x) {
                const float px = static_cast<float>(x) + 0.5f;
                // Barycentrics by edge functions; either winding (back faces hide points too).
                const float wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
                const float wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
                const float wc = 1.0f - wa - wb;
                if (wa < 0.0f || wb < 0.0f || wc < 0.0f) continue;
                const float inv = wa * a.inv_w + wb * b.inv_w + wc * c.inv_w;
                const std::size_t cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                         static_cast<std::size_t>(x);
                if (inv > out.inv_depth[cell]) {
                    out.inv_depth[cell] = inv;
                    out.part[cell] = part;
                }
            }
        }
    }
    return out;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

} // namespace

std::string sample_name(std::uint64_t k, std::size_t digits) {
    std::string s = std::to_string(k);
    return s.size() < digits ? std::string(digits - s.size(), '0') + s : s;
}

std::size_t sample_digits(std::uint64_t count) {
    return std::max<std::size_t>(6, std::to_string(count > 0 ? count - 1 : 0).size());
}

std::vector<FdpLabel> label_fdps(const HeadAsset& head, const Renderer& renderer,
                                 const HeadInstance& instance, const FrameLayout& layout,
                                 std::span<const float> deformed) {
    const std::size_t n = head.mesh.vertex_count();
    if (deformed.size() < 4 * n) {
        throw Error(ErrorKind::Runtime, "label_fdps: " + std::to_string(deformed.size() / 4) +
                                            " deformed vertices for a head of " +
                                            std::to_string(n));
    }
    const int width = static_cast<int>(layout.tile_width);
    const int height = static_cast<int>(layout.tile_height);
    const TileCamera camera = renderer.tile_camera(instance, layout);
    const DepthBuffer buffer = depth_buffer(head, camera, width, height, deformed);
    // Two tolerances. The surface through the point, sampled at the pixel centre up to 0.7 px
    // away, lies a little nearer on slanted skin (4 px of depth covers grazing views). And points
    // in creases (inner eye corners, the lower lip's border, seen from a little above) lie just
    // behind a fold of their own part: landmark conventions call them visible, so a fold of the
    // same part less than 0.15 ES0 (about 1 cm) in front does not hide them. Teeth behind the
    // lips stay hidden (another part), and so does the far side of a turned face (several cm
    // behind the nose and cheek); a point less than 1 cm behind the nose's edge counts as seen.
    const float crease = static_cast<float>(0.15 * (head.fapu.es0 > 0 ? head.fapu.es0 : 1.0));
    std::vector<FdpLabel> out;
    out.reserve(head.fdp_vertex.size());
    for (const auto& [id, v] : head.fdp_vertex) {
        const glm::vec3 p(deformed[4 * v], deformed[4 * v + 1], deformed[4 * v + 2]);
        const glm::vec3 q = renderer.project(instance, layout, p);
        FdpLabel label{id, q.x, q.y, q.z, false};
        const int px = static_cast<int>(std::floor(q.x));
        const int py = static_cast<int>(std::floor(q.y));
        if (q.z > 0.0f && px >= 0 && py >= 0 && px < width && py < height) {
            const float pixel = q.z * 2.0f / (std::abs(camera.fx) * static_cast<float>(width));
            const std::size_t cell = static_cast<std::size_t>(py) * static_cast<std::size_t>(width) +
                                     static_cast<std::size_t>(px);
            const float inv = buffer.inv_depth[cell];
            const float nearest = inv > 0.0f ? 1.0f / inv : std::numeric_limits<float>::infinity();
            const bool same_part = head.mesh.parts.empty() ||
                                   buffer.part[cell] == static_cast<std::uint8_t>(head.mesh.parts[v]);
            label.visible = q.z <= nearest + 4.0f * pixel || (same_part && q.z <= nearest + crease);
        }
        out.push_back(label);
    }
    return out;
}

json sample_label(const LabelContext& context, const DatasetSample& sample,
                  const HeadInstance& instance, const Renderer& renderer,
                  std::span<const float> deformed) {
    const SceneHead& head = *context.head;
    const Resolved resolved = context.expressions->resolve(sample.expression, sample.t);
    json label;
    label["schema"] = "quadface.dataset.label";
    label["version"] = 1;
    label["k"] = sample.k;
    const std::string name = sample_name(sample.k, context.digits);
    label["image"] = "images/" + name + ".png";
    label["width"] = sample.width;
    label["height"] = sample.height;
    label["head"] = head.name;
    label["expression"] = sample.expression;
    label["t"] = resolved.parts.empty() ? 0.0 : sample.t;
    label["how"] = resolved.how;
    json blend = json::array();
    for (const auto& part : resolved.parts) {
        blend.push_back({{"expression", part.expression}, {"weight", part.weight}});
    }
    label["blend"] = blend;
    // AU intensities: each part's FACS prototype scaled by its weight (the FDTs were fitted to
    // the prototypes at t = 1; C(t) is linear in t, so an AU's intensity is too).
    json aus = json::object();
    if (context.facs != nullptr) {
        std::map<int, double> sum;
        for (const auto& part : resolved.parts) {
            const auto it = context.facs->find(part.expression);
            if (it == context.facs->end()) continue;
            for (const auto& [au, intensity] : it->second) {
                sum[au] += part.weight * intensity;
            }
        }
        for (const auto& [au, intensity] : sum) {
            aus["AU" + std::to_string(au)] = round_to(intensity, 6);
        }
    }
    label["aus"] = aus;
    // All 68 FAP values: the FDT's (paper §V, the standard mapping) and head roll (FAP 50).
    // Issue 19: a person's FAPs are in its own FAPUs (its feature points and frame).
    NeutralFace person_face;
    if (!instance.identity.empty() && context.people != nullptr) {
        const PersonShape who = context.people->person(instance.identity);
        person_face = make_neutral_face(who.fdp_positions, who.frame, who.fapu);
        person_face.region_weights = head.neutral.region_weights;
    }
    FapFrame faps = fdt_to_fap(instance.fdt, instance.identity.empty() || context.people == nullptr
                                                 ? head.neutral
                                                 : person_face);
    if (instance.faps.has(50)) {
        faps.set(50, instance.faps.get(50));
    }
    json fap_values = json::array();
    for (int f = 1; f <= static_cast<int>(fap_count); ++f) {
        fap_values.push_back(round_to(faps.get(f), 3));
    }
    label["faps"] = fap_values;
    const FrameLayout layout{sample.width, sample.height, 1};
    json fdps = json::array();
    for (const auto& f : label_fdps(head.asset, renderer, instance, layout, deformed)) {
        fdps.push_back({{"id", f.id.to_string()},
                        {"x", number_or_null(round_to(f.x, 3))},
                        {"y", number_or_null(round_to(f.y, 3))},
                        {"depth", number_or_null(round_to(f.depth, 6))},
                        {"visible", f.visible}});
    }
    label["fdps"] = fdps;
    label["pose"] = {{"yaw", sample.yaw}, {"pitch", sample.pitch}, {"roll", sample.roll}};
    const TileCamera camera = renderer.tile_camera(instance, layout);
    json view = json::array();
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            view.push_back(round_to(camera.view[c][r], 7));
        }
    }
    label["camera"] = {{"view", view},
                       {"fx", round_to(camera.fx, 7)},
                       {"fy", round_to(camera.fy, 7)},
                       {"orbit_yaw", sample.yaw},
                       {"orbit_pitch", sample.pitch}};
    label["light"] = sample.light;
    label["look"] = sample.look;
    json coefficients = json::array();
    for (const float c : instance.identity) coefficients.push_back(round_to(c, 6));
    label["identity"] = {{"index", sample.identity == identity_mix ? json("mix") : json(sample.identity)},
                         {"coefficients", coefficients}};
    return label;
}

} // namespace quadface
