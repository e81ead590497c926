#include "quadface/error.hpp"
#include "quadface/job_plan.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace quadface;

TEST(Turntable, PulseGoesNeutralExpressionNeutralWhileOrbiting) {
    TurntableSpec spec;
    spec.frame_count = 121;
    spec.peak_t = 0.8;
    EXPECT_DOUBLE_EQ(turntable_key(spec, 0).t, 0.0);
    EXPECT_NEAR(turntable_key(spec, 60).t, 0.8, 1e-12);
    EXPECT_NEAR(turntable_key(spec, 120).t, 0.0, 1e-12);
    EXPECT_LT(turntable_key(spec, 30).t, 0.8);
    // A full orbit steps by 360/N, so frame N would equal frame 0.
    EXPECT_DOUBLE_EQ(turntable_key(spec, 0).yaw_deg, 0.0);
    EXPECT_NEAR(turntable_key(spec, 120).yaw_deg, 360.0 * 120.0 / 121.0, 1e-9);
}

TEST(Turntable, SweepAndYawRangeReachBothEnds) {
    TurntableSpec spec;
    spec.frame_count = 5;
    spec.motion = TurntableMotion::Sweep;
    spec.t_from = 0.25;
    spec.t_to = 1.25;
    spec.yaw_from = -45.0;
    spec.yaw_to = 45.0;
    EXPECT_DOUBLE_EQ(turntable_key(spec, 0).t, 0.25);
    EXPECT_DOUBLE_EQ(turntable_key(spec, 4).t, 1.25);
    EXPECT_DOUBLE_EQ(turntable_key(spec, 2).yaw_deg, 0.0);
    EXPECT_DOUBLE_EQ(turntable_key(spec, 4).yaw_deg, 45.0);
    spec.frame_count = 0;
    EXPECT_THROW(validate(spec), Error);
    spec.frame_count = 5;
    spec.t_to = -1.0;
    EXPECT_THROW(validate(spec), Error);
}

TEST(Crowd, DeterministicCoversEveryExpressionAndStaysInRange) {
    CrowdSpec spec;
    spec.count = 256;
    spec.expressions = {"neutral", "joy", "sadness", "anger", "fear", "disgust", "surprise"};
    const auto a = plan_crowd(spec);
    const auto b = plan_crowd(spec);
    ASSERT_EQ(a.size(), 256u);
    std::set<std::string> kinds;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].expression, b[i].expression);
        EXPECT_EQ(a[i].t, b[i].t);
        EXPECT_GE(a[i].t, spec.t_min);
        EXPECT_LE(a[i].t, spec.t_max);
        EXPECT_LE(std::abs(a[i].yaw_deg), spec.yaw_jitter);
        kinds.insert(a[i].expression);
    }
    EXPECT_EQ(kinds.size(), 7u);
    spec.seed = 2;
    EXPECT_NE(plan_crowd(spec)[10].t, a[10].t);
    spec.count = 0;
    EXPECT_THROW(plan_crowd(spec), Error);
    EXPECT_EQ(crowd_columns(64), 8u);
    EXPECT_EQ(crowd_columns(65), 9u);
    EXPECT_EQ(crowd_columns(1024), 32u);
}

TEST(Lists, NumbersAndNames) {
    EXPECT_EQ(parse_number_list("0.25,0.5,1", "--t", 0, 10), (std::vector<double>{0.25, 0.5, 1}));
    EXPECT_THROW(parse_number_list("0.25,,1", "--t", 0, 10), Error);
    EXPECT_THROW(parse_number_list("nan", "--t", 0, 10), Error);
    EXPECT_THROW(parse_number_list("-1", "--t", 0, 10), Error);
    EXPECT_EQ(parse_name_list("joy,anger", "--rows"), (std::vector<std::string>{"joy", "anger"}));
    EXPECT_THROW(parse_name_list("joy,", "--rows"), Error);
    EXPECT_EQ(format_number(0.25), "0.25");
    EXPECT_EQ(format_number(1.0), "1");
    EXPECT_EQ(format_number(0.1), "0.1");
}
