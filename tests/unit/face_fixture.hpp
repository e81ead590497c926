#pragma once
// TEST FIXTURE, not head data: a hand-made set of neutral MPEG-4 feature points with plausible
// adult proportions (centimetres, model space: y up, the face looks along +z, +x = the face's own
// left: 2.4, 3.5, 4.1, 8.3 ... are at +x). Pupils 6.3 apart, eye opening 1.1, pupils to nose base 4.4,
// nose base to inner upper lip 1.7, mouth 5.0 wide. The whole face is shifted off the origin so
// that the face frame has a translation to undo. Real heads come from head assets (load_head).
#include "quadface/fdt.hpp"
#include "quadface/mpeg4.hpp"

#include <initializer_list>
#include <utility>

namespace quadface::test {

inline FdpPositions fixture_face_fdps(glm::dvec3 offset = {0.4, 161.0, -1.5}) {
    // {group, index, x (left side; mirrored for the right), y, z}; midline points have x = 0.
    struct Row {
        int group, index;
        double x, y, z;
        int mirror_index; // 0 = midline point
    };
    const std::initializer_list<Row> rows{
        {2, 1, 0.0, -9.5, 9.6, 0},     {2, 2, 0.0, -6.1, 10.6, 0},    {2, 3, 0.0, -6.2, 10.5, 0},
        {2, 4, 2.3, -6.15, 9.9, 5},    {2, 6, 1.15, -6.05, 10.4, 7},  {2, 8, 1.15, -6.25, 10.35, 9},
        {2, 10, 0.0, -8.3, 10.2, 0},   {2, 11, 1.6, -9.1, 9.2, 12},   {2, 13, 5.6, -7.0, 4.0, 14},
        {3, 1, 3.15, 0.55, 9.3, 2},    {3, 3, 3.15, -0.55, 9.3, 4},   {3, 5, 3.15, 0.0, 9.0, 6},
        {3, 7, 4.55, 0.05, 8.4, 12},   {3, 11, 1.75, 0.0, 8.9, 8},    {3, 9, 3.15, -0.8, 9.2, 10},
        {3, 13, 3.15, 0.8, 9.2, 14},   {4, 1, 1.2, 1.6, 9.9, 2},      {4, 3, 3.2, 2.0, 9.6, 4},
        {4, 5, 5.0, 1.6, 8.6, 6},      {5, 1, 4.2, -4.0, 8.2, 2},     {5, 3, 4.6, -1.8, 8.4, 4},
        {8, 1, 0.0, -5.5, 11.0, 0},    {8, 2, 0.0, -6.9, 10.8, 0},    {8, 3, 2.5, -6.15, 9.8, 4},
        {8, 5, 1.25, -5.6, 10.7, 6},   {8, 7, 1.25, -6.7, 10.6, 8},   {9, 1, 1.6, -4.1, 10.6, 2},
        {9, 3, 0.0, -3.7, 12.0, 0},    {9, 15, 0.0, -4.4, 10.8, 0},   {9, 12, 0.0, -3.3, 11.6, 0},
        {11, 3, 4.5, 6.5, 7.5, 2},     {11, 1, 0.0, 7.0, 8.5, 0},     {10, 1, 7.4, 0.5, 0.0, 2},
    };
    FdpPositions points;
    auto add = [&](int group, int index, glm::dvec3 p) {
        points[FdpId{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)}] =
            p + offset;
    };
    for (const Row& r : rows) {
        add(r.group, r.index, {r.x, r.y, r.z});
        if (r.mirror_index != 0) {
            add(r.group, r.mirror_index, {-r.x, r.y, r.z});
        }
    }
    return points;
}

/// Distances of the fixture (cm), for expectations.
inline constexpr double fixture_es0 = 6.3;
inline constexpr double fixture_irisd0 = 1.1;
inline constexpr double fixture_ens0 = 4.4;
inline constexpr double fixture_mns0 = 1.7;
inline constexpr double fixture_mw0 = 5.0;

/// An FDT that is the identity except for the maps given.
inline Fdt fdt_with(std::string name, std::initializer_list<std::pair<Region, QuadraticMap>> maps) {
    Fdt fdt = Fdt::neutral();
    fdt.expression = std::move(name);
    for (const auto& [region, map] : maps) {
        fdt.map(region) = map;
    }
    return fdt;
}

/// x' = sx * x + tx, y' = sy * y + ty.
inline QuadraticMap affine(double sx, double tx, double sy, double ty) {
    QuadraticMap m;
    m.a = {0, 0, 0, sx, 0, tx};
    m.b = {0, 0, 0, 0, sy, ty};
    return m;
}

} // namespace quadface::test
