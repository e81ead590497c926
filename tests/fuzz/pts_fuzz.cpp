// iBUG .pts landmark files, normalised to the face frame and turned into correspondences as
// `quadface fit --neutral-pts/--pts` does, then fitted (neutral = expressive input: the fit of a
// file against itself must be finite).
#include "fuzz_support.hpp"

#include "quadface/fit.hpp"
#include "quadface/landmarks.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    std::vector<glm::dvec2> image;
    if (!fuzz::accepted("a.pts", [&] { image = parse_pts(text, "a.pts"); })) {
        return 0;
    }
    for (const auto& p : image) {
        fuzz::require(std::isfinite(p.x) && std::isfinite(p.y), "accepted a non-finite point");
    }
    if (image.size() != ibug_landmark_count) {
        return 0;
    }
    std::vector<glm::dvec2> face;
    if (!fuzz::accepted("a.pts", [&] { face = ibug_to_face_frame(image, "a.pts"); })) {
        return 0;
    }
    // Points may still be non-finite here (eyes 1e-300 apart): the fit must then name the point.
    const auto points = ibug_correspondences(face, face);
    FitResult result;
    if (!fuzz::accepted("landmark", [&] { result = fit_fdt(points); })) {
        return 0;
    }
    for (const auto& map : result.fdt.regions) {
        for (double c : map.a) {
            fuzz::require(std::isfinite(c), "fitted coefficient is not finite");
        }
    }
    return 0;
}
