// Landmarks followed from a neutral photo into an expressive one: see
// quadface/landmark_tracking.hpp.
#include "quadface/landmark_tracking.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace quadface {

namespace {

// One channel of float brightness, addressed by array coordinates (pixel i's centre at i).
struct Grey {
    int width = 0, height = 0;
    std::vector<float> v;

    float at(int x, int y) const {
        x = std::clamp(x, 0, width - 1);
        y = std::clamp(y, 0, height - 1);
        return v[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(x)];
    }
    // Bilinear, the border repeated outwards.
    double sample(double x, double y) const {
        const double fx = std::floor(x), fy = std::floor(y);
        const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
        const double ax = x - fx, ay = y - fy;
        const double top = (1.0 - ax) * at(ix, iy) + ax * at(ix + 1, iy);
        const double bottom = (1.0 - ax) * at(ix, iy + 1) + ax * at(ix + 1, iy + 1);
        return (1.0 - ay) * top + ay * bottom;
    }
};

Grey grey_of(const ImageRGBA8& image) {
    Grey g{image.width, image.height, {}};
    g.v.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            g.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                static_cast<std::size_t>(x)] =
                (0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2]) / 255.0f;
        }
    }
    return g;
}

// Blurred by the binomial [1 4 6 4 1] / 16 and every second pixel kept: level l's pixel j lies
// at level 0's 2^l j.
Grey half(const Grey& g) {
    constexpr std::array<float, 5> k{1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};
    Grey rows{(g.width + 1) / 2, g.height, {}};
    rows.v.resize(static_cast<std::size_t>(rows.width) * static_cast<std::size_t>(rows.height));
    for (int y = 0; y < rows.height; ++y) {
        for (int x = 0; x < rows.width; ++x) {
            float s = 0.0f;
            for (int i = -2; i <= 2; ++i) {
                s += k[static_cast<std::size_t>(i + 2)] * g.at(2 * x + i, y);
            }
            rows.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(rows.width) +
                   static_cast<std::size_t>(x)] = s;
        }
    }
    Grey out{rows.width, (g.height + 1) / 2, {}};
    out.v.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            float s = 0.0f;
            for (int i = -2; i <= 2; ++i) {
                s += k[static_cast<std::size_t>(i + 2)] * rows.at(x, 2 * y + i);
            }
            out.v[static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) +
                  static_cast<std::size_t>(x)] = s;
        }
    }
    return out;
}

std::vector<Grey> pyramid(const ImageRGBA8& image, int levels) {
    std::vector<Grey> p{grey_of(image)};
    for (int l = 1; l < levels && p.back().width >= 32 && p.back().height >= 32; ++l) {
        p.push_back(half(p.back()));
    }
    return p;
}

// The template: the neutral patch's offsets, brightness and Gaussian weights at one level.
struct Patch {
    std::vector<glm::dvec2> offset;
    std::vector<double> value, weight;
};

Patch neutral_patch(const Grey& g, glm::dvec2 centre, int radius) {
    Patch p;
    const double sigma = 0.5 * radius;
    for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
            const glm::dvec2 d{dx, dy};
            p.offset.push_back(d);
            p.value.push_back(g.sample(centre.x + d.x, centre.y + d.y));
            p.weight.push_back(std::exp(-(d.x * d.x + d.y * d.y) / (2.0 * sigma * sigma)));
        }
    }
    return p;
}

// The warp: the patch's offset d lands at centre + M d in the expressive image.
struct Warp {
    glm::dvec2 centre{0.0};
    Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
    glm::dvec2 apply(glm::dvec2 d) const {
        return centre + glm::dvec2{m(0, 0) * d.x + m(0, 1) * d.y, m(1, 0) * d.x + m(1, 1) * d.y};
    }
};

// Gauss-Newton on the residual I(centre + M d) - (a T(d) + b), weighted. `affine` frees M (else
// only the centre and the brightness move); M and the centre are held towards their start by a
// small ridge so that a patch with one edge (a brow) keeps the start along the edge.
void align(const Grey& image, const Patch& patch, Warp& warp, bool affine, int iterations) {
    const Warp start = warp;
    double gain = 1.0, bias = 0.0;
    for (int it = 0; it < iterations; ++it) {
        Eigen::Matrix<double, 8, 8> h = Eigen::Matrix<double, 8, 8>::Zero();
        Eigen::Matrix<double, 8, 1> g = Eigen::Matrix<double, 8, 1>::Zero();
        for (std::size_t k = 0; k < patch.offset.size(); ++k) {
            const glm::dvec2 d = patch.offset[k];
            const glm::dvec2 q = warp.apply(d);
            const double i = image.sample(q.x, q.y);
            const double gx = 0.5 * (image.sample(q.x + 1.0, q.y) - image.sample(q.x - 1.0, q.y));
            const double gy = 0.5 * (image.sample(q.x, q.y + 1.0) - image.sample(q.x, q.y - 1.0));
            Eigen::Matrix<double, 8, 1> j;
            j << gx, gy, gx * d.x, gx * d.y, gy * d.x, gy * d.y, -patch.value[k], -1.0;
            const double r = i - (gain * patch.value[k] + bias);
            h.noalias() += patch.weight[k] * j * j.transpose();
            g.noalias() += patch.weight[k] * r * j;
        }
        // The ridge: a thousandth of the translation's mean curvature, scaled by the patch's
        // extent for M's entries (they move a point by d).
        const double t = 1e-3 * 0.5 * (h(0, 0) + h(1, 1)) + 1e-12;
        const double extent = patch.offset.back().x * patch.offset.back().x;
        const Eigen::Vector2d dc{warp.centre.x - start.centre.x, warp.centre.y - start.centre.y};
        h(0, 0) += t;
        h(1, 1) += t;
        g(0) += t * dc(0);
        g(1) += t * dc(1);
        for (int e = 0; e < 4; ++e) {
            const double ridge = affine ? 0.1 * t * extent : 1e12;
            h(2 + e, 2 + e) += ridge;
            g(2 + e) += ridge * (warp.m(e / 2, e % 2) - start.m(e / 2, e % 2));
        }
        h(6, 6) += 1e-9;
        h(7, 7) += 1e-9;
        const Eigen::Matrix<double, 8, 1> step = -h.ldlt().solve(g);
        if (!step.allFinite()) {
            return;
        }
        warp.centre += glm::dvec2{step(0), step(1)};
        warp.m(0, 0) += step(2);
        warp.m(0, 1) += step(3);
        warp.m(1, 0) += step(4);
        warp.m(1, 1) += step(5);
        gain += step(6);
        bias += step(7);
        if (step(0) * step(0) + step(1) * step(1) < 1e-6) {
            return;
        }
    }
}

