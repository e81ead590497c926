// The painted look on the default MakeHuman head (imported into the build tree): in a neutral
// front render the brows are darker than the forehead and the iris darker than the sclera, the
// grey look has none of it, and an eyebrow raise carries the painted brow up with the brow.
#include "gpu_support.hpp"

#include "quadface/appearance.hpp"
#include "quadface/image_io.hpp"

#include <glm/geometric.hpp>

#include <algorithm>

namespace qf = quadface;

namespace {

constexpr std::uint32_t size = 320;

float lum_at(const qf::ImageRGBA8& img, glm::vec3 px, int r = 1) {
    float sum = 0.0f;
    int count = 0;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const int x = static_cast<int>(px.x) + dx, y = static_cast<int>(px.y) + dy;
            if (x < 0 || y < 0 || x >= img.width || y >= img.height)
                continue;
            const auto* p = img.pixel(x, y);
            sum += 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
            ++count;
        }
    return count > 0 ? sum / static_cast<float>(count) : 0.0f;
}

glm::vec3 model_point(const qf::HeadAsset& h, qf::FdpId id, glm::dvec3 face_offset = {}) {
    return glm::vec3(h.frame.to_model(h.frame.to_face(h.fdp_positions.at(id)) + face_offset));
}

// The darkest row (3-pixel-wide column mean) at column x between rows y0 and y1.
int darkest_row(const qf::ImageRGBA8& img, int x, int y0, int y1) {
    int best = y0;
    float best_lum = 1e9f;
    for (int y = y0; y <= y1; ++y) {
        const float l = lum_at(img, glm::vec3(static_cast<float>(x), static_cast<float>(y), 0), 1);
        if (l < best_lum) {
            best_lum = l;
            best = y;
        }
    }
    return best;
}

qf::Fdt brow_raise() {
    qf::Fdt fdt = qf::Fdt::neutral();
    fdt.expression = "brow raise";
    for (auto r : {qf::Region::BrowLeft, qf::Region::BrowRight})
        fdt.map(r).b[5] = 0.10;
    return fdt;
}

} // namespace

TEST(Appearance, NeutralFrontRenderShowsBrowsAndIrisWhereTheFdpsAre) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    ASSERT_EQ(head.mesh.albedo.size(), head.mesh.vertex_count()) << "the default head is unpainted";
    const qf::FrameLayout layout{size, size, 1};
    const qf::HeadInstance neutral;
    const qf::BrowBand band;
    for (const qf::Look look : {qf::Look::Painted, qf::Look::Grey}) {
        qf::RendererOptions options;
        options.look = look;
        QF_RENDERER(r, head, options);
        const auto img = r->render({&neutral, 1}, layout);
        EXPECT_EQ(r->validation_messages(), 0u);
        for (const qf::FdpId top : {qf::FdpId{4, 3}, qf::FdpId{4, 4}}) {
            const float brow = lum_at(
                img, r->project(neutral, layout, model_point(head, top, {0, -band.drop, 0})));
            const float forehead =
                lum_at(img, r->project(neutral, layout, model_point(head, top, {0, 0.40, 0})));
            if (look == qf::Look::Painted) {
                EXPECT_LT(brow, 0.6f * forehead) << top.to_string();
            } else {
                EXPECT_GT(brow, 0.8f * forehead) << "grey look: " << top.to_string();
            }
        }
        // Iris at the pupil point against the sclera 60% of the way to the outer eye corner.
        for (const auto& [pupil, corner] : {std::pair{qf::FdpId{3, 5}, qf::FdpId{3, 7}},
                                            std::pair{qf::FdpId{3, 6}, qf::FdpId{3, 12}}}) {
            const glm::vec3 p = model_point(head, pupil);
            const glm::vec3 s = glm::mix(p, model_point(head, corner), 0.6f);
            const float iris = lum_at(img, r->project(neutral, layout, p));
            const float sclera = lum_at(img, r->project(neutral, layout, s));
            if (look == qf::Look::Painted) {
                EXPECT_LT(iris, 0.4f * sclera) << pupil.to_string();
            } else {
                EXPECT_GT(iris, 0.7f * sclera) << "grey look: " << pupil.to_string();
            }
        }
    }
}

TEST(Appearance, TheFaceSpansAboutSixtyPercentOfTheTile) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    const qf::FrameLayout layout{size, size, 1};
    const qf::HeadInstance neutral;
    // Pupil distance on screen against the tile: faces are ~2.2 ES0 wide at the eyes.
    const glm::vec3 a = r->project(neutral, layout, model_point(head, {3, 5}));
    const glm::vec3 b = r->project(neutral, layout, model_point(head, {3, 6}));
    const float es0_px = glm::length(glm::vec2(a - b));
    EXPECT_GT(es0_px * 2.2f / static_cast<float>(size), 0.45f);
    EXPECT_LT(es0_px * 2.2f / static_cast<float>(size), 0.75f);
    EXPECT_NEAR(0.5f * (a.x + b.x), 0.5f * static_cast<float>(size), 0.05f * size);
    // The background is mid grey (sRGB 128).
    const auto img = r->render({&neutral, 1}, layout);
    EXPECT_NEAR(img.pixel(2, 2)[0], 128, 2);
    EXPECT_NEAR(img.pixel(2, 2)[2], 128, 2);
}

