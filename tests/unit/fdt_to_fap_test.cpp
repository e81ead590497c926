#include "face_fixture.hpp"

#include "quadface/error.hpp"
#include "quadface/fdt_to_fap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace quadface;
using quadface::test::affine;
using quadface::test::fdt_with;
using quadface::test::fixture_face_fdps;

namespace {

NeutralFace fixture_face() { return make_neutral_face(fixture_face_fdps(), "fixture"); }

QuadraticMap translate(double tx, double ty) { return affine(1.0, tx, 1.0, ty); }

} // namespace

TEST(OwnerRegion, EveryFapPointOfTheFaceHasOneOwnerOnItsSide) {
    const FdpPositions fixture = fixture_face_fdps({0, 0, 0});
    for (const auto& fap : fap_table()) {
        const bool xy = fap.direction.x != 0.0 || fap.direction.y != 0.0;
        if (!fap.fdp || !xy || fap.group == 6 || fap.group == 10) {
            continue; // angles, pupils, z-only FAPs, tongue and ears are not moved by skin maps
        }
        const auto region = find_owner_region(*fap.fdp);
        ASSERT_TRUE(region.has_value()) << fap.name;
        // The face's left is +x (the numbering is not a parity rule: 2.4 is the left corner).
        const double x = fixture.at(*fap.fdp).x;
        const std::string name(region_name(*region));
        if (name.ends_with("_left")) {
            EXPECT_GT(x, 0.0) << fap.name << " -> " << name;
        } else if (name.ends_with("_right")) {
            EXPECT_LT(x, 0.0) << fap.name << " -> " << name;
        }
    }
    EXPECT_EQ(owner_region({2, 4}), Region::MouthCornerLeft);
    EXPECT_EQ(owner_region({2, 5}), Region::MouthCornerRight);
    EXPECT_EQ(owner_region({4, 1}), Region::BrowLeft);
    EXPECT_EQ(owner_region({2, 2}), Region::UpperLip);
    EXPECT_EQ(owner_region({2, 1}), Region::Chin);
    EXPECT_EQ(owner_region({9, 3}), Region::Nose);
}

TEST(OwnerRegion, PointsOutsideTheSkinRegionsHaveNoOwner) {
    for (FdpId id : {FdpId{3, 5}, FdpId{3, 6}, FdpId{6, 1}, FdpId{7, 1}, FdpId{9, 8},
                     FdpId{10, 1}, FdpId{11, 1}, FdpId{11, 4}}) {
        EXPECT_FALSE(find_owner_region(id).has_value()) << id.to_string();
    }
    EXPECT_THROW(owner_region({10, 1}), Error);
    // Every region owns at least one point, so every map of an FDT reaches a FAP point.
    std::set<Region> owners;
    for (const auto& fdp : fdp_table()) {
        if (auto r = find_owner_region(fdp.id)) {
            owners.insert(*r);
        }
    }
    EXPECT_EQ(owners.size(), region_count);
}

TEST(ApplyFdt, NeutralIsIdentityAndEachPointFollowsItsOwnersMap) {
    const NeutralFace face = fixture_face();
    EXPECT_EQ(apply_fdt(Fdt::neutral(), face), face.face_points);
    const Fdt fdt = fdt_with("t", {{Region::UpperLip, translate(0.0, -0.05)}});
    const FdpPositions moved = apply_fdt(fdt, face);
    for (const auto& [id, p] : face.face_points) {
        const auto owner = find_owner_region(id);
        const double expected_dy = owner == Region::UpperLip ? -0.05 : 0.0;
        EXPECT_NEAR(moved.at(id).y - p.y, expected_dy, 1e-15) << id.to_string();
        EXPECT_EQ(moved.at(id).z, p.z) << id.to_string();
    }
}

