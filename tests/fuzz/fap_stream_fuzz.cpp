// .fap streams: the tolerant reader never crashes, and whatever it accepts the strict writer
// writes back as a stream that reads to the same frames (writer output is a fixed point).
#include "fuzz_support.hpp"

#include "quadface/fap_stream.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    FapStream stream;
    if (!fuzz::accepted("in.fap", [&] { stream = parse_fap_stream(text, "in.fap"); })) {
        return 0;
    }
    const std::string written = format_fap_stream(stream);
    FapStream again;
    if (!fuzz::accepted("out.fap", [&] { again = parse_fap_stream(written, "out.fap"); })) {
        fuzz::finding("the writer's output does not read back: " + written.substr(0, 200));
    }
    fuzz::require(again.frames.size() == stream.frames.size(), "frame count changed");
    fuzz::require(format_fap_stream(again) == written, "writer output is not a fixed point");
    return 0;
}
