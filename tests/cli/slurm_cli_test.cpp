// `quadface slurm` as a user runs it without a cluster (issue 20): the scripts it writes, the
// merge and check jobs' verdicts, a turntable whose shard scripts, run by bash as Slurm would run
// them, add up to the unsharded sequence byte for byte, and bad input that is one line, exit 2
// (or 1 for a failed shard) and nothing written. tests/slurm/run.sh runs the jobs on a real
// local cluster.
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using quadface::cli_test::read_bytes;
using quadface::cli_test::CliResult;
using quadface::cli_test::fresh_dir;
using quadface::cli_test::run_quadface;
using quadface::cli_test::run_shell;

namespace {

const std::string head = QUADFACE_MAKEHUMAN_HEAD;

const char* spec_text = R"({
  "schema": "quadface.dataset",
  "version": 1,
  "count": 4,
  "seed": 5,
  "expression": {"choice": ["neutral", "smile"], "balanced": true},
  "yaw": {"uniform": [-20, 20]},
  "size": 32
})";

fs::path write_file(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
}

int line_count(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// "quadface slurm ARGS" must fail with exit `code`, one line starting with `start`, and leave
/// `untouched` as it was (absent).
void expect_refused(const std::string& args, int code, const std::string& start,
                    const fs::path& untouched, const std::string& env = "") {
    const CliResult r = run_quadface("slurm " + args, env);
    EXPECT_EQ(r.code, code) << r.out;
    EXPECT_EQ(line_count(r.out), 1) << r.out;
    EXPECT_EQ(r.out.rfind("quadface slurm: error: " + start, 0), 0u) << r.out;
    EXPECT_FALSE(fs::exists(untouched)) << untouched << " was written: " << r.out;
}

} // namespace

TEST(SlurmCli, WritesTheArrayMergeAndSubmitScripts) {
    const fs::path dir = fresh_dir("slurm_write");
    const fs::path spec = write_file(dir / "spec.json", spec_text);
    const fs::path out = dir / "set";
    const CliResult r = run_quadface("slurm " + spec.string() + " -o " + out.string() +
                                     " --shards 2 --partition gpu --time 01:00:00 "
                                     "--gpus-per-task 1 -- --head " +
                                     head);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("submit both with " + (out / "slurm" / "submit.sh").string()),
              std::string::npos)
        << r.out;
    const std::string shards = read_bytes(out / "slurm" / "shards.sbatch");
    for (const std::string& line : std::vector<std::string>{
             "#SBATCH --array=0-1\n", "#SBATCH --requeue\n", "#SBATCH --partition=gpu\n",
             "#SBATCH --time=01:00:00\n", "#SBATCH --gpus-per-task=1\n",
             "#SBATCH --chdir=" + fs::current_path().string() + "\n"}) {
        EXPECT_NE(shards.find(line), std::string::npos) << line << " not in\n" << shards;
    }
    EXPECT_NE(shards.find(" dataset " + spec.string() + " -o " + out.string() + " --head " + head +
                          " --shard \"$task/$shards\""),
              std::string::npos)
        << shards;
    EXPECT_NE(read_bytes(out / "slurm" / "merge.sbatch")
                  .find(" slurm --merge " + out.string() + " --shards 2\n"),
              std::string::npos);
    EXPECT_TRUE(fs::is_directory(out / "slurm" / "logs"));
    // Nothing of the dataset itself yet: the tasks write it.
    EXPECT_FALSE(fs::exists(out / "dataset.json"));
}

TEST(SlurmCli, MergeJobNamesTheMissingSamplesAndMergesOnlyAWholeDataset) {
    const fs::path dir = fresh_dir("slurm_merge");
    const fs::path spec = write_file(dir / "spec.json", spec_text);
    const fs::path out = dir / "set";
    const std::string dataset = "dataset " + spec.string() + " -o " + out.string() + " --head " +
                                head + " --quiet --shard ";
    ASSERT_EQ(run_quadface(dataset + "0/2").code, 0);
    CliResult r = run_quadface("slurm --merge " + out.string() + " --shards 2");
    // A failed shard is a runtime failure of the run (exit 1), in one line, and nothing merged.
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(line_count(r.out), 1) << r.out;
    EXPECT_EQ(r.out, "quadface slurm: error: " + out.string() +
                         ": 2 of 4 samples are missing: 000001, 000003; rerun array task 1: "
                         "sbatch --array=1 shards.sbatch, then merge.sbatch after it; nothing "
                         "was merged\n");
    EXPECT_FALSE(fs::exists(out / "manifest.jsonl"));
    EXPECT_FALSE(fs::exists(out / "landmarks.csv"));
    ASSERT_EQ(run_quadface(dataset + "1/2").code, 0);
    r = run_quadface("slurm --merge " + out.string() + " --shards 2");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("all 4 samples"), std::string::npos) << r.out;
    EXPECT_EQ(line_count(read_bytes(out / "manifest.jsonl")), 4);
}

