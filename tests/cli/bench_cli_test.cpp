// `quadface bench --quick`: a smoke test that the bench runs and reports every section with
// sane, positive numbers (not a timed test: no speed is asserted).
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

using quadface::cli_test::run_quadface_stdout;

TEST(BenchCli, QuickRunReportsEverySection) {
    const auto run =
        run_quadface_stdout(std::string("bench --quick --json --head ") + QUADFACE_MAKEHUMAN_HEAD);
    ASSERT_EQ(run.code, 0) << run.out;
    const auto report = nlohmann::json::parse(run.out);
    EXPECT_GT(report.at("floors").at("triad_gb_per_s").get<double>(), 0.0);
    EXPECT_GT(report.at("floors").at("fma_gflop_per_s").get<double>(), 0.0);
    ASSERT_EQ(report.at("deform").size(), 4u); // fdt and fap paths at 1 and 16 heads
    for (const auto& row : report.at("deform")) {
        EXPECT_GT(row.at("vulkan_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("cpu_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("vulkan_fraction_of_floor").get<double>(), 0.0);
    }
    // Raster: 1 head at 256² and 16 at 512², with the default edge antialiasing and levels of
    // detail, then 1x without antialiasing on the full mesh.
    const auto& raster = report.at("raster");
    ASSERT_EQ(raster.size(), 4u);
    EXPECT_EQ(raster[1].at("width").get<int>(), 512);
    EXPECT_EQ(raster[1].at("samples").get<int>(), 1);
    EXPECT_EQ(raster[1].at("aa").get<std::string>(), "edge");
    EXPECT_GT(raster[1].at("aa_ms").get<double>(), 0.0);
    EXPECT_TRUE(raster[1].at("lod").get<bool>());
    EXPECT_EQ(raster[3].at("samples").get<int>(), 1);
    EXPECT_EQ(raster[3].at("aa").get<std::string>(), "off");
    EXPECT_FALSE(raster[3].at("lod").get<bool>());
    // Issue 16: 1x, the edge filter and 4x side by side, each with its distance from 4x.
    const auto& aa = report.at("antialiasing");
    ASSERT_EQ(aa.size(), 3u);
    EXPECT_EQ(aa[1].at("aa").get<std::string>(), "edge");
    EXPECT_GT(aa[1].at("aa_ms").get<double>(), 0.0);
    EXPECT_GT(aa[0].at("edge_pixels").get<double>(), 0.0);
    EXPECT_LT(aa[1].at("mean_edge_diff_vs_msaa").get<double>(),
              aa[0].at("mean_edge_diff_vs_msaa").get<double>());
    EXPECT_EQ(aa[2].at("mean_edge_diff_vs_msaa").get<double>(), 0.0);
    // Issue 16: the run's peak resident memory, at least the 512² frame it read back.
    EXPECT_GT(report.at("peak_rss_bytes").get<double>(), 512.0 * 512.0 * 4.0);
    for (const auto& row : raster) {
        EXPECT_GT(row.at("raster_ms").get<double>(), 0.0);
        EXPECT_GE(row.at("frame_ms").get<double>(), row.at("raster_ms").get<double>() * 0.5);
    }
    // The sheet end to end: 16 heads composed with labels (larger than the bare grid).
    ASSERT_EQ(report.at("sheet").size(), 2u);
    for (const auto& row : report.at("sheet")) {
        EXPECT_EQ(row.at("heads").get<int>(), 16);
        EXPECT_GT(row.at("width").get<int>(), 512);
        EXPECT_GT(row.at("png_write_ms").get<double>(), 0.0);
        EXPECT_GE(row.at("end_to_end_ms").get<double>(), row.at("render_compose_ms").get<double>());
    }
    ASSERT_EQ(report.at("encode").size(), 5u); // png level 1 and 6, exr, tif, jpg
    for (const auto& row : report.at("encode")) {
        EXPECT_GT(row.at("ms").get<double>(), 0.0);
        EXPECT_GT(row.at("bytes").get<double>(), 0.0);
    }
    // The turntable pipeline: png, and mp4 where ffmpeg is installed.
    const auto& turntable = report.at("turntable");
    ASSERT_GE(turntable.size(), 1u);
    EXPECT_EQ(turntable[0].at("format").get<std::string>(), "png");
    for (const auto& row : turntable) {
        EXPECT_GT(row.at("end_to_end_fps").get<double>(), 0.0);
        EXPECT_GT(row.at("render_only_ms_per_frame").get<double>(), 0.0);
        EXPECT_GT(row.at("encode_only_ms_per_frame").get<double>(), 0.0);
        EXPECT_GT(row.at("wall_over_bound").get<double>(), 0.0);
    }
}

// --deform-only with --ict: the deformation rows of both heads, their floors and counts, and no
// frame sections. The ICT head is replaced by the MakeHuman one (the option takes any imported
// head; ICT data is never part of the test tree).
TEST(BenchCli, DeformOnlyReportsEachHeadAgainstItsFloors) {
    const std::string head = QUADFACE_MAKEHUMAN_HEAD;
    const auto run = run_quadface_stdout(
        "bench --deform-only --heads 3 --repeats 1 --json --head " + head + " --ict " + head);
    ASSERT_EQ(run.code, 0) << run.out;
    const auto report = nlohmann::json::parse(run.out);
    EXPECT_FALSE(report.contains("raster"));
    const auto& rows = report.at("deform");
    ASSERT_EQ(rows.size(), 4u); // 2 heads × (fdt, fap) × 1 head count
    for (const auto& row : rows) {
        EXPECT_EQ(row.at("heads").get<int>(), 3);
        EXPECT_GT(row.at("flop_per_vertex_head").get<double>(), 0.0);
        EXPECT_EQ(row.at("bytes_per_vertex_head").get<double>(), 16.0);
        EXPECT_GT(row.at("cpu_simd_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("cpu_reference_vertex_heads_per_s").get<double>(), 0.0);
        EXPECT_GT(row.at("vulkan_fraction_of_compute_floor").get<double>(), 0.0);
        EXPECT_GT(row.at("vulkan_fraction_of_bandwidth_floor").get<double>(), 0.0);
    }
    // The FDT path runs the FDT stage only; the FAP path never the FDT stage.
    EXPECT_TRUE(rows[0].at("stages").at("fdt").get<bool>());
    EXPECT_FALSE(rows[0].at("stages").at("fap").get<bool>());
    EXPECT_FALSE(rows[1].at("stages").at("fdt").get<bool>());
    EXPECT_TRUE(rows[1].at("stages").at("fap").get<bool>());
}
