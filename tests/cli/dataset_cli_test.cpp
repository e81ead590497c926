// `quadface dataset` as a user runs it (issue 19, items 3, 4 and 7): the folder's layout, shards
// whose union is the full run byte for byte, restart after an interruption, and bad input that is
// one line, a non-zero exit and nothing written.
#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/mount.h>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using quadface::cli_test::read_tree;
using quadface::cli_test::CliResult;
using quadface::cli_test::fresh_dir;

namespace {

const std::string head = QUADFACE_MAKEHUMAN_HEAD;

// Two sizes and two lights (so frames split by size and renderer), a Whissell word, a Plutchik
// dyad, neutral, pose and roll.
const char* small_spec = R"({
  "schema": "quadface.dataset",
  "version": 1,
  "count": 9,
  "seed": 3,
  "expression": {"choice": ["neutral", "smile", "hostile", "awe", "sad"]},
  "t": {"uniform": [0.3, 1.1]},
  "yaw": {"uniform": [-40, 40]},
  "pitch": {"normal": [0, 5], "range": [-10, 10]},
  "roll": {"uniform": [-10, 10]},
  "light": {"choice": ["soft", "three-point"]},
  "size": {"choice": [48, 64]}
})";

fs::path write_spec(const fs::path& dir, const std::string& text) {
    const fs::path spec = dir / "spec.json";
    std::ofstream(spec) << text;
    return spec;
}

CliResult dataset(const std::string& args) {
    return quadface::cli_test::run_quadface("dataset " + args + " --head " + head + " --quiet");
}

} // namespace

TEST(DatasetCli, WritesImagesLabelsManifestAndLandmarks) {
    const fs::path dir = fresh_dir("dataset_layout");
    const fs::path spec = write_spec(dir, small_spec);
    const fs::path out = dir / "out";
    const CliResult r = dataset(spec.string() + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    const auto files = read_tree(out);
    // 9 images, 9 labels, dataset.json, manifest.jsonl, landmarks.csv.
    EXPECT_EQ(files.size(), 21u);
    ASSERT_TRUE(files.contains("images/000008.png"));
    const auto label = nlohmann::json::parse(files.at("labels/000004.json"));
    EXPECT_EQ(label.at("k"), 4);
    EXPECT_EQ(label.at("faps").size(), 68u);
    EXPECT_GE(label.at("fdps").size(), 60u);
    for (const char* key : {"expression", "t", "blend", "aus", "pose", "camera", "identity",
                            "light", "look", "width", "height"}) {
        EXPECT_TRUE(label.contains(key)) << key;
    }
    std::istringstream manifest(files.at("manifest.jsonl"));
    std::string line;
    int lines = 0;
    while (std::getline(manifest, line)) {
        const auto entry = nlohmann::json::parse(line);
        EXPECT_EQ(entry.at("k"), lines);
        EXPECT_TRUE(files.contains(entry.at("image").get<std::string>()));
        ++lines;
    }
    EXPECT_EQ(lines, 9);
    std::istringstream csv(files.at("landmarks.csv"));
    std::getline(csv, line);
    EXPECT_EQ(line.rfind("k,image,x0,y0,visible0,", 0), 0u) << line;
    EXPECT_NE(line.find(",x67,y67,visible67"), std::string::npos);
    std::getline(csv, line);
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 2 + 3 * 68 - 1);
    // Landmark 8 (chin, FDP 2.1) is given; landmark 0 (jaw at the ear) has no FDP.
    EXPECT_EQ(line.rfind("0,images/000000.png,,,,", 0), 0u) << line;
}

TEST(DatasetCli, ShardsUnionEqualsTheFullRunAndRestartSkipsCompleteSamples) {
    const fs::path dir = fresh_dir("dataset_shards");
    const fs::path spec = write_spec(dir, small_spec);
    const fs::path full = dir / "full";
    ASSERT_EQ(dataset(spec.string() + " -o " + full.string()).code, 0);
    // Three shards, two of them into the same folder and one elsewhere, then copied together.
    const fs::path sharded = dir / "sharded";
    const fs::path other = dir / "other";
    for (const auto& [shard, out] : {std::pair{"0/3", sharded}, std::pair{"1/3", other},
                                     std::pair{"2/3", sharded}}) {
        const CliResult r = dataset(spec.string() + " -o " + out.string() + " --shard " + shard);
        ASSERT_EQ(r.code, 0) << r.out;
        EXPECT_FALSE(fs::exists(out / "manifest.jsonl")) << "a shard alone is not the dataset";
    }
    // Shard 1/3 holds exactly k = 1, 4, 7.
    EXPECT_EQ(read_tree(other).size(), 7u);
    EXPECT_TRUE(fs::exists(other / "labels/000007.json"));
    // Merging before every shard is in is an error naming what is missing.
    CliResult merge = quadface::cli_test::run_quadface("dataset --merge " + sharded.string());
    EXPECT_EQ(merge.code, 2) << merge.out;
    EXPECT_NE(merge.out.find("3 of 9 samples are missing (first: 000001)"), std::string::npos)
        << merge.out;
    fs::copy(other, sharded, fs::copy_options::recursive | fs::copy_options::skip_existing);
    merge = quadface::cli_test::run_quadface("dataset --merge " + sharded.string() + " --quiet");
    ASSERT_EQ(merge.code, 0) << merge.out;
    EXPECT_EQ(read_tree(sharded), read_tree(full));

    // An interrupted run: one sample lost its label, another its image, a third left a temporary
    // file. The rerun renders just those two and ends with the same bytes.
    const auto before = read_tree(full);
    fs::remove(full / "labels/000002.json");
    fs::remove(full / "images/000005.png");
    std::ofstream(full / "images/000006.png.tmp-1-0") << "half";
    const CliResult rerun = quadface::cli_test::run_quadface(
        "dataset " + spec.string() + " -o " + full.string() + " --head " + head + " --json");
    ASSERT_EQ(rerun.code, 0) << rerun.out;
    const auto report = nlohmann::json::parse(rerun.out.substr(rerun.out.find('{')));
    EXPECT_EQ(report.at("rendered"), 2);
    EXPECT_EQ(report.at("skipped"), 7);
    EXPECT_EQ(read_tree(full), before);
}

