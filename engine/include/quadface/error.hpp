#pragma once
// Errors raised by the engine. The engine never exits; tools map ErrorKind to exit codes
// (DESIGN.md: 0 ok, 1 runtime failure, 2 usage or bad input, 3 no usable Vulkan device).
#include <stdexcept>
#include <string>

namespace quadface {

enum class ErrorKind {
    Usage,   ///< bad command line or parameter value (exit 2)
    Input,   ///< missing or malformed input file or value (exit 2)
    Output,  ///< output cannot be written (exit 2: the user named an unwritable place)
    Device,  ///< no usable Vulkan device or feature (exit 3)
    Runtime, ///< anything that failed while running on valid input (exit 1)
};

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const noexcept { return kind_; }

private:
    ErrorKind kind_;
};

/// The process exit code documented for an error kind.
constexpr int exit_code_for(ErrorKind kind) noexcept {
    switch (kind) {
    case ErrorKind::Usage:
    case ErrorKind::Input:
    case ErrorKind::Output:
        return 2;
    case ErrorKind::Device:
        return 3;
    case ErrorKind::Runtime:
        return 1;
    }
    return 1;
}

[[noreturn]] inline void throw_input(const std::string& message) {
    throw Error(ErrorKind::Input, message);
}
[[noreturn]] inline void throw_usage(const std::string& message) {
    throw Error(ErrorKind::Usage, message);
}

} // namespace quadface
