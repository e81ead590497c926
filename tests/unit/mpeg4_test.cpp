#include "face_fixture.hpp"

#include "quadface/error.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/mpeg4.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

using namespace quadface;
using quadface::test::fixture_face_fdps;

TEST(FapTable, Has68FapsNumberedInOrderWithUniqueNames) {
    const auto table = fap_table();
    ASSERT_EQ(table.size(), 68u);
    std::set<std::string_view> names;
    for (std::size_t i = 0; i < table.size(); ++i) {
        EXPECT_EQ(table[i].number, static_cast<int>(i) + 1);
        EXPECT_TRUE(names.insert(table[i].name).second) << table[i].name;
        EXPECT_EQ(fap_from_name(table[i].name), table[i].number);
    }
    EXPECT_EQ(fap_info(3).name, "open_jaw");
    EXPECT_EQ(fap_info(31).name, "raise_l_i_eyebrow");
    EXPECT_EQ(fap_info(68).name, "pull_r_ear");
    EXPECT_FALSE(fap_from_name("open_mouth"));
}

TEST(FapTable, UnidirectionalFapsAreExactly3_14_41_42_47) {
    std::vector<int> uni;
    for (const auto& fap : fap_table()) {
        if (!fap.bidirectional && fap.number > 2) {
            uni.push_back(fap.number);
        }
    }
    EXPECT_EQ(uni, (std::vector<int>{3, 14, 41, 42, 47}));
}

TEST(FapTable, GroupSizesMatchTheStandard) {
    // mpeg4.md §1: 2, 16, 12, 8, 4, 5, 3, 10, 4, 4 FAPs in groups 1..10.
    std::array<int, 11> size{};
    for (const auto& fap : fap_table()) {
        ASSERT_GE(fap.group, 1);
        ASSERT_LE(fap.group, 10);
        ++size[static_cast<std::size_t>(fap.group)];
    }
    EXPECT_EQ(size, (std::array<int, 11>{0, 2, 16, 12, 8, 4, 5, 3, 10, 4, 4}));
}

TEST(FapTable, TranslationDirectionsAreUnitAxesAndAnglesHaveNone) {
    for (const auto& fap : fap_table()) {
        const double length = glm::length(fap.direction);
        if (fap.unit == FapUnit::AU || fap.unit == FapUnit::None || fap.number == 29 ||
            fap.number == 30) {
            EXPECT_EQ(length, 0.0) << fap.name;
        } else {
            EXPECT_DOUBLE_EQ(length, 1.0) << fap.name;
            ASSERT_TRUE(fap.fdp.has_value()) << fap.name;
            EXPECT_TRUE(is_standard_fdp(*fap.fdp)) << fap.name;
        }
        EXPECT_LE(fap.range_min, fap.range_max) << fap.name;
    }
}

TEST(FapTable, LeftRightSignsFollowTheFaceFrame) {
    // +x is the face's own left: stretching the left lip corner moves it to +x, the right to -x;
    // squeezing the left eyebrow pulls it to the midline (-x).
    EXPECT_EQ(fap_info(6).direction, glm::dvec3(1, 0, 0));
    EXPECT_EQ(fap_info(7).direction, glm::dvec3(-1, 0, 0));
    EXPECT_EQ(fap_info(37).direction, glm::dvec3(-1, 0, 0));
    EXPECT_EQ(fap_info(38).direction, glm::dvec3(1, 0, 0));
    EXPECT_EQ(fap_info(3).direction, glm::dvec3(0, -1, 0));
    EXPECT_EQ(fap_info(31).fdp, (FdpId{4, 1}));
    EXPECT_EQ(fap_info(6).unit, FapUnit::MW);
    EXPECT_EQ(fap_info(45).unit, FapUnit::MW);
    EXPECT_EQ(fap_info(37).unit, FapUnit::ES);
    EXPECT_EQ(fap_info(19).unit, FapUnit::IRISD);
    EXPECT_FALSE(fap_info(1).fdp.has_value());
}

TEST(FapTable, FapInfoRejectsNumbersOutside1To68) {
    for (int bad : {0, -1, 69, 1000}) {
        try {
            fap_info(bad);
            FAIL() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Usage);
            EXPECT_NE(std::string(e.what()).find(std::to_string(bad)), std::string::npos);
        }
    }
}

TEST(FdpTable, Has84PointsInGroupOrderAndTheyParse) {
    const auto table = fdp_table();
    ASSERT_EQ(table.size(), 84u);
    std::array<int, 12> per_group{};
    for (std::size_t i = 0; i < table.size(); ++i) {
        if (i > 0) {
            EXPECT_LT(table[i - 1].id, table[i].id);
        }
        ++per_group[table[i].id.group];
        EXPECT_TRUE(is_standard_fdp(table[i].id));
        EXPECT_FALSE(table[i].description.empty());
        EXPECT_EQ(FdpId::parse(table[i].id.to_string()), table[i].id);
    }
    EXPECT_EQ(per_group, (std::array<int, 12>{0, 0, 14, 14, 6, 4, 4, 1, 10, 15, 10, 6}));
}

