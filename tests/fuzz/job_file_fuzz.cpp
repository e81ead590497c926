// JSON job files: every rejection is an Error(Input) naming the file; an accepted job's
// arguments all come from keys the command knows, and locate() names the file for any message.
#include "fuzz_support.hpp"

#include "quadface/job_file.hpp"

namespace {

const std::vector<std::string> job_types{"sheet", "turntable", "play"};

// The shape of the real commands' options: values, flags, repeatable values.
std::optional<std::vector<quadface::JobOptionSpec>> lookup(std::string_view command) {
    if (command == "turntable" || command == "play") {
        return std::vector<quadface::JobOptionSpec>{
            {"output", true, false}, {"frame-count", true, false}, {"fps", true, false},
            {"t", true, false},      {"expression", true, true},   {"frames", true, false},
            {"video", false, false}, {"quiet", false, false},      {"json", false, false},
            {"help", false, false}};
    }
    if (command == "sheet") {
        return std::vector<quadface::JobOptionSpec>{{"output", true, false},
                                                    {"t", true, true}};
    }
    return std::nullopt;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    JobFile job;
    if (!fuzz::accepted("x.json",
                        [&] { job = parse_job_file(text, "x.json", lookup, job_types); })) {
        return 0;
    }
    fuzz::require(lookup(job.command).has_value(), "accepted an unknown job type");
    fuzz::require(job.locate("--fps: bad").find("x.json") != std::string::npos,
                  "locate() lost the file name");
    fuzz::require(job.locate(job.inputs.empty() ? "x" : job.inputs.front()).find("x.json") !=
                      std::string::npos,
                  "locate() lost the file name");
    const auto keys = top_level_key_lines(text);
    for (const auto& [key, line] : keys) {
        fuzz::require(line >= 1, "a key line is 0");
    }
    return 0;
}
