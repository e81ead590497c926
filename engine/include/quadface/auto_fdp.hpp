#pragma once
// Feature points from landmarks (issue 21): a head is rendered from the front and from ±30°, the
// 68 iBUG landmarks are detected on the renders (face_landmarks.hpp), each is cast back onto the
// skin through the same camera, and the landmarks that stand for an MPEG-4 point (ibug_landmark()
// in landmarks.hpp) give that FDP its vertex.
#include "quadface/face_landmarks.hpp"
#include "quadface/head.hpp"
#include "quadface/renderer.hpp"

#include <glm/vec3.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadface {

/// Where a ray meets a mesh: the triangle, the distance along the ray and the point.
struct MeshHit {
    std::uint32_t triangle = 0;
    double distance = 0.0;
    glm::dvec3 point{0.0};
};
/// The nearest triangle hit by origin + t·direction, t > 0 (both sides count), among those whose
/// three vertices are all of part `part`, or with nullopt of every drawn part (all but Hidden and
/// Eyelashes); nullopt when none is hit.
std::optional<MeshHit> cast_ray(const HeadMesh& mesh, glm::dvec3 origin, glm::dvec3 direction,
                                std::optional<Part> part = Part::Skin);
/// The model-space ray through pixel position (x, y) of a tile of `width` × `height` (x right,
/// y down, pixel i covers [i, i + 1)) under `camera`: its origin (the eye) and unit direction.
std::pair<glm::dvec3, glm::dvec3> pixel_ray(const TileCamera& camera, int width, int height,
                                            glm::dvec2 pixel);

struct AutoFdpOptions {
    int tile = 640;         ///< square render size in pixels
    double side_yaw = 30.0; ///< degrees of the two side views (jaw points)
    unsigned upsample = 0;  ///< detector upsampling (see LandmarkDetector::detect)
    /// Grey clay by default: a head's painted albedo is painted from its own FDPs (brows, lips),
    /// which would show the detector where the hand-made points are.
    Look look = Look::Grey;
    /// Device, backend and light of the renders; face_fraction is set to 0 (the whole mesh
    /// framed), so that no feature point of the head is needed to place the camera.
    RendererOptions renderer;
};

/// One view: its name ("front", "right", "left"), camera yaw, the render, and the face found.
struct AutoFdpView {
    std::string name;
    double yaw_deg = 0.0;
    ImageRGBA8 image;
    TileCamera camera;
    std::size_t faces = 0; ///< how many faces the detector found (the best one is used)
    DetectedFace face;
};

/// One FDP placed from a landmark.
struct AutoFdpPoint {
    FdpId id;
    std::size_t landmark = 0;   ///< 0-based iBUG index
    std::string view;           ///< which view's detection placed it
    glm::dvec3 hit{0.0};        ///< where the landmark's ray met the first drawn surface
    Part hit_part = Part::Skin; ///< what it met there (an eyeball at an eye corner, teeth...)
    std::uint32_t vertex = 0;   ///< the skin vertex nearest the hit
};

struct AutoFdpResult {
    std::vector<AutoFdpView> views;
    std::vector<AutoFdpPoint> points; ///< in ibug order
    std::map<FdpId, std::uint32_t> fdp_vertex() const;
};

/// The views a head is rendered from: front, right (the camera at the subject's right, yaw
/// −side_yaw), left (+side_yaw).
std::vector<std::pair<std::string, double>> auto_fdp_views(const AutoFdpOptions& options);

/// Where a pixel of a view lies on the head: the first drawn surface its ray meets (or, where
/// the ray slips through a gap the render shows closed, the skin at the front around it), and
/// the skin vertex nearest that point. nullopt when the ray meets nothing.
struct PixelPlacement {
    glm::dvec3 hit{0.0};
    Part hit_part = Part::Skin;
    std::uint32_t vertex = 0;
};
std::optional<PixelPlacement> place_pixel(const HeadMesh& mesh, const AutoFdpView& view, int tile,
                                          glm::dvec2 pixel);

/// The inner lip points each on its own lip: 2.2, 2.6 and 2.7 on skin that faces down (the upper
/// lip's rim), 2.3, 2.8 and 2.9 on skin that faces up; a point on the other lip takes the nearest
/// skin vertex that faces its way, within a tenth of the mouth width (8.3 to 8.4). auto_fdps
/// applies it; a caller that moves these points afterwards applies it again.
void settle_inner_lips(const HeadMesh& mesh, std::map<FdpId, std::uint32_t>& fdp_vertex);

/// Renders `head` (neutral) from every view, detects the landmarks, and places the FDPs
/// they give: every one from the front view, except the jaw-bone corners 2.13 / 2.14, which the
/// mesh's shape places (the widest point of the lower face's outline below the mouth corners,
/// view "geometry"; iBUG's jaw-line points sit level with the mouth). A landmark's
/// ray stops at the first drawn surface, as the render did: the skin vertex nearest that point is
/// the FDP's (at an eye corner the ray meets the eyeball, at a lip corner perhaps the teeth; the
/// skin behind them is not what the detector saw). Throws Error(Input) naming `source` and the
/// view when a view shows no face, or when a landmark's ray meets nothing.
AutoFdpResult auto_fdps(const HeadAsset& head, LandmarkDetector& detector, std::string_view source,
                        const AutoFdpOptions& options = {});

} // namespace quadface
