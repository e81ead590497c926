// Issue 21: the FDPs the 68 detected landmarks give, on the two heads whose FDPs were placed by
// hand (scenes/heads/*/fdp.json). One process for every test here: the shape predictor (~100 MB)
// loads once.
#include "unit/head_fixture.hpp"

#include "quadface/auto_fdp.hpp"
#include "quadface/error.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/landmarks.hpp"
#include "quadface/photo_fit.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

namespace quadface {

LandmarkDetector& shared_landmark_detector() {
    static LandmarkDetector shared;
    return shared;
}

namespace {

LandmarkDetector& detector() {
    return shared_landmark_detector();
}

// The bar: every FDP within 0.1 ES0 of the hand-made one. Not all meet it (docs/photos.md
// lists each point's error on both heads): where the iBUG mark-up and MPEG-4 define the point
// differently (the "~" rows of ibug_landmark(): nostril bottoms against the nostrils' outer
// borders; the jaw-bone corners 2.13 / 2.14 come from the mesh's shape instead of the jaw line
// 3 / 13, level with the mouth, and miss by 0.31 on both heads, whose own corners lie 0.7 ES0
// apart in depth) or
// where the hand-made vertex and the detector disagree on the same feature (chin bottom, brow
// ends, outer lower lip, inner eye corner), the bound is the miss measured on the grey renders
// (the worse of the two heads) with a margin, so the test still fails when placement worsens.
// ICT's upper brow points 4.3 / 4.4 moved from 0.075 to 0.12 when import ict stopped drawing
// the lower lash cards (main 166689e): the detector sees the eyes, and so the brows, a little
// differently.
double known_miss(FdpId id) {
    static const std::map<FdpId, double> bounds{
        {{2, 13}, 0.35}, {{2, 14}, 0.35}, {{2, 1}, 0.2},  {{4, 4}, 0.15}, {{4, 3}, 0.15},
        {{4, 6}, 0.28},  {{4, 5}, 0.25},  {{4, 1}, 0.17}, {{4, 2}, 0.17}, {{9, 1}, 0.2},
        {{9, 2}, 0.2},   {{3, 8}, 0.15},  {{8, 7}, 0.18}, {{8, 8}, 0.18}, {{8, 2}, 0.15},
    };
    const auto found = bounds.find(id);
    return found == bounds.end() ? 0.0 : found->second;
}

// Every FDP a landmark stands for (ibug_landmark()) within `limit` ES0 of the hand-made one, or
// within its known miss.
// Each head's views, rendered and detected once for every test of this file.
const AutoFdpResult& auto_result(const HeadAsset& head) {
    static std::map<std::string, AutoFdpResult> results;
    auto found = results.find(head.name);
    if (found == results.end()) {
        found = results.emplace(head.name, auto_fdps(head, detector(), head.name)).first;
    }
    return found->second;
}

void expect_auto_fdps_near(const HeadAsset& head, double limit) {
    const AutoFdpResult& result = auto_result(head);
    ASSERT_EQ(result.views.size(), 3u);
    for (const auto& view : result.views) {
        EXPECT_EQ(view.faces, 1u) << head.name << ": " << view.name << " view";
    }
    std::size_t expected = 0;
    for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
        expected += ibug_landmark(i).fdp ? 1 : 0;
    }
    ASSERT_EQ(result.points.size(), expected);
    const double es0 = head.fapu.es0;
    for (const auto& p : result.points) {
        const glm::dvec3 given(head.mesh.positions.at(head.fdp_vertex.at(p.id)));
        const glm::dvec3 found(head.mesh.positions.at(p.vertex));
        const double error = glm::length(found - given) / es0;
        std::printf("%s %s landmark %zu (%s view): %.3f ES0\n", head.name.c_str(),
                    p.id.to_string().c_str(), p.landmark, p.view.c_str(), error);
        EXPECT_LE(error, std::max(limit, known_miss(p.id)))
            << head.name << " FDP " << p.id.to_string() << " from landmark " << p.landmark << " ("
            << p.view << " view)";
        EXPECT_EQ(head.mesh.parts.at(p.vertex), Part::Skin);
    }
}

TEST(AutoFdp, MakeHumanLandmarksLandOnTheHandMadeFdps) {
    expect_auto_fdps_near(test::makehuman_head(), 0.1);
}

TEST(AutoFdp, IctLandmarksLandOnTheHandMadeFdps) {
    const HeadAsset* ict = test::ict_head();
    ASSERT_NE(ict, nullptr) << "../shared/heads/ict-facekit-light.tar.xz is missing";
    expect_auto_fdps_near(*ict, 0.1);
}

TEST(AutoFdp, NeutralShapesTellTheTwoHeadsApart) {
    // fit --photos warns when two neutral photos differ in shape: MakeHuman's and ICT's front
    // views are two people; one face moved, turned in the image plane and scaled is one.
    const HeadAsset* ict = test::ict_head();
    ASSERT_NE(ict, nullptr);
    const auto& mh = auto_result(test::makehuman_head()).views.front().face.points;
    const auto& other = auto_result(*ict).views.front().face.points;
    std::vector<glm::dvec2> moved;
    for (const auto& p : mh) {
        moved.push_back({0.9 * p.x - 0.2 * p.y + 31.0, 0.2 * p.x + 0.9 * p.y - 12.0});
    }
    const double same = landmark_shape_difference(mh, moved);
    const double two = landmark_shape_difference(mh, other);
    std::printf("neutral shape difference: same face %.4f, MakeHuman vs ICT %.4f ES0\n", same, two);
    EXPECT_LT(same, 1e-9);
    EXPECT_GT(two, different_person_shape);
}

TEST(AutoFdp, RaysThroughProjectedVerticesComeBackToThem) {
    // pixel_ray inverts the renderer's projection: a ray through where a vertex projects passes
    // through the vertex.
    const HeadAsset& head = test::makehuman_head();
    const glm::dvec3 vertex(head.mesh.positions.at(head.fdp_vertex.at({9, 3})));
    TileCamera camera;
    // In front of the nose tip and a little above, looking past it.
    const glm::vec3 tip(vertex);
    const float es0 = static_cast<float>(head.fapu.es0);
    camera.view = glm::lookAt(tip + es0 * glm::vec3(0.3f, 1.0f, 8.0f),
                              tip + es0 * glm::vec3(0.1f, 0.2f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    camera.fx = 3.0f;
    camera.fy = -3.0f;
    const glm::dvec4 v = glm::dmat4(camera.view) * glm::dvec4(vertex, 1.0);
    const glm::dvec2 pixel{(camera.fx * v.x / -v.z * 0.5 + 0.5) * 640.0,
                           (camera.fy * v.y / -v.z * 0.5 + 0.5) * 480.0};
    const auto [origin, direction] = pixel_ray(camera, 640, 480, pixel);
    const glm::dvec3 to = vertex - origin;
    const double off_ray = glm::length(to - glm::dot(to, direction) * direction);
    EXPECT_LT(off_ray, 1e-4 * glm::length(to));
    const auto hit = cast_ray(head.mesh, origin, direction, Part::Skin);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT(glm::length(hit->point - vertex), 0.02 * head.fapu.es0);
}

TEST(AutoFdp, MissingModelIsARuntimeErrorNamingIt) {
    try {
        LandmarkDetector missing("/nonexistent/shape_predictor.dat");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Runtime);
        EXPECT_NE(std::string(e.what()).find("/nonexistent/shape_predictor.dat"),
                  std::string::npos);
        EXPECT_NE(std::string(e.what()).find("libdlib-data"), std::string::npos);
    }
}

} // namespace
} // namespace quadface
