#include "support/scratch.hpp"
#include "quadface/error.hpp"
#include "quadface/video.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;
using quadface::Error;
using quadface::ErrorKind;
using quadface::ImageRGBA8;

namespace {

using quadface::testing::fresh_dir;

std::string run(const std::string& command) {
    std::string out;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
        return out;
    }
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) {
        out += buffer;
    }
    ::pclose(pipe);
    return out;
}

struct PathGuard {
    std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
    ~PathGuard() { ::setenv("PATH", saved.c_str(), 1); }
};

} // namespace

TEST(Video, Mp4HasEveryFrame) {
    if (quadface::find_on_path("ffmpeg").empty() || quadface::find_on_path("ffprobe").empty()) {
        GTEST_SKIP() << "ffmpeg not installed";
    }
    const auto dir = fresh_dir("video");
    const fs::path out = dir / "clip.mp4";
    {
        quadface::VideoWriter video(out, 65, 33, {.fps = 12.0}); // odd size: padded
        for (int i = 0; i < 10; ++i) {
            ImageRGBA8 frame(65, 33, {static_cast<std::uint8_t>(i * 25), 40, 200, 255});
            video.write_frame(frame);
        }
        EXPECT_FALSE(fs::exists(out)); // only appears when complete
        video.finish();
    }
    ASSERT_TRUE(fs::exists(out));
    const std::string probe =
        run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
            "stream=nb_read_frames,codec_name,pix_fmt,width,r_frame_rate -of csv=p=0 '" +
            out.string() + "'");
    EXPECT_NE(probe.find("h264"), std::string::npos) << probe;
    EXPECT_NE(probe.find("yuv420p"), std::string::npos) << probe;
    EXPECT_NE(probe.find("66"), std::string::npos) << probe;
    EXPECT_NE(probe.find("12/1"), std::string::npos) << probe;
    EXPECT_NE(probe.find(",10"), std::string::npos) << probe;
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
        ++entries;
    }
    EXPECT_EQ(entries, 1u);
    fs::remove_all(dir);
}

TEST(Video, AbandonedVideoLeavesNothing) {
    if (quadface::find_on_path("ffmpeg").empty()) {
        GTEST_SKIP() << "ffmpeg not installed";
    }
    const auto dir = fresh_dir("video_abort");
    {
        quadface::VideoWriter video(dir / "clip.mp4", 32, 32);
        video.write_frame(ImageRGBA8(32, 32));
        EXPECT_THROW(video.write_frame(ImageRGBA8(16, 16)), Error);
    } // destroyed without finish()
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(Video, MissingFfmpegIsAClearError) {
    const auto dir = fresh_dir("video_noff");
    PathGuard guard;
    ::setenv("PATH", dir.c_str(), 1);
    try {
        quadface::VideoWriter video(dir / "clip.mp4", 32, 32);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_NE(std::string(e.what()).find("ffmpeg not found: install the ffmpeg package"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(Video, BadExtensionAndFps) {
    const auto dir = fresh_dir("video_bad");
    EXPECT_THROW(quadface::VideoWriter(dir / "clip.gif", 8, 8), Error);
    EXPECT_THROW(quadface::VideoWriter(dir / "clip.mp4", 8, 8, {.fps = 0.0}), Error);
    EXPECT_THROW(quadface::VideoWriter(dir / "clip.mp4", 0, 8), Error);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}