TEST(SlurmCli, TurntableShardsRunAsSlurmRunsThemEqualTheWholeSequence) {
    const fs::path dir = fresh_dir("slurm_turntable");
    const std::string options = " --head " + head + " --frame-count 7 --width 32 --quiet";
    ASSERT_EQ(
        run_quadface("turntable -o " + (dir / "whole" / "t_####.png").string() + options).code, 0);
    const fs::path pattern = dir / "split" / "t_####.png";
    CliResult r =
        run_quadface("slurm turntable -o " + pattern.string() + " --shards 3 --" + options);
    ASSERT_EQ(r.code, 0) << r.out;
    const fs::path scripts = dir / "split" / "slurm";
    // Slurm runs the script with the task's id in the environment; so does this test.
    for (int task : {2, 0}) {
        r = run_shell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
                      (scripts / "shards.sbatch").string() + " 2>&1");
        ASSERT_EQ(r.code, 0) << r.out;
    }
    // Task 1 (frames 3-4) has not run: the check job names its frames and fails.
    r = run_shell("bash " + (scripts / "merge.sbatch").string() + " 2>&1");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("2 of 7 frames are missing: " + (dir / "split" / "t_0003.png").string() +
                         ", " + (dir / "split" / "t_0004.png").string() +
                         "; rerun array task 1: sbatch --array=1 shards.sbatch"),
              std::string::npos)
        << r.out;
    ASSERT_EQ(
        run_shell("SLURM_ARRAY_TASK_ID=1 bash " + (scripts / "shards.sbatch").string() + " 2>&1")
            .code,
        0);
    r = run_shell("bash " + (scripts / "merge.sbatch").string() + " 2>&1");
    EXPECT_EQ(r.code, 0) << r.out;
    for (int f = 1; f <= 7; ++f) {
        const std::string name = "t_000" + std::to_string(f) + ".png";
        ASSERT_TRUE(fs::exists(dir / "split" / name)) << name;
        EXPECT_EQ(read_bytes(dir / "split" / name), read_bytes(dir / "whole" / name)) << name;
    }
}

TEST(SlurmCli, PlayShardsSplitTheStreamsFrames) {
    const fs::path dir = fresh_dir("slurm_play");
    const std::string stream =
        std::string(QUADFACE_SOURCE_DIR) + "/tests/data/fap/expression_10fps.fap";
    const CliResult r =
        run_quadface("slurm play " + stream + " -o " + (dir / "p_%04d.png").string() +
                     " --shards 4 --frames 3-12 -- --width 64");
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string shards = read_bytes(dir / "slurm" / "shards.sbatch");
    EXPECT_NE(shards.find("first=3\ncount=10\n"), std::string::npos) << shards;
    EXPECT_NE(shards.find(" play " + stream + " -o " + (dir / "p_%04d.png").string() +
                          " --width 64 --frames \"$from-$to\""),
              std::string::npos)
        << shards;
    EXPECT_NE(read_bytes(dir / "slurm" / "merge.sbatch").find(" --frames 3-12 --shards 4\n"),
              std::string::npos);
}

TEST(SlurmCli, BadInputIsOneLineAndWritesNothing) {
    const fs::path dir = fresh_dir("slurm_bad");
    const fs::path spec = write_file(dir / "spec.json", spec_text);
    const fs::path out = dir / "set";
    const std::string base = spec.string() + " -o " + out.string();
    // No sbatch: checked before anything is written.
    expect_refused(base + " --shards 2 --submit", 2, "sbatch is not on PATH", out,
                   "PATH=" + (dir / "no-bin").string());
    expect_refused(base + " --shards 0", 2, "--shards 0: N must be at least 1", out);
    expect_refused(base + " --shards -3", 2, "--shards -3: N must be at least 1", out);
    expect_refused(base, 2, "--shards N is required", out);
    expect_refused(base + " --shards 5", 2,
                   "--shards 5: more shards than the 4 samples of " + spec.string(), out);
    expect_refused(base + " --shards 2 --time 90", 2, "--time: '90' is not HH:MM:SS", out);
    expect_refused(base + " --shards 2 --partition 'a b'", 2, "--partition: 'a b' is not", out);
    expect_refused(base + " --shards 2 -- --hed x", 2,
                   "after --, for dataset: unknown option '--hed'", out);
    expect_refused(base + " --shards 2 -- --shard 0/2", 2,
                   "after --: --shard is set by quadface slurm", out);
    const fs::path bad = write_file(
        dir / "bad.json",
        std::string(spec_text).replace(std::string(spec_text).find("smile"), 5, "smirkle"));
    expect_refused(bad.string() + " -o " + out.string() + " --shards 2", 2, bad.string() + ":",
                   out);
    expect_refused("play " + (dir / "none.fap").string() + " -o " + (dir / "p_####.png").string() +
                       " --shards 2",
                   2, (dir / "none.fap").string(), dir / "slurm");
    expect_refused("turntable -o " + (dir / "t.png").string() + " --shards 2", 2,
                   "-o '" + (dir / "t.png").string() + "' names one file", dir / "slurm");
    expect_refused("turntable -o " + (dir / "t_##.png").string() + " --shards 9 -- --frame-count 8",
                   2, "--shards: 9 shards for 8 frames", dir / "slurm");
    expect_refused("turntable -o " + (dir / "t_##.png").string() + " --shards 2 -- --video v.mp4",
                   2, "after --: --video: the shards write image sequences", dir / "slurm");
    expect_refused("--merge " + (dir / "nothing").string() + " --shards 2", 2,
                   (dir / "nothing").string() + ": no dataset.json here", dir / "nothing");
}