// Issue 14: a player moves the lower lip with the jaw (FAP 3) and adds the lip FAPs on top, so
// an FDT that drops chin and lower lip together by the same amount is open_jaw alone; before,
// the lower lip FAPs repeated the drop and the FAP path's lower lip fell twice as far.
TEST(FdtToFap, LowerLipFapsAreMeasuredAgainstTheJaw) {
    const NeutralFace face = fixture_face();
    const double drop = 0.04;
    const Fdt together = fdt_with("t", {{Region::Chin, translate(0.0, -drop)},
                                        {Region::LowerLip, translate(0.0, -drop)}});
    const FapFrame faps = fdt_to_fap(together, face);
    const double jaw = drop * test::fixture_es0 * 1024.0 / test::fixture_mns0;
    EXPECT_NEAR(faps.get(3), jaw, 1e-9);
    for (int fap : {5, 10, 11, 18, 52, 57, 58}) {
        EXPECT_TRUE(faps.has(fap)) << fap;
        EXPECT_NEAR(faps.get(fap), 0.0, 1e-9) << fap;
    }
    // The jaw alone: the lower lip stays, so against the jaw it rises by the drop.
    const FapFrame chin_only = fdt_to_fap(fdt_with("t", {{Region::Chin, translate(0.0, -drop)}}), face);
    EXPECT_NEAR(chin_only.get(5), jaw, 1e-9);
    // A chin that rises is no jaw motion (open_jaw is unidirectional): nothing is taken out.
    const FapFrame up = fdt_to_fap(fdt_with("t", {{Region::Chin, translate(0.0, drop)},
                                                  {Region::LowerLip, translate(0.0, drop)}}), face);
    EXPECT_EQ(up.get(3), 0.0);
    EXPECT_NEAR(up.get(5), jaw, 1e-9);
}

TEST(FdtToFap, StandardMappingIsDisplacementOverFapuAlongTheDirection) {
    const NeutralFace face = fixture_face();
    // The upper lip moves down by 0.05 ES0; the left mouth corner region stretches by 10 %.
    const Fdt fdt = fdt_with("t", {{Region::UpperLip, translate(0.0, -0.05)},
                                   {Region::MouthCornerLeft, affine(1.1, 0.0, 1.0, 0.0)}});
    const FapFrame faps = fdt_to_fap(fdt, face);
    // FAP 4 lower_t_midlip (2.2, down, MNS): 0.05 ES0 / (MNS0 / 1024).
    const double lip = 0.05 * test::fixture_es0 * 1024.0 / test::fixture_mns0;
    EXPECT_NEAR(faps.get(4), lip, 1e-9);
    EXPECT_NEAR(faps.get(8), lip, 1e-9);
    EXPECT_NEAR(faps.get(51), lip, 1e-9);
    EXPECT_NEAR(faps.get(55), lip, 1e-9);
    // FAP 6 stretch_l_cornerlip (2.4 at x = 2.3 cm, left, MW): 0.1 * 2.3 cm / (MW0 / 1024).
    EXPECT_NEAR(faps.get(6), 0.1 * 2.3 * 1024.0 / test::fixture_mw0, 1e-9);
    EXPECT_NEAR(faps.get(53), 0.1 * 2.5 * 1024.0 / test::fixture_mw0, 1e-9);
    // The right corner and all vertical corner FAPs did not move, but are driven (masked, 0).
    EXPECT_TRUE(faps.has(7));
    EXPECT_EQ(faps.get(7), 0.0);
    EXPECT_TRUE(faps.has(12));
    EXPECT_EQ(faps.get(12), 0.0);
}

TEST(FdtToFap, MaskHoldsExactlyTheXyTranslationFapsOfOwnedPoints) {
    const FapFrame faps = fdt_to_fap(Fdt::neutral(), fixture_face());
    for (const auto& fap : fap_table()) {
        const bool xy = fap.direction.x != 0.0 || fap.direction.y != 0.0;
        const bool expected = fap.fdp && xy && find_owner_region(*fap.fdp).has_value() &&
                              fixture_face_fdps().count(*fap.fdp) == 1;
        EXPECT_EQ(faps.has(fap.number), expected) << fap.number << " " << fap.name;
        EXPECT_EQ(faps.get(fap.number), 0.0) << fap.name;
    }
    EXPECT_TRUE(faps.has(3));   // open_jaw: 2.1 is owned by the chin
    EXPECT_FALSE(faps.has(17)); // push_t_lip is along z: an FDT never moves z
    EXPECT_FALSE(faps.has(23)); // eyeball yaw is an angle
    EXPECT_FALSE(faps.has(65)); // ears are not in any region
}

