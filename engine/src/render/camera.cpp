#include "render/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadface::render {

CameraFraming measure_framing(const HeadAsset& head, std::span<const std::uint32_t> drawn) {
    CameraFraming c;
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto v : drawn) {
        lo = glm::min(lo, head.mesh.positions[v]);
        hi = glm::max(hi, head.mesh.positions[v]);
    }
    c.centre = drawn.empty() ? glm::vec3(0.0f) : 0.5f * (lo + hi);
    c.radius = 0.0f;
    for (const auto v : drawn)
        c.radius = std::max(c.radius, glm::length(head.mesh.positions[v] - c.centre));

    // The face's width at the eyes (skin in front of the ears within a band about the pupils),
    // its height from chin to hairline and the depth of the eyes, all from the neutral mesh.
    const FaceFrame& f = head.frame;
    const auto chin = head.fdp_positions.find({2, 1});
    const auto hair = head.fdp_positions.find({11, 1});
    if (chin == head.fdp_positions.end() || hair == head.fdp_positions.end() ||
        head.mesh.parts.size() != head.mesh.vertex_count() || !(f.scale > 0.0))
        return c;
    double lo_x = 0.0, hi_x = 0.0;
    for (std::size_t v = 0; v < head.mesh.vertex_count(); ++v) {
        if (head.mesh.parts[v] != Part::Skin)
            continue;
        const glm::dvec3 p = f.to_face(glm::dvec3(head.mesh.positions[v]));
        if (std::abs(p.y) > 0.15 || p.z < -1.0)
            continue;
        lo_x = std::min(lo_x, p.x);
        hi_x = std::max(hi_x, p.x);
    }
    const double width =
        hi_x - lo_x > 1.0 ? hi_x - lo_x : 2.2; // ES0; a typical face when unmeasured
    const double mid = 0.5 * (f.to_face(chin->second).y + f.to_face(hair->second).y);
    // The orbit centre lies a little behind the pupils: a three-quarter view then keeps the
    // face in the middle of the tile (orbiting the whole head's centre swings it aside).
    constexpr double pivot_depth = 0.3; // ES0
    c.face_orbit = glm::vec3(f.to_model({0.0, mid, -pivot_depth}));
    c.face_width = static_cast<float>(width * f.scale);
    c.face_front = static_cast<float>(pivot_depth * f.scale);
    c.has_face = true;
    return c;
}

CameraMatrices orbit_camera(const CameraFraming& framing, double face_fraction, double yaw_deg,
                            double pitch_deg, float aspect) {
    const float fov_y = glm::radians(28.0f);
    const float fov_x = 2.0f * std::atan(std::tan(fov_y / 2.0f) * aspect);
    const bool by_face = framing.has_face && face_fraction > 0.0;
    const glm::vec3 target = by_face ? framing.face_orbit : framing.centre;
    const float dist = by_face ? framing.face_front + 0.5f * framing.face_width /
                                                          static_cast<float>(face_fraction) /
                                                          std::tan(fov_x / 2.0f)
                               : framing.radius / std::sin(std::min(fov_x, fov_y) / 2.0f) * 1.02f;
    const float yaw = glm::radians(static_cast<float>(yaw_deg));
    const float pitch = glm::radians(static_cast<float>(pitch_deg));
    const glm::vec3 eye =
        target + dist * glm::vec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                                  std::cos(yaw) * std::cos(pitch));
    const glm::vec3 up =
        std::abs(std::cos(pitch)) < 1e-3f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
    CameraMatrices m;
    m.view = glm::lookAt(eye, target, up);
    const float near_z = std::max(dist - 1.6f * framing.radius, 0.01f * dist);
    const float far_z = dist + 1.6f * framing.radius;
    const float fy = 1.0f / std::tan(fov_y / 2.0f);
    m.proj =
        glm::vec4(fy / aspect, -fy, far_z / (near_z - far_z), near_z * far_z / (near_z - far_z));
    return m;
}

glm::vec3 project_to_tile(const CameraMatrices& camera, float width, float height,
                          glm::vec3 point) {
    const glm::vec4 v = camera.view * glm::vec4(point, 1.0f);
    const float clip_w = -v.z;
    return {(camera.proj.x * v.x / clip_w * 0.5f + 0.5f) * width,
            (camera.proj.y * v.y / clip_w * 0.5f + 0.5f) * height, clip_w};
}

} // namespace quadface::render
