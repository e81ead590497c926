#include "render/edge_aa.hpp"

#include "quadface/error.hpp"

#include <algorithm>
#include <cmath>

namespace quadface::render {
namespace {

// The search along the edge: step lengths in pixels (FXAA 3.11's quality presets use 1, 1.5,
// 2, ... with bilinear taps; whole pixels keep every tap a mean of two texels, exactly the same
// on the CPU and in the shader). Ends found within 23 pixels either way.
constexpr int search_step[edge_aa_search_steps] = {1, 1, 1, 1, 1, 2, 2, 2, 4, 8};

// Luma of the stored (sRGB-encoded) bytes: Rec. 601 weights as FXAA's FxaaLuma, in 1/256ths
// (77, 150, 29), an exact integer (edge_aa.hpp).
float luma(std::uint32_t w) {
    return static_cast<float>((w & 255u) * 77u + ((w >> 8) & 255u) * 150u +
                              ((w >> 16) & 255u) * 29u);
}

struct Tile {
    int x0, y0, x1, y1; // inclusive
};

class Neighbourhood {
public:
    Neighbourhood(std::span<const std::uint32_t> in, int width, const Tile& tile, int x, int y)
        : in_(in), width_(width), tile_(tile), x_(x), y_(y) {}
    std::uint32_t at(int dx, int dy) const {
        const int x = std::clamp(x_ + dx, tile_.x0, tile_.x1);
        const int y = std::clamp(y_ + dy, tile_.y0, tile_.y1);
        return in_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                   static_cast<std::size_t>(x)];
    }
    float l(int dx, int dy) const { return luma(at(dx, dy)); }

private:
    std::span<const std::uint32_t> in_;
    int width_;
    Tile tile_;
    int x_, y_;
};

std::uint32_t blend(std::uint32_t m, std::uint32_t s, float f) {
    std::uint32_t out = 0;
    for (int c = 0; c < 4; ++c) {
        const auto mb = static_cast<float>((m >> (8 * c)) & 255u);
        const auto sb = static_cast<float>((s >> (8 * c)) & 255u);
        out |= static_cast<std::uint32_t>(mb + (sb - mb) * f + 0.5f) << (8 * c);
    }
    return out;
}

std::uint32_t filter_pixel(const Neighbourhood& p) {
    const float lm = p.l(0, 0), ln = p.l(0, -1), ls = p.l(0, 1), lw = p.l(-1, 0), le = p.l(1, 0);
    const float lmax = std::max(std::max(std::max(ln, ls), std::max(lw, le)), lm);
    const float lmin = std::min(std::min(std::min(ln, ls), std::min(lw, le)), lm);
    const float range = lmax - lmin;
    if (range < std::max(edge_aa_threshold_min, lmax * edge_aa_threshold))
        return p.at(0, 0);
    const float lnw = p.l(-1, -1), lne = p.l(1, -1), lsw = p.l(-1, 1), lse = p.l(1, 1);
    const float lns = ln + ls, lwe = lw + le;
    const float lnwne = lnw + lne, lswse = lsw + lse, lnwsw = lnw + lsw, lnese = lne + lse;
    const float edge_h = std::fabs(-2.0f * lw + lnwsw) + 2.0f * std::fabs(-2.0f * lm + lns) +
                         std::fabs(-2.0f * le + lnese);
    const float edge_v = std::fabs(-2.0f * ls + lswse) + 2.0f * std::fabs(-2.0f * lm + lwe) +
                         std::fabs(-2.0f * ln + lnwne);
    // A horizontal edge blends across it, vertically.
    const bool horizontal = edge_h >= edge_v;

    // Sub-pixel aliasing: how far the pixel stands out of its neighbourhood's low-pass.
    const float sub_a = ((lns + lwe) * 2.0f + (lnwsw + lnese)) * (1.0f / 12.0f) - lm;
    const float sub_c = std::clamp(std::fabs(sub_a) / range, 0.0f, 1.0f);
    const float sub_f = (-2.0f * sub_c + 3.0f) * (sub_c * sub_c);
    const float subpixel = sub_f * sub_f * edge_aa_subpixel;

    const float l1 = horizontal ? ln : lw, l2 = horizontal ? ls : le;
    const float g1 = std::fabs(l1 - lm), g2 = std::fabs(l2 - lm);
    const int side = g1 >= g2 ? -1 : 1;
    const float l_side = side < 0 ? l1 : l2;
    const float l_avg = 0.5f * (l_side + lm);
    const float grad_scaled = 0.25f * std::max(g1, g2);
    const int ax = horizontal ? 1 : 0, ay = horizontal ? 0 : 1;
    const int px = horizontal ? 0 : side, py = horizontal ? side : 0;
    // Luma halfway between the pixel's row and the side's, t pixels along the edge.
    auto edge_luma = [&](int t) {
        return 0.5f * (p.l(t * ax, t * ay) + p.l(t * ax + px, t * ay + py)) - l_avg;
    };
    int dn = 1, dp = 1;
    float end_n = edge_luma(-dn), end_p = edge_luma(dp);
    bool done_n = std::fabs(end_n) >= grad_scaled, done_p = std::fabs(end_p) >= grad_scaled;
    for (int i = 1; i < edge_aa_search_steps && !(done_n && done_p); ++i) {
        if (!done_n) {
            dn += search_step[i];
            end_n = edge_luma(-dn);
            done_n = std::fabs(end_n) >= grad_scaled;
        }
        if (!done_p) {
            dp += search_step[i];
            end_p = edge_luma(dp);
            done_p = std::fabs(end_p) >= grad_scaled;
        }
    }
    // The nearer end decides; blend only when the luma there moves away from the pixel's side
    // (the edge really ends there, rather than the pixel being on the far side of it).
    const bool centre_smaller = lm - l_avg < 0.0f;
    const bool nearer_n = dn < dp;
    const bool good =
        nearer_n ? ((end_n < 0.0f) != centre_smaller) : ((end_p < 0.0f) != centre_smaller);
    const float dist = static_cast<float>(std::min(dn, dp));
    const float span = static_cast<float>(dn + dp);
    const float edge_offset = good ? 0.5f - dist / span : 0.0f;
    const float f = std::max(edge_offset, subpixel);
    if (!(f > 0.0f))
        return p.at(0, 0);
    return blend(p.at(0, 0), p.at(px, py), f);
}

} // namespace

void edge_aa_cpu(std::span<const std::uint32_t> in, const EdgeAaParams& params,
                 std::span<std::uint32_t> out) {
    const std::size_t n = std::size_t{params.width} * params.height;
    if (params.width == 0 || params.height == 0 || params.tile_width == 0 ||
        params.tile_height == 0 || in.size() != n || out.size() != n)
        throw_usage("edge_aa_cpu: the image and tile sizes must be positive and match");
    const int w = static_cast<int>(params.width), h = static_cast<int>(params.height);
    const int tw = static_cast<int>(params.tile_width), th = static_cast<int>(params.tile_height);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Tile tile{x - x % tw, y - y % th, std::min(x - x % tw + tw, w) - 1,
                            std::min(y - y % th + th, h) - 1};
            out[static_cast<std::size_t>(y) * params.width + static_cast<std::size_t>(x)] =
                filter_pixel(Neighbourhood(in, w, tile, x, y));
        }
}

} // namespace quadface::render
