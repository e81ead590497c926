#pragma once
// Outputs are written to a temporary name beside the target and renamed into place, so a failed
// or interrupted run never leaves a half-written file (DESIGN.md "Files").
#include <filesystem>
#include <functional>
#include <string_view>

namespace quadface {

/// Writes `contents` to `path` atomically, creating missing parent folders. Throws Error(Output)
/// naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// Calls `write(temp_path)` to produce the file at a temporary path in the same directory, then
/// renames it onto `path`. If `write` throws, the temporary file is removed and the error rethrown.
void write_atomically_via(const std::filesystem::path& path,
                          const std::function<void(const std::filesystem::path&)>& write);

/// Checks up front that `path` can be created: `path` is not a directory, and the nearest of its
/// folders that exists is a directory that takes new files (missing folders below it are fine:
/// the writers create them). Creates nothing. Throws Error(Output) naming the path and problem.
void check_output_path(const std::filesystem::path& path);

/// Creates the missing folders above `path` (the writers call it just before writing, so that
/// nothing is made for a run that fails earlier). Throws Error(Output) when they cannot be made.
void create_output_parent(const std::filesystem::path& path);

/// Reads a whole file. Throws Error(Input) naming the path when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

} // namespace quadface
