// Dataset labels against the pictures (issue 19, item 5): each visible feature point's label lies
// on its marker in the rendered image, points hidden by the head in profile are invisible, and
// t = 0 labels and pictures equal neutral's.
#include "gpu/gpu_support.hpp"
#include "quadface/dataset.hpp"
#include "quadface/facs_prototypes.hpp"
#include "support/synthetic_identity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace qf = quadface;

namespace {

const std::string source = QUADFACE_SOURCE_DIR;

qf::Expressions scene_expressions() {
    return qf::Expressions::load({source + "/scenes/fdt", source + "/scenes/affect/whissell.json",
                                  source + "/scenes/affect/plutchik.json"});
}

qf::DatasetSample sample_at(const std::string& expression, double t, double yaw, double roll,
                            std::uint32_t size) {
    qf::DatasetSample s;
    s.expression = expression;
    s.t = t;
    s.yaw = yaw;
    s.pitch = 5.0;
    s.roll = roll;
    s.width = s.height = size;
    s.light = "soft";
    s.look = "painted";
    return s;
}

struct Labelled {
    qf::ImageRGBA8 image;
    qf::DeformedHeads deformed;
    qf::TileCamera camera;
    std::vector<qf::FdpLabel> fdps;
    nlohmann::json label;
};

Labelled render_labelled(qf::Renderer& renderer, const qf::LabelContext& context,
                         const qf::DatasetSample& s) {
    const qf::HeadInstance instance =
        qf::sample_instance(s, *context.expressions, context.head->asset.identity);
    const qf::FrameLayout layout{s.width, s.height, 1};
    Labelled out;
    out.image = renderer.render(std::span(&instance, 1), layout);
    const qf::DeformedHeads deformed = renderer.deform(std::span(&instance, 1));
    out.fdps = qf::label_fdps(context.head->asset, renderer, instance, layout, deformed.positions);
    out.label = qf::sample_label(context, s, instance, renderer, deformed.positions);
    out.camera = renderer.tile_camera(instance, layout);
    out.deformed = deformed;
    return out;
}

/// How much of the marker's red shows in a pixel: chroma over brightness, so the light's falloff
/// over the face does not move the peak.
double redness(const qf::ImageRGBA8& image, int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return (p[0] - 0.5 * (p[1] + p[2])) / (p[0] + p[1] + p[2] + 1.0);
}

/// Cosine between the surface normal at vertex v and the direction to the camera.
double facing(const Labelled& out, std::uint32_t v) {
    const auto& p = out.deformed.positions;
    const auto& n = out.deformed.normals;
    const glm::vec3 pv(out.camera.view * glm::vec4(p[4 * v], p[4 * v + 1], p[4 * v + 2], 1.0f));
    const glm::vec3 nv(out.camera.view * glm::vec4(n[4 * v], n[4 * v + 1], n[4 * v + 2], 0.0f));
    return glm::dot(glm::normalize(nv), glm::normalize(-pv));
}

/// Sub-pixel offset of a peak from its three samples (parabola through them).
double peak_offset(double left, double centre, double right) {
    const double curvature = left - 2.0 * centre + right;
    return curvature < 0.0 ? std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5) : 0.0;
}

