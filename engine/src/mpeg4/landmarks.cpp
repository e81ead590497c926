#include "quadface/landmarks.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include "io/token_lines.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace quadface {

namespace {

using R = Region;

struct FdpRegions {
    FdpId id;
    std::vector<Region> regions;
};

// Region membership of the feature points: reference/expressions.md §1.3 (a proposal; the paper's
// region figure is not public). One fix against that table: it lists "3.11 / 3.12" as the inner
// eye corners, but by reference/mpeg4.md §2 the right eye's inner corner is 3.8 (3.12 is its outer
// corner), so brow_right takes 3.8 and the eye corners go to the eyelid of their own eye.
const std::vector<FdpRegions>& fdp_region_table() {
    static const std::vector<FdpRegions> table{
        {{2, 1}, {R::Chin}},
        {{2, 2}, {R::UpperLip}},
        {{2, 3}, {R::LowerLip}},
        {{2, 4}, {R::CheekLeft, R::MouthCornerLeft}},
        {{2, 5}, {R::CheekRight, R::MouthCornerRight}},
        {{2, 6}, {R::UpperLip}},
        {{2, 7}, {R::UpperLip}},
        {{2, 8}, {R::LowerLip}},
        {{2, 9}, {R::LowerLip}},
        {{2, 10}, {R::Chin}},
        {{2, 11}, {R::MouthCornerLeft, R::Chin}},
        {{2, 12}, {R::MouthCornerRight, R::Chin}},
        {{2, 13}, {R::MouthCornerLeft}},
        {{2, 14}, {R::MouthCornerRight}},
        {{3, 1}, {R::UpperEyelidLeft}},
        {{3, 2}, {R::UpperEyelidRight}},
        {{3, 3}, {R::LowerEyelidLeft}},
        {{3, 4}, {R::LowerEyelidRight}},
        {{3, 7}, {R::UpperEyelidLeft}},
        {{3, 8}, {R::UpperEyelidRight, R::BrowRight}},
        {{3, 9}, {R::LowerEyelidLeft}},
        {{3, 10}, {R::LowerEyelidRight}},
        {{3, 11}, {R::UpperEyelidLeft, R::BrowLeft}},
        {{3, 12}, {R::UpperEyelidRight}},
        {{3, 13}, {R::UpperEyelidLeft}},
        {{3, 14}, {R::UpperEyelidRight}},
        {{4, 1}, {R::ForeheadLeft, R::BrowLeft, R::Nose}},
        {{4, 2}, {R::ForeheadRight, R::BrowRight, R::Nose}},
        {{4, 3}, {R::ForeheadLeft, R::BrowLeft}},
        {{4, 4}, {R::ForeheadRight, R::BrowRight}},
        {{4, 5}, {R::ForeheadLeft, R::BrowLeft}},
        {{4, 6}, {R::ForeheadRight, R::BrowRight}},
        {{5, 1}, {R::CheekLeft}},
        {{5, 2}, {R::CheekRight}},
        {{5, 3}, {R::LowerEyelidLeft, R::CheekLeft}},
        {{5, 4}, {R::LowerEyelidRight, R::CheekRight}},
        {{8, 1}, {R::UpperLip}},
        {{8, 2}, {R::LowerLip}},
        {{8, 3}, {R::CheekLeft, R::MouthCornerLeft}},
        {{8, 4}, {R::CheekRight, R::MouthCornerRight}},
        {{8, 5}, {R::UpperLip}},
        {{8, 6}, {R::UpperLip}},
        {{8, 7}, {R::LowerLip, R::MouthCornerLeft}},
        {{8, 8}, {R::LowerLip, R::MouthCornerRight}},
        {{8, 9}, {R::UpperLip}},
        {{8, 10}, {R::UpperLip}},
        {{9, 1}, {R::Nose}},
        {{9, 2}, {R::Nose}},
        {{9, 3}, {R::Nose}},
        {{9, 4}, {R::Nose}},
        {{9, 5}, {R::Nose}},
        {{9, 6}, {R::Nose}},
        {{9, 7}, {R::Nose}},
        {{9, 12}, {R::Nose}},
        {{9, 13}, {R::Nose}},
        {{9, 14}, {R::Nose}},
        {{9, 15}, {R::Nose, R::UpperLip}},
        {{11, 1}, {R::ForeheadLeft, R::ForeheadRight}},
        {{11, 2}, {R::ForeheadRight}},
        {{11, 3}, {R::ForeheadLeft}},
    };
    return table;
}

// The iBUG 68-point mark-up (0-based here; the 300-W papers number 1..68): Sagonas et al., "300
// Faces In-The-Wild Challenge: Database and results", Image and Vision Computing 2016, Fig. 2; the
// same order is dlib's shape_predictor_68_face_landmarks. 0-16 jaw line from the subject's right
// to left, 17-21 right brow (outer to inner), 22-26 left brow (inner to outer), 27-30 nose bridge
// to tip, 31-35 lower nose right to left, 36-41 right eye and 42-47 left eye (clockwise in the
// image from the corner nearest the image's left), 48-59 outer lips, 60-67 inner lips from the
// right corner. Image left is the subject's right in a frontal photo (reference/mpeg4.md §0).
// FDP equivalents are approximate where marked "~": the two mark-ups were not made to coincide.
const std::array<LandmarkInfo, ibug_landmark_count>& landmark_table() {
    static const std::array<LandmarkInfo, ibug_landmark_count> table{{
        {std::nullopt, {R::CheekRight}, "jaw line, right, at the ear"},
        {std::nullopt, {R::CheekRight}, "jaw line, right"},
        {std::nullopt, {R::CheekRight}, "jaw line, right"},
        {FdpId{2, 14}, {R::MouthCornerRight}, "jaw line, right (~2.14 jaw-bone corner)"},
        {std::nullopt, {R::MouthCornerRight}, "jaw line, right"},
        {std::nullopt, {R::MouthCornerRight}, "jaw line, right, below the mouth corner"},
        {std::nullopt, {R::Chin}, "jaw line, right of the chin"},
        {std::nullopt, {R::Chin}, "jaw line, right of the chin"},
        {FdpId{2, 1}, {R::Chin}, "chin bottom (2.1)"},
        {std::nullopt, {R::Chin}, "jaw line, left of the chin"},
        {std::nullopt, {R::Chin}, "jaw line, left of the chin"},
        {std::nullopt, {R::MouthCornerLeft}, "jaw line, left, below the mouth corner"},
        {std::nullopt, {R::MouthCornerLeft}, "jaw line, left"},
        {FdpId{2, 13}, {R::MouthCornerLeft}, "jaw line, left (~2.13 jaw-bone corner)"},
        {std::nullopt, {R::CheekLeft}, "jaw line, left"},
        {std::nullopt, {R::CheekLeft}, "jaw line, left"},
        {std::nullopt, {R::CheekLeft}, "jaw line, left, at the ear"},
        {FdpId{4, 6}, {R::BrowRight, R::ForeheadRight}, "right brow, outer end (4.6)"},
        {std::nullopt, {R::BrowRight, R::ForeheadRight}, "right brow"},
        {FdpId{4, 4}, {R::BrowRight, R::ForeheadRight}, "right brow, top (~4.4)"},
        {std::nullopt, {R::BrowRight, R::ForeheadRight}, "right brow"},
        {FdpId{4, 2}, {R::BrowRight, R::ForeheadRight, R::Nose}, "right brow, inner end (4.2)"},
        {FdpId{4, 1}, {R::BrowLeft, R::ForeheadLeft, R::Nose}, "left brow, inner end (4.1)"},
        {std::nullopt, {R::BrowLeft, R::ForeheadLeft}, "left brow"},
        {FdpId{4, 3}, {R::BrowLeft, R::ForeheadLeft}, "left brow, top (~4.3)"},
        {std::nullopt, {R::BrowLeft, R::ForeheadLeft}, "left brow"},
        {FdpId{4, 5}, {R::BrowLeft, R::ForeheadLeft}, "left brow, outer end (4.5)"},
        {std::nullopt, {R::Nose}, "nose bridge, top"},
        {std::nullopt, {R::Nose}, "nose bridge"},
        {std::nullopt, {R::Nose}, "nose bridge"},
        {FdpId{9, 3}, {R::Nose}, "nose tip (9.3)"},
        {FdpId{9, 2}, {R::Nose}, "nose bottom, right nostril border (~9.2)"},
        {std::nullopt, {R::Nose}, "nose bottom, right nostril"},
        {FdpId{9, 15}, {R::Nose, R::UpperLip}, "nose bottom, middle (~9.15)"},
        {std::nullopt, {R::Nose}, "nose bottom, left nostril"},
        {FdpId{9, 1}, {R::Nose}, "nose bottom, left nostril border (~9.1)"},
        {FdpId{3, 12},
         {R::UpperEyelidRight, R::LowerEyelidRight},
         "right eye, outer corner (3.12)"},
        {std::nullopt, {R::UpperEyelidRight}, "right eye, upper lid, outer half"},
        {std::nullopt, {R::UpperEyelidRight}, "right eye, upper lid, inner half"},
        {FdpId{3, 8},
         {R::UpperEyelidRight, R::LowerEyelidRight, R::BrowRight},
         "right eye, inner corner (3.8)"},
        {std::nullopt, {R::LowerEyelidRight}, "right eye, lower lid, inner half"},
        {std::nullopt, {R::LowerEyelidRight}, "right eye, lower lid, outer half"},
        {FdpId{3, 11},
         {R::UpperEyelidLeft, R::LowerEyelidLeft, R::BrowLeft},
         "left eye, inner corner (3.11)"},
        {std::nullopt, {R::UpperEyelidLeft}, "left eye, upper lid, inner half"},
        {std::nullopt, {R::UpperEyelidLeft}, "left eye, upper lid, outer half"},
        {FdpId{3, 7}, {R::UpperEyelidLeft, R::LowerEyelidLeft}, "left eye, outer corner (3.7)"},
        {std::nullopt, {R::LowerEyelidLeft}, "left eye, lower lid, outer half"},
        {std::nullopt, {R::LowerEyelidLeft}, "left eye, lower lid, inner half"},
        {FdpId{8, 4},
         {R::UpperLip, R::LowerLip, R::MouthCornerRight, R::CheekRight},
         "outer lip, right corner (8.4)"},
        {std::nullopt, {R::UpperLip}, "outer upper lip, right"},
        {FdpId{8, 9}, {R::UpperLip}, "outer upper lip, right Cupid's-bow peak (~8.9)"},
        {FdpId{8, 1}, {R::UpperLip}, "outer upper lip, middle (8.1)"},
        {FdpId{8, 10}, {R::UpperLip}, "outer upper lip, left Cupid's-bow peak (~8.10)"},
        {std::nullopt, {R::UpperLip}, "outer upper lip, left"},
        {FdpId{8, 3},
         {R::UpperLip, R::LowerLip, R::MouthCornerLeft, R::CheekLeft},
         "outer lip, left corner (8.3)"},
        {std::nullopt, {R::LowerLip}, "outer lower lip, left"},
        {FdpId{8, 7}, {R::LowerLip, R::MouthCornerLeft}, "outer lower lip, left (~8.7)"},
        {FdpId{8, 2}, {R::LowerLip}, "outer lower lip, middle (8.2)"},
        {FdpId{8, 8}, {R::LowerLip, R::MouthCornerRight}, "outer lower lip, right (~8.8)"},
        {std::nullopt, {R::LowerLip}, "outer lower lip, right"},
        {FdpId{2, 5},
         {R::UpperLip, R::LowerLip, R::MouthCornerRight, R::CheekRight},
         "inner lip, right corner (2.5)"},
        {FdpId{2, 7}, {R::UpperLip}, "inner upper lip, right (~2.7)"},
        {FdpId{2, 2}, {R::UpperLip}, "inner upper lip, middle (2.2)"},
        {FdpId{2, 6}, {R::UpperLip}, "inner upper lip, left (~2.6)"},
        {FdpId{2, 4},
         {R::UpperLip, R::LowerLip, R::MouthCornerLeft, R::CheekLeft},
         "inner lip, left corner (2.4)"},
        {FdpId{2, 8}, {R::LowerLip}, "inner lower lip, left (~2.8)"},
        {FdpId{2, 3}, {R::LowerLip}, "inner lower lip, middle (2.3)"},
        {FdpId{2, 9}, {R::LowerLip}, "inner lower lip, right (~2.9)"},
    }};
    return table;
}

[[noreturn]] void fail_at(std::string_view source, std::size_t line, const std::string& problem) {
    throw_input(std::string(source) + ":" + std::to_string(line) + ": " + problem);
}

std::optional<double> to_number(std::string_view token) {
    double value = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || ptr != token.data() + token.size()) {
        return std::nullopt;
    }
    if (ec == std::errc::result_out_of_range) {
        return HUGE_VAL;
    }
    if (ec != std::errc()) {
        return std::nullopt;
    }
    return value;
}

} // namespace

