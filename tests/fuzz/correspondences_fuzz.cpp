// Fit correspondence files (quadface.correspondences), fitted as `quadface fit` does: the fit of
// any accepted file is finite in every coefficient.
#include "fuzz_support.hpp"

#include "quadface/fit.hpp"
#include "quadface/landmarks.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    CorrespondenceSet set;
    if (!fuzz::accepted("c.json", [&] { set = parse_correspondences(text, "c.json"); })) {
        return 0;
    }
    FitResult result;
    // Labels name the source file, so rejections of points name it too.
    if (!fuzz::accepted("c.json", [&] { result = fit_fdt(set.points); })) {
        return 0;
    }
    for (const auto& map : result.fdt.regions) {
        for (double c : map.a) {
            fuzz::require(std::isfinite(c), "fitted coefficient is not finite");
        }
        for (double c : map.b) {
            fuzz::require(std::isfinite(c), "fitted coefficient is not finite");
        }
    }
    return 0;
}
