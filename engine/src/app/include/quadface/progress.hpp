#pragma once
// Progress of a job on stderr (reference/style.md §3 "Progress and logging"): a bar redrawn in
// place when stderr is a terminal, otherwise one line every N frames so logs stay readable, and
// nothing with --quiet. stdout stays free for --json.
#include <chrono>
#include <cstdio>
#include <string>

namespace quadface {

enum class ProgressMode { Bar, Lines, Quiet };

/// Bar when `stream` is a terminal, else Lines; Quiet when `quiet`.
ProgressMode progress_mode_for(std::FILE* stream, bool quiet);

/// "1:05" / "1:02:03" for a duration in seconds (negative or non-finite -> "--:--").
std::string format_duration(double seconds);

class Progress {
public:
    /// `total` frames, labelled `what` ("turntable"); Lines mode prints every `every` frames
    /// (and the last one).
    Progress(std::size_t total, std::string what, ProgressMode mode, std::FILE* stream = stderr,
             std::size_t every = 10);
    ~Progress(); ///< ends a bar's line

    /// One frame done; `name` is the file it went to (may be empty).
    void step(const std::string& name = {});
    /// The line that step() last printed or would print, for tests: "turntable 12/120 ...".
    std::string status_line() const;
    void done();

    std::size_t completed() const { return done_; }
    double elapsed_seconds() const;
    double fps() const;

private:
    std::size_t total_;
    std::string what_;
    ProgressMode mode_;
    std::FILE* stream_;
    std::size_t every_;
    std::size_t done_ = 0;
    std::string last_name_;
    bool finished_ = false;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_draw_{};
};

} // namespace quadface
