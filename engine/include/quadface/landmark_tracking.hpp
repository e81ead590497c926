#pragma once
// Landmarks followed from a neutral photo into an expressive one by local image alignment
// (issue 21, fit --photos). dlib's shape predictor places each photo's 68 points on its own,
// from a cascade that regresses towards its mean face, so an expression's small moves come out
// shrunk (sad's brows at a fifth of their move; docs/photos.md). Matching the image patch
// around each neutral landmark in the expressive photo instead finds where that piece of skin
// went, which is the motion a mesh fit sees at the skin vertex under the landmark.
//
// The matching is Lucas-Kanade image alignment (Lucas & Kanade 1981; Baker & Matthews 2004,
// "Lucas-Kanade 20 Years On", the forwards-additive algorithm): per landmark an affine warp of a
// Gaussian-weighted square patch plus a gain and bias of its brightness (the skin's shading
// changes as it folds), Gauss-Newton, coarse to fine on an image pyramid, started from the
// detected expressive point and the pair's similarity.
#include "quadface/image_io.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <span>

namespace quadface {

struct LandmarkTrackingOptions {
    /// The patch's half-size, a fraction of the neutral photo's eye-centre distance.
    double patch_radius = 0.12;
    /// Pyramid levels (each halves the image); the coarsest sees the patch at 2^(levels-1) its
    /// size, for moves the detected start point misses by more than the patch.
    int levels = 4;
    int iterations = 40;
    /// A track is kept when the aligned patches' weighted correlation reaches this, and it ends
    /// no further than `max_correction` eye distances from the detected point.
    double min_correlation = 0.9;
    double max_correction = 0.15;
};

struct TrackedLandmarks {
    std::array<glm::dvec2, 68> points{}; ///< the tracked point, or the detected one where not kept
    std::array<bool, 68> tracked{};      ///< whether the track was kept
    std::array<double, 68> correlation{};
};

/// Each of `which` (0-based iBUG indices) of the neutral photo's landmarks followed into the
/// expressive photo; the others, and the tracks not kept, keep `expressive` (the detected
/// points). Image coordinates of pixel centres (x + 0.5, y + 0.5), as DetectedFace's.
/// Contract: 68 points in each span; images at least 16 pixels a side.
TrackedLandmarks
track_landmarks(const ImageRGBA8& neutral_image, const ImageRGBA8& expressive_image,
                std::span<const glm::dvec2> neutral, std::span<const glm::dvec2> expressive,
                std::span<const std::size_t> which, const LandmarkTrackingOptions& options = {});

} // namespace quadface
