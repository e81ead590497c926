// Painted albedo (quadface/appearance.hpp) on both heads: the paint lands where the feature
// points say (brows, lips, lash line, iris), presets apply, bad presets are usage errors.
#include "import.hpp"
#include "quadface/appearance.hpp"
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <filesystem>
#include <limits>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace quadface;

const std::string source_dir = QUADFACE_SOURCE_DIR;
const fs::path ict_archive =
    fs::path(source_dir) / ".." / "shared" / "heads" / "ict-facekit-light.tar.xz";

HeadAsset annotated(HeadAsset head) {
    const FdpFile fdp = read_fdp_file(source_dir + "/scenes/heads/" + head.name + "/fdp.json",
                                      head.mesh.vertex_count());
    head.fdp_vertex = fdp.fdp_vertex;
    head.has_ears = fdp.ears;
    derive_head_data(head, head.name);
    return head;
}

const HeadAsset& makehuman() {
    static const HeadAsset head = [] {
        HeadAsset h = annotated(import::import_makehuman(import::makehuman_default_source));
        paint_albedo(h, {}, "makehuman");
        return h;
    }();
    return head;
}

const HeadAsset* ict() {
    static const std::unique_ptr<HeadAsset> head = []() -> std::unique_ptr<HeadAsset> {
        if (!fs::exists(ict_archive))
            return nullptr;
        const fs::path cache =
            fs::temp_directory_path() / ("quadface-look-test-" + std::to_string(::getpid()));
        auto h = std::make_unique<HeadAsset>(annotated(import::import_ict(ict_archive, cache)));
        fs::remove_all(cache);
        paint_albedo(*h, {}, "ict");
        return h;
    }();
    return head.get();
}

std::vector<const HeadAsset*> heads() {
    std::vector<const HeadAsset*> all{&makehuman()};
    if (ict() != nullptr)
        all.push_back(ict());
    return all;
}

float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

glm::dvec3 face(const HeadAsset& h, FdpId id) {
    return h.frame.to_face(h.fdp_positions.at(id));
}

// The skin vertex nearest to a face-frame point (x/y only, on the front surface near `z`).
std::uint32_t skin_vertex_near(const HeadAsset& h, glm::dvec3 target) {
    double best = std::numeric_limits<double>::max();
    std::uint32_t found = 0;
    for (std::uint32_t v = 0; v < h.mesh.vertex_count(); ++v) {
        if (h.mesh.parts[v] != Part::Skin)
            continue;
        const glm::dvec3 p = h.frame.to_face(glm::dvec3(h.mesh.positions[v]));
        if (std::abs(p.z - target.z) > 0.2)
            continue;
        const double d = glm::length(glm::dvec2(p - target));
        if (d < best) {
            best = d;
            found = v;
        }
    }
    return found;
}

TEST(Appearance, EveryVertexIsPaintedWithAFiniteColour) {
    for (const HeadAsset* h : heads()) {
        ASSERT_EQ(h->mesh.albedo.size(), h->mesh.vertex_count()) << h->name;
        for (const glm::vec3& c : h->mesh.albedo)
            for (int k = 0; k < 3; ++k) {
                ASSERT_TRUE(std::isfinite(c[k])) << h->name;
                ASSERT_GE(c[k], 0.0f) << h->name;
                ASSERT_LE(c[k], 1.0f) << h->name;
            }
    }
}

TEST(Appearance, BrowsAreDarkUnderTheBrowPointsAndTheForeheadIsSkin) {
    const glm::vec3 skin = skin_preset("medium");
    const BrowBand band;
    for (const HeadAsset* h : heads()) {
        for (const FdpId top : {FdpId{4, 3}, FdpId{4, 4}}) {
            const glm::dvec3 p = face(*h, top);
            const glm::vec3 brow =
                h->mesh.albedo[skin_vertex_near(*h, p - glm::dvec3(0, band.drop, 0))];
            const glm::vec3 forehead =
                h->mesh.albedo[skin_vertex_near(*h, p + glm::dvec3(0, 0.45, 0))];
            EXPECT_LT(luminance(brow), 0.45f * luminance(skin))
                << h->name << " " << top.to_string();
            EXPECT_NEAR(luminance(forehead), luminance(skin), 1e-4f) << h->name;
        }
        // Between the brows (the glabella) stays skin.
        const glm::dvec3 mid = 0.5 * (face(*h, {4, 1}) + face(*h, {4, 2}));
        EXPECT_GT(luminance(h->mesh.albedo[skin_vertex_near(*h, mid)]), 0.8f * luminance(skin))
            << h->name;
    }
}

TEST(Appearance, LipsAreTintedAndTheChinIsNot) {
    const glm::vec3 skin = skin_preset("medium");
    for (const HeadAsset* h : heads()) {
        for (const auto& [outer, inner] :
             {std::pair{FdpId{8, 1}, FdpId{2, 2}}, std::pair{FdpId{8, 2}, FdpId{2, 3}}}) {
            const glm::vec3 lip =
                h->mesh.albedo[skin_vertex_near(*h, 0.5 * (face(*h, outer) + face(*h, inner)))];
            EXPECT_GT(lip.r / lip.g, 1.15f * skin.r / skin.g)
                << h->name << " " << outer.to_string();
        }
        const glm::vec3 chin = h->mesh.albedo[skin_vertex_near(*h, face(*h, {2, 10}))];
        EXPECT_NEAR(chin.r / chin.g, skin.r / skin.g, 1e-3f) << h->name;
    }
}

