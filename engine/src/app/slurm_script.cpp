// The sbatch scripts of a sharded job (quadface/slurm.hpp; docs/cluster.md).
#include "quadface/slurm.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <cctype>
#include <sys/stat.h>

namespace quadface {
namespace fs = std::filesystem;
namespace {

constexpr std::uint64_t max_shards = 1'000'000;

bool all_digits(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c)) != 0;
    });
}

/// Slurm's "[D-]HH:MM:SS" with minutes and seconds below 60.
bool time_limit_ok(std::string_view t) {
    if (const auto dash = t.find('-'); dash != std::string_view::npos) {
        if (!all_digits(t.substr(0, dash)))
            return false;
        t = t.substr(dash + 1);
    }
    if (t.size() < 8 || t[t.size() - 3] != ':' || t[t.size() - 6] != ':')
        return false;
    const auto h = t.substr(0, t.size() - 6), m = t.substr(t.size() - 5, 2),
               s = t.substr(t.size() - 2);
    return all_digits(h) && all_digits(m) && all_digits(s) && m[0] < '6' && s[0] < '6';
}

void check_path(const fs::path& path, std::string_view what) {
    const std::string text = path.string();
    if (!path.is_absolute()) {
        throw_usage(std::string(what) + " '" + text + "' is not an absolute path");
    }
    if (text.find_first_of("\n\r\"\\") != std::string::npos) {
        throw_usage(std::string(what) + " '" + text +
                    "' holds a newline, '\"' or '\\', which an #SBATCH line cannot carry");
    }
}

std::string command_line(const SlurmJob& job, const std::vector<std::string>& arguments) {
    std::string line = shell_quote(job.quadface);
    for (const auto& a : arguments) {
        line += " " + shell_quote(a);
    }
    return line;
}

/// The #SBATCH lines both jobs share.
std::string common_options(const SlurmJob& job) {
    std::string s = "#SBATCH --ntasks=1\n#SBATCH --chdir=" + sbatch_path(job.workdir) + "\n";
    if (!job.partition.empty())
        s += "#SBATCH --partition=" + job.partition + "\n";
    if (!job.time.empty())
        s += "#SBATCH --time=" + job.time + "\n";
    return s;
}

std::string what_it_renders(const SlurmJob& job) {
    if (job.kind == SlurmJob::Kind::Dataset) {
        return "the dataset " + job.output.string();
    }
    return "frames " + std::to_string(job.first_frame) + "-" +
           std::to_string(job.first_frame + job.frame_count - 1) + " of " + job.output.string();
}

} // namespace

void check_slurm_job(const SlurmJob& job) {
    if (job.shards < 1 || job.shards > max_shards) {
        throw_usage("shards: " + std::to_string(job.shards) + " is not in 1 .. " +
                    std::to_string(max_shards));
    }
    if (job.kind == SlurmJob::Kind::Frames) {
        if (job.frame_count < 1) {
            throw_usage("the sequence has no frames to split");
        }
        if (job.shards > static_cast<std::uint64_t>(job.frame_count)) {
            throw_usage("shards: " + std::to_string(job.shards) + " shards for " +
                        std::to_string(job.frame_count) + " frames leave some shards empty");
        }
    }
    if (!job.time.empty() && !time_limit_ok(job.time)) {
        throw_usage("time: '" + job.time + "' is not HH:MM:SS or D-HH:MM:SS");
    }
    const bool partition_ok = std::all_of(job.partition.begin(), job.partition.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' ||
               c == '.' || c == ',';
    });
    if (!partition_ok) {
        throw_usage("partition: '" + job.partition +
                    "' is not a partition name (letters, digits, '_', '-', '.'; ',' between "
                    "names)");
    }
    check_path(job.quadface, "the quadface binary");
    check_path(job.workdir, "the working folder");
    check_path(job.jobs_dir, "the scripts folder");
    check_path(job.output, "the output");
}

std::string shell_quote(std::string_view text) {
    const bool safe = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
               std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
    });
    if (safe)
        return std::string(text);
    std::string out = "'";
    for (const char c : text) {
        if (c == '\'') {
            out += "'\\''";
        } else {
            out += c;
        }
    }
    return out + "'";
}

std::string sbatch_path(const fs::path& path, std::string_view pattern) {
    std::string out;
    for (const char c : path.string()) {
        out += c;
        if (c == '%')
            out += '%';
    }
    if (!pattern.empty())
        out += "/" + std::string(pattern);
    return out.find_first_of(" \t") == std::string::npos ? out : "\"" + out + "\"";
}

FrameSpan shard_frames(const SlurmJob& job, std::uint64_t index) {
    // The bash of shards_script computes the same with 64-bit arithmetic.
    const auto count = static_cast<std::uint64_t>(job.frame_count);
    const auto begin = static_cast<long long>(index * count / job.shards);
    const auto end = static_cast<long long>((index + 1) * count / job.shards);
    return {job.first_frame + begin, job.first_frame + end - 1};
}

