// JSON job files: every rejection is an Error(Input) naming the file; an accepted job's
// arguments all come from keys the command knows, and locate() names the file for any message.
#include "fuzz_support.hpp"

#include "io/json_reader.hpp"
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
    const JsonDocument doc = JsonDocument::parse(text, "x.json");
    for (const auto& [key, value] : doc.root().json().items()) {
        fuzz::require(doc.line_of(key) >= 1, "a top-level key has no line");
    }
    return 0;
}
