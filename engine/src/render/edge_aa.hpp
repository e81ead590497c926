#pragma once
// Edge-directed post-process antialiasing of a single-sampled frame (issue 16): an FXAA-style
// filter (Lottes, "FXAA", NVIDIA white paper 2009; the 3.11 quality variant's steps) that finds
// each pixel's edge from the luma of its 3×3 neighbourhood, searches along the edge for its two
// ends, and blends the pixel with its neighbour across the edge by how far it lies from the
// nearer end; pixels whose neighbourhood has no contrast are left exactly as they were.
// lavapipe offers only 1× and 4× MSAA and 4× costs ~3.9× the 1× raster (docs/performance.md);
// this costs one pass over the image. The GPU pass is shaders/edge_aa.comp (render/aa_pass.hpp);
// this is its CPU twin, the same arithmetic in the same order.
//
// Pixels are RGBA8 packed little-endian into 32-bit words (R in the low byte), the colour
// values as stored (sRGB-encoded), so the filter works on perceptual luma as FXAA intends.
// Every neighbourhood is clamped to the pixel's tile, so heads drawn side by side never bleed
// into each other's tiles.
#include <cstdint>
#include <span>

namespace quadface::render {

struct EdgeAaParams {
    std::uint32_t width = 0, height = 0;           ///< the image
    std::uint32_t tile_width = 0, tile_height = 0; ///< the tiles the neighbourhood is clamped to
};

/// The filter's constants, shared with edge_aa.comp (which has them as literals). Luma is in
/// units of 1/65280 (Rec. 601 weights in 1/256ths times the byte), an integer, so sums and
/// differences of lumas are exact on both sides whether or not multiply-adds are fused.
inline constexpr float edge_aa_threshold = 0.125f;      // local contrast, relative to max luma
inline constexpr float edge_aa_threshold_min = 2037.0f; // ... and absolute: 0.0312 (dark areas)
/// FXAA 3.11's sub-pixel blend is 0.75; 0.25 measured nearer 4x MSAA on the default head
/// (its shading detail softened less), docs/performance.md.
inline constexpr float edge_aa_subpixel = 0.25f;
inline constexpr int edge_aa_search_steps = 10;

/// `out` = the filtered `in` (both width × height words). Throws Error(Usage) on bad sizes.
void edge_aa_cpu(std::span<const std::uint32_t> in, const EdgeAaParams& params,
                 std::span<std::uint32_t> out);

} // namespace quadface::render
