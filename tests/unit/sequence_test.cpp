#include "support/scratch.hpp"
#include "quadface/error.hpp"
#include "quadface/interrupt.hpp"
#include "quadface/sequence.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;
using quadface::ImageRGBA8;

namespace {

using quadface::testing::fresh_dir;

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        out.push_back(e.path().filename().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

ImageRGBA8 solid(long long frame, std::size_t) {
    return ImageRGBA8(24, 16, {static_cast<std::uint8_t>(frame * 9), 10, 20, 255});
}

} // namespace

TEST(Sequence, FileNamesFollowThePatternAndFrameList) {
    const auto dir = fresh_dir("seq");
    quadface::SequenceOutput out;
    out.images = quadface::FramePattern((dir / "turn_####.png").string());
    const auto frames = quadface::parse_frame_range("1-9x4,12");
    const auto report = quadface::write_sequence(frames, out, solid, nullptr);
    EXPECT_EQ(report.frames, 4u);
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"turn_0001.png", "turn_0005.png",
                                                        "turn_0009.png", "turn_0012.png"}));
    EXPECT_EQ(quadface::read_image(dir / "turn_0005.png").pixel(0, 0)[0], 45);
    fs::remove_all(dir);
}

TEST(Sequence, PatternWithoutPlaceholderFailsBeforeRendering) {
    const auto dir = fresh_dir("seq_nopat");
    quadface::SequenceOutput out;
    out.images = quadface::FramePattern((dir / "turn.png").string());
    int rendered = 0;
    EXPECT_THROW(quadface::write_sequence(
                     {1, 2}, out,
                     [&](long long f, std::size_t i) {
                         ++rendered;
                         return solid(f, i);
                     },
                     nullptr),
                 quadface::Error);
    EXPECT_EQ(rendered, 0);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(Sequence, InterruptLeavesOnlyCompleteFilesAndNoVideo) {
    if (quadface::find_on_path("ffmpeg").empty()) {
        GTEST_SKIP() << "ffmpeg not installed";
    }
    const auto dir = fresh_dir("seq_int");
    quadface::SequenceOutput out;
    out.images = quadface::FramePattern((dir / "f_%03d.png").string());
    out.video = dir / "f.mp4";
    quadface::set_interrupt_requested(false);
    EXPECT_THROW(quadface::write_sequence(quadface::parse_frame_range("0-19"), out,
                                          [](long long f, std::size_t i) {
                                              if (f == 6) {
                                                  quadface::set_interrupt_requested(true);
                                              }
                                              return solid(f, i);
                                          },
                                          nullptr),
                 quadface::Interrupted);
    quadface::set_interrupt_requested(false);
    const auto names = names_in(dir);
    EXPECT_LE(names.size(), 6u);
    for (const auto& name : names) {
        EXPECT_EQ(name.size(), 9u) << name; // f_NNN.png, nothing else: no temp, no video
        EXPECT_NO_THROW(quadface::read_image(dir / name));
    }
    fs::remove_all(dir);
}

TEST(Sequence, RenderErrorPropagatesAndVideoAppearsOnlyWhenDone) {
    if (quadface::find_on_path("ffmpeg").empty()) {
        GTEST_SKIP() << "ffmpeg not installed";
    }
    const auto dir = fresh_dir("seq_err");
    quadface::SequenceOutput out;
    out.video = dir / "clip.mp4";
    EXPECT_THROW(quadface::write_sequence(quadface::parse_frame_range("0-9"), out,
                                          [](long long f, std::size_t i) {
                                              if (f == 4) {
                                                  throw quadface::Error(
                                                      quadface::ErrorKind::Runtime, "boom");
                                              }
                                              return solid(f, i);
                                          },
                                          nullptr),
                 quadface::Error);
    EXPECT_TRUE(fs::is_empty(dir));
    const auto report =
        quadface::write_sequence(quadface::parse_frame_range("0-9"), out, solid, nullptr);
    EXPECT_EQ(report.video, (dir / "clip.mp4").string());
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"clip.mp4"});
    fs::remove_all(dir);
}
