// `quadface bench --quick`: a smoke test that the bench runs and reports every section with
// sane, positive numbers (not a timed test: no speed is asserted).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

TEST(BenchCli, QuickRunReportsEverySection) {
    const std::string command = std::string(QUADFACE_BINARY) + " bench --quick --json --head " +
                                QUADFACE_MAKEHUMAN_HEAD + " 2>/dev/null";
    std::string out;
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[4096];
    while (fgets(buffer, sizeof buffer, pipe) != nullptr) {
        out += buffer;
    }
    ASSERT_EQ(pclose(pipe), 0) << out;
    const auto report = nlohmann::json::parse(out);
    EXPECT_GT(report.at("floors").at("triad_gb_per_s").get<double>(), 0.0);
    EXPECT_GT(report.at("floors").at("fma_gflop_per_s").get<double>(), 0.0);
    ASSERT_EQ(report.at("deform").size(), 4u); // fdt and fap paths at 1 and 16 heads
    for (const auto& row : report.at("deform")) {
        EXPECT_GT(row.at("vulkan_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("cpu_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("vulkan_fraction_of_floor").get<double>(), 0.0);
    }
    ASSERT_EQ(report.at("raster").size(), 2u);
    EXPECT_EQ(report.at("raster")[1].at("width").get<int>(), 512);
    EXPECT_EQ(report.at("encode").size(), 4u);
}
