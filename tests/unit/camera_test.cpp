// The tile camera (engine/src/render/camera.hpp) without a device: framing of the whole head and
// of the face, orbit direction, projection to tile pixels, the pitch = ±90° up vector.
#include "render/camera.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>

namespace {

using namespace quadface;
using namespace quadface::render;

// A box of 8 corners about (1, 2, 3) with half-size 0.5, drawn as its corner list.
HeadAsset box_head() {
    HeadAsset h;
    for (int i = 0; i < 8; ++i)
        h.mesh.positions.push_back(glm::vec3(1.0f + ((i & 1) ? 0.5f : -0.5f),
                                             2.0f + ((i & 2) ? 0.5f : -0.5f),
                                             3.0f + ((i & 4) ? 0.5f : -0.5f)));
    return h;
}

std::vector<std::uint32_t> all_vertices(const HeadAsset& h) {
    std::vector<std::uint32_t> v(h.mesh.vertex_count());
    for (std::uint32_t i = 0; i < v.size(); ++i)
        v[i] = i;
    return v;
}

TEST(Camera, FramingIsTheBoundingSphereOfTheDrawnVertices) {
    const HeadAsset h = box_head();
    const auto drawn = all_vertices(h);
    const CameraFraming f = measure_framing(h, drawn);
    EXPECT_NEAR(f.centre.x, 1.0f, 1e-6f);
    EXPECT_NEAR(f.centre.y, 2.0f, 1e-6f);
    EXPECT_NEAR(f.centre.z, 3.0f, 1e-6f);
    EXPECT_NEAR(f.radius, std::sqrt(0.75f), 1e-6f);
    EXPECT_FALSE(f.has_face); // no FDPs
    // Only the drawn vertices count: two corners give a smaller sphere about their midpoint.
    const std::vector<std::uint32_t> two{0, 7};
    const CameraFraming g = measure_framing(h, two);
    EXPECT_NEAR(g.radius, std::sqrt(0.75f), 1e-6f);
    const std::vector<std::uint32_t> edge{0, 1};
    EXPECT_NEAR(measure_framing(h, edge).radius, 0.5f, 1e-6f);
}

TEST(Camera, WholeHeadFitsTheTileAndCentreLandsInTheMiddle) {
    const HeadAsset h = box_head();
    const auto drawn = all_vertices(h);
    const CameraFraming f = measure_framing(h, drawn);
    for (const float aspect : {1.0f, 2.0f, 0.5f}) {
        const float w = 256.0f * aspect, ht = 256.0f;
        for (const double yaw : {0.0, 35.0, -90.0, 180.0}) {
            const CameraMatrices cam = orbit_camera(f, 0.0, yaw, 10.0, aspect);
            const glm::vec3 c = project_to_tile(cam, w, ht, f.centre);
            EXPECT_NEAR(c.x, w / 2, 1e-2f) << yaw;
            EXPECT_NEAR(c.y, ht / 2, 1e-2f) << yaw;
            EXPECT_GT(c.z, 0.0f);
            for (const auto& p : h.mesh.positions) {
                const glm::vec3 q = project_to_tile(cam, w, ht, p);
                EXPECT_GT(q.x, 0.0f);
                EXPECT_LT(q.x, w);
                EXPECT_GT(q.y, 0.0f);
                EXPECT_LT(q.y, ht);
                // Inside the depth range: clip z / w in (0, 1).
                const glm::vec4 v = cam.view * glm::vec4(p, 1.0f);
                const float ndc_z = (cam.proj.z * v.z + cam.proj.w) / -v.z;
                EXPECT_GT(ndc_z, 0.0f);
                EXPECT_LT(ndc_z, 1.0f);
            }
        }
    }
}

TEST(Camera, YawMovesTheCameraTowardsTheFacesLeftAndUpIsUp) {
    const HeadAsset h = box_head();
    const auto drawn = all_vertices(h);
    const CameraFraming f = measure_framing(h, drawn);
    // Front view: +y is up on screen (smaller pixel y), +x (the face's left) is on the right of
    // the image as seen by the viewer facing the face.
    const CameraMatrices front = orbit_camera(f, 0.0, 0.0, 0.0, 1.0f);
    const glm::vec3 up = project_to_tile(front, 100, 100, f.centre + glm::vec3(0, 0.3f, 0));
    const glm::vec3 left = project_to_tile(front, 100, 100, f.centre + glm::vec3(0.3f, 0, 0));
    EXPECT_LT(up.y, 50.0f);
    EXPECT_GT(left.x, 50.0f);
    // Yaw 90: the camera sits on +x, so the +x side is nearer than the centre.
    const CameraMatrices side = orbit_camera(f, 0.0, 90.0, 0.0, 1.0f);
    const glm::vec3 near_side = project_to_tile(side, 100, 100, f.centre + glm::vec3(0.3f, 0, 0));
    const glm::vec3 centre = project_to_tile(side, 100, 100, f.centre);
    EXPECT_NEAR(near_side.x, 50.0f, 1e-3f);
    EXPECT_LT(near_side.z, centre.z - 0.29f);
}

TEST(Camera, FaceFramingSpansTheFractionOfTheTile) {
    CameraFraming f;
    f.centre = glm::vec3(0.0f);
    f.radius = 1.5f;
    f.has_face = true;
    f.face_orbit = glm::vec3(0.0f, 0.1f, 0.0f);
    f.face_width = 1.2f;
    f.face_front = 0.2f;
    for (const double fraction : {0.4, 0.6, 1.0}) {
        const CameraMatrices cam = orbit_camera(f, fraction, 0.0, 0.0, 1.0f);
        const glm::vec3 a =
            project_to_tile(cam, 200, 200, f.face_orbit + glm::vec3(-0.6f, 0.0f, f.face_front));
        const glm::vec3 b =
            project_to_tile(cam, 200, 200, f.face_orbit + glm::vec3(0.6f, 0.0f, f.face_front));
        EXPECT_NEAR((b.x - a.x) / 200.0f, fraction, 1e-4) << fraction;
    }
    // Fraction 0 (turntables) ignores the face and fits the whole sphere instead.
    const CameraMatrices whole = orbit_camera(f, 0.0, 0.0, 0.0, 1.0f);
    const glm::vec3 c = project_to_tile(whole, 200, 200, f.centre);
    EXPECT_NEAR(c.x, 100.0f, 1e-3f);
    EXPECT_NEAR(c.y, 100.0f, 1e-3f);
}

TEST(Camera, StraightDownStaysFinite) {
    const HeadAsset h = box_head();
    const auto drawn = all_vertices(h);
    const CameraFraming f = measure_framing(h, drawn);
    for (const double pitch : {90.0, -90.0}) {
        const CameraMatrices cam = orbit_camera(f, 0.0, 0.0, pitch, 1.0f);
        const glm::vec3 c = project_to_tile(cam, 64, 64, f.centre);
        EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
        EXPECT_NEAR(c.x, 32.0f, 1e-2f);
        EXPECT_NEAR(c.y, 32.0f, 1e-2f);
    }
}

} // namespace