TEST(Appearance, LashLineOnlyWhereTheMeshHasNoLashes) {
    const glm::vec3 skin = skin_preset("medium");
    // MakeHuman has no lash geometry: its upper lid margin is painted dark.
    const HeadAsset& mh = makehuman();
    for (const FdpId lid : {FdpId{3, 1}, FdpId{3, 2}})
        EXPECT_LT(luminance(mh.mesh.albedo[mh.fdp_vertex.at(lid)]), 0.6f * luminance(skin));
    // ICT has lash strips (painted dark themselves): its lid margin keeps the skin tone.
    if (const HeadAsset* h = ict()) {
        for (const FdpId lid : {FdpId{3, 1}, FdpId{3, 2}})
            EXPECT_NEAR(luminance(h->mesh.albedo[h->fdp_vertex.at(lid)]), luminance(skin), 1e-4f);
        // Upper lash strips (above the pupils) are dark at the lid margin and fade to the lid
        // skin's colour towards their tips: opaque cards painted dark all over hung as a black
        // band in front of a closed lid. The lower cards, opaque without their alpha texture,
        // painted a flat band under each eye: the importer hides them.
        std::vector<glm::dvec3> skin_near_eyes;
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            const glm::dvec3 p = h->frame.to_face(glm::dvec3(h->mesh.positions[v]));
            if (h->mesh.parts[v] == Part::Skin && std::abs(p.y) < 0.5 && p.z > -0.5)
                skin_near_eyes.push_back(p);
        }
        int roots = 0, tips = 0, lower = 0;
        for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
            if (h->mesh.parts[v] != Part::Eyelashes)
                continue;
            const glm::dvec3 p = h->frame.to_face(glm::dvec3(h->mesh.positions[v]));
            if (p.y > 0.05) {
                double from_skin = std::numeric_limits<double>::max();
                for (const glm::dvec3& q : skin_near_eyes)
                    from_skin = std::min(from_skin, glm::distance(p, q));
                const float lum = luminance(h->mesh.albedo[v]);
                if (from_skin < 0.01) {
                    EXPECT_LT(lum, 0.05f) << "lash root " << v;
                    ++roots;
                } else if (from_skin > 0.1) {
                    EXPECT_GT(lum, 0.8f * luminance(skin)) << "lash tip " << v;
                    ++tips;
                }
            }
            // Under the pupil, below the lower lid's midpoint, only a lower card can lie.
            const glm::dvec3 lower_lid = face(*h, p.x > 0.0 ? FdpId{3, 3} : FdpId{3, 4});
            if (std::abs(p.x - lower_lid.x) < 0.1 && p.y < lower_lid.y)
                ++lower;
        }
        EXPECT_GT(roots, 30);
        EXPECT_GT(tips, 50);
        EXPECT_EQ(lower, 0);
    }
}

TEST(Appearance, IrisAndPupilAreDarkerThanTheSclera) {
    for (const HeadAsset* h : heads()) {
        for (int e = 0; e < 2; ++e) {
            const Part part = e == 0 ? Part::EyeLeft : Part::EyeRight;
            const glm::vec3 c = h->rigid.eye_centre[e];
            const glm::vec3 fwd = glm::normalize(glm::vec3(h->frame.z_axis));
            float front_lum = 1.0f, side_lum = 0.0f;
            int pupils = 0;
            for (std::size_t v = 0; v < h->mesh.vertex_count(); ++v) {
                if (h->mesh.parts[v] != part)
                    continue;
                const float cosine = glm::dot(glm::normalize(h->mesh.positions[v] - c), fwd);
                const float lum = luminance(h->mesh.albedo[v]);
                if (cosine > pupil_edge_cosine) {
                    front_lum = std::min(front_lum, lum);
                    ++pupils;
                }
                if (cosine > 0.3f && cosine < 0.6f)
                    side_lum = std::max(side_lum, lum);
            }
            EXPECT_GT(pupils, 0) << h->name;
            EXPECT_LT(front_lum, 0.05f) << h->name;
            EXPECT_GT(side_lum, 0.5f) << h->name;
        }
    }
}

TEST(Appearance, PresetsApplyAndUnknownOnesAreUsageErrors) {
    HeadAsset h = makehuman();
    AppearanceOptions dark;
    dark.skin = "dark";
    dark.iris = "blue";
    paint_albedo(h, dark, "test");
    const glm::dvec3 forehead = face(h, {4, 3}) + glm::dvec3(0, 0.45, 0);
    const glm::vec3 c = h.mesh.albedo[skin_vertex_near(h, forehead)];
    EXPECT_LT(glm::length(c - skin_preset("dark")), 1e-5f);
    AppearanceOptions bad;
    bad.skin = "purple";
    try {
        paint_albedo(h, bad, "test");
        FAIL() << "an unknown skin tone was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_NE(std::string(e.what()).find("purple"), std::string::npos);
    }
    bad = {};
    bad.iris = "red";
    EXPECT_THROW(paint_albedo(h, bad, "test"), Error);
}

} // namespace
