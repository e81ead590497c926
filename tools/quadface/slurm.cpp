// `quadface slurm`: a dataset, a FAP stream or a turntable as a Slurm array job of N shards plus
// a merge/check job after it (issue 20; docs/cluster.md). engine/src/app/slurm*.cpp writes the
// scripts, submits them and checks what the shards left.
//
//   quadface slurm [dataset] SPEC.json -o DIR --shards N [options] [-- dataset options]
//   quadface slurm play IN.fap -o frame_####.png --shards N [options] [-- play options]
//   quadface slurm turntable -o turn_####.png --shards N [options] [-- turntable options]
//   quadface slurm --merge DIR --shards N        (the merge job of a dataset)
//   quadface slurm --check PATTERN --frames A-B --shards N   (the check job of frames)
#include "cli.hpp"
#include "scene.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/dataset.hpp"
#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"
#include "quadface/frames.hpp"
#include "quadface/image_io.hpp"
#include "quadface/slurm.hpp"

#include <iostream>

namespace quadface::cli {
namespace {
namespace fs = std::filesystem;

std::uint64_t shard_count(const Args& args) {
    if (!args.has("shards"))
        throw_usage("--shards N is required (the number of array tasks)");
    const long long n = parse_int(*args.get("shards"), "--shards");
    if (n < 1)
        throw_usage("--shards " + std::to_string(n) + ": N must be at least 1");
    return static_cast<std::uint64_t>(n);
}

/// The contiguous range A-B of --frames.
std::pair<long long, long long> frame_span(const std::string& text) {
    const std::vector<long long> frames = parse_frame_range(text);
    for (std::size_t i = 1; i < frames.size(); ++i) {
        if (frames[i] != frames[i - 1] + 1) {
            throw_usage("--frames " + text + ": shards split one contiguous range A-B");
        }
    }
    return {frames.front(), frames.back()};
}

/// Errors of the engine name the SlurmJob field; the command line names its flag.
template <typename Run> auto with_flags(Run&& run) -> decltype(run()) {
    try {
        return run();
    } catch (const Error& e) {
        const std::string what = e.what();
        for (const char* field : {"shards", "time", "partition"}) {
            if (what.rfind(std::string(field) + ": ", 0) == 0) {
                throw Error(e.kind(), "--" + what);
            }
        }
        throw;
    }
}

int run_merge(const Args& args) {
    const std::string dir = *args.get("merge");
    const std::uint64_t shards = shard_count(args);
    const ShardCheck check = check_dataset_shards(dir, shards);
    if (!check.missing.empty()) {
        // A shard that failed is a failure of the run, not of the input: exit 1.
        throw Error(ErrorKind::Runtime,
                    dir + ": " + describe_missing(check) + "; nothing was merged");
    }
    merge_dataset(dir);
    print_report(args, {{"command", "slurm"}, {"merged", dir}, {"samples", check.total}},
                 "slurm: all " + std::to_string(check.total) + " samples of " + dir +
                     " are there; wrote manifest.jsonl and landmarks.csv");
    return 0;
}

int run_check(const Args& args) {
    SlurmJob job;
    job.kind = SlurmJob::Kind::Frames;
    job.output = *args.get("check");
    job.shards = shard_count(args);
    if (!args.has("frames"))
        throw_usage("--check PATTERN needs --frames A-B");
    const auto [first, last] = frame_span(*args.get("frames"));
    job.first_frame = first;
    job.frame_count = last - first + 1;
    FramePattern(job.output.string()).require_placeholder("--check");
    with_flags([&] {
        if (job.shards > static_cast<std::uint64_t>(job.frame_count)) {
            throw_usage("shards: " + std::to_string(job.shards) + " shards for " +
                        std::to_string(job.frame_count) + " frames");
        }
    });
    const ShardCheck check = check_frame_shards(job);
    if (!check.missing.empty()) {
        throw Error(ErrorKind::Runtime, job.output.string() + ": " + describe_missing(check));
    }
    print_report(args, {{"command", "slurm"}, {"checked", job.output}, {"frames", check.total}},
                 "slurm: all " + std::to_string(check.total) + " frames of " + job.output.string() +
                     " are there");
    return 0;
}

/// The forwarded options (after "--"), parsed with the subcommand's own options so that a typo
/// fails here rather than in every task on the cluster.
Args forwarded_args(const std::string& command, const std::vector<std::string>& rest,
                    std::initializer_list<const char*> owned) {
    const Command& target = commands().at(command);
    Args parsed = [&] {
        try {
            return Args(rest, with_common_options(target.options));
        } catch (const Error& e) {
            throw Error(e.kind(), std::string("after --, for ") + command + ": " + e.what());
        }
    }();
    if (!parsed.positional().empty()) {
        throw_usage("unexpected argument '" + parsed.positional().front() + "' (options for " +
                    command + " go after --)");
    }
    if (parsed.has("video")) {
        throw_usage("after --: --video: the shards write image sequences; join the frames "
                    "with ffmpeg when the check job has passed (docs/cluster.md)");
    }
    for (const char* key : owned) {
        if (parsed.has(key)) {
            throw_usage(std::string("after --: --") + key + " is set by quadface slurm for " +
                        command + " (each task gets its own)");
        }
    }
    return parsed;
}

/// Checks the dataset before anything is written or submitted: the spec, its names, the folder.
void check_dataset(const std::string& spec_path, const fs::path& dir, std::uint64_t shards,
                   const Args& options) {
    const DatasetSpec spec = read_dataset_spec(spec_path);
    if (shards > spec.count) {
        throw_usage("--shards " + std::to_string(shards) + ": more shards than the " +
                    std::to_string(spec.count) + " samples of " + spec_path);
    }
    DatasetRun run;
    run.dir = dir;
    run.shard_count = shards;
    run.force = options.has("force");
    check_dataset_run(spec, run);
    std::vector<std::string> argv;
    for (const char* key : {"head", "fdt"}) {
        if (auto v = options.get(key)) {
            argv.insert(argv.end(), {std::string("--") + key, *v});
        } else if (std::string_view(key) == "head" && !spec.head.empty()) {
            argv.insert(argv.end(), {"--head", spec.head});
        } else if (std::string_view(key) == "fdt" && !spec.fdt.empty()) {
            argv.insert(argv.end(), {"--fdt", spec.fdt});
        }
    }
    const Args scene_args(argv, with_common_options(scene_options({})));
    const HeadAsset head = load_scene_head(scene_args);
    check_dataset_names(spec, load_scene_expressions(scene_args), head.identity, head.name);
}

/// The output pattern of a frame job: a placeholder, an image extension, a writable place.
void check_pattern(const fs::path& pattern, long long first) {
    const FramePattern frames(pattern.string());
    frames.require_placeholder("-o");
    check_image_extension(frames.resolve(first));
    check_output_path(frames.resolve(first));
}

SlurmJob make_job(const Args& args) {
    std::vector<std::string> positional = args.positional();
    std::string kind = "dataset";
    if (!positional.empty() && (positional.front() == "dataset" || positional.front() == "play" ||
                                positional.front() == "turntable")) {
        kind = positional.front();
        positional.erase(positional.begin());
    }
    SlurmJob job;
    job.shards = shard_count(args);
    job.quadface = fs::read_symlink("/proc/self/exe").string();
    job.workdir = fs::current_path();
    job.name = "quadface-" + kind;
    const std::string output = args.get_or("output", "");
    if (output.empty()) {
        throw_usage(kind == "dataset" ? "-o DIR is required (the dataset folder)"
                                      : "-o PATTERN is required (e.g. frames/f_####.png)");
    }
    job.output = fs::absolute(output);
    const bool needs_input = kind != "turntable";
    if (needs_input && positional.empty()) {
        throw_usage(kind == "play" ? "expected the FAP stream: quadface slurm play IN.fap ..."
                                   : "expected one SPEC.json");
    }
    const std::string input = needs_input ? fs::absolute(positional.front()).string() : "";
    const std::vector<std::string> rest(positional.begin() + (needs_input ? 1 : 0),
                                        positional.end());
    if (kind == "dataset") {
        if (args.has("frames"))
            throw_usage("--frames is for play and turntable jobs");
        const Args options = forwarded_args("dataset", rest, {"output", "shard", "merge", "help"});
        check_dataset(input, job.output, job.shards, options);
        job.task_arguments = {"dataset", input, "-o", job.output.string()};
    } else {
        job.kind = SlurmJob::Kind::Frames;
        const Args options = forwarded_args(kind, rest, {"output", "frames", "help"});
        long long total = 0;
        if (kind == "play") {
            total = static_cast<long long>(read_fap_stream(input).frames.size());
            if (total == 0)
                throw_input(input + ": the stream has no frames");
            job.task_arguments = {"play", input, "-o", job.output.string()};
        } else {
            total = options.get_int("frame-count", 120, 1, 1'000'000);
            job.task_arguments = {"turntable", "-o", job.output.string()};
        }
        job.first_frame = 1;
        job.frame_count = total;
        if (auto frames = args.get("frames")) {
            const auto [first, last] = frame_span(*frames);
            if (first < 1 || last > total) {
                throw_usage("--frames " + *frames + ": outside the job's frames 1-" +
                            std::to_string(total));
            }
            job.first_frame = first;
            job.frame_count = last - first + 1;
        }
        check_pattern(job.output, job.first_frame);
    }
    job.task_arguments.insert(job.task_arguments.end(), rest.begin(), rest.end());
    job.jobs_dir = fs::absolute(args.get_or(
        "scripts",
        ((kind == "dataset" ? job.output : job.output.parent_path()) / "slurm").string()));
    job.partition = args.get_or("partition", "");
    job.time = args.get_or("time", "");
    job.gpus_per_task = static_cast<unsigned>(args.get_int("gpus-per-task", 0, 0, 64));
    const std::string after = args.get_or("merge-after", "any");
    if (after != "any" && after != "ok") {
        throw_usage("--merge-after: '" + after + "' is not any or ok");
    }
    job.merge_after = after == "ok" ? MergeAfter::Ok : MergeAfter::Any;
    with_flags([&] { check_slurm_job(job); });
    return job;
}

int run_slurm(const Args& args) {
    if (args.has("merge") || args.has("check")) {
        if (args.has("merge") && args.has("check"))
            throw_usage("--merge or --check, not both");
        if (!args.positional().empty() || args.has("output") || args.has("submit")) {
            throw_usage("--merge/--check take no spec, -o or --submit");
        }
        return args.has("merge") ? run_merge(args) : run_check(args);
    }
    const SlurmJob job = make_job(args);
    const bool submit = args.has("submit");
    if (submit)
        find_sbatch(); // before anything is written
    // What did not exist before: a refused submission takes it away again.
    std::vector<fs::path> made;
    for (fs::path p = job.jobs_dir; !p.empty() && !fs::exists(p); p = p.parent_path()) {
        made.push_back(p);
    }
    const SlurmFiles files = write_slurm_scripts(job);
    nlohmann::json report{
        {"command", "slurm"},
        {"shards", job.shards},
        {"scripts", {{"shards", files.shards}, {"merge", files.merge}, {"submit", files.submit}}},
        {"logs", files.logs}};
    if (!submit) {
        print_report(args, report,
                     "slurm: wrote " + files.shards.string() + " (" + std::to_string(job.shards) +
                         " array tasks) and " + files.merge.string() + "; submit both with " +
                         files.submit.string());
        return 0;
    }
    SlurmSubmission ids;
    try {
        ids = submit_slurm_job(job, files);
    } catch (const Error&) {
        std::error_code ec;
        for (const fs::path& p : {files.shards, files.merge, files.submit, files.logs}) {
            fs::remove(p, ec);
        }
        for (const fs::path& p : made)
            fs::remove(p, ec); // innermost first; only if empty
        throw;
    }
    report["array_job"] = ids.array_id;
    report["merge_job"] = ids.merge_id;
    if (args.has("json")) {
        std::cout << report.dump(2) << "\n";
    } else {
        // On stdout: the ids are what a script that submits wants to read.
        std::cout << "array job " << ids.array_id << " (tasks 0-" << job.shards - 1
                  << "), merge job " << ids.merge_id << " (after them; logs in "
                  << files.logs.string() << ")\n";
    }
    return 0;
}

const Registrar slurm_command{Command{
    "slurm",
    "split a dataset, FAP stream or turntable into a Slurm array job plus a merge/check job",
    "quadface slurm [dataset] SPEC.json -o DIR --shards N [--submit] [-- dataset options] | "
    "quadface slurm play IN.fap|turntable -o f_####.png --shards N [-- options] | "
    "quadface slurm --merge DIR --shards N | quadface slurm --check PATTERN --frames A-B "
    "--shards N",
    {
        {"output", true, "the dataset folder, or the frame pattern of play/turntable"},
        {"shards", true,
         "N: the array tasks (dataset: task I renders k = I mod N; frames: "
         "contiguous ranges)"},
        {"partition", true, "the Slurm partition (default: the cluster's)"},
        {"time", true, "time limit of each task, HH:MM:SS or D-HH:MM:SS"},
        {"gpus-per-task", true, "G GPUs for each task (--gpus-per-task; the cluster's GRES)"},
        {"submit", false, "submit both jobs with sbatch and print their ids"},
        {"scripts", true,
         "where the scripts and logs/ go (default DIR/slurm, or the frames' "
         "folder/slurm)"},
        {"merge-after", true,
         "any (default): the merge job starts when every task has ended "
         "and fails naming what is missing; ok: only when all succeeded"},
        {"frames", true, "A-B: the frames to split (play, turntable) or to check (--check)"},
        {"merge", true, "DIR: the merge job: check every sample, then write the manifest"},
        {"check", true, "PATTERN: the check job of a frame job: every frame there"},
    },
    run_slurm,
}};

} // namespace
} // namespace quadface::cli
