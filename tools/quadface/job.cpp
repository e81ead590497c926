// `quadface job JOB.json`: runs a JSON job file (format: engine/include/quadface/job_file.hpp).
#include "job.hpp"

#include "cli.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/interrupt.hpp"
#include "quadface/job_file.hpp"

namespace quadface::cli {

namespace {

// Commands that make no sense inside a job file.
bool is_job_type(std::string_view name) { return name != "job"; }

} // namespace

bool is_job_file(std::string_view path) {
    return path.size() > 5 && path.substr(path.size() - 5) == ".json";
}

int run_job_file(const std::string& path) {
    const std::string text = read_text_file(path);
    std::vector<std::string> types;
    for (const auto& [name, command] : commands()) {
        if (is_job_type(name)) {
            types.push_back(name);
        }
    }
    auto lookup = [](std::string_view name) -> std::optional<std::vector<JobOptionSpec>> {
        auto it = commands().find(std::string(name));
        if (it == commands().end() || !is_job_type(name)) {
            return std::nullopt;
        }
        std::vector<JobOptionSpec> spec;
        for (const auto& option : with_common_options(it->second.options)) {
            spec.push_back({option.name, option.takes_value, option.repeatable});
        }
        return spec;
    };
    const JobFile job = parse_job_file(text, path, lookup, types);
    for (const auto& input : job.inputs) {
        if (job.command == "render" && is_job_file(input)) {
            throw_input(path + ":" + std::to_string(job.inputs_line) +
                        ": a job file cannot run another job file (" + input + ")");
        }
    }
    const Command& command = commands().at(job.command);
    try {
        const Args args(job.argv, with_common_options(command.options));
        return command.run(args);
    } catch (const Interrupted&) {
        throw;
    } catch (const Error& e) {
        throw Error(e.kind(), job.locate(e.what()));
    }
}

namespace {

int run_job(const Args& args) {
    if (args.positional().size() != 1 || !is_job_file(args.positional().front())) {
        throw_usage("expected one job file (JOB.json)");
    }
    return run_job_file(args.positional().front());
}

const Registrar job_command({
    "job",
    "run a JSON job file (sheet, turntable, play, crowd, ...)",
    "quadface job JOB.json",
    {},
    run_job,
});

} // namespace

} // namespace quadface::cli
