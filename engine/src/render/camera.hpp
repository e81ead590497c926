#pragma once
// The orbit camera of one head's tile: pure maths (no device), so framing and projection can be
// tested on the CPU. mesh.vert applies `view` and the 4-number perspective `proj`.
#include "quadface/head.hpp"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <span>

namespace quadface::render {

/// What the camera frames, measured once per head asset.
struct CameraFraming {
    glm::vec3 centre{0.0f}; ///< centre of the drawn geometry's bounding box
    float radius = 1.0f;    ///< of the drawn geometry about `centre`
    /// Face framing (RendererOptions::face_fraction): the orbit centre at the face's height, the
    /// face's width at the eyes and how far the pupils lie before the orbit centre.
    bool has_face = false;
    glm::vec3 face_orbit{0.0f};
    float face_width = 0.0f, face_front = 0.0f;
};

/// Bounding sphere of the drawn vertices `drawn` (indices into head.mesh.positions) plus the face
/// measurements when the head has the FDPs (2.1 chin, 11.1 hairline) and skin parts for them.
CameraFraming measure_framing(const HeadAsset& head, std::span<const std::uint32_t> drawn);

struct CameraMatrices {
    glm::mat4 view{1.0f};
    /// x: focal x, y: focal y (negated for Vulkan's y-down framebuffer), z, w: depth A, B
    /// (clip z = A·z_view + B, clip w = −z_view; reversed depth not used: near → 0, far → 1).
    glm::vec4 proj{0.0f};
};

/// The camera of a tile of aspect `aspect` (width / height) orbiting the head by yaw and pitch
/// (degrees; positive yaw towards the face's left, +x). face_fraction > 0 frames the face so
/// that its width spans that fraction of the tile; 0 fits the whole head.
CameraMatrices orbit_camera(const CameraFraming& framing, double face_fraction, double yaw_deg,
                            double pitch_deg, float aspect);

/// Pixel position (x right, y down, within a tile of width × height) and view depth of a
/// model-space point under `camera`.
glm::vec3 project_to_tile(const CameraMatrices& camera, float width, float height, glm::vec3 point);

} // namespace quadface::render