// Renders two samples of `marked` as person `identity` (0 = the head's own face) and checks
// every visible marker against its label.
void expect_labels_on_markers(qf::HeadAsset marked, int identity) {
    const double es0 = marked.fapu.es0;
    const double radius = 0.05 * es0;
    // Markers only on points with no other feature point near (one blob per point).
    std::vector<qf::FdpId> markers;
    for (const auto& [id, v] : marked.fdp_vertex) {
        bool alone = true;
        for (const auto& [other, w] : marked.fdp_vertex) {
            if (other != id && glm::distance(marked.mesh.positions[v], marked.mesh.positions[w]) <
                                   4.0 * radius) {
                alone = false;
            }
        }
        if (alone && marked.mesh.parts[v] == qf::Part::Skin) markers.push_back(id);
    }
    ASSERT_GE(markers.size(), 12u);
    // A marker is the feature point's own vertex in pure red among grey ones: the albedo is
    // interpolated over the triangles, so the red peaks exactly at the vertex.
    marked.mesh.albedo.assign(marked.mesh.vertex_count(), glm::vec3(0.35f));
    for (const auto& id : markers) {
        marked.mesh.albedo[marked.fdp_vertex.at(id)] = glm::vec3(0.9f, 0.0f, 0.0f);
    }
    // No highlights: a specular spot would wash the marker's red out where it sits.
    qf::RendererOptions options;
    options.light.specular = 0.0f;
    QF_RENDERER(renderer, marked, options);
    const qf::Expressions expressions = scene_expressions();
    const qf::SceneHead head = qf::make_scene_head(marked);
    const qf::IdentityRig people(marked);
    const qf::LabelContext context{&head, &expressions, nullptr, 6, &people};

    int checked = 0;
    double worst = 0.0, mean_dx = 0.0, mean_dy = 0.0;
    for (const auto& s : {sample_at("smile", 1.0, 25.0, 0.0, 384),
                          sample_at("surprise", 0.9, -15.0, 8.0, 384)}) {
        qf::DatasetSample person = s;
        person.identity = identity;
        const Labelled out = render_labelled(*renderer, context, person);
        if (identity != 0) { // the person's shape moved the labels
            const Labelled own = render_labelled(*renderer, context, s);
            double shift = 0.0;
            for (std::size_t i = 0; i < out.fdps.size(); ++i)
                shift = std::max(shift, double(std::hypot(out.fdps[i].x - own.fdps[i].x,
                                                          out.fdps[i].y - own.fdps[i].y)));
            EXPECT_GT(shift, 3.0) << "pixels the person moved a label";
        }
        if (const char* dir = std::getenv("QUADFACE_DUMP_DIR")) {
            qf::write_image(std::string(dir) + "/dataset-markers-" + s.expression + ".png",
                            out.image);
        }
        for (const auto& f : out.fdps) {
            if (std::find(markers.begin(), markers.end(), f.id) == markers.end() || !f.visible) {
                continue;
            }
            // Near the silhouette part of a marker's neighbourhood is hidden and its red peak
            // moves off the vertex: only points whose skin faces the camera can be checked so.
            if (facing(out, marked.fdp_vertex.at(f.id)) < 0.5) {
                continue;
            }
            // The marker's peak in a window about the label, refined to a sub-pixel position.
            const int r = 4;
            int bx = -1, by = -1;
            double best = 0.0;
            for (int y = static_cast<int>(f.y) - r; y <= static_cast<int>(f.y) + r; ++y) {
                for (int x = static_cast<int>(f.x) - r; x <= static_cast<int>(f.x) + r; ++x) {
                    if (x < 1 || y < 1 || x + 1 >= out.image.width || y + 1 >= out.image.height) {
                        continue;
                    }
                    if (const double w = redness(out.image, x, y); w > best) {
                        best = w, bx = x, by = y;
                    }
                }
            }
            if (best < 0.08) {
                continue; // a marker seen edge-on at the silhouette: too little of it shows
            }
            const double mx = bx + 0.5 + peak_offset(redness(out.image, bx - 1, by), best,
                                                     redness(out.image, bx + 1, by));
            const double my = by + 0.5 + peak_offset(redness(out.image, bx, by - 1), best,
                                                     redness(out.image, bx, by + 1));
            ++checked;
            EXPECT_LE(std::hypot(mx - f.x, my - f.y), 1.0)
                << s.expression << " FDP " << f.id.to_string() << " label (" << f.x << ", " << f.y
                << ") marker (" << mx << ", " << my << ")";
            worst = std::max(worst, std::hypot(mx - f.x, my - f.y));
            mean_dx += mx - f.x, mean_dy += my - f.y;
        }
    }
    ASSERT_GE(checked, 20) << "markers seen";
    // The marker's peak scatters by up to ~0.7 px about the vertex (the pixel grid, uneven
    // triangle fans); a convention error (half a pixel, a flipped axis) would show as a bias.
    EXPECT_LT(std::abs(mean_dx / checked), 0.25);
    EXPECT_LT(std::abs(mean_dy / checked), 0.25);
    std::printf("identity %d: %d markers, worst label-to-marker distance %.2f px, mean offset "
                "(%.2f, %.2f)\n", identity, checked, worst, mean_dx / checked, mean_dy / checked);
}

} // namespace

