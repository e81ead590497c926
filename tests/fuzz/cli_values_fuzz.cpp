// The small value grammars of the command line and job files: frame ranges ("1-120x2,200"),
// frame patterns ("turn_####.png", "%04d") and number lists ("0.25,0.5,1"). Rejections are
// Error(Usage); accepted ranges hold no frame twice, stay within bounds and the documented
// limit; resolved patterns hold the frame number.
#include "fuzz_support.hpp"

#include "quadface/frames.hpp"
#include "quadface/job_plan.hpp"

#include <algorithm>
#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    // Command-line values are single lines; a newline would only make the message two lines.
    std::string text(fuzz::as_text(data, size));
    std::replace(text.begin(), text.end(), '\n', ' ');

    std::vector<long long> frames;
    if (fuzz::accepted("", [&] { frames = parse_frame_range(text); }, ErrorKind::Usage)) {
        fuzz::require(!frames.empty(), "accepted an empty frame range");
        fuzz::require(frames.size() <= max_frames_in_range, "range longer than the limit");
        for (std::size_t i = 0; i < frames.size(); ++i) {
            fuzz::require(frames[i] >= 0 && frames[i] <= max_frame_number, "frame out of bounds");
        }
        // Lists may go backwards ("12,1-3" is a valid order); a frame may not repeat. A bitmap,
        // not a sort, so that checking a million-frame range costs less than parsing it.
        std::vector<bool> listed(static_cast<std::size_t>(max_frame_number) + 1);
        for (long long frame : frames) {
            auto slot = listed[static_cast<std::size_t>(frame)];
            fuzz::require(!slot, "a frame appears twice");
            slot = true;
        }
    }
    fuzz::accepted(
        "",
        [&] {
            const FramePattern pattern(text);
            const std::string name = pattern.resolve(1234567);
            if (pattern.has_placeholder()) {
                fuzz::require(name.find("1234567") != std::string::npos,
                              "resolved name lacks the frame number");
                (void)pattern.printf_form();
            }
        },
        ErrorKind::Usage);
    std::vector<double> values;
    if (fuzz::accepted("--t", [&] { values = parse_number_list(text, "--t", 0.0, 10.0); },
                       ErrorKind::Usage)) {
        for (double v : values) {
            fuzz::require(std::isfinite(v) && v >= 0.0 && v <= 10.0, "number outside bounds");
        }
    }
    fuzz::accepted("--expression", [&] { (void)parse_name_list(text, "--expression"); },
                   ErrorKind::Usage);
    return 0;
}
