#include "quadface/photo_fit.hpp"

#include "quadface/error.hpp"
#include "quadface/fdt_recipes.hpp"
#include "quadface/landmarks.hpp"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <string>

namespace quadface {

namespace {

constexpr std::array<std::size_t, 8> stable_indices{36, 39, 42, 45, 27, 28, 29, 30};

double rms_distance(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::dvec2 d = a[i] - b[i];
        sum += d.x * d.x + d.y * d.y;
    }
    return a.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.size()));
}

} // namespace

std::span<const std::size_t> stable_landmarks() {
    return stable_indices;
}

glm::dvec2 Similarity2::apply(glm::dvec2 p) const {
    return {rotation_scale.x * p.x - rotation_scale.y * p.y + translation.x,
            rotation_scale.y * p.x + rotation_scale.x * p.y + translation.y};
}

Similarity2 fit_similarity(std::span<const glm::dvec2> from, std::span<const glm::dvec2> to) {
    // As complex numbers: to ≈ z·from + t with z = s·e^{iθ}; the centred least-squares z is
    // Σ conj(f)·g / Σ |f|².
    glm::dvec2 mf{0.0}, mt{0.0};
    for (std::size_t i = 0; i < from.size(); ++i) {
        mf += from[i];
        mt += to[i];
    }
    const auto n = static_cast<double>(from.size());
    mf /= n;
    mt /= n;
    double re = 0.0, im = 0.0, norm = 0.0;
    for (std::size_t i = 0; i < from.size(); ++i) {
        const glm::dvec2 f = from[i] - mf, g = to[i] - mt;
        re += f.x * g.x + f.y * g.y;
        im += f.x * g.y - f.y * g.x;
        norm += f.x * f.x + f.y * f.y;
    }
    Similarity2 s;
    if (norm > 0.0) {
        s.rotation_scale = {re / norm, im / norm};
    }
    s.translation = mt - glm::dvec2{s.rotation_scale.x * mf.x - s.rotation_scale.y * mf.y,
                                    s.rotation_scale.y * mf.x + s.rotation_scale.x * mf.y};
    return s;
}

PhotoPairPoints photo_pair_correspondences(std::span<const glm::dvec2> neutral,
                                           std::span<const glm::dvec2> expressive,
                                           std::string_view neutral_source,
                                           std::string_view label) {
    const std::vector<glm::dvec2> face_neutral = ibug_to_face_frame(neutral, neutral_source);
    if (expressive.size() != ibug_landmark_count) {
        throw_input(std::string(label) + ": expected 68 expressive landmarks");
    }
    // y flipped first, so that the similarity to the (y-up) face frame has no reflection.
    std::vector<glm::dvec2> up(expressive.begin(), expressive.end());
    for (auto& p : up) {
        p.y = -p.y;
    }
    std::vector<glm::dvec2> from, to;
    for (const std::size_t i : stable_indices) {
        from.push_back(up[i]);
        to.push_back(face_neutral[i]);
    }
    const Similarity2 align = fit_similarity(from, to);
    std::vector<glm::dvec2> face_expressive(up.size());
    for (std::size_t i = 0; i < up.size(); ++i) {
        face_expressive[i] = align.apply(up[i]);
    }
    PhotoPairPoints out;
    std::vector<glm::dvec2> aligned;
    for (const std::size_t i : stable_indices) {
        aligned.push_back(face_expressive[i]);
    }
    out.stable_rms = rms_distance(aligned, to);
    out.points = ibug_correspondences(face_neutral, face_expressive);
    out.neutral = face_neutral;
    out.expressive = face_expressive;
    for (auto& c : out.points) {
        c.label = std::string(label) + ": " + c.label;
    }
    return out;
}

double landmark_shape_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
    const std::vector<glm::dvec2> fa = ibug_to_face_frame(a, "landmarks a");
    const std::vector<glm::dvec2> fb = ibug_to_face_frame(b, "landmarks b");
    const Similarity2 s = fit_similarity(fb, fa);
    std::vector<glm::dvec2> moved(fb.size());
    for (std::size_t i = 0; i < fb.size(); ++i) {
        moved[i] = s.apply(fb[i]);
    }
    return rms_distance(moved, fa);
}