std::vector<Region> regions_of_fdp(FdpId id) {
    for (const auto& entry : fdp_region_table()) {
        if (entry.id == id) {
            return entry.regions;
        }
    }
    return {};
}

const LandmarkInfo& ibug_landmark(std::size_t index) {
    if (index >= ibug_landmark_count) {
        throw_usage("landmark index " + std::to_string(index) + " is not in 0..67");
    }
    return landmark_table()[index];
}

std::vector<glm::dvec2> parse_pts(std::string_view text, std::string_view source) {
    const std::vector<TokenLine> lines = token_lines(text);
    const std::size_t number = physical_line_count(text);
    if (lines.empty()) {
        fail_at(source, 1, "empty file: expected an iBUG .pts file starting with 'version: 1'");
    }
    std::size_t k = 0;
    const auto& version = lines[k];
    if (version.tokens.size() != 2 || version.tokens[0] != "version:" || version.tokens[1] != "1") {
        fail_at(source, version.number, "expected 'version: 1' (iBUG .pts header)");
    }
    ++k;
    if (k >= lines.size() || lines[k].tokens.size() != 2 || lines[k].tokens[0] != "n_points:") {
        fail_at(source, k < lines.size() ? lines[k].number : number,
                "expected 'n_points: 68' after the version line");
    }
    const auto declared = to_number(lines[k].tokens[1]);
    if (!declared || *declared != static_cast<double>(ibug_landmark_count)) {
        fail_at(source, lines[k].number,
                "n_points is " + std::string(lines[k].tokens[1]) +
                    ": only the 68-point iBUG mark-up is supported");
    }
    ++k;
    if (k >= lines.size() || lines[k].tokens.size() != 1 || lines[k].tokens[0] != "{") {
        fail_at(source, k < lines.size() ? lines[k].number : number,
                "expected '{' before the points");
    }
    ++k;
    std::vector<glm::dvec2> points;
    // Image coordinates beyond this are not pixels of any camera.
    constexpr double max_pixel_coordinate = 1e7;
    while (k < lines.size() && !(lines[k].tokens.size() == 1 && lines[k].tokens[0] == "}")) {
        const auto& [line, tokens] = lines[k];
        if (points.size() == ibug_landmark_count) {
            fail_at(source, line, "more than 68 points (or a missing '}')");
        }
        if (tokens.size() != 2) {
            fail_at(source, line,
                    "expected two numbers 'x y' for point " + std::to_string(points.size()) +
                        ", found " + std::to_string(tokens.size()) + " field(s)");
        }
        glm::dvec2 p{0.0};
        for (int c = 0; c < 2; ++c) {
            const auto v = to_number(tokens[static_cast<std::size_t>(c)]);
            if (!v) {
                fail_at(source, line,
                        "point " + std::to_string(points.size()) + ": '" +
                            std::string(tokens[static_cast<std::size_t>(c)]) + "' is not a number");
            }
            if (!std::isfinite(*v) || std::fabs(*v) > max_pixel_coordinate) {
                fail_at(source, line,
                        "point " + std::to_string(points.size()) + ": '" +
                            std::string(tokens[static_cast<std::size_t>(c)]) +
                            "' is not a finite coordinate (|x| <= 1e7)");
            }
            (c == 0 ? p.x : p.y) = *v;
        }
        points.push_back(p);
        ++k;
    }
    if (k >= lines.size()) {
        fail_at(source, number,
                "file ends after " + std::to_string(points.size()) + " of 68 points (no '}')");
    }
    if (points.size() != ibug_landmark_count) {
        fail_at(source, lines[k].number,
                "'}' after " + std::to_string(points.size()) + " points, expected 68");
    }
    if (k + 1 < lines.size()) {
        fail_at(source, lines[k + 1].number, "unexpected text after '}'");
    }
    return points;
}

