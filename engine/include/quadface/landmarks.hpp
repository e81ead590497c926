#pragma once
// Feature points and landmarks as fitting input: which regions an MPEG-4 feature point belongs
// to, and the iBUG / dlib 68-point landmark format mapped to MPEG-4 points and regions.
#include "quadface/fdt.hpp"
#include "quadface/fit.hpp"
#include "quadface/mpeg4.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// The regions an MPEG-4 feature point belongs to (reference/expressions.md §1.3; border points
/// such as the lip corners belong to two). Empty for points outside every region (pupils, tongue,
/// ears, skull).
std::vector<Region> regions_of_fdp(FdpId id);


// ---- iBUG / dlib 68-point landmarks -----------------------------------------------------------

inline constexpr std::size_t ibug_landmark_count = 68;

/// Parses an iBUG .pts file ("version: 1", "n_points: 68", "{", 68 lines "x y", "}"), image
/// coordinates (x right, y down). Throws Error(Input) "file:line: problem".
std::vector<glm::dvec2> parse_pts(std::string_view text, std::string_view source);
std::vector<glm::dvec2> read_pts_file(const std::string& path);

struct LandmarkInfo {
    std::optional<FdpId> fdp;    ///< the MPEG-4 point it stands for, when there is one
    std::vector<Region> regions; ///< the regions whose fit it constrains (may be empty)
    std::string_view description;
};
/// What each of the 68 landmarks means (0-based iBUG order); the table cites its sources.
const LandmarkInfo& ibug_landmark(std::size_t index);

/// Image landmarks -> face frame: y flipped to up, origin at the midpoint of the eye centres
/// (means of 36-41 and 42-47), x from the subject's right eye (image left, 36-41) towards the left
/// eye, unit = the eye-centre distance. Throws Error(Input) naming `source` when the eyes coincide
/// or the subject's left eye is on the image's left (a mirrored image or wrong point order).
/// Contract: image_points.size() == 68.
std::vector<glm::dvec2> ibug_to_face_frame(std::span<const glm::dvec2> image_points,
                                           std::string_view source);

/// One correspondence per landmark that belongs to a region (labels "landmark N (FDP)").
/// Contract: both spans hold 68 face-frame points.
std::vector<Correspondence> ibug_correspondences(std::span<const glm::dvec2> neutral,
                                                 std::span<const glm::dvec2> expressive);

} // namespace quadface

namespace quadface {

// ---- correspondence files (docs/formats.md "Correspondence files") ---------------------------

struct CorrespondenceSet {
    std::string expression;             ///< from the file ("" when it names none)
    std::string source;                 ///< the file(s) it came from
    std::vector<Correspondence> points; ///< in the face frame, labelled "file: points[i] (4.1)"
};

/// Reads a "quadface.correspondences" JSON file. Every field is validated; errors are
/// Error(Input) naming the file (and line, for malformed JSON) and the field.
CorrespondenceSet parse_correspondences(std::string_view text, std::string_view source);
CorrespondenceSet read_correspondence_file(const std::string& path);

/// A neutral and an expressive iBUG .pts file, each normalised to the face frame by its own eyes.
CorrespondenceSet read_pts_correspondences(const std::string& neutral_path,
                                           const std::string& expressive_path);

} // namespace quadface