double correlation(const Grey& image, const Patch& patch, const Warp& warp) {
    double sw = 0.0, st = 0.0, si = 0.0;
    std::vector<double> values(patch.offset.size());
    for (std::size_t k = 0; k < patch.offset.size(); ++k) {
        const glm::dvec2 q = warp.apply(patch.offset[k]);
        values[k] = image.sample(q.x, q.y);
        sw += patch.weight[k];
        st += patch.weight[k] * patch.value[k];
        si += patch.weight[k] * values[k];
    }
    st /= sw;
    si /= sw;
    double tt = 0.0, ii = 0.0, ti = 0.0;
    for (std::size_t k = 0; k < patch.offset.size(); ++k) {
        const double a = patch.value[k] - st, b = values[k] - si;
        tt += patch.weight[k] * a * a;
        ii += patch.weight[k] * b * b;
        ti += patch.weight[k] * a * b;
    }
    return tt > 0.0 && ii > 0.0 ? ti / std::sqrt(tt * ii) : 0.0;
}

glm::dvec2 mean_of(std::span<const glm::dvec2> p, std::size_t first, std::size_t count) {
    glm::dvec2 s{0.0};
    for (std::size_t i = first; i < first + count; ++i) {
        s += p[i];
    }
    return s / static_cast<double>(count);
}

} // namespace

TrackedLandmarks
track_landmarks(const ImageRGBA8& neutral_image, const ImageRGBA8& expressive_image,
                std::span<const glm::dvec2> neutral, std::span<const glm::dvec2> expressive,
                std::span<const std::size_t> which, const LandmarkTrackingOptions& options) {
    TrackedLandmarks out;
    std::copy(expressive.begin(), expressive.end(), out.points.begin());
    const std::vector<Grey> from = pyramid(neutral_image, options.levels);
    const std::vector<Grey> to = pyramid(expressive_image, options.levels);
    const std::size_t levels = std::min(from.size(), to.size());
    // The pair's similarity from the eye centres: the patch's starting rotation and scale.
    const glm::dvec2 en = mean_of(neutral, 42, 6) - mean_of(neutral, 36, 6);
    const glm::dvec2 ee = mean_of(expressive, 42, 6) - mean_of(expressive, 36, 6);
    const double eye_distance = std::sqrt(en.x * en.x + en.y * en.y);
    const double norm = en.x * en.x + en.y * en.y;
    const double c = (en.x * ee.x + en.y * ee.y) / norm, s = (en.x * ee.y - en.y * ee.x) / norm;
    Eigen::Matrix2d similarity;
    similarity << c, -s, s, c;
    for (const std::size_t i : which) {
        Warp warp;
        warp.m = similarity;
        // Array coordinates (pixel centre at i) at level 0.
        const glm::dvec2 p = neutral[i] - glm::dvec2(0.5);
        warp.centre = expressive[i] - glm::dvec2(0.5);
        for (std::size_t l = levels; l-- > 0;) {
            const double scale = std::ldexp(1.0, -static_cast<int>(l));
            // One window size at every level (as pyramidal trackers do): the coarse levels
            // see a wider stretch of the face, which brings a start a patch away into reach.
            const int radius =
                std::max(4, static_cast<int>(std::lround(options.patch_radius * eye_distance)));
            const Patch patch = neutral_patch(from[l], p * scale, radius);
            Warp at_level = warp;
            at_level.centre = warp.centre * scale;
            align(to[l], patch, at_level, l == 0, options.iterations);
            warp.m = at_level.m;
            warp.centre = at_level.centre / scale;
        }
        const int radius =
            std::max(4, static_cast<int>(std::lround(options.patch_radius * eye_distance)));
        out.correlation[i] = correlation(to[0], neutral_patch(from[0], p, radius), warp);
        const glm::dvec2 q = warp.centre + glm::dvec2(0.5);
        const glm::dvec2 moved = q - expressive[i];
        const bool near = std::sqrt(moved.x * moved.x + moved.y * moved.y) <=
                          options.max_correction * eye_distance;
        out.tracked[i] = near && out.correlation[i] >= options.min_correlation;
        if (out.tracked[i]) {
            out.points[i] = q;
        }
    }
    return out;
}

} // namespace quadface
