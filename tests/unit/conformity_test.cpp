#include "face_fixture.hpp"

#include "quadface/conformity.hpp"
#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace quadface;
using quadface::test::affine;
using quadface::test::fdt_with;
using quadface::test::fixture_face_fdps;

namespace {

NeutralFace fixture_face() { return make_neutral_face(fixture_face_fdps(), "fixture"); }

QuadraticMap translate(double tx, double ty) { return affine(1.0, tx, 1.0, ty); }

/// A synthetic smile that follows Fig. 3: cheeks lift (AU6), the lip corners are pulled outwards
/// and up (AU12), the inner lips press together (AU12's 2.2y down / 2.3y up).
Fdt synthetic_smile() {
    return fdt_with("smile", {{Region::CheekLeft, translate(0.0, 0.03)},
                              {Region::CheekRight, translate(0.0, 0.03)},
                              {Region::MouthCornerLeft, affine(1.06, 0.0, 1.0, 0.04)},
                              {Region::MouthCornerRight, affine(1.06, 0.0, 1.0, 0.04)},
                              {Region::UpperLip, translate(0.0, -0.01)},
                              {Region::LowerLip, translate(0.0, 0.01)}});
}

/// The deliberately wrong "smile": everything as above, except that the lip corners are pulled
/// down and towards the midline, as in sadness.
Fdt wrong_smile() {
    Fdt fdt = synthetic_smile();
    fdt.map(Region::MouthCornerLeft) = affine(0.95, 0.0, 1.0, -0.04);
    fdt.map(Region::MouthCornerRight) = affine(0.95, 0.0, 1.0, -0.04);
    return fdt;
}

const RuleResult& find_result(const ConformityReport& report, int au, const std::string& text) {
    for (const auto& r : report.results) {
        if (r.rule.au == au && r.rule.text() == text) {
            return r;
        }
    }
    throw std::runtime_error("no result for AU" + std::to_string(au) + " " + text);
}

} // namespace

TEST(AuRules, AreFig3) {
    const auto rules = au_rules();
    ASSERT_EQ(rules.size(), 43u);
    std::set<int> aus;
    for (const auto& r : rules) {
        aus.insert(r.au);
        EXPECT_TRUE(r.sign == 1 || r.sign == -1);
        EXPECT_TRUE(is_standard_fdp(r.fdp));
        // Every rule's point is moved by some region's map, or no FDT could ever satisfy it.
        EXPECT_TRUE(find_owner_region(r.fdp).has_value()) << r.text();
    }
    EXPECT_EQ(aus, (std::set<int>{1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 17, 20, 25}));
    EXPECT_EQ(rules[0].text(), "4.1y' - 4.1y > 0");
    EXPECT_EQ(au_rules_for(4).size(), 8u);
    EXPECT_EQ(au_rules_for(20).size(), 9u);
    EXPECT_TRUE(au_rules_for(26).empty());
    std::vector<std::string> au12;
    for (const auto& r : au_rules_for(12)) {
        au12.push_back(r.text());
    }
    EXPECT_EQ(au12, (std::vector<std::string>{"2.3y' - 2.3y > 0", "2.2y' - 2.2y < 0",
                                              "2.4x' - 2.4x > 0", "2.5x' - 2.5x < 0"}));
    EXPECT_EQ(au_rules_for(17).at(0).text(), "2.10y' - 2.10y > 0");
}

TEST(AuRules, XRulesPointOutwardsOrInwardsOnTheFacesOwnSides) {
    // With +x = the face's left, a left point (x > 0) moving outwards grows in x and a right one
    // shrinks. AU4 pulls the brows together, AU9/AU10 flare the nostrils, AU12/AU20
    // stretch the mouth: every x rule must be mirror-symmetric between a left/right pair.
    const NeutralFace face = fixture_face();
    for (const auto& r : au_rules()) {
        if (r.axis != Axis::X) {
            continue;
        }
        const double x = face.face_points.at(r.fdp).x;
        ASSERT_NE(x, 0.0) << r.text();
        const bool outwards = (r.sign > 0) == (x > 0.0);
        EXPECT_EQ(outwards, r.au != 4) << r.text(); // only AU4 pulls inwards
    }
}

