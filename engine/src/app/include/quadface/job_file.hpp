#pragma once
// JSON job files (DESIGN.md "Files": every CLI flag has a job-file key; errors name file:line).
//
//   {
//     "version": 1,
//     "command": "turntable",          // the job type: a quadface subcommand
//     "description": "free text",      // optional, ignored
//     "inputs": ["in.fap"],            // optional: the command's positional arguments
//     "expression": "joy",             // any option of the command, by its long name
//     "frame-count": 120,              // '-' or '_' both work: "frame_count"
//     "frames": "1-120x2",
//     "quiet": true                    // flags take true/false
//   }
//
// A number is passed as the option's text; a list passes a repeatable option once per item and
// joins other options' items with ',' ("t": [0.25, 0.5] is --t 0.25,0.5). Relative paths mean
// what they mean on the command line: relative to the current directory.
//
// nlohmann::json keeps no source positions, so a small scanner over the (already validated)
// text records the line of every top-level key; errors found later by the command are mapped
// back to the key they name (locate()).
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

struct JobOptionSpec {
    std::string name; ///< long option name, without "--"
    bool takes_value = true;
    bool repeatable = false;
};

struct JobFile {
    std::string source;
    std::string command;
    /// Arguments for the command's option parser: options first, then "--" and the inputs.
    std::vector<std::string> argv;
    std::vector<std::string> inputs;
    std::size_t command_line = 1;
    std::size_t inputs_line = 1;
    std::map<std::string, std::size_t, std::less<>> option_lines; ///< option name -> line

    /// `message` prefixed with "source:line: " for the key it names ("--fps", "'--fps'" or an
    /// input path), or with "source: " when it names none.
    std::string locate(const std::string& message) const;
};

/// Options of a job type, or nullopt when `command` is no job type.
using JobSpecLookup =
    std::function<std::optional<std::vector<JobOptionSpec>>(std::string_view command)>;

/// Parses and validates a job file. Malformed JSON, a missing or unknown "command", unknown keys,
/// duplicate keys and values of the wrong type are Error(Input) "source:line: problem".
JobFile parse_job_file(std::string_view text, std::string_view source, const JobSpecLookup& specs,
                       const std::vector<std::string>& job_types);

} // namespace quadface
