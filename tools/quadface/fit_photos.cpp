#include "fit_photos.hpp"

#include "import.hpp"
#include "photo_landmarks.hpp"

#include "quadface/error.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/photo_fit.hpp"

#include <cstdio>
#include <filesystem>

namespace quadface::cli {

namespace {

// The stable points (eye corners, nose) of one person's two shots after alignment.
constexpr double unstable_alignment = 0.05;

std::string format_fixed(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4f", value);
    return buffer;
}

} // namespace

PhotoCorrespondences photo_correspondences(const std::vector<std::string>& photos,
                                           unsigned upsample, const HeadAsset& head) {
    if (photos.empty() || photos.size() % 2 != 0) {
        throw_usage("--photos takes pairs: NEUTRAL.jpg EXPRESSIVE.jpg [NEUTRAL2 EXPRESSIVE2 ...]");
    }
    // Every file's header is checked before the model loads (a second) or a pixel is decoded.
    std::vector<ImageRGBA8> images;
    for (const auto& path : photos) {
        images.push_back(read_photo(path));
    }
    LandmarkDetector detector;
    std::vector<std::vector<glm::dvec2>> landmarks;
    PhotoCorrespondences out;
    for (std::size_t i = 0; i < photos.size(); ++i) {
        const auto faces = detector.detect(images[i], upsample, photo_landmark_averaging);
        const DetectedFace& face = single_face(faces, photos[i]);
        landmarks.emplace_back(face.points.begin(), face.points.end());
        const std::string key = "photo." + std::to_string(i) + ".";
        out.provenance[key + "file"] = std::filesystem::path(photos[i]).filename().string();
        out.provenance[key + "sha256"] = import::sha256_file(photos[i]);
        out.provenance[key + "size"] =
            std::to_string(images[i].width) + "x" + std::to_string(images[i].height);
        out.provenance[key + "landmarks"] = std::to_string(face.points.size());
        out.provenance[key + "detector_score"] = format_fixed(face.score);
    }
    out.provenance["landmarks.averaging"] =
        "the mean of 54 shape-predictor runs per face: the detector's box and boxes shifted and "
        "scaled by 3 % of it (3 x 3 x 3), on the photo and its mirror image";
    out.set.source = "photos";
    std::vector<PhotoPairPoints> pairs;
    for (std::size_t pair = 0; pair * 2 < photos.size(); ++pair) {
        const std::string& neutral = photos[2 * pair];
        const std::string& expressive = photos[2 * pair + 1];
        const std::string label = "pair " + std::to_string(pair);
        PhotoPairPoints points = photo_pair_correspondences(
            landmarks[2 * pair], landmarks[2 * pair + 1], neutral, label);
        const double shape = landmark_shape_difference(landmarks[2 * pair], landmarks[0]);
        const std::string key = "pair." + std::to_string(pair) + ".";
        out.provenance[key + "stable_rms_es0"] = format_fixed(points.stable_rms);
        out.provenance[key + "correspondences"] = std::to_string(points.points.size());
        if (pair > 0) {
            out.provenance[key + "neutral_shape_vs_pair0_es0"] = format_fixed(shape);
            if (shape > different_person_shape) {
                out.warnings.push_back(neutral + ": the neutral face's shape differs from " +
                                       photos[0] + "'s by " + format_fixed(shape) +
                                       " ES0: another person, or another pose?");
            }
        }
        if (points.stable_rms > unstable_alignment) {
            out.warnings.push_back(expressive + ": its eye corners and nose do not match " +
                                   neutral + "'s (" + format_fixed(points.stable_rms) +
                                   " ES0 after alignment): another person, or a turned head?");
        }
        out.set.source += (pair ? ", " : " ") + std::filesystem::path(neutral).filename().string() +
                          " -> " + std::filesystem::path(expressive).filename().string();
        pairs.push_back(std::move(points));
    }
    SurfacePhotoReport surface;
    out.set.points = surface_photo_correspondences(pairs, head, {}, &surface);
    out.provenance["photos.dense"] =
        "the landmarks' motion spread over the skin of head '" + head.name + "' (" +
        std::to_string(surface.surface_vertices) + " welded vertices, " +
        std::to_string(surface.constrained_vertices) +
        " pinned by landmarks; not the jaw line or the inner lips): a biharmonic field with the "
        "hairline held, evaluated at " +
        std::to_string(out.set.points.size()) + " face vertices";
    out.provenance["photos.registration_rms_es0"] = format_fixed(surface.registration_rms);
    out.provenance["photos.pairs"] = std::to_string(photos.size() / 2);
    out.provenance["photos.assumption"] =
        "frontal photos taken as orthographic; the FDT acts in the face frame's xy-plane and a "
        "head keeps each vertex's depth from its own neutral surface";
    out.provenance["photos.alignment"] =
        "similarity (Umeyama) of the expressive to the neutral landmarks on eye corners 36 39 42 "
        "45 and nose 27-30, then the neutral photo's face frame (eye centres)";
    return out;
}

} // namespace quadface::cli