TEST(ExpressionAus, SixExpressionsWithTheirAusAndConsistentWaivers) {
    const auto& table = expression_table();
    ASSERT_EQ(table.size(), 6u);
    EXPECT_EQ(expression_aus("smile").aus, (std::vector<int>{6, 12}));
    EXPECT_EQ(expression_aus("sad").aus, (std::vector<int>{1, 4, 15}));
    EXPECT_EQ(expression_aus("surprise").aus, (std::vector<int>{1, 2, 5, 26}));
    EXPECT_EQ(expression_aus("fear").aus, (std::vector<int>{1, 2, 4, 5, 20, 26}));
    EXPECT_EQ(expression_aus("anger").aus, (std::vector<int>{4, 5, 7, 23}));
    EXPECT_EQ(expression_aus("disgust").aus, (std::vector<int>{9, 15, 16}));
    EXPECT_EQ(&expression_aus("joy"), &expression_aus("smile"));
    EXPECT_EQ(&expression_aus("sadness"), &expression_aus("sad"));
    for (const auto& e : table) {
        auto waived = [&](const AuRule& r) {
            return std::any_of(e.waivers.begin(), e.waivers.end(), [&](const RuleWaiver& w) {
                return w.au == r.au && w.fdp == r.fdp && w.axis == r.axis;
            });
        };
        // No expression may ask for a point to move both ways: every pair of opposite rules
        // inside one expression has one of its two rules waived.
        for (int a : e.aus) {
            for (int b : e.aus) {
                for (const auto& ra : au_rules_for(a)) {
                    for (const auto& rb : au_rules_for(b)) {
                        if (ra.fdp == rb.fdp && ra.axis == rb.axis && ra.sign == -rb.sign) {
                            EXPECT_TRUE(waived(ra) != waived(rb))
                                << e.name << ": " << ra.text() << " AU" << a << " vs AU" << b;
                        }
                    }
                }
            }
        }
        // Every waiver names a rule of an AU of the expression, decided by another of its AUs.
        for (const auto& w : e.waivers) {
            const auto rules = au_rules_for(w.au);
            EXPECT_TRUE(std::any_of(rules.begin(), rules.end(), [&](const AuRule& r) {
                return r.fdp == w.fdp && r.axis == w.axis;
            })) << e.name;
            EXPECT_NE(std::find(e.aus.begin(), e.aus.end(), w.au), e.aus.end()) << e.name;
            EXPECT_NE(std::find(e.aus.begin(), e.aus.end(), w.by_au), e.aus.end()) << e.name;
            EXPECT_NE(w.au, w.by_au);
            EXPECT_FALSE(w.reason.empty());
        }
    }
}

