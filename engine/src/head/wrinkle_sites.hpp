#pragma once
// Where a head's skin folds when it is compressed, and how (issue 15, expression wrinkles):
// masks placed relative to the feature points at load, in the face frame, for the sites where
// expression lines form (FACS: Ekman, Friesen & Hager 2002, the appearance changes of AU 4, 9,
// 1+2, 6 and 12): the glabella (vertical furrows of AU 4), the forehead (horizontal lines of
// AU 1+2), the nose bridge and sides (AU 9), the nasolabial fold (AU 6+12, AU 10) and the outer
// eye corners (crow's feet, AU 6). mesh.vert/mesh.frag turn them, with the compression of the
// normals pass (quadface/compression.hpp), into furrows running across the squeeze.
#include "quadface/head.hpp"

#include <array>
#include <vector>

namespace quadface {

/// Per vertex, 12 floats (three texels of the mesh pass's wrinkle buffer):
///   across.xyz, s         s: the site's furrow coordinate (ES0; furrows are its level lines),
///                         across: its direction of increase (model axes, unit), which is also
///                         the squeeze direction that folds the site
///   k, phase, slope, darkening
///   mask, gate, 0, 0      mask 0..1: 0 off the sites and on every non-skin vertex; gate 1
///                         where only a squeeze across the furrows folds the site, 0 where any
/// The furrow phase of a fragment is k · s + phase; furrow floors lie where it is a multiple of
/// 2π. slope is the steepest surface slope a furrow reaches at full strength and darkening the
/// albedo lost at its floor. The strength is the mask times a ramp of the compression
/// (quadface/compression.hpp) times, where gated, a ramp of |d · across|: the forehead folds only
/// when squeezed up and down, the glabella only across.
inline constexpr std::size_t wrinkle_site_floats = 12;

/// Names of the sites, in the order the tests and the docs list them.
enum class WrinkleSite : std::uint8_t { Glabella, Forehead, Nose, Nasolabial, EyeCorner };
inline constexpr std::size_t wrinkle_site_count = 5;

/// The per-vertex data in the head's vertex order; all zero (no sites) for a head without the
/// feature points they are placed from (groups 3, 4, 8, 9 and 11.1).
std::vector<float> wrinkle_sites(const HeadAsset& head);

/// The site each vertex belongs to most (the one its mask came from), or none (−1) where the
/// mask is 0: for tests and diagnostics.
std::vector<int> wrinkle_site_of(const HeadAsset& head);

} // namespace quadface