std::vector<glm::dvec2> read_pts_file(const std::string& path) {
    return parse_pts(read_text_file(path), path);
}

std::vector<glm::dvec2> ibug_to_face_frame(std::span<const glm::dvec2> image_points,
                                           std::string_view source) {
    if (image_points.size() != ibug_landmark_count) {
        throw_input(std::string(source) + ": expected 68 landmarks, got " +
                    std::to_string(image_points.size()));
    }
    // y down -> y up.
    std::vector<glm::dvec2> up(image_points.begin(), image_points.end());
    for (auto& p : up) {
        p.y = -p.y;
    }
    glm::dvec2 right_eye{0.0}, left_eye{0.0};
    for (std::size_t i = 36; i < 42; ++i) {
        right_eye += up[i] / 6.0;
        left_eye += up[i + 6] / 6.0;
    }
    const glm::dvec2 d = left_eye - right_eye;
    const double distance = std::sqrt(d.x * d.x + d.y * d.y);
    if (!(distance > 1e-9)) {
        throw_input(std::string(source) + ": the eye centres (landmarks 36-41, 42-47) coincide");
    }
    const glm::dvec2 x_axis = d / distance;
    if (x_axis.x <= 0.0) {
        throw_input(std::string(source) +
                    ": the subject's left eye (landmarks 42-47) is not on the image's right: a "
                    "mirrored image, a head rolled past 90 degrees, or another landmark order");
    }
    const glm::dvec2 y_axis{-x_axis.y, x_axis.x};
    const glm::dvec2 origin = 0.5 * (left_eye + right_eye);
    std::vector<glm::dvec2> face(up.size());
    for (std::size_t i = 0; i < up.size(); ++i) {
        const glm::dvec2 r = up[i] - origin;
        face[i] =
            glm::dvec2{r.x * x_axis.x + r.y * x_axis.y, r.x * y_axis.x + r.y * y_axis.y} / distance;
    }
    return face;
}

std::vector<Correspondence> ibug_correspondences(std::span<const glm::dvec2> neutral,
                                                 std::span<const glm::dvec2> expressive) {
    if (neutral.size() != ibug_landmark_count || expressive.size() != ibug_landmark_count) {
        throw_usage("ibug_correspondences needs 68 neutral and 68 expressive landmarks");
    }
    std::vector<Correspondence> out;
    for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
        const LandmarkInfo& info = landmark_table()[i];
        if (info.regions.empty()) {
            continue;
        }
        Correspondence c;
        for (const Region r : info.regions) {
            c.region_weights[region_index(r)] = 1.0;
        }
        c.neutral = neutral[i];
        c.expressive = expressive[i];
        c.label = "landmark " + std::to_string(i) +
                  (info.fdp ? " (" + info.fdp->to_string() + ")" : std::string());
        out.push_back(std::move(c));
    }
    return out;
}

} // namespace quadface