TEST(ExpressionAus, UnknownExpressionIsAUsageErrorListingTheKnownOnes) {
    try {
        expression_aus("contempt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_NE(std::string(e.what()).find("contempt"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("surprise"), std::string::npos);
    }
    EXPECT_EQ(find_expression("Smile"), nullptr);
}

TEST(Conformity, ACorrectSyntheticSmilePassesEveryRule) {
    const ConformityReport report = check_conformity(synthetic_smile(), fixture_face());
    EXPECT_EQ(report.expression, "smile");
    ASSERT_EQ(report.results.size(), 6u); // AU6: 2 rules, AU12: 4 rules
    EXPECT_TRUE(report.passed());
    EXPECT_TRUE(report.unchecked_aus.empty());
    const RuleResult& corner = find_result(report, 12, "2.4x' - 2.4x > 0");
    EXPECT_NEAR(corner.displacement, 0.06 * 2.3 / test::fixture_es0, 1e-12);
    EXPECT_EQ(corner.status, RuleStatus::Pass);
}

TEST(Conformity, ASmileThatPullsTheLipCornersDownFailsOnAu12) {
    const ConformityReport report = check_conformity(wrong_smile(), fixture_face());
    EXPECT_FALSE(report.passed());
    std::vector<std::string> failed;
    for (const RuleResult* r : report.failures()) {
        EXPECT_EQ(r->rule.au, 12);
        failed.push_back(r->rule.text());
    }
    EXPECT_EQ(failed, (std::vector<std::string>{"2.4x' - 2.4x > 0", "2.5x' - 2.5x < 0"}));
    EXPECT_NEAR(find_result(report, 12, "2.4x' - 2.4x > 0").displacement,
                -0.05 * 2.3 / test::fixture_es0, 1e-12);
    // The same mouth is what AU15 (lip corner depressor) asks for: as "sad" its rules pass.
    const ConformityReport as_sad = check_conformity(wrong_smile(), fixture_face(), "sad");
    EXPECT_EQ(find_result(as_sad, 15, "2.4y' - 2.4y < 0").status, RuleStatus::Pass);
    EXPECT_EQ(find_result(as_sad, 15, "2.5y' - 2.5y < 0").status, RuleStatus::Pass);
}

TEST(Conformity, TheNeutralFaceSatisfiesNoStrictRule) {
    const ConformityReport report = check_conformity(Fdt::neutral(), fixture_face(), "surprise");
    ASSERT_FALSE(report.results.empty());
    for (const auto& r : report.results) {
        EXPECT_EQ(r.status, RuleStatus::Fail) << r.rule.text();
        EXPECT_EQ(r.displacement, 0.0);
    }
    EXPECT_EQ(report.unchecked_aus, (std::vector<int>{26}));
}

TEST(Conformity, SadnessRaisesTheInnerBrowsAndWaivesAu4There) {
    // Brows: inner ends up and towards the midline, middle and outer parts down (y' = y - 0.1|x|
    // + 0.035, x' = 0.9 x); mouth corners down (AU15).
    QuadraticMap brow_left = affine(0.9, 0.0, 1.0, 0.035);
    brow_left.b[3] = -0.1;
    QuadraticMap brow_right = affine(0.9, 0.0, 1.0, 0.035);
    brow_right.b[3] = 0.1;
    const Fdt sad = fdt_with("sadness", {{Region::BrowLeft, brow_left},
                                         {Region::BrowRight, brow_right},
                                         {Region::MouthCornerLeft, translate(0.0, -0.03)},
                                         {Region::MouthCornerRight, translate(0.0, -0.03)}});
    const ConformityReport report = check_conformity(sad, fixture_face());
    EXPECT_EQ(report.expression, "sad");
    EXPECT_TRUE(report.passed());
    const RuleResult& waived = find_result(report, 4, "4.1y' - 4.1y < 0");
    EXPECT_EQ(waived.status, RuleStatus::Waived);
    ASSERT_TRUE(waived.waiver.has_value());
    EXPECT_EQ(waived.waiver->by_au, 1);
    EXPECT_GT(waived.displacement, 0.0);
    EXPECT_EQ(find_result(report, 1, "4.1y' - 4.1y > 0").status, RuleStatus::Pass);
    EXPECT_EQ(find_result(report, 4, "4.1x' - 4.1x < 0").status, RuleStatus::Pass);
    EXPECT_EQ(find_result(report, 4, "4.2x' - 4.2x > 0").status, RuleStatus::Pass);
    EXPECT_EQ(find_result(report, 4, "4.5y' - 4.5y < 0").status, RuleStatus::Pass);
}

TEST(Conformity, ToleranceAndMissingPoints) {
    // A corner pull of 1e-7 ES0 is below the default tolerance: it moves nothing visible.
    const Fdt tiny = fdt_with("smile", {{Region::MouthCornerLeft, translate(1e-7, 0)}});
    EXPECT_EQ(find_result(check_conformity(tiny, fixture_face()), 12, "2.4x' - 2.4x > 0").status,
              RuleStatus::Fail);
    EXPECT_EQ(
        find_result(check_conformity(tiny, fixture_face(), 0.0), 12, "2.4x' - 2.4x > 0").status,
        RuleStatus::Pass);
    EXPECT_THROW(check_conformity(tiny, fixture_face(), -1.0), Error);

    NeutralFace no_cheek = fixture_face();
    no_cheek.face_points.erase(FdpId{5, 3});
    try {
        check_conformity(synthetic_smile(), no_cheek);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find("5.3"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("AU6"), std::string::npos);
    }
    EXPECT_THROW(check_conformity(fdt_with("awe", {}), fixture_face()), Error);
}

TEST(Conformity, FearRaisesTheWholeBrowsWhileAu4PullsThemTogether) {
    const Fdt fear = fdt_with("fear", {{Region::BrowLeft, affine(0.9, 0.0, 1.0, 0.03)},
                                       {Region::BrowRight, affine(0.9, 0.0, 1.0, 0.03)},
                                       {Region::UpperEyelidLeft, translate(0.0, 0.01)},
                                       {Region::UpperEyelidRight, translate(0.0, 0.01)},
                                       {Region::MouthCornerLeft, affine(1.05, 0.0, 1.0, -0.02)},
                                       {Region::MouthCornerRight, affine(1.05, 0.0, 1.0, -0.02)},
                                       {Region::UpperLip, translate(0.0, -0.01)},
                                       {Region::LowerLip, translate(0.0, 0.01)}});
    const ConformityReport report = check_conformity(fear, fixture_face());
    EXPECT_TRUE(report.passed());
    EXPECT_EQ(report.unchecked_aus, (std::vector<int>{26}));
    const RuleResult& middle = find_result(report, 4, "4.3y' - 4.3y < 0");
    EXPECT_EQ(middle.status, RuleStatus::Waived);
    EXPECT_EQ(middle.waiver->by_au, 2);
    EXPECT_EQ(find_result(report, 4, "4.2x' - 4.2x > 0").status, RuleStatus::Pass);
    // The same brows without the squeeze fail AU4's horizontal rules, which fear keeps.
    Fdt unsqueezed = fear;
    unsqueezed.map(Region::BrowLeft) = translate(0.0, 0.03);
    unsqueezed.map(Region::BrowRight) = translate(0.0, 0.03);
    const ConformityReport bad = check_conformity(unsqueezed, fixture_face());
    ASSERT_EQ(bad.failures().size(), 2u);
    EXPECT_EQ(bad.failures()[0]->rule.text(), "4.1x' - 4.1x < 0");
    EXPECT_EQ(bad.failures()[1]->rule.text(), "4.2x' - 4.2x > 0");
}