namespace {

double tps_kernel(double r2) {
    return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; // r² log r
}

} // namespace

std::vector<Correspondence> dense_photo_correspondences(std::span<const Correspondence> sparse,
                                                        const HeadAsset& head, double smoothing) {
    // Anchors: the hairline (the head's 11.1-11.3) does not move in an expression. No landmark
    // lies above the brows, and without them the spline's affine part carried the brows' lift up
    // the whole forehead (4-6 times the mesh fit's forehead displacement in fear, surprise, anger
    // and disgust; 30-66 % of the round trip's error). Anchors at the ears' attachment
    // (10.7-10.10) as well changed nothing measurable and are not used.
    std::vector<Correspondence> points(sparse.begin(), sparse.end());
    for (const auto& [id, p] : head.fdp_positions) {
        if (id.group == 11) {
            const glm::dvec3 f = head.frame.to_face(p);
            Correspondence c;
            c.neutral = c.expressive = {f.x, f.y};
            c.label = "hairline anchor " + id.to_string();
            points.push_back(c);
        }
    }
    const auto n = static_cast<Eigen::Index>(points.size());
    if (n < 3) {
        throw_input("photo fit: " + std::to_string(n) + " landmark correspondences, need 3");
    }
    // [K + λI  P; Pᵀ 0] [w; a] = [d; 0], K_ij = U(|p_i − p_j|), P = [1 x y].
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 3, n + 3);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 3, 2);
    for (Eigen::Index i = 0; i < n; ++i) {
        const Correspondence& ci = points[static_cast<std::size_t>(i)];
        for (Eigen::Index j = 0; j < n; ++j) {
            const glm::dvec2 d = ci.neutral - points[static_cast<std::size_t>(j)].neutral;
            a(i, j) = tps_kernel(d.x * d.x + d.y * d.y);
        }
        a(i, i) += smoothing / std::max(ci.weight, 1e-12);
        a(i, n) = a(n, i) = 1.0;
        a(i, n + 1) = a(n + 1, i) = ci.neutral.x;
        a(i, n + 2) = a(n + 2, i) = ci.neutral.y;
        rhs(i, 0) = ci.expressive.x - ci.neutral.x;
        rhs(i, 1) = ci.expressive.y - ci.neutral.y;
    }
    const Eigen::MatrixXd coef = a.fullPivLu().solve(rhs);
    if (!coef.allFinite()) {
        throw_input("photo fit: the landmarks are collinear; no displacement field fits them");
    }
    const auto displacement = [&](glm::dvec2 p) {
        glm::dvec2 d{coef(n, 0) + coef(n + 1, 0) * p.x + coef(n + 2, 0) * p.y,
                     coef(n, 1) + coef(n + 1, 1) * p.x + coef(n + 2, 1) * p.y};
        for (Eigen::Index i = 0; i < n; ++i) {
            const glm::dvec2 e = p - points[static_cast<std::size_t>(i)].neutral;
            const double u = tps_kernel(e.x * e.x + e.y * e.y);
            d += u * glm::dvec2{coef(i, 0), coef(i, 1)};
        }
        return d;
    };
    std::vector<glm::vec3> moved(head.mesh.positions);
    for (std::size_t v = 0; v < moved.size(); ++v) {
        if (!is_face_vertex(head.regions[v])) {
            continue;
        }
        const glm::dvec3 f = head.frame.to_face(glm::dvec3(head.mesh.positions[v]));
        const glm::dvec2 d = displacement({f.x, f.y});
        moved[v] = glm::vec3(head.frame.to_model({f.x + d.x, f.y + d.y, f.z}));
    }
    auto out = correspondences_from_deformation(head, moved);
    for (auto& c : out) {
        c.label = "landmark spline at " + c.label;
    }
    return out;
}

} // namespace quadface
