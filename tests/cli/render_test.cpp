// `quadface render` as a user runs it: bad input is exit 2 with a message, a real render writes
// the file.
#include "cli_support.hpp"

#include "quadface/head.hpp"
#include "quadface/image_io.hpp"
#include "quadface/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
namespace qf = quadface;

namespace {

using Result = quadface::cli_test::CliResult;

Result run(const std::string& args) { return quadface::cli_test::run_quadface("render " + args); }

fs::path temp_dir() {
    const fs::path dir = fs::temp_directory_path() / ("quadface_cli_render_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

const std::string head = QUADFACE_MAKEHUMAN_HEAD;

} // namespace

TEST(RenderCli, BadInputIsExitTwoNamingTheProblem) {
    const std::string out = (temp_dir() / "x.png").string();
    auto r = run("--head " + head);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("-o/--output"), std::string::npos) << r.out;
    r = run("scene.txt -o " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("'scene.txt'"), std::string::npos) << r.out;
    r = run("--head /nonexistent/head -o " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("/nonexistent/head"), std::string::npos) << r.out;
    r = run("--head " + head + " -o " + out + " --size 12by12");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
    r = run("--head " + head + " -o " + out + " --backend fpga");
    EXPECT_EQ(r.code, 2);
    r = run("--head " + head + " -o " + (temp_dir() / "x.bmpx").string());
    EXPECT_EQ(r.code, 2);
    r = run("--head " + head + " -o " + out + " --t nan");
    EXPECT_EQ(r.code, 2);
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, NoDeviceIsExitThree) {
    const std::string out = (temp_dir() / "none.png").string();
    const Result r = quadface::cli_test::run_quadface(
        "render --head " + head + " -o " + out + " --size 64x64",
        "env VK_ICD_FILENAMES=/nonexistent VK_DRIVER_FILES=/nonexistent");
    const std::string& text = r.out;
    EXPECT_EQ(r.code, 3) << text;
    EXPECT_NE(text.find("mesa-vulkan-drivers"), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, RendersTheDefaultHeadWhereItsFeaturePointsProject) {
    const fs::path out = temp_dir() / "neutral.png";
    fs::remove(out);
    const auto r = run("--head " + head + " -o " + out.string() + " --size 96x96 --yaw 20 --quiet");
    const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
    if (r.code == 3 && allow && std::strcmp(allow, "1") == 0) GTEST_SKIP() << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    const qf::ImageRGBA8 image = qf::read_image(out);
    ASSERT_EQ(image.width, 96);
    ASSERT_EQ(image.height, 96);
    // Where the renderer's camera (CPU maths, the options `render` uses by default: face
    // framing) puts the neutral feature points in this frame.
    const qf::HeadAsset asset = qf::load_head(head);
    const qf::Renderer renderer(asset, {});
    qf::HeadInstance instance;
    instance.yaw_deg = 20.0;
    const qf::FrameLayout layout{96, 96, 1};
    const std::uint8_t* bg = image.pixel(0, 0);
    auto background = [&](int x, int y) {
        const std::uint8_t* p = image.pixel(x, y);
        return std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) <= 6;
    };
    int inside = 0, on_head = 0;
    int lo_x = 96, hi_x = -1, lo_y = 96, hi_y = -1;
    for (const auto& [id, p] : asset.fdp_positions) {
        const glm::vec3 q = renderer.project(instance, layout, glm::vec3(p));
        const int x = static_cast<int>(q.x), y = static_cast<int>(q.y);
        if (x < 0 || y < 0 || x >= 96 || y >= 96) {
            continue;
        }
        ++inside;
        on_head += background(x, y) ? 0 : 1;
        lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
        lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    ASSERT_GE(inside, 40) << "the face's feature points lie in the frame";
    // Contour points may sit on the silhouette's antialiased edge; nearly all others are head.
    EXPECT_GE(on_head, inside * 9 / 10) << on_head << " of " << inside;
    // The face spans most of the frame (face framing: ~60 % of the width) ...
    EXPECT_GT(hi_x - lo_x, 30);
    EXPECT_GT(hi_y - lo_y, 30);
    // ... and every corner beyond the points' box is background.
    for (const auto& [x, y] : {std::pair{0, 95}, std::pair{95, 0}, std::pair{95, 95}}) {
        EXPECT_TRUE(background(x, y)) << x << "," << y;
    }
}

// Issue 5: `quadface render JOB.json` runs the job the file describes, with the file's options.
TEST(RenderCli, RunsAJobFile) {
    const fs::path dir = quadface::cli_test::fresh_dir("render_job");
    const fs::path sheet = dir / "sheet.png";
    const fs::path job = dir / "sheet.json";
    std::ofstream(job) << "{\n  \"version\": 1,\n  \"command\": \"sheet\",\n  \"output\": \""
                       << sheet.string()
                       << "\",\n  \"rows\": [\"neutral\", \"smile\"],\n  \"t\": [1.0],\n"
                          "  \"tile\": 64,\n  \"head\": \""
                       << head << "\",\n  \"quiet\": true\n}\n";
    // LD_DEBUG=files: the dynamic loader names every library the process opens. Issue 16: a
    // sheet (PNG, labels) must not load OpenImageIO, whose ~240 libraries cost ~0.35 s a start.
    const Result r = quadface::cli_test::run_quadface("render " + job.string(), "LD_DEBUG=files");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("libOpenImageIO"), std::string::npos) << "the sheet loaded OpenImageIO";
    EXPECT_NE(r.out.find("file=libvulkan"), std::string::npos) << "LD_DEBUG names no library";
    // The job's options hold: two rows of one 64-pixel column, composed with labels and padding.
    const qf::ImageRGBA8 composed = qf::read_image(sheet);
    EXPECT_GT(composed.height, 2 * 64);
    EXPECT_GT(composed.width, 64);
    EXPECT_LT(composed.width, composed.height) << "two rows, one column";

    // The file's own mistakes are named with file:line, and nothing is written.
    fs::remove(sheet);
    std::ofstream(job) << "{\n  \"command\": \"sheet\",\n  \"output\": \"" << sheet.string()
                       << "\",\n  \"tile\": \"big\"\n}\n";
    const Result bad = run(job.string());
    EXPECT_EQ(bad.code, 2) << bad.out;
    EXPECT_NE(bad.out.find(job.string() + ":4:"), std::string::npos) << bad.out;
    EXPECT_FALSE(fs::exists(sheet));
}
