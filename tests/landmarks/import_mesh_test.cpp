// Issue 21: quadface import mesh --auto-fdp on the two hand-annotated heads read as plain meshes
// (ICT-FaceKit's OBJ, MakeHuman's Collada) and on a glTF the project writes itself: the FDPs it
// places against the hand-made ones, the six expressions on the auto-annotated heads, and the
// conformity table against the hand-annotated heads'.
#include "support/deform_by_fdt.hpp"
#include "unit/head_fixture.hpp"

#include "mesh.hpp"
#include "quadface/conformity.hpp"
#include "quadface/deform.hpp"
#include "quadface/error.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/landmarks.hpp"
#include "quadface/renderer.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

namespace quadface {

LandmarkDetector& shared_landmark_detector(); // auto_fdp_test.cpp: loaded once per process

namespace {

namespace fs = std::filesystem;

// Where the landmark FDPs miss the 0.1 ES0 bar on these heads (docs/photos.md lists every
// point): the bound is the worse of the two heads' misses with a margin, as auto_fdp_test.cpp's.
double landmark_bound(FdpId id) {
    // The jaw corners come from the mesh's shape (0.31 on both heads: the two hand-made
    // corners lie 0.7 ES0 apart in depth); the rest are landmarks moved by the template's
    // offsets, in-sample here (docs/own-head.md has the leave-one-out figures).
    static const std::map<FdpId, double> bounds{
        {{2, 13}, 0.35}, {{2, 14}, 0.35}, {{3, 8}, 0.12},
        {{3, 11}, 0.12}, {{8, 7}, 0.17},  {{8, 8}, 0.17},
    };
    const auto found = bounds.find(id);
    return found == bounds.end() ? 0.1 : found->second;
}
// The template's points: in-sample on these heads (the template is their mean), at most 0.21
// ES0 measured (the teeth points); docs/photos.md has the leave-one-out figures.
constexpr double template_bound = 0.25;

struct Annotated {
    import::MeshImport imported;
    import::PlacedFdps placed;
};

Annotated annotate(const fs::path& file) {
    Annotated a{import::import_mesh(file, {}), {}};
    const auto fdp_template =
        import::read_fdp_template(test::source_dir() + "/scenes/heads/fdp-template.json");
    a.placed = import::annotate_mesh(a.imported, shared_landmark_detector(), fdp_template, {},
                                     file.string());
    derive_head_data(a.imported.head, file.string());
    return a;
}

glm::dvec3 eye_mean(const HeadAsset& head) {
    glm::dvec3 sum(0.0);
    double n = 0.0;
    for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
        if (head.mesh.parts[v] == Part::EyeLeft || head.mesh.parts[v] == Part::EyeRight) {
            sum += glm::dvec3(head.mesh.positions[v]);
            n += 1.0;
        }
    }
    return sum / n;
}

// Every FDP against the hand-made head's; `shift` takes the imported head's model space to the
// hand-made head's.
void expect_fdps_near(const Annotated& a, const HeadAsset& given, glm::dvec3 shift,
                      const char* what) {
    const HeadAsset& head = a.imported.head;
    // The hand-annotated heads have ears, so the template carries 10.1-10.10 too.
    ASSERT_TRUE(head.has_ears) << what;
    std::vector<FdpId> ids(required_fdps().begin(), required_fdps().end());
    ids.insert(ids.end(), ear_fdps().begin(), ear_fdps().end());
    ASSERT_EQ(head.fdp_vertex.size(), ids.size()) << what;
    const double es0 = given.fapu.es0;
    std::size_t within = 0;
    for (const FdpId id : ids) {
        const glm::dvec3 found = glm::dvec3(head.mesh.positions.at(head.fdp_vertex.at(id))) + shift;
        const glm::dvec3 hand(given.mesh.positions.at(given.fdp_vertex.at(id)));
        const double error = glm::length(found - hand) / es0;
        const std::string how = a.placed.how.at(id);
        const bool landmark = how.rfind("landmark", 0) == 0;
        within += error <= 0.1 ? 1 : 0;
        std::printf("%s FDP %s %.3f ES0 (%s)\n", what, id.to_string().c_str(), error, how.c_str());
        EXPECT_LE(error, landmark ? landmark_bound(id) : template_bound)
            << what << " FDP " << id.to_string() << " (" << how << ")";
    }
    std::printf("%s: %zu of %zu FDPs within 0.1 ES0\n", what, within, ids.size());
    // The units and the face frame: the imported head is the hand-made one's size.
    EXPECT_NEAR(head.fapu.es0, es0, 0.02 * es0) << what;
}

// The six expressions of scenes/fdt: the Fig. 3 rules decide as on the hand-annotated head,
// except a rule that head decides by a hair (the feature points differ by up to 0.1 ES0, and the
// region weights under them with them): measured, one flips on ICT (sad's 4.6y, decided by
// 0.0002 ES0) and one on MakeHuman (disgust's 2.4y, decided by 0.014); each comes from its own
// point's placement (0.07 and 0.04 ES0 off: with that one point hand-made, the rule decides as on
// the hand-made head), not from the jaw corners. Each expression renders as a change of the face.
void expect_expressions_as_on(const HeadAsset& head, const HeadAsset& given, const char* what) {
    const NeutralFace auto_face = make_neutral_face(head), hand_face = make_neutral_face(given);
    std::vector<HeadInstance> instances(1);
    std::size_t rules = 0, flips = 0, passed_auto = 0, passed_hand = 0;
    for (const char* name : {"smile", "sad", "fear", "surprise", "anger", "disgust"}) {
        const Fdt fdt = read_fdt_file(test::source_dir() + "/scenes/fdt/" + name + ".json").at(0);
        const ConformityReport mine = check_conformity(fdt, auto_face);
        const ConformityReport theirs = check_conformity(fdt, hand_face);
        ASSERT_EQ(mine.results.size(), theirs.results.size()) << what << " " << name;
        for (std::size_t r = 0; r < mine.results.size(); ++r) {
            const auto& m = mine.results[r];
            const auto& t = theirs.results[r];
            ++rules;
            passed_auto += m.status != RuleStatus::Fail ? 1 : 0;
            passed_hand += t.status != RuleStatus::Fail ? 1 : 0;
            if (m.status != t.status) {
                ++flips;
                std::printf("%s %s: %s moved %.4f ES0 (hand-made head %.4f)\n", what, name,
                            m.rule.text().c_str(), m.displacement, t.displacement);
                // ICT's smile 2.2y flipped while its automatic 2.2 took the lower lip's rim
                // vertex (settle_inner_lips): no rule is exempt.
                EXPECT_LT(std::abs(t.displacement), 0.02)
                    << what << " " << name << ": " << m.rule.text() << " flipped";
            }
        }
        HeadInstance instance;
        instance.fdt = fdt;
        instances.push_back(instance);
    }
    std::printf("%s: conformity %zu of %zu rules pass (hand-made head %zu), %zu decide "
                "differently\n",
                what, passed_auto, rules, passed_hand, flips);
    EXPECT_LE(flips, 1u) << what;
    RendererOptions options;
    Renderer renderer(head, options);
    const FrameLayout layout{128, 128, 7};
    const ImageRGBA8 image = renderer.render(instances, layout);
    for (std::size_t k = 1; k < instances.size(); ++k) {
        std::size_t changed = 0, face = 0;
        for (std::uint32_t y = 0; y < 128; ++y) {
            for (std::uint32_t x = 0; x < 128; ++x) {
                const auto at = [&](std::size_t tile, int c) {
                    return static_cast<int>(
                        image.pixels[4 * (y * static_cast<std::size_t>(image.width) + tile * 128 +
                                          x) +
                                     static_cast<std::size_t>(c)]);
                };
                int diff = 0;
                for (int c = 0; c < 3; ++c) {
                    diff = std::max(diff, std::abs(at(k, c) - at(0, c)));
                }
                changed += diff > 24 ? 1 : 0;
                face += 1;
            }
        }
        // At least 1% of the tile (the face is about a third of it) visibly moved.
        EXPECT_GT(changed, face / 100) << what << " expression " << k << " looks neutral";
    }
}

std::vector<glm::dvec3> displacements(const HeadAsset& head, const Fdt& fdt) {
    std::vector<glm::dvec3> d = testing::deform_by_fdt(head, fdt);
    for (std::size_t v = 0; v < d.size(); ++v) {
        d[v] -= glm::dvec3(head.mesh.positions[v]);
    }
    return d;
}

/// A mesh position rounded to 1e-3 (the two heads' vertices match to far better than that).
using PositionKey = std::array<long, 3>;
PositionKey position_key(glm::dvec3 p) {
    return {std::lround(p.x * 1e3), std::lround(p.y * 1e3), std::lround(p.z * 1e3)};
}

/// The skin vertices of `head` by their rounded positions.
std::map<PositionKey, std::uint32_t> skin_by_position(const HeadAsset& head) {
    std::map<PositionKey, std::uint32_t> by_position;
    for (std::uint32_t v = 0; v < head.mesh.vertex_count(); ++v) {
        if (head.mesh.parts[v] == Part::Skin) {
            by_position.emplace(position_key(glm::dvec3(head.mesh.positions[v])), v);
        }
    }
    return by_position;
}

/// Calls visit(v, u, face) for each skin vertex v of `head` whose position + shift is the skin
/// vertex u of `given` (matched by skin_by_position), with u in `given`'s face frame.
template <typename Visit>
void for_each_matched_skin(const HeadAsset& head, const HeadAsset& given, glm::dvec3 shift,
                           const std::map<PositionKey, std::uint32_t>& by_position, Visit visit) {
    for (std::uint32_t v = 0; v < head.mesh.vertex_count(); ++v) {
        const auto found =
            by_position.find(position_key(glm::dvec3(head.mesh.positions[v]) + shift));
        if (head.mesh.parts[v] != Part::Skin || found == by_position.end()) {
            continue;
        }
        visit(v, found->second,
              given.frame.to_face(glm::dvec3(given.mesh.positions[found->second])));
    }
}

// The temples and the skin before the ears (face frame |x| > 0.6, -1 < y < 0.6, z < -0.1 ES0)
// move under sad, anger and disgust as on the hand-annotated head: the RMS of the difference of
// the two heads' displacements there, vertex by vertex (matched by position). With iBUG's jaw
// points (level with the mouth) and brow points (their middle, not MPEG-4's upper edge) as
// FDPs, the jaw-side and brow regions reached the temple, which they pulled in and bulged in
// front of the ear: 0.034, 0.032 and 0.068 ES0; with the geometric jaw corners and the
// template's landmark offsets 0.009, 0.007 and 0.018.
void expect_temples_as_on(const HeadAsset& head, const HeadAsset& given, glm::dvec3 shift,
                          const char* what) {
    const auto by_position = skin_by_position(given);
    for (const char* name : {"sad", "anger", "disgust"}) {
        const Fdt fdt = read_fdt_file(test::source_dir() + "/scenes/fdt/" + name + ".json").at(0);
        const auto mine = displacements(head, fdt), theirs = displacements(given, fdt);
        double sum = 0.0;
        std::size_t n = 0;
        for_each_matched_skin(
            head, given, shift, by_position, [&](std::uint32_t v, std::uint32_t u, glm::dvec3 f) {
                if (std::abs(f.x) > 0.6 && f.y > -1.0 && f.y < 0.6 && f.z < -0.1) {
                    const glm::dvec3 d = (mine[v] - theirs[u]) / given.fapu.es0;
                    sum += glm::dot(d, d);
                    ++n;
                }
            });
        ASSERT_GT(n, 500u) << what << ": the temples' vertices were not matched";
        const double rms = std::sqrt(sum / static_cast<double>(n));
        std::printf("%s %s: temples differ by %.4f ES0 RMS over %zu vertices\n", what, name, rms,
                    n);
        EXPECT_LT(rms, 0.025) << what << " " << name
                              << ": the temples move unlike the hand-made head's";
    }
}

// The lips' regions as on the hand-annotated head: the RMS difference of the skin's upper and
// lower lip weights about the mouth (face frame |x| < 0.4, -1.3 < y < -0.95), vertex by vertex
// (matched by position). With inner lip points on the other lip's rim (ICT's 2.2, 2.6 and 2.7 on
// the lower lip), the lower lip beside the midline was half upper lip and stayed shut as the jaw
// dropped: 0.244 RMS, 0.547 at worst; with settle_inner_lips 0.076 and 0.278.
void expect_lip_regions_as_on(const HeadAsset& head, const HeadAsset& given, glm::dvec3 shift,
                              const char* what) {
    const auto by_position = skin_by_position(given);
    // The two lip zones are the regions of the hand-made 2.2 and 2.3.
    const auto main_region = [](const HeadAsset& h, std::uint32_t v) {
        const RegionWeights& r = h.regions.at(v);
        return r.region[static_cast<std::size_t>(
            std::max_element(r.weight.begin(), r.weight.end()) - r.weight.begin())];
    };
    const std::uint8_t upper = main_region(given, given.fdp_vertex.at({2, 2}));
    const std::uint8_t lower = main_region(given, given.fdp_vertex.at({2, 3}));
    ASSERT_NE(upper, lower) << what;
    const auto weight_of = [](const RegionWeights& r, std::uint8_t region) {
        double w = 0.0;
        for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
            w += r.region[k] == region ? static_cast<double>(r.weight[k]) : 0.0;
        }
        return w;
    };
    double worst = 0.0, sum = 0.0;
    std::size_t n = 0;
    for_each_matched_skin(head, given, shift, by_position,
                          [&](std::uint32_t v, std::uint32_t u, glm::dvec3 f) {
                              if (std::abs(f.x) < 0.4 && f.y > -1.3 && f.y < -0.95) {
                                  for (const std::uint8_t region : {upper, lower}) {
                                      const double d = weight_of(head.regions[v], region) -
                                                       weight_of(given.regions[u], region);
                                      worst = std::max(worst, std::abs(d));
                                      sum += d * d;
                                  }
                                  ++n;
                              }
                          });
    ASSERT_GT(n, 200u) << what << ": the lips' vertices were not matched";
    const double rms = std::sqrt(sum / static_cast<double>(2 * n));
    std::printf("%s: lip regions differ by %.3f RMS, at most %.3f, over %zu vertices\n", what, rms,
                worst, n);
    EXPECT_LT(rms, 0.12) << what << ": a lip took the other lip's region";
}

