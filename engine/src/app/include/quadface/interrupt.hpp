#pragma once
// Ctrl-C for long jobs. The first SIGINT (or SIGTERM) only sets a flag that job loops poll
// between frames: the frame being written completes (or its temporary file is removed), queued
// frames are dropped, and the job throws Interrupted, which the CLI maps to exit code 130
// (128 + SIGINT, what shells report for a process killed by Ctrl-C). A second Ctrl-C kills at
// once (default action); even then only temporary files can be left, never a half output file.
#include "quadface/error.hpp"

namespace quadface {

/// Thrown by throw_if_interrupted(); kind Runtime.
class Interrupted : public Error {
public:
    Interrupted() : Error(ErrorKind::Runtime, "interrupted: stopped after the last complete file") {}
};

inline constexpr int interrupted_exit_code = 130;

/// Installs the handlers (idempotent).
void install_interrupt_handler();
bool interrupt_requested() noexcept;
/// Throws Interrupted when a signal has arrived.
void throw_if_interrupted();
/// For tests: behaves as if SIGINT had arrived (or clears the flag).
void set_interrupt_requested(bool value) noexcept;

} // namespace quadface