TEST(DatasetGpu, VisibleFeaturePointLabelsLieOnTheirMarkers) {
    expect_labels_on_markers(qf::load_head(QUADFACE_MAKEHUMAN_HEAD), 0);
}

// Issue 19: the labels follow the person's shape (a made-up basis on the MakeHuman head; the
// identity stage and the labels are the same code for ICT's).
TEST(DatasetGpu, LabelsOfPeopleLieOnTheirMarkers) {
    qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    qf::testing::add_synthetic_identity(head);
    expect_labels_on_markers(head, 1);
    expect_labels_on_markers(head, 3);
}

TEST(DatasetGpu, PointsOnTheFarSideAreInvisibleInProfile) {
    const qf::HeadAsset asset = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(renderer, asset, qf::RendererOptions{});
    const qf::Expressions expressions = scene_expressions();
    const qf::SceneHead head = qf::make_scene_head(asset);
    const qf::LabelContext context{&head, &expressions, nullptr, 6};
    // Positive yaw moves the camera towards the face's left (+x): its left side faces us.
    const Labelled out = render_labelled(*renderer, context, sample_at("neutral", 0, 90, 0, 256));
    const glm::vec3 origin(asset.fdp_positions.at({3, 5}) * 0.5 +
                           asset.fdp_positions.at({3, 6}) * 0.5);
    int far = 0, far_visible = 0, near = 0, near_visible = 0;
    for (const auto& f : out.fdps) {
        const auto& p = asset.mesh.positions[asset.fdp_vertex.at(f.id)];
        const double x = (p.x - origin.x) / asset.fapu.es0;
        if (x < -0.4) {
            ++far, far_visible += f.visible;
        } else if (x > 0.4 && p.z > origin.z - 0.5 * asset.fapu.es0) {
            ++near, near_visible += f.visible;
        }
    }
    ASSERT_GE(far, 8);
    ASSERT_GE(near, 8);
    EXPECT_EQ(far_visible, 0) << "of " << far << " points on the face's right";
    EXPECT_GE(near_visible, near * 3 / 4) << "of " << near << " points on the face's left";
    // Frontal: nearly every face point is visible.
    const Labelled front = render_labelled(*renderer, context, sample_at("neutral", 0, 0, 0, 256));
    int visible = 0;
    for (const auto& f : front.fdps) visible += f.visible;
    EXPECT_GE(visible, static_cast<int>(front.fdps.size()) * 3 / 4);
}

TEST(DatasetGpu, ZeroIntensityLabelsEqualNeutral) {
    const qf::HeadAsset asset = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(renderer, asset, qf::RendererOptions{});
    const qf::Expressions expressions = scene_expressions();
    const qf::FacsPrototypes facs =
        qf::load_facs_prototypes(source + "/scenes/expressions/facs-prototypes.json");
    const qf::SceneHead head = qf::make_scene_head(asset);
    const qf::LabelContext context{&head, &expressions, &facs, 6};
    const Labelled neutral = render_labelled(*renderer, context, sample_at("neutral", 0, 20, 0, 128));
    for (const char* name : {"smile", "anger", "hostile"}) {
        const Labelled zero = render_labelled(*renderer, context, sample_at(name, 0, 20, 0, 128));
        EXPECT_EQ(zero.label.at("fdps"), neutral.label.at("fdps")) << name;
        EXPECT_EQ(zero.label.at("faps"), neutral.label.at("faps")) << name;
        for (const auto& [au, value] : zero.label.at("aus").items()) {
            EXPECT_EQ(value.get<double>(), 0.0) << name << " " << au;
        }
        EXPECT_EQ(zero.image.pixels, neutral.image.pixels) << name;
        // ... and t = 1 is not neutral: the labels move with the face.
        const Labelled full = render_labelled(*renderer, context, sample_at(name, 1, 20, 0, 128));
        EXPECT_NE(full.label.at("fdps"), neutral.label.at("fdps")) << name;
        EXPECT_NE(full.label.at("faps"), neutral.label.at("faps")) << name;
        EXPECT_FALSE(full.label.at("aus").empty()) << name;
    }
}
