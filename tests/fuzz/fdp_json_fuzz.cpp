// FDP position files (quadface.fdps), then what `quadface check --fdps` derives from them: the
// FAPU and the face frame. Accepted files round-trip through the writer.
#include "fuzz_support.hpp"

#include "quadface/mpeg4.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    FdpPositions points;
    if (!fuzz::accepted("fdp.json", [&] { points = fdp_positions_from_json(text, "fdp.json"); })) {
        return 0;
    }
    const std::string written = fdp_positions_to_json(points);
    FdpPositions again;
    if (!fuzz::accepted("out.json", [&] { again = fdp_positions_from_json(written, "out.json"); })) {
        fuzz::finding("the writer's output does not read back: " + written.substr(0, 200));
    }
    fuzz::require(again == points, "FDP JSON round trip changed the points");
    Fapu fapu;
    if (fuzz::accepted("fdp.json", [&] { fapu = compute_fapu(points, "fdp.json"); })) {
        for (double unit : {fapu.irisd0, fapu.es0, fapu.ens0, fapu.mns0, fapu.mw0}) {
            fuzz::require(std::isfinite(unit) && unit > 0.0, "accepted FAPU is not positive");
        }
    }
    FaceFrame frame;
    if (fuzz::accepted("fdp.json", [&] { frame = face_frame_from_fdps(points, "fdp.json"); })) {
        fuzz::require(std::isfinite(frame.scale) && frame.scale > 0.0,
                      "accepted face frame has no positive scale");
        for (const auto& [id, p] : points) {
            const glm::dvec3 f = frame.to_face(p);
            fuzz::require(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z),
                          "an accepted point maps to a non-finite face-frame position");
        }
    }
    return 0;
}