std::string shards_script(const SlurmJob& job) {
    const bool dataset = job.kind == SlurmJob::Kind::Dataset;
    const std::string n = std::to_string(job.shards);
    std::string s = "#!/bin/bash\n";
    s += "# " + what_it_renders(job) + " as a Slurm array job of " + n +
         " tasks (docs/cluster.md).\n";
    s += dataset ? "# Task I renders the samples k = I (mod " + n +
                       "), each written atomically: a sample\n"
                       "# is complete once its label exists, and a requeued task (scontrol "
                       "requeue, or the cluster\n# after a node failure) skips the samples it "
                       "already wrote.\n"
                 : "# Task I renders one contiguous range of frames, each image written "
                   "atomically; a requeued\n# task (scontrol requeue, or the cluster after a "
                   "node failure) renders its range again.\n";
    s += "# submit.sh submits it and then merge.sbatch, which runs once every task has ended and "
         "fails,\n# naming what is missing, unless all is there.\n";
    s += "#SBATCH --job-name=" + job.name + "\n";
    s += "#SBATCH --array=0-" + std::to_string(job.shards - 1) + "\n";
    s += "#SBATCH --requeue\n";
    s += common_options(job);
    s += "#SBATCH --output=" + sbatch_path(job.jobs_dir / "logs", "%x-%A_%a.out") + "\n";
    s += "#SBATCH --open-mode=append\n"; // a requeued task's log keeps the first run's lines
    if (job.gpus_per_task > 0) {
        s += "#SBATCH --gpus-per-task=" + std::to_string(job.gpus_per_task) + "\n";
    }
    s += "set -euo pipefail\n";
    s += "shards=" + n + "\n";
    s += "task=${SLURM_ARRAY_TASK_ID:?this is an array job: submit it with sbatch}\n";
    std::vector<std::string> arguments = job.task_arguments;
    std::string selection;
    if (dataset) {
        selection = " --shard \"$task/$shards\"";
    } else {
        s += "first=" + std::to_string(job.first_frame) + "\n";
        s += "count=" + std::to_string(job.frame_count) + "\n";
        s += "from=$((first + task * count / shards))\n";
        s += "to=$((first + (task + 1) * count / shards - 1))\n";
        selection = " --frames \"$from-$to\"";
    }
    s += "echo \"quadface: task $task of $shards on $(hostname), restart "
         "${SLURM_RESTART_COUNT:-0}\" >&2\n";
    s += "exec " + command_line(job, arguments) + selection + "\n";
    return s;
}

std::string merge_script(const SlurmJob& job) {
    const bool dataset = job.kind == SlurmJob::Kind::Dataset;
    std::string s = "#!/bin/bash\n";
    s += "# The merge/check job of " + what_it_renders(job) + " (docs/cluster.md).\n";
    s += "# submit.sh starts it after every task of shards.sbatch has ended (" +
         merge_dependency(job, "ARRAY") + ").\n";
    s += dataset ? "# It writes manifest.jsonl and landmarks.csv when every sample is there; "
                   "else it names the\n# missing samples and their tasks and fails (exit 1), "
                   "writing nothing.\n"
                 : "# It fails (exit 1) naming the missing frames and their tasks unless every "
                   "frame is there.\n";
    s += "#SBATCH --job-name=" + job.name + "-merge\n";
    s += common_options(job);
    s += "#SBATCH --output=" + sbatch_path(job.jobs_dir / "logs", "%x-%j.out") + "\n";
    s += "set -euo pipefail\n";
    std::vector<std::string> arguments{"slurm"};
    if (dataset) {
        arguments.insert(arguments.end(), {"--merge", job.output.string()});
    } else {
        arguments.insert(arguments.end(),
                         {"--check", job.output.string(), "--frames",
                          std::to_string(job.first_frame) + "-" +
                              std::to_string(job.first_frame + job.frame_count - 1)});
    }
    arguments.insert(arguments.end(), {"--shards", std::to_string(job.shards)});
    s += "exec " + command_line(job, arguments) + "\n";
    return s;
}

std::string merge_dependency(const SlurmJob& job, std::string_view array_id) {
    return std::string("--dependency=") +
           (job.merge_after == MergeAfter::Ok ? "afterok:" : "afterany:") + std::string(array_id);
}

std::string submit_script(const SlurmJob& job) {
    const SlurmFiles files = slurm_files(job);
    std::string s = "#!/bin/bash\n";
    s += "# Submits " + what_it_renders(job) + ": shards.sbatch (" + std::to_string(job.shards) +
         " array tasks), then merge.sbatch\n";
    s += "# to run after them. Prints the two job ids. (quadface slurm --submit does the same.)\n";
    s += "set -euo pipefail\n";
    s += "array=$(sbatch --parsable " + shell_quote(files.shards.string()) + ")\n";
    s += "array=${array%%;*}\n";
    s += "if ! merge=$(sbatch --parsable " + merge_dependency(job, "\"$array\"") + " " +
         shell_quote(files.merge.string()) + "); then\n";
    s += "  scancel \"$array\" || true\n";
    s += "  echo \"submit.sh: the merge job was refused; array job $array is cancelled\" >&2\n";
    s += "  exit 1\n";
    s += "fi\n";
    s += "echo \"array job $array, merge job ${merge%%;*}\"\n";
    return s;
}

SlurmFiles slurm_files(const SlurmJob& job) {
    return {job.jobs_dir / "shards.sbatch", job.jobs_dir / "merge.sbatch",
            job.jobs_dir / "submit.sh", job.jobs_dir / "logs"};
}

SlurmFiles write_slurm_scripts(const SlurmJob& job) {
    check_slurm_job(job);
    const SlurmFiles files = slurm_files(job);
    const std::pair<const fs::path*, std::string> scripts[] = {{&files.shards, shards_script(job)},
                                                               {&files.merge, merge_script(job)},
                                                               {&files.submit, submit_script(job)}};
    for (const auto& [path, text] : scripts) {
        write_file_atomically(*path, text);
        if (::chmod(path->c_str(), 0755) != 0) {
            throw Error(ErrorKind::Output, path->string() + ": cannot make it executable");
        }
    }
    // sbatch does not make the folder of --output: without it a task's log is lost silently.
    std::error_code ec;
    fs::create_directories(files.logs, ec);
    if (ec) {
        throw Error(ErrorKind::Output, files.logs.string() + ": cannot create: " + ec.message());
    }
    return files;
}

} // namespace quadface