fs::path scratch(const std::string& what) {
    std::random_device rd;
    const fs::path dir =
        fs::temp_directory_path() / ("quadface-import-mesh-" + what + "-" + std::to_string(rd()));
    fs::create_directories(dir);
    return dir;
}

TEST(ImportMesh, IctObjAutoFdpsLandOnTheHandMadeOnes) {
    const HeadAsset* ict = test::ict_head();
    ASSERT_NE(ict, nullptr) << "../shared/heads/ict-facekit-light.tar.xz is missing";
    const fs::path cache = scratch("ict");
    const auto model =
        import::locate_ict_model(test::shared_dir() / "heads" / "ict-facekit-light.tar.xz", cache);
    Annotated a = annotate(model.dir / "generic_neutral_mesh.obj");
    fs::remove_all(cache);
    const auto& parts = a.imported.head.mesh.parts;
    for (const Part p : {Part::EyeLeft, Part::EyeRight, Part::Teeth, Part::TeethLower,
                         Part::MouthSocket, Part::Eyelashes, Part::Hidden}) {
        EXPECT_NE(std::find(parts.begin(), parts.end(), p), parts.end())
            << "no " << part_name(p) << " found by connectivity";
    }
    // Its 32 single teeth are found as ICT-FaceKit's README ranges have them (upper 2208
    // vertices, lower 2204), none taken for a tongue; the tongue, welded to the gums in one
    // piece, is split off by its UV islands as import ict splits it (1190 vertices).
    for (const Part p : {Part::Teeth, Part::TeethLower, Part::Tongue}) {
        EXPECT_EQ(std::count(parts.begin(), parts.end(), p),
                  std::count(ict->mesh.parts.begin(), ict->mesh.parts.end(), p))
            << part_name(p);
    }
    // The tongue FAPs (43-46) reach it as on import ict: its points 6.1 / 6.2 come from the
    // tongue's own shape (fap_fields.cpp), so the head files carry no tongue FDPs.
    const auto tongue_fap_vertices = [](const HeadAsset& head) {
        constexpr std::uint8_t raise_tongue = 46 - 1; // stored 0-based
        std::size_t n = 0;
        for (std::size_t v = 0; v < head.influences.size(); ++v) {
            const auto& f = head.influences[v].fap;
            const bool raised = std::find(f.begin(), f.end(), raise_tongue) != f.end();
            n += head.mesh.parts[v] == Part::Tongue && raised ? 1 : 0;
        }
        return n;
    };
    EXPECT_GT(tongue_fap_vertices(*ict), 100u);
    EXPECT_EQ(tongue_fap_vertices(a.imported.head), tongue_fap_vertices(*ict));
    // ICT's lashes are six cards per eye welded into one piece: the three along the lower lid,
    // opaque without their alpha texture, would paint a band under the eye (import ict hides
    // them). Only the upper cards are drawn, as on the ICT head, and none under a pupil below
    // the lower lid's midpoint.
    const auto drawn_lash_triangles = [](const HeadAsset& head) {
        std::size_t n = 0;
        for (std::size_t t = 0; t + 2 < head.mesh.indices.size(); t += 3) {
            n += head.mesh.parts[head.mesh.indices[t]] == Part::Eyelashes ? 1 : 0;
        }
        return n;
    };
    EXPECT_EQ(drawn_lash_triangles(a.imported.head), drawn_lash_triangles(*ict));
    std::size_t under_lower_lid = 0;
    const HeadAsset& head = a.imported.head;
    for (const auto v : head.mesh.indices) {
        if (parts[v] != Part::Eyelashes) {
            continue;
        }
        const glm::dvec3 p = head.frame.to_face(glm::dvec3(head.mesh.positions[v]));
        const FdpId lid = p.x > 0.0 ? FdpId{3, 3} : FdpId{3, 4};
        const glm::dvec3 l =
            head.frame.to_face(glm::dvec3(head.mesh.positions[head.fdp_vertex.at(lid)]));
        under_lower_lid += std::abs(p.x - l.x) < 0.1 && p.y < l.y ? 1 : 0;
    }
    EXPECT_EQ(under_lower_lid, 0u);
    // ICT is in centimetres with y up and +z front already: only the centring moved it.
    expect_fdps_near(a, *ict, a.imported.centre, "ict obj");
    expect_expressions_as_on(a.imported.head, *ict, "ict obj");
    expect_temples_as_on(a.imported.head, *ict, a.imported.centre, "ict obj");
    expect_lip_regions_as_on(a.imported.head, *ict, a.imported.centre, "ict obj");
}