TEST(FdpId, ParsesStandardPointsAndRejectsEverythingElse) {
    EXPECT_EQ(FdpId::parse("3.5"), (FdpId{3, 5}));
    EXPECT_EQ(FdpId::parse("2.10"), (FdpId{2, 10}));
    EXPECT_EQ(FdpId::parse("11.6"), (FdpId{11, 6}));
    EXPECT_EQ((FdpId{2, 10}).to_string(), "2.10");
    for (const char* bad : {"", "3", "3.", ".5", "3.0", "1.1", "12.1", "2.15", "4.7", "7.2",
                            "2.01", "02.1", "3.5.1", " 3.5", "3.5 ", "-3.5", "3,5", "a.b",
                            "2.100"}) {
        EXPECT_FALSE(FdpId::parse(bad).has_value()) << "'" << bad << "'";
    }
    EXPECT_LT((FdpId{2, 14}), (FdpId{3, 1}));
    EXPECT_LT((FdpId{2, 2}), (FdpId{2, 10}));
}

TEST(Fapu, StandardDefinitionsOnTheFixture) {
    const Fapu fapu = compute_fapu(fixture_face_fdps(), "fixture");
    EXPECT_NEAR(fapu.es0, test::fixture_es0, 1e-12);
    EXPECT_NEAR(fapu.irisd0, test::fixture_irisd0, 1e-12);
    EXPECT_NEAR(fapu.ens0, test::fixture_ens0, 1e-12);
    EXPECT_NEAR(fapu.mns0, test::fixture_mns0, 1e-12);
    EXPECT_NEAR(fapu.mw0, test::fixture_mw0, 1e-12);
    EXPECT_NEAR(fapu.unit(FapUnit::MNS), test::fixture_mns0 / 1024.0, 1e-15);
    EXPECT_EQ(fapu.unit(FapUnit::AU), 1e-5);
    EXPECT_EQ(fapu.unit(FapUnit::None), 0.0);
}