TEST(Appearance, AnEyebrowRaiseCarriesThePaintedBrowUp) {
    const qf::HeadAsset head = qf::load_head(QUADFACE_MAKEHUMAN_HEAD);
    QF_RENDERER(r, head, qf::RendererOptions{});
    const qf::FrameLayout layout{size, size, 1};
    const qf::BrowBand band;
    const qf::Fdt raise = brow_raise();
    std::vector<qf::HeadInstance> heads(3);
    heads[1].fdt = qf::interpolate(raise, 1.0);
    heads[2].fdt = qf::interpolate(raise, 1.5);
    const auto deformed = r->deform(heads);
    const std::size_t n = head.mesh.vertex_count();
    const float es0_px =
        glm::length(glm::vec2(r->project(heads[0], layout, model_point(head, {3, 5})) -
                              r->project(heads[0], layout, model_point(head, {3, 6}))));
    for (const qf::FdpId top : {qf::FdpId{4, 3}, qf::FdpId{4, 4}}) {
        const glm::vec3 rest =
            r->project(heads[0], layout, model_point(head, top, {0, -band.drop, 0}));
        const int x = static_cast<int>(rest.x);
        const qf::FdpId fold = top.index == 3 ? qf::FdpId{3, 13} : qf::FdpId{3, 14};
        // Search from well above the raised brow down to the lid fold (above the lash line).
        const int y0 =
            static_cast<int>(r->project(heads[0], layout, model_point(head, top, {0, 0.45, 0})).y);
        const int y1 = static_cast<int>(r->project(heads[0], layout, model_point(head, fold)).y);
        int previous = 0;
        for (std::size_t i = 0; i < heads.size(); ++i) {
            const auto img = r->render({&heads[i], 1}, layout);
            const int row = darkest_row(img, x, y0, y1);
            // Where the deformer moved the FDP's vertex (the band is painted just below it).
            const std::size_t v = head.fdp_vertex.at(top);
            const float* p = deformed.positions.data() + (i * n + v) * 4;
            const float fdp_y = r->project(heads[i], layout, {p[0], p[1], p[2]}).y;
            const float drop_px = rest.y - r->project(heads[0], layout, model_point(head, top)).y;
            // Within 0.08 ES0: about half the MakeHuman mesh's spacing at the brow.
            EXPECT_NEAR(static_cast<float>(row), fdp_y + drop_px, 0.08f * es0_px)
                << top.to_string() << " t index " << i;
            if (i > 0) {
                EXPECT_LT(row, previous - 2) << top.to_string() << " t index " << i;
            }
            previous = row;
        }
    }
    EXPECT_EQ(r->validation_messages(), 0u);
}

namespace {

// The largest spread between an RGBA8 pixel's colour channels: 0 for a pure grey.
int max_chroma(const qf::ImageRGBA8& img) {
    int most = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto* p = img.pixel(x, y);
            most = std::max(most, std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}));
        }
    return most;
}

} // namespace

// The mouth's inside, tongue and lashes are coloured materials; the grey look must show them as
// greys. A synthetic head whose lower face is made of those parts, so they fill the view.
TEST(Appearance, GreyLookHasNoHueInAnyPart) {
    qf::HeadAsset head = qf::testing::make_synthetic_head();
    const qf::Part coloured[] = {qf::Part::MouthSocket, qf::Part::Tongue, qf::Part::Teeth,
                                 qf::Part::Eyelashes};
    for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
        const glm::vec3 p = head.mesh.positions[v];
        if (head.mesh.parts[v] == qf::Part::Skin && p.z > 0.3f && p.y < 0.0f) {
            head.mesh.parts[v] = coloured[static_cast<std::size_t>(p.x > 0.0f) +
                                          2 * static_cast<std::size_t>(p.y < -0.5f)];
        }
    }
    const qf::HeadInstance neutral;
    for (const qf::Look look : {qf::Look::Painted, qf::Look::Grey}) {
        qf::RendererOptions options;
        options.look = look;
        QF_RENDERER(r, head, options);
        const auto img = r->render({&neutral, 1}, {128, 128, 1});
        EXPECT_EQ(r->validation_messages(), 0u);
        // The light rig is faintly warm and cool: a few levels of spread at most on a grey.
        if (look == qf::Look::Grey) {
            EXPECT_LE(max_chroma(img), 16);
        } else {
            EXPECT_GT(max_chroma(img), 48) << "the painted look shows the parts' colours";
        }
    }
}
