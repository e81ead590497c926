// The Slurm scripts of `quadface slurm` (issue 20): what they ask of sbatch (the array, requeue,
// the dependency, partition, time, GPUs) and what they run. The scripts are run with bash, with
// a stub quadface, sbatch and scancel that record their arguments, so that quoting, the shard
// selection and the submission are checked as bash and sbatch would see them.
#include "quadface/error.hpp"
#include "quadface/slurm.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace quadface;

namespace {

/// A fresh folder whose name holds a space and a quote, as a user's might.
fs::path fresh(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("quadface slurm's " + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void write_executable(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
    ::chmod(path.c_str(), 0755);
}

std::string read(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

/// Runs `bash SCRIPT` with `env` before it (VAR=value ...); returns the exit status.
int run_bash(const std::string& env, const fs::path& script) {
    const std::string command = env + " bash " + shell_quote(script.string()) + " > /dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A stub quadface that writes each argument on a line of $ARGS_OUT.
fs::path stub_quadface(const fs::path& dir) {
    const fs::path stub = dir / "bin dir" / "quadface";
    fs::create_directories(stub.parent_path());
    write_executable(stub, "#!/bin/bash\nprintf '%s\\n' \"$@\" > \"$ARGS_OUT\"\n");
    return stub;
}

SlurmJob dataset_job(const fs::path& dir) {
    SlurmJob job;
    job.kind = SlurmJob::Kind::Dataset;
    job.quadface = stub_quadface(dir).string();
    job.workdir = dir;
    job.output = dir / "out set";
    job.jobs_dir = job.output / "slurm";
    job.task_arguments = {"dataset", (dir / "my spec.json").string(),
                          "-o",      job.output.string(),
                          "--head",  "it's a head"};
    job.name = "quadface-dataset";
    job.shards = 4;
    return job;
}

SlurmJob frames_job(const fs::path& dir, long long first, long long count, std::uint64_t shards) {
    SlurmJob job = dataset_job(dir);
    job.kind = SlurmJob::Kind::Frames;
    job.output = dir / "frames" / "f_####.png";
    job.jobs_dir = dir / "frames" / "slurm";
    job.task_arguments = {"turntable", "-o", job.output.string(), "--frame-count", "500"};
    job.first_frame = first;
    job.frame_count = count;
    job.shards = shards;
    return job;
}

bool has_line(const std::string& script, const std::string& line) {
    for (const auto& l : lines(script)) {
        if (l == line)
            return true;
    }
    return false;
}

} // namespace

TEST(SlurmScript, ShellQuoteRoundTripsThroughBash) {
    for (const std::string text :
         {"plain/path-1.json", "with space", "it's", "a'b'c", "$HOME", "back\\slash", "*", ""}) {
        const fs::path dir = fresh("quote");
        const fs::path out = dir / "out";
        const std::string command =
            "printf '%s' " + shell_quote(text) + " > " + shell_quote(out.string());
        ASSERT_EQ(std::system(command.c_str()), 0) << text;
        EXPECT_EQ(read(out), text);
        fs::remove_all(dir);
    }
    EXPECT_EQ(shell_quote("a/b.json"), "a/b.json");
    EXPECT_EQ(shell_quote("a b"), "'a b'");
}

TEST(SlurmScript, SbatchPathsDoubleThePercentAndQuoteSpaces) {
    EXPECT_EQ(sbatch_path("/data/run"), "/data/run");
    EXPECT_EQ(sbatch_path("/data/my run/100%"), "\"/data/my run/100%%\"");
    EXPECT_EQ(sbatch_path("/data/100%/logs", "%x-%j.out"), "/data/100%%/logs/%x-%j.out");
}

TEST(SlurmScript, ArrayJobAsksForTheArrayRequeueAndTheOptionsGiven) {
    const fs::path dir = fresh("array");
    SlurmJob job = dataset_job(dir);
    std::string s = shards_script(job);
    EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
    EXPECT_TRUE(has_line(s, "#SBATCH --array=0-3"));
    EXPECT_TRUE(has_line(s, "#SBATCH --requeue"));
    EXPECT_TRUE(has_line(s, "#SBATCH --job-name=quadface-dataset"));
    EXPECT_TRUE(has_line(s, "#SBATCH --chdir=\"" + dir.string() + "\""));
    EXPECT_TRUE(
        has_line(s, "#SBATCH --output=\"" + (job.jobs_dir / "logs").string() + "/%x-%A_%a.out\""));
    EXPECT_EQ(s.find("--partition"), std::string::npos);
    EXPECT_EQ(s.find("--time"), std::string::npos);
    EXPECT_EQ(s.find("--gpus-per-task"), std::string::npos);
    job.partition = "gpu";
    job.time = "02:30:00";
    job.gpus_per_task = 2;
    job.shards = 1000;
    s = shards_script(job);
    EXPECT_TRUE(has_line(s, "#SBATCH --array=0-999"));
    EXPECT_TRUE(has_line(s, "#SBATCH --partition=gpu"));
    EXPECT_TRUE(has_line(s, "#SBATCH --time=02:30:00"));
    EXPECT_TRUE(has_line(s, "#SBATCH --gpus-per-task=2"));
    const std::string merge = merge_script(job);
    EXPECT_TRUE(has_line(merge, "#SBATCH --partition=gpu"));
    EXPECT_TRUE(has_line(merge, "#SBATCH --time=02:30:00"));
    EXPECT_EQ(merge.find("--array"), std::string::npos);
    EXPECT_EQ(merge.find("--gpus-per-task"), std::string::npos); // merging needs no GPU
    fs::remove_all(dir);
}

TEST(SlurmScript, EachTaskRunsItsShardWithEveryArgumentIntact) {
    const fs::path dir = fresh("tasks");
    const SlurmJob job = dataset_job(dir);
    const SlurmFiles files = write_slurm_scripts(job);
    ASSERT_TRUE(fs::is_directory(files.logs));
    EXPECT_NE(fs::status(files.shards).permissions() & fs::perms::owner_exec, fs::perms::none);
    for (int task = 0; task < 4; ++task) {
        const fs::path out = dir / "args";
        ASSERT_EQ(run_bash("SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                               " ARGS_OUT=" + shell_quote(out.string()),
                           files.shards),
                  0);
        std::vector<std::string> want = job.task_arguments;
        want.insert(want.end(), {"--shard", std::to_string(task) + "/4"});
        EXPECT_EQ(lines(read(out)), want);
    }
    // Outside an array job the script refuses instead of rendering something else.
    EXPECT_NE(run_bash("ARGS_OUT=/dev/null", files.shards), 0);
    fs::remove_all(dir);
}

TEST(SlurmScript, FrameShardsAreContiguousAndCoverTheRangeOnce) {
    for (const auto& [first, count, shards] :
         std::vector<std::tuple<long long, long long, std::uint64_t>>{
             {1, 120, 4}, {1, 10, 3}, {7, 7, 7}, {100, 1001, 16}, {1, 5, 1}}) {
        const SlurmJob job = frames_job(fresh("frames"), first, count, shards);
        long long next = first;
        for (std::uint64_t task = 0; task < shards; ++task) {
            const FrameSpan span = shard_frames(job, task);
            EXPECT_EQ(span.first, next);
            EXPECT_GE(span.last, span.first);
            next = span.last + 1;
        }
        EXPECT_EQ(next, first + count);
        fs::remove_all(job.workdir);
    }
}

TEST(SlurmScript, FrameTasksRenderTheRangesTheCheckExpects) {
    const fs::path dir = fresh("frame tasks");
    const SlurmJob job = frames_job(dir, 11, 10, 3);
    const SlurmFiles files = write_slurm_scripts(job);
    for (std::uint64_t task = 0; task < 3; ++task) {
        const fs::path out = dir / "args";
        ASSERT_EQ(run_bash("SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                               " ARGS_OUT=" + shell_quote(out.string()),
                           files.shards),
                  0);
        const FrameSpan span = shard_frames(job, task);
        std::vector<std::string> want = job.task_arguments;
        want.insert(want.end(),
                    {"--frames", std::to_string(span.first) + "-" + std::to_string(span.last)});
        EXPECT_EQ(lines(read(out)), want);
    }
    fs::remove_all(dir);
}

TEST(SlurmScript, MergeJobRunsTheMergeOrCheckOfTheSameShards) {
    const fs::path dir = fresh("merge");
    SlurmJob job = dataset_job(dir);
    SlurmFiles files = write_slurm_scripts(job);
    const fs::path out = dir / "args";
    ASSERT_EQ(run_bash("ARGS_OUT=" + shell_quote(out.string()), files.merge), 0);
    EXPECT_EQ(lines(read(out)),
              (std::vector<std::string>{"slurm", "--merge", job.output.string(), "--shards", "4"}));
    EXPECT_TRUE(has_line(read(files.merge), "#SBATCH --job-name=quadface-dataset-merge"));
    job = frames_job(dir, 1, 500, 8);
    files = write_slurm_scripts(job);
    ASSERT_EQ(run_bash("ARGS_OUT=" + shell_quote(out.string()), files.merge), 0);
    EXPECT_EQ(lines(read(out)), (std::vector<std::string>{"slurm", "--check", job.output.string(),
                                                          "--frames", "1-500", "--shards", "8"}));
    fs::remove_all(dir);
}

TEST(SlurmScript, TheMergeJobDependsOnTheWholeArray) {
    SlurmJob job;
    EXPECT_EQ(merge_dependency(job, "123"), "--dependency=afterany:123");
    job.merge_after = MergeAfter::Ok;
    EXPECT_EQ(merge_dependency(job, "123"), "--dependency=afterok:123");
}

namespace {

/// Stub sbatch and scancel in `bin`: sbatch prints the next job id (from 100) and logs its
/// arguments, or fails with a cluster's message when $FAIL_ON is its call number.
void stub_slurm(const fs::path& bin) {
    fs::create_directories(bin);
    write_executable(bin / "sbatch", R"(#!/bin/bash
n=$(( $(cat "$LOG_DIR/calls" 2>/dev/null || echo 0) + 1 ))
echo $n > "$LOG_DIR/calls"
printf '%s\n' "$@" > "$LOG_DIR/sbatch.$n"
if [ "${FAIL_ON:-0}" = "$n" ]; then
  echo "sbatch: error: Batch job submission failed: Invalid partition name specified" >&2
  exit 1
fi
echo "$((99 + n));cluster"
)");
    write_executable(bin / "scancel",
                     "#!/bin/bash\nprintf '%s\\n' \"$@\" > \"$LOG_DIR/scancel\"\n");
}

struct PathGuard {
    std::string old = std::getenv("PATH") ? std::getenv("PATH") : "";
    ~PathGuard() { ::setenv("PATH", old.c_str(), 1); }
};

} // namespace

TEST(SlurmScript, SubmitScriptChainsTheMergeJobAfterTheArray) {
    const fs::path dir = fresh("submit");
    const SlurmJob job = dataset_job(dir);
    const SlurmFiles files = write_slurm_scripts(job);
    stub_slurm(dir / "bin");
    const std::string env = "PATH=" + shell_quote((dir / "bin").string()) + ":/usr/bin:/bin" +
                            " LOG_DIR=" + shell_quote(dir.string());
    ASSERT_EQ(run_bash(env, files.submit), 0);
    EXPECT_EQ(lines(read(dir / "sbatch.1")),
              (std::vector<std::string>{"--parsable", files.shards.string()}));
    EXPECT_EQ(lines(read(dir / "sbatch.2")),
              (std::vector<std::string>{"--parsable", "--dependency=afterany:100",
                                        files.merge.string()}));
    EXPECT_FALSE(fs::exists(dir / "scancel"));
    // A refused merge job takes the array back.
    fs::remove(dir / "calls");
    EXPECT_EQ(run_bash(env + " FAIL_ON=2", files.submit), 1);
    EXPECT_EQ(read(dir / "scancel"), "100\n");
    fs::remove_all(dir);
}

TEST(SlurmSubmit, SubmitsBothAndCancelsTheArrayWhenTheMergeIsRefused) {
    const fs::path dir = fresh("submit cpp");
    const SlurmJob job = dataset_job(dir);
    const SlurmFiles files = write_slurm_scripts(job);
    stub_slurm(dir / "bin");
    PathGuard guard;
    ::setenv("PATH", ((dir / "bin").string() + ":/usr/bin:/bin").c_str(), 1);
    ::setenv("LOG_DIR", dir.c_str(), 1);
    ::unsetenv("FAIL_ON");
    const SlurmSubmission ids = submit_slurm_job(job, files);
    EXPECT_EQ(ids.array_id, "100");
    EXPECT_EQ(ids.merge_id, "101");
    EXPECT_EQ(lines(read(dir / "sbatch.2"))[1], "--dependency=afterany:100");

    fs::remove(dir / "calls");
    ::setenv("FAIL_ON", "1", 1);
    try {
        submit_slurm_job(job, files);
        ADD_FAILURE() << "a refused array job was taken as submitted";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Runtime);
        EXPECT_EQ(std::string(e.what()), files.shards.string() +
                                             ": the cluster refused the job (sbatch: Batch job "
                                             "submission failed: Invalid partition name "
                                             "specified)");
    }
    EXPECT_FALSE(fs::exists(dir / "scancel"));

    fs::remove(dir / "calls");
    ::setenv("FAIL_ON", "2", 1);
    try {
        submit_slurm_job(job, files);
        ADD_FAILURE() << "a refused merge job was taken as submitted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("array job 100 is cancelled again"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(read(dir / "scancel"), "100\n");
    ::unsetenv("FAIL_ON");

    ::setenv("PATH", (dir / "empty").c_str(), 1);
    try {
        submit_slurm_job(job, files);
        ADD_FAILURE() << "submitted without sbatch";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_EQ(std::string(e.what()).rfind("sbatch is not on PATH", 0), 0u) << e.what();
    }
    fs::remove_all(dir);
}

TEST(SlurmScript, RefusesWhatSlurmWouldTakeWrongly) {
    const fs::path dir = fresh("refuse");
    auto refused = [&](auto change, const std::string& start) {
        SlurmJob job = dataset_job(dir);
        change(job);
        try {
            check_slurm_job(job);
            ADD_FAILURE() << "accepted; expected: " << start;
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Usage);
            EXPECT_EQ(std::string(e.what()).rfind(start, 0), 0u) << e.what();
        }
    };
    refused([](SlurmJob& j) { j.shards = 0; }, "shards: 0 is not in 1 .. 1000000");
    refused([](SlurmJob& j) { j.time = "1:00"; }, "time: '1:00' is not HH:MM:SS");
    refused([](SlurmJob& j) { j.time = "01:60:00"; }, "time: '01:60:00'");
    refused([](SlurmJob& j) { j.time = "x-01:00:00"; }, "time: 'x-01:00:00'");
    refused([](SlurmJob& j) { j.partition = "gpu long"; }, "partition: 'gpu long'");
    refused([](SlurmJob& j) { j.output = "relative/dir"; }, "the output 'relative/dir' is not");
    refused([](SlurmJob& j) { j.workdir = "/tmp/a\"b"; }, "the working folder '/tmp/a\"b' holds");
    refused([&](SlurmJob& j) { j = frames_job(dir, 1, 3, 4); }, "shards: 4 shards for 3 frames");
    SlurmJob ok = dataset_job(dir);
    ok.time = "2-01:00:00";
    ok.partition = "gpu,long";
    EXPECT_NO_THROW(check_slurm_job(ok));
    ok.time = "100:00:00";
    EXPECT_NO_THROW(check_slurm_job(ok));
    fs::remove_all(dir);
}

TEST(SlurmCheck, NamesTheMissingSamplesAndTheirTasks) {
    const fs::path dir = fresh("check");
    std::ofstream(dir / "dataset.json")
        << R"({"schema": "quadface.dataset.folder", "version": 1, "count": 10, "digits": 6})";
    fs::create_directories(dir / "images");
    fs::create_directories(dir / "labels");
    for (int k : {0, 2, 3, 4, 6, 8}) {
        const std::string name = "00000" + std::to_string(k);
        std::ofstream(dir / "images" / (name + ".png")) << "png";
        std::ofstream(dir / "labels" / (name + ".json")) << "{}";
    }
    std::ofstream(dir / "images" / "000009.png") << "png"; // image without label: not complete
    const ShardCheck check = check_dataset_shards(dir, 4);
    EXPECT_EQ(check.total, 10u);
    EXPECT_EQ(check.missing, (std::vector<std::string>{"000001", "000005", "000007", "000009"}));
    EXPECT_EQ(check.tasks, (std::vector<std::uint64_t>{1, 3}));
    EXPECT_EQ(describe_missing(check, 3),
              "4 of 10 samples are missing: 000001, 000005, 000007 and 1 more; rerun array tasks "
              "1,3: sbatch --array=1,3 shards.sbatch, then merge.sbatch after it");
    EXPECT_THROW(check_dataset_shards(dir / "images", 4), Error);
    fs::remove_all(dir);
}

TEST(SlurmCheck, NamesTheMissingFramesAndTheirTasks) {
    const fs::path dir = fresh("check frames");
    const SlurmJob job = frames_job(dir, 1, 12, 6);
    fs::create_directories(dir / "frames");
    for (int f : {1, 2, 3, 4, 7, 8, 9, 10, 12}) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%04d.png", f);
        std::ofstream(dir / "frames" / name) << "png";
    }
    const ShardCheck check = check_frame_shards(job);
    EXPECT_EQ(check.total, 12u);
    EXPECT_EQ(check.missing, (std::vector<std::string>{(dir / "frames/f_0005.png").string(),
                                                       (dir / "frames/f_0006.png").string(),
                                                       (dir / "frames/f_0011.png").string()}));
    EXPECT_EQ(check.tasks, (std::vector<std::uint64_t>{2, 5}));
    const std::string line = describe_missing(check);
    EXPECT_NE(line.find("sbatch --array=2,5 shards.sbatch"), std::string::npos) << line;
    fs::remove_all(dir);
}

TEST(SlurmCheck, ManyTasksInARowAreOneRange) {
    ShardCheck check;
    check.what = "samples";
    check.total = 100;
    check.missing = {"a"};
    check.tasks = {0, 1, 2, 3, 7, 9, 10};
    EXPECT_NE(describe_missing(check).find("--array=0-3,7,9-10 "), std::string::npos)
        << describe_missing(check);
}
