#include "quadface/error.hpp"
#include "quadface/frames.hpp"

#include <gtest/gtest.h>

using quadface::Error;
using quadface::ErrorKind;
using quadface::FramePattern;
using quadface::parse_frame_range;

namespace {

std::string usage_message(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        return e.what();
    }
    ADD_FAILURE() << "no error thrown";
    return {};
}

} // namespace

TEST(FramePattern, HashRunIsOneDigitPerHash) {
    EXPECT_EQ(FramePattern("turn_####.png").resolve(7), "turn_0007.png");
    EXPECT_EQ(FramePattern("f#.png").resolve(3), "f3.png");
    EXPECT_EQ(FramePattern("f##.png").resolve(123), "f123.png"); // wider than padding: in full
    EXPECT_EQ(FramePattern("out/######").resolve(42), "out/000042");
}

TEST(FramePattern, PrintfForms) {
    EXPECT_EQ(FramePattern("a_%04d.png").resolve(12), "a_0012.png");
    EXPECT_EQ(FramePattern("a_%d.png").resolve(12), "a_12.png");
    EXPECT_EQ(FramePattern("100%%_%03d.png").resolve(5), "100%_005.png");
    EXPECT_EQ(FramePattern("100%%_%03d.png").printf_form(), "100%%_%03d.png");
    EXPECT_EQ(FramePattern("t_####.png").printf_form(), "t_%04d.png");
    EXPECT_EQ(FramePattern("50%%.png").resolve(1), "50%.png");
}

TEST(FramePattern, NoPlaceholderIsOneFile) {
    FramePattern p("sheet.png");
    EXPECT_FALSE(p.has_placeholder());
    EXPECT_EQ(p.resolve(9), "sheet.png");
    const auto msg = usage_message([&] { p.require_placeholder("-o"); });
    EXPECT_NE(msg.find("sheet.png"), std::string::npos);
    EXPECT_NE(msg.find("####"), std::string::npos);
    EXPECT_NO_THROW(FramePattern("x_##.png").require_placeholder("-o"));
}

TEST(FramePattern, RejectsSeveralPlaceholdersAndBadDirectives) {
    for (const char* bad : {"a_##_##.png", "a_%04d_#.png", "%d%d", "a_%s.png", "a_%4d.png",
                            "a_%.png", "a%"}) {
        const auto msg = usage_message([&] { FramePattern p(bad); });
        EXPECT_NE(msg.find(bad), std::string::npos) << msg;
    }
}

TEST(FrameRange, SinglesRangesStepsLists) {
    using V = std::vector<long long>;
    EXPECT_EQ(parse_frame_range("5"), V{5});
    EXPECT_EQ(parse_frame_range("0-3"), (V{0, 1, 2, 3}));
    EXPECT_EQ(parse_frame_range("1-9x4"), (V{1, 5, 9}));
    EXPECT_EQ(parse_frame_range("1-10x4,200"), (V{1, 5, 9, 200}));
    EXPECT_EQ(parse_frame_range("3,1,2"), (V{3, 1, 2}));
    EXPECT_EQ(parse_frame_range("1-120").size(), 120u);
    EXPECT_EQ(parse_frame_range("1-120x2,200").size(), 61u);
}

TEST(FrameRange, RejectsBadRanges) {
    for (const char* bad : {"", "-5", "1,-5", "5-1", "1-", "-", "1,,2", "1,", ",1", "a", "1-5x0",
                            "1-5x", "1-5y2", "99999999999999999999", "20000000", "1-3,2",
                            "0-9999999", "1.5", " 1"}) {
        const auto msg = usage_message([&] { parse_frame_range(bad); });
        EXPECT_NE(msg.find("frame range"), std::string::npos) << bad << ": " << msg;
    }
    // A repeat is named by its frame, wherever in the list the two mentions are.
    EXPECT_NE(usage_message([] { parse_frame_range("7,1-9x3"); }).find("frame 7 is listed twice"),
              std::string::npos);
    EXPECT_NE(usage_message([] { parse_frame_range("0-99999,5"); }).find("frame 5 is listed twice"),
              std::string::npos);
}
