#pragma once
// Correspondences from a neutral and an expressive photo's 68 landmarks (issue 21, paper §IV):
// the expressive landmarks are aligned to the neutral ones by a similarity transform on the
// points an expression barely moves (eye corners, nose bridge and tip), so the head may move,
// turn in the image plane and change size between the shots; both then go to the neutral
// photo's face frame (landmarks.hpp ibug_to_face_frame).
//
// The 2D-to-3D assumption: the photos are frontal and taken as orthographic; the FDT lives in
// the face frame's xy-plane, and a head it is applied to keeps each vertex's depth from its own
// neutral surface (the deformer moves x and y only), so no depth is read from the photos.
#include "quadface/fit.hpp"
#include "quadface/head.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace quadface {

/// The smallest reciprocal condition number for fitting a photo's landmarks alone
/// (FitOptions), as the paper does and fit --photos did before dense_photo_correspondences:
/// 68 landmarks leave most regions a handful of points, detected to about a pixel, and the
/// default 1e-3 lets a quadratic amplify that noise (0.86-4.2 of the displacement RMS on the
/// round trip of tests/landmarks/photo_roundtrip_test.cpp, 0.61-1.50 at 0.05).
inline constexpr double photo_min_rcond = 0.05;

/// The landmarks the alignment uses (0-based iBUG): eye corners 36, 39, 42, 45, nose bridge
/// 27-29 and tip 30.
std::span<const std::size_t> stable_landmarks();

/// x ↦ s·R·x + t in 2D: `rotation_scale` is (s cos θ, s sin θ).
struct Similarity2 {
    glm::dvec2 rotation_scale{1.0, 0.0};
    glm::dvec2 translation{0.0};
    glm::dvec2 apply(glm::dvec2 p) const;
};
/// The least-squares similarity taking `from` to `to` (Umeyama, no reflection).
/// Contract: equal sizes, at least 2 distinct points.
Similarity2 fit_similarity(std::span<const glm::dvec2> from, std::span<const glm::dvec2> to);

struct PhotoPairPoints {
    std::vector<Correspondence> points; ///< as ibug_correspondences, labelled with the pair
    /// RMS distance (face units, ES0) of the aligned stable landmarks: the shots' disagreement
    /// on what should not move; large for two people or a turned head.
    double stable_rms = 0.0;
    /// All 68 landmarks of each shot in the neutral photo's face frame (the expressive ones
    /// aligned), for surface_photo_correspondences.
    std::vector<glm::dvec2> neutral;
    std::vector<glm::dvec2> expressive;
};
/// One pair's correspondences. `neutral` and `expressive` are 68 image points each (x right,
/// y down). Throws Error(Input) naming `neutral_source` for a degenerate or mirrored face.
PhotoPairPoints photo_pair_correspondences(std::span<const glm::dvec2> neutral,
                                           std::span<const glm::dvec2> expressive,
                                           std::string_view neutral_source, std::string_view label);

/// Above this landmark_shape_difference (ES0) two neutral photos are taken for two people or
/// two poses (fit --photos warns). Two shots of one neutral face differ by a few hundredths;
/// MakeHuman's and ICT's neutral renders by more (tests/landmarks/auto_fdp_test.cpp).
inline constexpr double different_person_shape = 0.06;

/// How different two faces' shapes are: RMS over the 68 landmarks (ES0 of `a`) after the best
/// similarity from `b` to `a`. Two shots of one person's neutral face give a few hundredths.
double landmark_shape_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b);

/// The photo's few landmarks made dense over the face frame's plane (what fit --photos did in
/// sessions 9-10; surface_photo_correspondences replaced it): a smoothing thin-plate spline of the
/// landmarks' displacement over the face frame's plane (Bookstein 1989; Wahba 1990 for the
/// smoothing term: the spline's bending energy against its residuals, weighted by `smoothing`, in
/// ES0²), evaluated at every face vertex of `head`'s neutral and given that vertex's region weights
/// (correspondences_from_deformation's layout), with the head's hairline (11.x) held still. Every
/// region gets points, neighbours see one smooth field, and each region's quadratic is fitted from
/// hundreds of points instead of four to six, so the default min_rcond suits it. Throws
/// Error(Input) for fewer than 3 points or collinear ones.
std::vector<Correspondence> dense_photo_correspondences(std::span<const Correspondence> sparse,
                                                        const HeadAsset& head, double smoothing);

/// The spline's smoothing for photo landmarks: on the round trip
/// (tests/landmarks/photo_roundtrip_test.cpp) 0.01 and 0.1 gave the same error within 0.04 each
/// (0.1 a little better on 4 of 6); 0 (interpolation) was worse on 5 of 6.
inline constexpr double photo_smoothing = 0.1;

/// A neutral photo's landmarks on a head: the similarity that registers them to the head's face
/// frame, from the stable landmarks that stand for an FDP (the eye corners 3.7, 3.8, 3.11, 3.12
/// and the nose tip 9.3), its residual (ES0), and the skin vertex under each registered landmark
/// (the nearest in the face frame's plane, one nearer the camera winning near ties: the outer lip
/// over the inner). Throws Error(Input) when fewer than 3 of those FDPs exist or there is no skin.
struct LandmarksOnHead {
    Similarity2 registration;
    double registration_rms = 0.0;
    std::array<std::uint32_t, 68> vertex{};
};
LandmarksOnHead landmarks_on_head(std::span<const glm::dvec2> neutral, const HeadAsset& head);

struct SurfaceFieldOptions {
    /// Pin only the landmarks the shape predictor places reliably on a photo: not the jaw line
    /// (0-16, a silhouette in a frontal shot: where the cheek turns away, not a point of the
    /// skin) nor the inner lips (60-67, a contour that vanishes when the lips touch). On the
    /// round trip (tests/landmarks/photo_roundtrip_test.cpp) their detected moves differ from the
    /// skin's under them by more than the skin moves in sad, anger and disgust; with the true
    /// motion under all 68 landmarks, pinning them all is better (false).
    bool reliable_only = true;
};

/// How surface_photo_correspondences took the pairs onto the head.
struct SurfacePhotoReport {
    std::size_t constrained_vertices = 0; ///< skin vertices the landmarks were pinned to
    std::size_t surface_vertices = 0;     ///< welded skin vertices the field was solved on
    double registration_rms = 0.0;        ///< ES0: the similarity's residual, mean over pairs
};

/// The photos' landmark motion spread over the head's skin surface instead of the face frame's
/// plane (what fit --photos uses; dense_photo_correspondences was the first way). Per pair, the
/// neutral landmarks are registered to the head (landmarks_on_head), so photo and head share the
/// face frame and the displacements are in the head's ES0, and each landmark is pinned to the
/// skin vertex under it. The displacement in
/// the plane is then the biharmonic field on the welded skin mesh (min Σ|L d|², L the uniform
/// graph Laplacian) that takes the landmarks' displacements, with the hairline (11.x) held still:
/// upper and lower lip meet only at the mouth corners on the surface, so the field does not leak
/// across the mouth as a plane spline does, nor from the nose onto the cheek. Several pairs pin
/// the same vertices and are averaged by the least squares. Each skin face vertex becomes a
/// correspondence with its region weights. Throws Error(Input) when fewer than 3 landmarks
/// register or the head has no skin.
std::vector<Correspondence> surface_photo_correspondences(std::span<const PhotoPairPoints> pairs,
                                                          const HeadAsset& head,
                                                          const SurfaceFieldOptions& options = {},
                                                          SurfacePhotoReport* report = nullptr);

} // namespace quadface
