#pragma once
// Fitting an FDT from point correspondences (paper §IV step 2, DESIGN.md "Fitting"): per region, a
// weighted least-squares quadratic map from neutral to expressive positions in the face frame.
// Each region's points are centred and scaled before the fit and the coefficients are transformed
// back; the decomposition's condition number decides whether the quadratic is trusted, or the fit
// falls back to the affine part, to a translation, or to the identity. Every region reports which
// model it got, why, its point count and its residual.
#include "quadface/fdt.hpp"

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// One neutral -> expressive correspondence in the face frame.
struct Correspondence {
    /// Membership of the point in each region (soft weights >= 0; most points have one 1).
    std::array<double, region_count> region_weights{};
    glm::dvec2 neutral{0.0};
    glm::dvec2 expressive{0.0};
    double weight = 1.0; ///< confidence of the point (>= 0; 0 ignores it)
    std::string label;   ///< for messages: "4.1", "landmark 17", "points[3]"

    static Correspondence in_region(Region region, glm::dvec2 neutral, glm::dvec2 expressive,
                                    double weight = 1.0, std::string label = {});
};

enum class FitModel : unsigned char {
    Quadratic,   ///< all 12 coefficients
    Affine,      ///< a4..a6, b4..b6; the quadratic terms are 0
    Translation, ///< a6, b6 only (the linear part stays the identity)
    Identity,    ///< no usable points
};
std::string_view fit_model_name(FitModel model);

struct FitOptions {
    /// Smallest accepted reciprocal condition number (sigma_min / sigma_max of the centred, scaled,
    /// weighted design matrix) for a model to be used. Below it the next simpler model is tried.
    double min_rcond = 1e-3;
    std::string expression = "expression"; ///< the FDT's expression name
    std::string source;                    ///< provenance: where the correspondences came from
};

struct RegionFitReport {
    Region region{};
    FitModel model = FitModel::Identity;
    std::size_t points = 0;        ///< points with a positive weight in this region
    double weight_sum = 0.0;       ///< Σ weight × region weight
    double residual_rms = 0.0;     ///< weighted RMS of |map(neutral) − expressive|, face units
    double residual_max = 0.0;     ///< largest |map(neutral) − expressive| over the points
    double displacement_rms = 0.0; ///< weighted RMS of |expressive − neutral| (what was to fit)
    double rcond = 0.0;            ///< of the model that was used (0 for translation / identity)
    std::string note;              ///< why a simpler model was used ("" for a full quadratic)
};

struct FitResult {
    Fdt fdt; ///< with provenance: method, source, per-region model and residuals
    std::array<RegionFitReport, region_count> regions{};
};

/// Fits every region. Throws Error(Input) naming the point's label for non-finite coordinates or
/// negative / non-finite weights.
FitResult fit_fdt(std::span<const Correspondence> points, const FitOptions& options = {});

} // namespace quadface