TEST(DatasetCli, BadInputIsOneLineAndWritesNothing) {
    const fs::path dir = fresh_dir("dataset_bad");
    const fs::path out = dir / "out";
    auto expect_bad = [&](const std::string& spec_text, const std::string& extra, int code,
                          const std::string& needle) {
        const fs::path spec = write_spec(dir, spec_text);
        const CliResult r = dataset(spec.string() + " -o " + out.string() + extra);
        EXPECT_EQ(r.code, code) << r.out;
        EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
        EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
        EXPECT_FALSE(fs::exists(out)) << spec_text << extra;
    };
    const std::string spec = dir.string() + "/spec.json";
    expect_bad("{\n  \"count\": 4,\n  \"expression\": [\"smile\", \"glee\"]\n}", "", 2,
               spec + ":3: expression: unknown expression 'glee'");
    expect_bad("{\n  \"count\": 4,\n  \"identity\": [0, 3]\n}", "", 2,
               spec + ":3: identity: no identity 3");
    expect_bad("{\n  \"count\": -5\n}", "", 2, spec + ":2: count is -5: negative");
    expect_bad("{\"count\": 4}", " --shard 3/3", 2, "--shard 3/3: I must be in 0 .. N-1");
    expect_bad("{\"count\": 4}", " --shard 1/0", 2, "--shard 1/0: N must be at least 1");
    expect_bad("{\n\"count\": 6000000\n}", "", 2, spec + ":2: count: 6000000 samples make "
                                                          "12000003 files, over 10^7");
    expect_bad("{\"count\": 4, \"light\": \"disco\"}", "", 2, "light: 'disco' is not soft");
    // A folder that holds another dataset is refused.
    ASSERT_EQ(dataset(write_spec(dir, "{\"count\": 1, \"size\": 32}").string() + " -o " +
                      out.string())
                  .code,
              0);
    const CliResult other = dataset(write_spec(dir, "{\"count\": 2, \"size\": 32}").string() +
                                    " -o " + out.string());
    EXPECT_EQ(other.code, 2) << other.out;
    EXPECT_NE(other.out.find("holds another dataset"), std::string::npos) << other.out;
}

// A full disk (ENOSPC) stops the run with one line; every sample left is complete, and a rerun
// with space continues. Needs a small tmpfs (root, as the CI runs); says so otherwise.
TEST(DatasetCli, FullDiskStopsWithOneLineAndLeavesOnlyCompleteSamples) {
    const fs::path dir = fresh_dir("dataset_enospc");
    const fs::path mount_point = dir / "small";
    fs::create_directories(mount_point);
    if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=96k") != 0) {
        GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno)
                     << "): the full-disk case needs root";
    }
    const fs::path spec = write_spec(dir, "{\"count\": 40, \"size\": 96, "
                                          "\"expression\": [\"smile\", \"sad\"]}");
    const fs::path out = mount_point / "out";
    const CliResult r = dataset(spec.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    int labels = 0;
    for (const auto& e : fs::directory_iterator(out / "labels")) {
        const std::string name = e.path().stem().string();
        EXPECT_EQ(e.path().extension(), ".json") << e.path();
        EXPECT_TRUE(fs::exists(out / "images" / (name + ".png"))) << name;
        EXPECT_TRUE(nlohmann::json::accept(read_bytes(e.path()))) << e.path();
        ++labels;
    }
    for (const auto& e : fs::directory_iterator(out / "images")) {
        EXPECT_EQ(e.path().extension(), ".png") << "no temporary file left: " << e.path();
    }
    EXPECT_GT(labels, 0);
    EXPECT_LT(labels, 40);
    EXPECT_FALSE(fs::exists(out / "manifest.jsonl"));
    ::umount(mount_point.c_str());
}