TEST(FdtToFap, UnidirectionalFapsAreClampedAtZero) {
    // The chin moving up would be a negative open_jaw; the standard only knows positive values.
    const FapFrame up = fdt_to_fap(fdt_with("t", {{Region::Chin, translate(0, 0.02)}}),
                                   fixture_face());
    EXPECT_EQ(up.get(3), 0.0);
    // depress_chin is bidirectional; 2.10 moving up is its positive direction.
    EXPECT_NEAR(up.get(18), 0.02 * test::fixture_es0 * 1024.0 / test::fixture_mns0, 1e-9);
    const FapFrame down = fdt_to_fap(fdt_with("t", {{Region::Chin, translate(0, -0.02)}}),
                                     fixture_face());
    EXPECT_NEAR(down.get(3), 0.02 * test::fixture_es0 * 1024.0 / test::fixture_mns0, 1e-9);
}

TEST(GetFapValueY, IsThePapersLinearMapping) {
    // range = Ymax - Ymin = 0.2; deformed_range = 0.05 + 0.1; ratio 0.75; 0.75 * 1200 - 600.
    const LinearRange r{-0.1, 0.1, -600, 600};
    EXPECT_DOUBLE_EQ(get_fap_value_y(0.05, r), 300.0);
    EXPECT_DOUBLE_EQ(get_fap_value_y(-0.1, r), -600.0);
    EXPECT_DOUBLE_EQ(get_fap_value_y(0.1, r), 600.0);
    EXPECT_DOUBLE_EQ(get_fap_value_y(0.0, r), 0.0);
    // An asymmetric model range, as for open_jaw 0..1080.
    EXPECT_DOUBLE_EQ(get_fap_value_y(0.03, {0.0, 0.12, 0, 1080}), 270.0);
    EXPECT_THROW(get_fap_value_y(0.0, {0.1, 0.1, 0, 600}), Error);
    EXPECT_THROW(get_fap_value_y(std::nan(""), r), Error);
}

TEST(FdtToFap, LinearRangeMapsTheLibrarysExtremeOntoTheModelRange) {
    NeutralFace face = fixture_face();
    const std::vector<Fdt> library{
        fdt_with("strong", {{Region::UpperLip, translate(0.0, -0.05)}}),
        fdt_with("weak", {{Region::UpperLip, translate(0.0, -0.02)}}),
    };
    EXPECT_THROW(fdt_to_fap(library[0], face, FapMapping::LinearRange), Error);
    face.linear_ranges = calibrate_linear_ranges(library, face);
    const LinearRange& r4 = (*face.linear_ranges)[3];
    EXPECT_NEAR(r4.y_max, 0.05, 1e-12);
    EXPECT_NEAR(r4.y_min, -0.05, 1e-12);
    EXPECT_EQ(r4.fap_max, 600.0);

    EXPECT_NEAR(fdt_to_fap(library[0], face, FapMapping::LinearRange).get(4), 600.0, 1e-9);
    EXPECT_NEAR(fdt_to_fap(library[1], face, FapMapping::LinearRange).get(4), 240.0, 1e-9);
    EXPECT_NEAR(fdt_to_fap(interpolate(library[0], 0.5), face, FapMapping::LinearRange).get(4),
                300.0, 1e-9);
    // The neutral face maps to 0; points no expression of the set moves are left out.
    const FapFrame neutral = fdt_to_fap(Fdt::neutral(), face, FapMapping::LinearRange);
    EXPECT_NEAR(neutral.get(4), 0.0, 1e-12);
    EXPECT_FALSE(neutral.has(5));
    // An expression outside the calibration set that moves such a point is refused.
    const Fdt lower = fdt_with("lower", {{Region::LowerLip, translate(0.0, 0.03)}});
    EXPECT_THROW(fdt_to_fap(lower, face, FapMapping::LinearRange), Error);
}
