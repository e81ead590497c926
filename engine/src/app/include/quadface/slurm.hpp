#pragma once
// Slurm array jobs (issue 20; docs/cluster.md): a dataset or a frame sequence split into N shards,
// one array task per shard, and a merge/check job that runs after them and fails, naming what
// is missing, unless every sample or frame is there. Nothing here knows a command-line flag: the
// front end (tools/quadface/slurm.cpp) fills a SlurmJob and adds its flags to the errors.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// When the merge/check job may start. Slurm 22.05's afterok on an array is never satisfied
/// once one task has failed or been cancelled, even after that task is requeued and succeeds
/// (measured on the local cluster, docs/cluster.md); the merge job then waits forever and never
/// says what is missing. afterany starts it when every task has ended, and it fails itself when
/// something is missing.
enum class MergeAfter { Any, Ok };

struct SlurmJob {
    enum class Kind { Dataset, Frames };
    Kind kind = Kind::Dataset;
    /// The binary every job runs (absolute: the nodes have no PATH of ours).
    std::string quadface;
    /// What each array task runs after the binary, without its shard selection: e.g. {"dataset",
    /// SPEC, "-o", DIR, ...forwarded options}. The task appends "--shard I/N" (Dataset) or
    /// "--frames A-B" (Frames).
    std::vector<std::string> task_arguments;
    std::filesystem::path workdir;  ///< --chdir of every job (relative paths resolve from it)
    std::filesystem::path jobs_dir; ///< the scripts, and logs/ for their output
    std::filesystem::path output;   ///< the dataset folder, or the frame pattern (absolute)
    std::string name = "quadface";  ///< job name; the merge job is NAME-merge
    std::uint64_t shards = 1;
    long long first_frame = 1; ///< Frames: the sequence is first_frame .. first_frame+count-1
    long long frame_count = 0;
    std::string partition;      ///< "" = the cluster's default partition
    std::string time;           ///< "" = the partition's default limit; else [D-]HH:MM:SS
    unsigned gpus_per_task = 0; ///< 0 = none requested
    MergeAfter merge_after = MergeAfter::Any;
};

/// Error(Usage) for what Slurm would take wrongly or refuse later: shards < 1 or more than
/// 1'000'000, more shards than frames, a time that is not [D-]HH:MM:SS, a partition name with
/// characters Slurm does not allow, a relative path, a path an #SBATCH line cannot carry (a
/// newline, '"' or '\').
void check_slurm_job(const SlurmJob& job);

/// `text` as one word for bash: unchanged when it holds only safe characters, else in single
/// quotes (a ' inside becomes '\'').
std::string shell_quote(std::string_view text);

/// A path as the value of an #SBATCH option: its '%' doubled (Slurm's file-name patterns),
/// then "/" + `pattern` (Slurm's own %-pattern, e.g. "%x-%j.out") when one is given, in double
/// quotes when it holds a space (sbatch splits #SBATCH lines on white space).
std::string sbatch_path(const std::filesystem::path& path, std::string_view pattern = {});

/// The frames of shard `index` of a Frames job: contiguous, as equal as can be, together
/// exactly first_frame .. first_frame+frame_count-1. The shard script computes the same bounds
/// in bash: first + index*count/shards .. first + (index+1)*count/shards - 1.
struct FrameSpan {
    long long first = 0, last = -1; ///< empty when last < first
};
FrameSpan shard_frames(const SlurmJob& job, std::uint64_t index);

/// The array job: one task per shard, requeueable, its output in jobs_dir/logs.
std::string shards_script(const SlurmJob& job);
/// The merge/check job: `quadface slurm --merge DIR` or `--check PATTERN` with the job's
/// shards, frames and so on.
std::string merge_script(const SlurmJob& job);
/// Submits the array job, then the merge job with its dependency; cancels the array when the
/// second submission is refused.
std::string submit_script(const SlurmJob& job);

/// The dependency option of the merge job on the array job `array_id`.
std::string merge_dependency(const SlurmJob& job, std::string_view array_id);

struct SlurmFiles {
    std::filesystem::path shards, merge, submit, logs;
};
/// The scripts' paths in jobs_dir (nothing is written).
SlurmFiles slurm_files(const SlurmJob& job);
/// Writes the three scripts (atomically, executable) and makes logs/. Error(Output) on failure.
SlurmFiles write_slurm_scripts(const SlurmJob& job);

/// What a submission got: the job ids sbatch printed.
struct SlurmSubmission {
    std::string array_id, merge_id;
};
/// Runs sbatch on the two scripts. Error(Usage) when sbatch is not on PATH; Error(Runtime)
/// naming the script and sbatch's own message when the cluster refuses one (the array job, if
/// it was accepted, is cancelled again: a refused merge job leaves nothing queued).
SlurmSubmission submit_slurm_job(const SlurmJob& job, const SlurmFiles& files);

/// Where sbatch is, or Error(Usage) saying it is not on PATH.
std::string find_sbatch();

/// What the merge/check job found: every sample or frame there, or which are missing and
/// which array tasks hold them.
struct ShardCheck {
    std::string what; ///< "samples" or "frames"
    std::uint64_t total = 0;
    std::vector<std::string> missing; ///< sample names ("000005") or frame files, in order
    std::vector<std::uint64_t> tasks; ///< the array task ids that hold them, ascending
};
/// Samples k of the dataset folder `dir` are in task k mod shards. Error(Input) when `dir`
/// holds no dataset.
ShardCheck check_dataset_shards(const std::filesystem::path& dir, std::uint64_t shards);
/// The frames of a Frames job's pattern (job.output), split as shard_frames splits them.
ShardCheck check_frame_shards(const SlurmJob& job);
/// "N of M samples are missing: a, b, ... (array tasks 1, 3: requeue them, ...)": the first
/// `shown` by name, the tasks and how to resume.
std::string describe_missing(const ShardCheck& check, std::size_t shown = 20);

} // namespace quadface
