// The merge/check job's look at what the shards left (quadface/slurm.hpp; docs/cluster.md).
#include "quadface/slurm.hpp"

#include "quadface/dataset.hpp"
#include "quadface/frames.hpp"

#include <set>

namespace quadface {
namespace fs = std::filesystem;
namespace {

/// "1-3,7" for {1, 2, 3, 7}: sbatch's --array syntax, short even for many tasks in a row.
std::string array_ranges(const std::vector<std::uint64_t>& tasks) {
    std::string out;
    for (std::size_t i = 0; i < tasks.size();) {
        std::size_t j = i;
        while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1)
            ++j;
        out += (out.empty() ? "" : ",") + std::to_string(tasks[i]);
        if (j > i)
            out += "-" + std::to_string(tasks[j]);
        i = j + 1;
    }
    return out;
}

} // namespace

ShardCheck check_dataset_shards(const fs::path& dir, std::uint64_t shards) {
    const DatasetFolder folder = inspect_dataset(dir);
    ShardCheck check;
    check.what = "samples";
    check.total = folder.count;
    std::set<std::uint64_t> tasks;
    for (const std::uint64_t k : folder.missing) {
        check.missing.push_back(sample_name(k, folder.digits));
        tasks.insert(k % shards);
    }
    check.tasks.assign(tasks.begin(), tasks.end());
    return check;
}

ShardCheck check_frame_shards(const SlurmJob& job) {
    const FramePattern pattern(job.output.string());
    ShardCheck check;
    check.what = "frames";
    check.total = static_cast<std::uint64_t>(job.frame_count);
    for (std::uint64_t task = 0; task < job.shards; ++task) {
        const FrameSpan span = shard_frames(job, task);
        bool any = false;
        for (long long f = span.first; f <= span.last; ++f) {
            // Images are renamed into place when whole, so a file that is there is complete.
            const std::string name = pattern.resolve(f);
            std::error_code ec;
            if (!fs::is_regular_file(name, ec)) {
                check.missing.push_back(name);
                any = true;
            }
        }
        if (any)
            check.tasks.push_back(task);
    }
    return check;
}

std::string describe_missing(const ShardCheck& check, std::size_t shown) {
    std::string s = std::to_string(check.missing.size()) + " of " + std::to_string(check.total) +
                    " " + check.what + " are missing: ";
    for (std::size_t i = 0; i < check.missing.size() && i < shown; ++i) {
        s += (i == 0 ? "" : ", ") + check.missing[i];
    }
    if (check.missing.size() > shown) {
        s += " and " + std::to_string(check.missing.size() - shown) + " more";
    }
    const std::string tasks = array_ranges(check.tasks);
    // sbatch's --array on the command line overrides the script's: it reruns just those tasks,
    // also once the controller has forgotten them (scontrol requeue no longer can then).
    s += std::string("; rerun array task") + (check.tasks.size() > 1 ? "s " : " ") + tasks +
         ": sbatch --array=" + tasks + " shards.sbatch, then merge.sbatch after it";
    return s;
}

} // namespace quadface
