// Per-region weighted least squares (paper §IV step 2). See fit.hpp for the contract.
//
// Why centre and scale: the monomials x², xy, y², x, y, 1 of points far from the origin, or spread
// over a small area, are nearly dependent columns; in u = (x − c)/s coordinates with unit RMS
// spread the design matrix is as well conditioned as the point layout allows, so its reciprocal
// condition number measures the layout, not the placement. The fit is of the displacement
// (expressive − neutral), so points that do not move give exactly the identity.
//
// Why SVD and not normal equations: AᵀA squares the condition number; JacobiSVD of the 6-column
// design is cheap at these sizes and gives sigma_min / sigma_max directly.
#include "quadface/fit.hpp"

#include "quadface/error.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

namespace quadface {

namespace {

struct Sample {
    glm::dvec2 p;
    glm::dvec2 q;
    double w;
};

std::string format_g(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
}

struct Frame {
    glm::dvec2 centre{0.0};
    double scale = 1.0;
};

/// The design row of one point for the quadratic (6 columns) or affine (3 columns) model.
void design_row(Eigen::MatrixXd& a, Eigen::Index row, glm::dvec2 uv, double sqrt_w,
                bool quadratic) {
    const double u = uv.x, v = uv.y;
    if (quadratic) {
        a.row(row) << u * u, u * v, v * v, u, v, 1.0;
    } else {
        a.row(row) << u, v, 1.0;
    }
    a.row(row) *= sqrt_w;
}

struct Solution {
    bool ok = false;
    double rcond = 0.0;
    Eigen::VectorXd x, y; ///< coefficients of the displacement in (u, v)
};

Solution solve(const std::vector<Sample>& samples, const Frame& frame, bool quadratic,
               double min_rcond) {
    const auto n = static_cast<Eigen::Index>(samples.size());
    const Eigen::Index cols = quadratic ? 6 : 3;
    Eigen::MatrixXd a(n, cols);
    Eigen::MatrixXd rhs(n, 2);
    for (Eigen::Index i = 0; i < n; ++i) {
        const Sample& s = samples[static_cast<std::size_t>(i)];
        const double sqrt_w = std::sqrt(s.w);
        design_row(a, i, (s.p - frame.centre) / frame.scale, sqrt_w, quadratic);
        rhs(i, 0) = sqrt_w * (s.q.x - s.p.x);
        rhs(i, 1) = sqrt_w * (s.q.y - s.p.y);
    }
    Solution result;
    if (n < cols) {
        return result;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& sigma = svd.singularValues();
    result.rcond = sigma(0) > 0.0 ? sigma(cols - 1) / sigma(0) : 0.0;
    if (!(result.rcond >= min_rcond)) {
        return result;
    }
    const Eigen::MatrixXd solution = svd.solve(rhs);
    result.x = solution.col(0);
    result.y = solution.col(1);
    result.ok = true;
    return result;
}

/// Rewrites α1 u² + α2 uv + α3 v² + α4 u + α5 v + α6, u = (x − cx)/s, v = (y − cy)/s, in x and y.
std::array<double, 6> to_face_coefficients(const Eigen::VectorXd& alpha, const Frame& frame,
                                           bool quadratic) {
    const double cx = frame.centre.x, cy = frame.centre.y, s = frame.scale, s2 = s * s;
    const double a1 = quadratic ? alpha(0) : 0.0, a2 = quadratic ? alpha(1) : 0.0,
                 a3 = quadratic ? alpha(2) : 0.0;
    const Eigen::Index o = quadratic ? 3 : 0;
    const double a4 = alpha(o), a5 = alpha(o + 1), a6 = alpha(o + 2);
    return {a1 / s2,
            a2 / s2,
            a3 / s2,
            (-2.0 * cx * a1 - cy * a2) / s2 + a4 / s,
            (-cx * a2 - 2.0 * cy * a3) / s2 + a5 / s,
            (cx * cx * a1 + cx * cy * a2 + cy * cy * a3) / s2 - (cx * a4 + cy * a5) / s + a6};
}

QuadraticMap fit_region(const std::vector<Sample>& samples, double min_rcond,
                        RegionFitReport& report) {
    QuadraticMap map = QuadraticMap::identity();
    report.points = samples.size();
    if (samples.empty()) {
        report.model = FitModel::Identity;
        report.note = "no points: identity";
        return map;
    }
    double w_sum = 0.0;
    glm::dvec2 centre{0.0};
    for (const Sample& s : samples) {
        w_sum += s.w;
        centre += s.w * s.p;
    }
    centre /= w_sum;
    double spread = 0.0;
    for (const Sample& s : samples) {
        const glm::dvec2 d = s.p - centre;
        spread += s.w * (d.x * d.x + d.y * d.y);
    }
    report.weight_sum = w_sum;
    Frame frame{centre, std::sqrt(spread / w_sum)};

    std::string note;
    bool fitted = false;
    // Points closer together than this (face units = pupil distances) carry no shape.
    constexpr double min_spread = 1e-9;
    if (frame.scale > min_spread) {
        for (const bool quadratic : {true, false}) {
            const std::size_t needed = quadratic ? 6 : 3;
            const char* model = quadratic ? "quadratic" : "affine";
            if (samples.size() < needed) {
                note += std::string(note.empty() ? "" : "; ") + std::to_string(samples.size()) +
                        " point(s): " + model + " needs " + std::to_string(needed);
                continue;
            }
            const Solution solution = solve(samples, frame, quadratic, min_rcond);
            if (!solution.ok) {
                note += std::string(note.empty() ? "" : "; ") + model + " ill-conditioned (rcond " +
                        format_g(solution.rcond) + " < " + format_g(min_rcond) + ": points " +
                        (quadratic ? "near one conic" : "(nearly) collinear") + ")";
                continue;
            }
            const auto ax = to_face_coefficients(solution.x, frame, quadratic);
            const auto ay = to_face_coefficients(solution.y, frame, quadratic);
            for (std::size_t c = 0; c < 6; ++c) {
                map.a[c] += ax[c];
                map.b[c] += ay[c];
            }
            report.model = quadratic ? FitModel::Quadratic : FitModel::Affine;
            report.rcond = solution.rcond;
            fitted = true;
            break;
        }
    } else {
        note = samples.size() == 1 ? "1 point(s): affine needs 3" : "all points coincide";
    }
    if (!fitted) {
        glm::dvec2 t{0.0};
        for (const Sample& s : samples) {
            t += s.w * (s.q - s.p);
        }
        t /= w_sum;
        map.a[5] = t.x;
        map.b[5] = t.y;
        report.model = FitModel::Translation;
        note += "; translation only";
    }
    report.note = note;

    double sq = 0.0, disp = 0.0, max_r = 0.0;
    for (const Sample& s : samples) {
        const glm::dvec2 r = map.apply(s.p) - s.q;
        const double r2 = r.x * r.x + r.y * r.y;
        sq += s.w * r2;
        const glm::dvec2 d = s.q - s.p;
        disp += s.w * (d.x * d.x + d.y * d.y);
        max_r = std::max(max_r, std::sqrt(r2));
    }
    report.residual_rms = std::sqrt(sq / w_sum);
    report.displacement_rms = std::sqrt(disp / w_sum);
    report.residual_max = max_r;
    return map;
}

void check_point(const Correspondence& c, std::size_t index) {
    const std::string name = c.label.empty() ? "point " + std::to_string(index) : c.label;
    const auto finite2 = [](glm::dvec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); };
    if (!finite2(c.neutral) || !finite2(c.expressive)) {
        throw_input(name + ": coordinate is not a finite number");
    }
    if (!std::isfinite(c.weight) || c.weight < 0.0) {
        throw_input(name + ": weight " + format_g(c.weight) + " must be a finite number >= 0");
    }
    for (std::size_t r = 0; r < region_count; ++r) {
        const double w = c.region_weights[r];
        if (!std::isfinite(w) || w < 0.0) {
            throw_input(name + ": region weight of " + std::string(region_name(region_at(r))) +
                        " must be a finite number >= 0");
        }
    }
}

} // namespace

Correspondence Correspondence::in_region(Region region, glm::dvec2 neutral, glm::dvec2 expressive,
                                         double weight, std::string label) {
    Correspondence c;
    c.region_weights[region_index(region)] = 1.0;
    c.neutral = neutral;
    c.expressive = expressive;
    c.weight = weight;
    c.label = std::move(label);
    return c;
}

std::string_view fit_model_name(FitModel model) {
    switch (model) {
    case FitModel::Quadratic:
        return "quadratic";
    case FitModel::Affine:
        return "affine";
    case FitModel::Translation:
        return "translation";
    case FitModel::Identity:
        return "identity";
    }
    return "identity";
}

FitResult fit_fdt(std::span<const Correspondence> points, const FitOptions& options) {
    if (!std::isfinite(options.min_rcond) || options.min_rcond <= 0.0 || options.min_rcond >= 1.0) {
        throw_usage("fit: min_rcond " + format_g(options.min_rcond) + " must be in (0, 1)");
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        check_point(points[i], i);
    }
    FitResult result;
    result.fdt.expression = options.expression;
    std::array<std::size_t, 4> model_counts{};
    for (std::size_t r = 0; r < region_count; ++r) {
        std::vector<Sample> samples;
        for (const Correspondence& c : points) {
            const double w = c.weight * c.region_weights[r];
            if (w > 0.0) {
                samples.push_back({c.neutral, c.expressive, w});
            }
        }
        RegionFitReport& report = result.regions[r];
        report.region = region_at(r);
        result.fdt.regions[r] = fit_region(samples, options.min_rcond, report);
        ++model_counts[static_cast<std::size_t>(report.model)];

        std::string line = std::string(fit_model_name(report.model)) + ", " +
                           std::to_string(report.points) + " points";
        if (report.points > 0) {
            line += ", residual rms " + format_g(report.residual_rms) + " max " +
                    format_g(report.residual_max) + " (displacement rms " +
                    format_g(report.displacement_rms) + ")";
        }
        if (report.rcond > 0.0) {
            line += ", rcond " + format_g(report.rcond);
        }
        if (!report.note.empty()) {
            line += "; " + report.note;
        }
        result.fdt.provenance["fit." + std::string(region_name(report.region))] = line;
    }
    auto& prov = result.fdt.provenance;
    prov["method"] = "weighted least squares per region (Eigen JacobiSVD of the centred, scaled "
                     "design matrix; min rcond " +
                     format_g(options.min_rcond) + "; fallback affine -> translation -> identity)";
    prov["source"] = options.source;
    prov["points"] = std::to_string(points.size());
    prov["models"] = std::to_string(model_counts[0]) + " quadratic, " +
                     std::to_string(model_counts[1]) + " affine, " +
                     std::to_string(model_counts[2]) + " translation, " +
                     std::to_string(model_counts[3]) + " identity";
    return result;
}

} // namespace quadface
