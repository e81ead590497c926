#pragma once
// Mesh quality of FAP frames on a head, without rendering (`quadface check --fap`, issue 14): the
// CPU reference deformer plays each frame and the deformed mesh is compared with the neutral one.
// No Vulkan types here.
#include "quadface/head.hpp"
#include "quadface/mpeg4.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace quadface {

/// The limits a frame is held to (issue 14, Deliver 7).
struct FapQualityLimits {
    double stretch_min = 0.3;   ///< shortest allowed face edge, × its neutral length
    double stretch_max = 2.5;   ///< longest allowed
    double lid_closed = 0.05;   ///< IRISD0: the widest lid gap allowed at the closing value
    double lip_overlap = 0.02;  ///< MNS0: how far the upper lip may sink below the lower one
};

struct FapFrameQuality {
    std::size_t flipped_face = 0; ///< face triangles whose normal turned more than 90° from neutral
    std::size_t flipped_lips = 0; ///< of those, triangles on the lips
    /// Where they are: the feature point nearest each flipped triangle (neutral mesh) with how
    /// many flipped there, most first, so an animator sees which part of the face breaks.
    std::vector<std::pair<FdpId, std::size_t>> flipped_near;
    double stretch_max = 1.0;     ///< longest face edge / its neutral length
    double stretch_min = 1.0;
    /// Worst (lowest) upper-minus-lower height of the inner lip pairs 2.2/2.3, 2.6/2.8, 2.7/2.9
    /// in MNS0, over the pairs whose FAPs do not cross them; +inf when every pair crosses.
    double lip_order = 0.0;
    bool lips_in_order = true;
    /// Per eye ([0] left, [1] right): the widest upper-minus-lower lid gap along the margin in
    /// IRISD0 (face-frame y), and whether the frame's FAPs close that eye (19+21 or 20+22 ≥ 1024).
    std::array<double, 2> lid_gap{0.0, 0.0};
    std::array<bool, 2> lid_closing{false, false};
    std::vector<std::string> defects; ///< one line per broken limit; empty = a good frame
};

/// Plays FAP frames on one head (CPU reference deformer, neutral FDT) and measures them.
class FapQualityProbe {
public:
    /// Throws Error(Input) naming the head when it lacks derived data or feature points.
    explicit FapQualityProbe(const HeadAsset& head, FapQualityLimits limits = {});
    ~FapQualityProbe();
    FapQualityProbe(const FapQualityProbe&) = delete;
    FapQualityProbe& operator=(const FapQualityProbe&) = delete;

    /// Deformed positions (xyzw per vertex) of one frame. Throws Error(Usage) for non-finite
    /// values, as the renderer does.
    std::vector<float> deform(const FapFrame& faps) const;
    FapFrameQuality measure(const FapFrame& faps) const;
    FapFrameQuality measure(const FapFrame& faps, std::span<const float> deformed) const;

    /// The brow-line rule (issue 14, Deliver 1): along each brow line, between adjacent brow FDPs,
    /// the skin's vertical displacement stays within that of the two FDPs (plus `slack` of the
    /// larger one). Returns the worst excess in ES0 (≤ 0 when the rule holds).
    double brow_line_excess(std::span<const float> deformed, double slack = 0.05) const;

    const FapQualityLimits& limits() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace quadface
