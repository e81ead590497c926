#pragma once
// JSON job files (quadface/job_file.hpp). `quadface job JOB.json` runs one; `quadface render`
// calls run_job_file() when its only positional argument ends in .json.
#include <string>
#include <string_view>

namespace quadface::cli {

/// True for a path that names a job file (ends in .json).
bool is_job_file(std::string_view path);

/// Reads, validates and runs a job file; returns the command's exit code. Errors (from the file
/// or from the command) are Error with the message prefixed "file:line: ".
int run_job_file(const std::string& path);

} // namespace quadface::cli
