// --look / --light / --framing on `quadface render` (issue 9): each value renders, the looks
// differ, and a bad value is exit 2 naming the flag, with no file left behind.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;

namespace {

using Result = quadface::cli_test::CliResult;

Result render(const std::string& args) {
    return quadface::cli_test::run_quadface("render --quiet --head " +
                                            std::string(QUADFACE_MAKEHUMAN_HEAD) +
                                            " --size 96x96 " + args);
}

} // namespace

TEST(LookCli, LooksLightsAndFramingsRenderAndDiffer) {
    const fs::path dir =
        fs::temp_directory_path() / ("quadface_cli_look_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::array<std::string, 4> variants{"--look painted", "--look grey",
                                              "--light three-point", "--framing head"};
    std::vector<std::string> images;
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const fs::path out = dir / ("v" + std::to_string(i) + ".png");
        const Result r = render(variants[i] + " -o " + out.string());
        // No silent skip: a broken driver (exit 3) fails unless the run allows no device.
        const char* allow = std::getenv("QUADFACE_ALLOW_NO_DEVICE");
        if (r.code == 3 && allow != nullptr && std::string(allow) == "1")
            GTEST_SKIP() << "no Vulkan device: " << r.out;
        ASSERT_EQ(r.code, 0) << variants[i] << ": " << r.out;
        images.push_back(read_bytes(out));
        ASSERT_FALSE(images.back().empty());
    }
    for (std::size_t i = 1; i < images.size(); ++i)
        EXPECT_NE(images[0], images[i]) << variants[i] << " looks the same as the default";
    fs::remove_all(dir);
}

TEST(LookCli, BadValuesAreExitTwoNamingTheFlag) {
    const fs::path dir =
        fs::temp_directory_path() / ("quadface_cli_look_bad_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path out = dir / "x.png";
    for (const std::string flag : {"--look", "--light", "--framing"}) {
        const Result r = render(flag + " chrome -o " + out.string());
        EXPECT_EQ(r.code, 2) << flag << ": " << r.out;
        EXPECT_NE(r.out.find(flag), std::string::npos) << r.out;
        EXPECT_FALSE(fs::exists(out)) << flag;
    }
    fs::remove_all(dir);
}
