#include "quadface/progress.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace quadface {

ProgressMode progress_mode_for(std::FILE* stream, bool quiet) {
    if (quiet) {
        return ProgressMode::Quiet;
    }
    return ::isatty(::fileno(stream)) ? ProgressMode::Bar : ProgressMode::Lines;
}

std::string format_duration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0.0) {
        return "--:--";
    }
    const auto total = static_cast<long long>(std::llround(seconds));
    const long long h = total / 3600;
    const long long m = (total / 60) % 60;
    const long long s = total % 60;
    char buffer[48];
    if (h > 0) {
        std::snprintf(buffer, sizeof buffer, "%lld:%02lld:%02lld", h, m, s);
    } else {
        std::snprintf(buffer, sizeof buffer, "%lld:%02lld", m, s);
    }
    return buffer;
}

Progress::Progress(std::size_t total, std::string what, ProgressMode mode, std::FILE* stream,
                   std::size_t every)
    : total_(total), what_(std::move(what)), mode_(mode), stream_(stream),
      every_(std::max<std::size_t>(1, every)), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { done(); }

double Progress::elapsed_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Progress::fps() const {
    const double t = elapsed_seconds();
    return t > 0.0 ? static_cast<double>(done_) / t : 0.0;
}

std::string Progress::status_line() const {
    const double rate = fps();
    const double eta =
        rate > 0.0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : -1.0;
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "%zu/%zu %.1f fps ETA %s", done_, total_, rate,
                  format_duration(eta).c_str());
    if (mode_ == ProgressMode::Bar) {
        constexpr std::size_t width = 30;
        const std::size_t filled = total_ == 0 ? width : width * std::min(done_, total_) / total_;
        return what_ + " [" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
               numbers;
    }
    return what_ + " " + numbers + (last_name_.empty() ? "" : " " + last_name_);
}

void Progress::step(const std::string& name) {
    ++done_;
    last_name_ = name;
    const bool last = done_ >= total_;
    switch (mode_) {
    case ProgressMode::Quiet:
        return;
    case ProgressMode::Lines:
        if (done_ % every_ == 0 || last) {
            std::fprintf(stream_, "%s\n", status_line().c_str());
            std::fflush(stream_);
        }
        return;
    case ProgressMode::Bar: {
        // Redraw at most ~10 times a second: a terminal is slow next to a fast renderer.
        const auto now = std::chrono::steady_clock::now();
        if (!last && now - last_draw_ < std::chrono::milliseconds(100)) {
            return;
        }
        last_draw_ = now;
        std::fprintf(stream_, "\r%s\x1b[K", status_line().c_str());
        std::fflush(stream_);
        return;
    }
    }
}

void Progress::done() {
    if (finished_) {
        return;
    }
    finished_ = true;
    if (mode_ == ProgressMode::Bar && done_ > 0) {
        std::fprintf(stream_, "\n");
        std::fflush(stream_);
    }
}

} // namespace quadface