TEST(ImportMesh, MakeHumanColladaBodyIsCutAndAnnotated) {
    const HeadAsset& mh = test::makehuman_head();
    Annotated a = annotate(import::makehuman_default_source);
    EXPECT_TRUE(a.imported.body_cut);
    EXPECT_DOUBLE_EQ(a.imported.cm_per_unit, 100.0); // a 1.66-unit body: metres
    // The eyeballs are the same mesh in both heads.
    expect_fdps_near(a, mh, eye_mean(mh) - eye_mean(a.imported.head), "makehuman collada");
    expect_expressions_as_on(a.imported.head, mh, "makehuman collada");
}

TEST(ImportMesh, AGltfTheProjectWroteComesBack) {
    const HeadAsset& mh = test::makehuman_head();
    const fs::path dir = scratch("gltf");
    save_head(mh, dir.string());
    Annotated a = annotate(dir / "head.glb");
    fs::remove_all(dir);
    // Its own teeth (add_inner_mouth's, written into the glb) are found as pieces behind the
    // mouth, so it gets no second set.
    const auto& parts = a.imported.head.mesh.parts;
    EXPECT_EQ(std::count(parts.begin(), parts.end(), Part::Teeth),
              std::count(mh.mesh.parts.begin(), mh.mesh.parts.end(), Part::Teeth));
    expect_fdps_near(a, mh, a.imported.centre, "project glb");
}

TEST(ImportMesh, AMeshWithNoFaceNamesTheFileAndTheView) {
    const std::string box = "/usr/share/assimp/models/OBJ/box.obj";
    import::MeshImport imported = import::import_mesh(box, {});
    const auto fdp_template =
        import::read_fdp_template(test::source_dir() + "/scenes/heads/fdp-template.json");
    try {
        import::annotate_mesh(imported, shared_landmark_detector(), fdp_template, {}, box);
        FAIL() << "a box got feature points";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        const std::string what = e.what();
        EXPECT_NE(what.find(box), std::string::npos) << what;
        EXPECT_NE(what.find("front view"), std::string::npos) << what;
    }
}

} // namespace

} // namespace quadface
