#include "quadface/interrupt.hpp"
#include "quadface/progress.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>

namespace {

std::string read_all(std::FILE* f) {
    std::rewind(f);
    std::string out;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, f) != nullptr) {
        out += buffer;
    }
    return out;
}

std::size_t count_lines(const std::string& s) {
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

} // namespace

TEST(Progress, FormatDuration) {
    EXPECT_EQ(quadface::format_duration(0.0), "0:00");
    EXPECT_EQ(quadface::format_duration(65.4), "1:05");
    EXPECT_EQ(quadface::format_duration(3723.0), "1:02:03");
    EXPECT_EQ(quadface::format_duration(-1.0), "--:--");
}

TEST(Progress, LinesEveryNFramesAndTheLast) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        quadface::Progress progress(25, "turntable", quadface::ProgressMode::Lines, f, 10);
        for (int i = 0; i < 25; ++i) {
            progress.step("t_" + std::to_string(i) + ".png");
        }
    }
    const std::string out = read_all(f);
    EXPECT_EQ(count_lines(out), 3u) << out; // after 10, 20 and 25
    EXPECT_NE(out.find("turntable 10/25"), std::string::npos) << out;
    EXPECT_NE(out.find("turntable 25/25"), std::string::npos) << out;
    EXPECT_NE(out.find("t_24.png"), std::string::npos) << out;
    EXPECT_NE(out.find("fps"), std::string::npos);
    std::fclose(f);
}

TEST(Progress, QuietPrintsNothingAndBarEndsItsLine) {
    std::FILE* f = std::tmpfile();
    {
        quadface::Progress progress(5, "x", quadface::ProgressMode::Quiet, f);
        for (int i = 0; i < 5; ++i) {
            progress.step();
        }
    }
    EXPECT_TRUE(read_all(f).empty());
    std::fclose(f);
    f = std::tmpfile();
    {
        quadface::Progress progress(4, "sheet", quadface::ProgressMode::Bar, f);
        for (int i = 0; i < 4; ++i) {
            progress.step();
        }
        EXPECT_NE(progress.status_line().find("[##############################] 4/4"),
                  std::string::npos)
            << progress.status_line();
    }
    const std::string out = read_all(f);
    EXPECT_EQ(out.front(), '\r');
    EXPECT_EQ(out.back(), '\n');
    EXPECT_NE(out.find("4/4"), std::string::npos);
    std::fclose(f);
}

TEST(Interrupt, SigintSetsTheFlagOnce) {
    quadface::set_interrupt_requested(false);
    quadface::install_interrupt_handler();
    EXPECT_NO_THROW(quadface::throw_if_interrupted());
    std::raise(SIGINT); // handled: the process goes on
    EXPECT_TRUE(quadface::interrupt_requested());
    EXPECT_THROW(quadface::throw_if_interrupted(), quadface::Interrupted);
    quadface::set_interrupt_requested(false);
    std::signal(SIGINT, SIG_DFL);
}