TEST(Fapu, AreMeasuredInTheFaceFrameSoATurnedOrRolledHeadGivesTheSameUnits) {
    // A head modelled turned about the vertical axis (yaw), or with its head tilted sideways
    // (roll): the face frame follows the pupil line, so the units stay those of the upright head.
    // (A yaw and a roll together tilt the frame's up axis: up is the model's +y made orthogonal
    // to the pupil line, which is the face's up only without that combination.)
    const Fapu upright = compute_fapu(fixture_face_fdps(), "fixture");
    for (const bool use_roll : {false, true}) {
        const double angle = (use_roll ? 10.0 : 20.0) * M_PI / 180.0;
        const double c = std::cos(angle), s = std::sin(angle);
        FdpPositions turned;
        for (const auto& [id, p] : fixture_face_fdps({0, 0, 0})) {
            turned[id] = use_roll ? glm::dvec3{c * p.x - s * p.y, s * p.x + c * p.y, p.z}
                                  : glm::dvec3{c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
        }
        const Fapu fapu = compute_fapu(turned, "turned");
        EXPECT_NEAR(fapu.es0, upright.es0, 1e-9) << use_roll;
        EXPECT_NEAR(fapu.irisd0, upright.irisd0, 1e-9) << use_roll;
        EXPECT_NEAR(fapu.ens0, upright.ens0, 1e-9) << use_roll;
        EXPECT_NEAR(fapu.mns0, upright.mns0, 1e-9) << use_roll;
        EXPECT_NEAR(fapu.mw0, upright.mw0, 1e-9) << use_roll;
    }
}

TEST(Fapu, MissingOrDegeneratePointsAreInputErrorsNamingThePoint) {
    FdpPositions no_nose = fixture_face_fdps();
    no_nose.erase(FdpId{9, 15});
    try {
        compute_fapu(no_nose, "heads/x/fdp.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find("heads/x/fdp.json"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("9.15"), std::string::npos);
    }
    FdpPositions flat_mouth = fixture_face_fdps();
    flat_mouth[FdpId{8, 4}] = flat_mouth[FdpId{8, 3}];
    EXPECT_THROW(compute_fapu(flat_mouth, "x"), Error);
    FdpPositions closed_eye = fixture_face_fdps();
    closed_eye[FdpId{3, 3}] = closed_eye[FdpId{3, 1}];
    EXPECT_THROW(compute_fapu(closed_eye, "x"), Error);
    FdpPositions nan_point = fixture_face_fdps();
    nan_point[FdpId{2, 2}].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(compute_fapu(nan_point, "x"), Error);
}

TEST(FaceFrame, FromPupilsAndRoundTrip) {
    const FdpPositions fdps = fixture_face_fdps();
    const FaceFrame frame = face_frame_from_fdps(fdps, "fixture");
    EXPECT_NEAR(frame.scale, test::fixture_es0, 1e-12);
    // The pupils land on (±0.5, 0, 0): origin between them, unit = ES0, x to the face's left.
    const glm::dvec3 left = frame.to_face(fdps.at({3, 5}));
    const glm::dvec3 right = frame.to_face(fdps.at({3, 6}));
    EXPECT_NEAR(left.x, 0.5, 1e-12);
    EXPECT_NEAR(right.x, -0.5, 1e-12);
    EXPECT_NEAR(left.y, 0.0, 1e-12);
    // The nose tip is in front of the pupils (+z) and the chin below them (-y).
    EXPECT_GT(frame.to_face(fdps.at({9, 3})).z, 0.0);
    EXPECT_LT(frame.to_face(fdps.at({2, 1})).y, 0.0);
    EXPECT_NEAR(glm::dot(glm::cross(frame.x_axis, frame.y_axis), frame.z_axis), 1.0, 1e-12);
    for (const auto& [id, p] : fdps) {
        const glm::dvec3 back = frame.to_model(frame.to_face(p));
        EXPECT_NEAR(glm::length(back - p), 0.0, 1e-9) << id.to_string();
    }
    const glm::dvec3 dir = frame.direction_to_model({0, 1, 0});
    EXPECT_NEAR(glm::length(dir - frame.y_axis), 0.0, 1e-15);
}

TEST(FaceFrame, RejectsMissingCoincidentOrMirroredPupils) {
    FdpPositions fdps = fixture_face_fdps();
    fdps.erase(FdpId{3, 6});
    EXPECT_THROW(face_frame_from_fdps(fdps, "x"), Error);
    fdps = fixture_face_fdps();
    fdps[FdpId{3, 6}] = fdps[FdpId{3, 5}];
    EXPECT_THROW(face_frame_from_fdps(fdps, "x"), Error);
    fdps = fixture_face_fdps();
    std::swap(fdps[FdpId{3, 5}], fdps[FdpId{3, 6}]); // a mirrored head: left pupil at -x
    try {
        face_frame_from_fdps(fdps, "mirrored.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find("mirrored.json"), std::string::npos);
    }
}

TEST(FapFrame, SetGetAndMask) {
    FapFrame frame;
    EXPECT_FALSE(frame.has(3));
    EXPECT_EQ(frame.get(3), 0.0);
    frame.set(3, 120.5);
    EXPECT_TRUE(frame.has(3));
    EXPECT_EQ(frame.get(3), 120.5);
    EXPECT_EQ(frame.mask.count(), 1u);
    EXPECT_THROW(frame.set(0, 1.0), Error);
    EXPECT_THROW(frame.set(69, 1.0), Error);
    EXPECT_THROW(frame.set(5, std::numeric_limits<double>::infinity()), Error);
    EXPECT_THROW(frame.get(69), Error);
}

TEST(FdpPositionsFile, RoundTripsAndValidatesEveryField) {
    const FdpPositions fdps = fixture_face_fdps();
    EXPECT_EQ(fdp_positions_from_json(fdp_positions_to_json(fdps), "rt.json"), fdps);

    auto expect_input_error = [](const std::string& text, const std::string& needle) {
        try {
            fdp_positions_from_json(text, "points.json");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Input);
            const std::string what = e.what();
            EXPECT_EQ(what.rfind("points.json", 0), 0u) << what;
            EXPECT_NE(what.find(needle), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    };
    const std::string head = R"({"schema":"quadface.fdps","version":1,)";
    expect_input_error("[1,2]", "document");
    expect_input_error(R"({"schema":"x","version":1,"points":{"3.5":[0,0,0]}})", "schema");
    expect_input_error(R"({"schema":"quadface.fdps","version":2,"points":{"3.5":[0,0,0]}})",
                       "version");
    expect_input_error(head + R"("points":{}})", "points");
    expect_input_error(head + R"("points":{"12.1":[0,0,0]}})", "points.12.1");
    expect_input_error(head + R"("points":{"3.5":[0,0]}})", "points.3.5");
    expect_input_error(head + R"("points":{"3.5":[0,"1",0]}})", "points.3.5[1]");
    expect_input_error(head + R"("points":{"3.5":[0,1e999,0]}})", "points.json");
    expect_input_error(head + R"("points":{"3.5":[0,0,0]},"extra":1})", "extra");
    expect_input_error(head + R"("provenance":{"a":1},"points":{"3.5":[0,0,0]}})",
                       "provenance.a");
    expect_input_error(head + R"("points":{"3.5":[0,0,0]})", "points.json:1");
}

TEST(NeutralFace, MovesPointsIntoTheFaceFrameAndScalesTheUnits) {
    const NeutralFace face = make_neutral_face(fixture_face_fdps(), "fixture");
    EXPECT_NEAR(face.fapu.es0, 1.0, 1e-12);
    EXPECT_NEAR(face.fapu.mns0, test::fixture_mns0 / test::fixture_es0, 1e-12);
    EXPECT_NEAR(face.face_points.at({3, 5}).x, 0.5, 1e-12);
    EXPECT_NEAR(face.face_points.at({2, 4}).x, 2.3 / test::fixture_es0, 1e-12);
    EXPECT_NEAR(face.face_points.at({2, 4}).y, -6.15 / test::fixture_es0, 1e-12);
    EXPECT_FALSE(face.linear_ranges.has_value());
}
