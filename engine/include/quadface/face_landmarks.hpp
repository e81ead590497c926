#pragma once
// Faces and their 68 iBUG landmarks found in an image (issue 21): dlib's HOG frontal face
// detector and its 68-point shape predictor (libdlib-data) behind a dlib-free interface, so that
// only engine/src/landmark/face_detector.cpp compiles dlib's headers. The landmarks are in the
// order of quadface/landmarks.hpp's ibug_landmark() table.
#include "quadface/image_io.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace quadface {

/// Where libdlib-data installs the 68-point model; QUADFACE_SHAPE_PREDICTOR overrides it.
std::string default_shape_predictor_path();

struct DetectedFace {
    /// The detector's box in pixels (x right, y down): left, top, right, bottom.
    std::array<double, 4> box{};
    double score = 0.0; ///< HOG detection confidence (> 0 above dlib's threshold)
    /// The 68 landmarks, pixel coordinates of the pixel centres (x + 0.5, y + 0.5).
    std::array<glm::dvec2, 68> points{};
};

/// How each face's 68 landmarks are found once the detector has its box. dlib's shape predictor
/// starts from the box and rounds its points to whole pixels, so one run carries the box's
/// placement and the rounding in every point; averaging runs from boxes jittered about the
/// detector's (shifted and scaled by up to `jitter` of its size, on a 3 x 3 x 3 grid) and from
/// the mirrored image (its points mirrored back) averages much of that away, as test-time
/// augmentation does for a learnt detector. The default is one run from the detector's box.
struct LandmarkAveraging {
    double jitter = 0.0; ///< the largest shift or scale change, a fraction of the box's size
    bool mirror = false; ///< also run on the mirrored image
};

/// What photos get (fit --photos, quadface landmarks PHOTO): on the round trip of
/// tests/landmarks/photo_roundtrip_test.cpp, 0.03 with the mirror took the mean ratio from 0.80
/// (one run) to 0.72; 0.06 gave 0.73, 0.1 0.91 (boxes that far off start the predictor on
/// another face shape). The head renders of import mesh --auto-fdp keep one run: the FDP
/// template was measured with it.
inline constexpr LandmarkAveraging photo_landmark_averaging{0.03, true};

class LandmarkDetector {
public:
    /// Loads the shape predictor (about 1 s: load it once). Error(Runtime) naming the path and
    /// the package (libdlib-data) when the file is missing or unreadable.
    explicit LandmarkDetector(const std::string& model_path = default_shape_predictor_path());
    ~LandmarkDetector();
    LandmarkDetector(const LandmarkDetector&) = delete;
    LandmarkDetector& operator=(const LandmarkDetector&) = delete;

    /// Every face the detector finds in `image` (its RGB; alpha ignored), best score first, each
    /// with its 68 landmarks. `upsample` doubles the image that many times first (the detector
    /// finds faces of about 80 pixels and up). Not thread-safe (the detector keeps scratch).
    std::vector<DetectedFace> detect(const ImageRGBA8& image, unsigned upsample = 0,
                                     const LandmarkAveraging& averaging = {});

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Pixels a photo may have (80 Mpx): larger ones are refused from their header.
inline constexpr std::uint64_t max_photo_pixels = 80'000'000;

/// Reads a photo for landmark detection: the header first (Error(Input) naming the file when it
/// is not an image, smaller than 16 px a side, or over `max_pixels`, before any pixel is
/// decoded), then the pixels as 8-bit RGBA.
ImageRGBA8 read_photo(const std::filesystem::path& path,
                      std::uint64_t max_pixels = max_photo_pixels);

} // namespace quadface
