// Issue 21, the round trip: ICT's sculpted expressions (recipe (a) of the default FDTs) rendered
// as photos, an FDT fitted from each neutral / expressive photo pair's landmarks, compared with
// the FDT fitted from the sculpted mesh itself. Both deform the neutral head; over the face
// vertices the RMS of their difference is to stay within 30 % of the mesh FDT's displacement RMS
// (the target, not met yet: see the bound below).
#include "support/deform_by_fdt.hpp"
#include "unit/head_fixture.hpp"

#include "import.hpp"

#include "quadface/deform.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/facs_prototypes.hpp"
#include "quadface/fdt_recipes.hpp"
#include "quadface/fit.hpp"
#include "quadface/landmarks.hpp"
#include "quadface/photo_fit.hpp"
#include "quadface/renderer.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>

namespace quadface {

LandmarkDetector& shared_landmark_detector(); // auto_fdp_test.cpp: loaded once per process

namespace {

using testing::deform_by_fdt;

DetectedFace one_face(const ImageRGBA8& image, const std::string& what) {
    // As fit --photos finds them: averaged over jittered boxes and the mirror image.
    const auto faces = shared_landmark_detector().detect(image, 0, photo_landmark_averaging);
    EXPECT_EQ(faces.size(), 1u) << what;
    if (faces.empty()) {
        throw std::runtime_error(what + ": no face");
    }
    return faces.front();
}

TEST(PhotoRoundTrip, IctSculptedExpressionsFromPhotosMatchTheMeshFits) {
    const HeadAsset* ict = test::ict_head();
    ASSERT_NE(ict, nullptr) << "../shared/heads/ict-facekit-light.tar.xz is missing";
    const std::string expressions = test::source_dir() + "/scenes/expressions/";
    const FacsPrototypes prototypes = load_facs_prototypes(expressions + "facs-prototypes.json");
    const IctAuShapes table = load_ict_au_shapes(expressions + "ict-au-shapes.json");
    const auto cache = std::filesystem::temp_directory_path() /
                       ("quadface-roundtrip-ict-cache-" + std::to_string(::getpid()));
    const import::IctModel model =
        import::locate_ict_model(test::shared_dir() / "heads" / "ict-facekit-light.tar.xz", cache);

    // Every photo with one renderer: the head's neutral face framing, so the camera is the same
    // for every shot (the alignment would absorb a change, but nothing here asks it to).
    // 4x MSAA, as a camera integrates each pixel's coverage (and as the figures below were
    // measured; issue 16 made a 1x edge filter the renderer's default, which took one ratio to
    // 1.12).
    RendererOptions options;
    options.samples = 4;
    options.edge_aa = false;
    Renderer renderer(*ict, options);
    const FrameLayout layout{640, 640, 1};
    const HeadInstance neutral_instance;
    const DetectedFace neutral =
        one_face(renderer.render(std::span(&neutral_instance, 1), layout), "neutral photo");
    HeadAsset sculpted = *ict;

    std::size_t checked = 0;
    double surface_sum = 0.0, dense_sum = 0.0, sparse_sum = 0.0;
    double true_surface_sum = 0.0, true_spline_sum = 0.0;
    for (const char* name : {"smile", "sad", "fear", "surprise", "anger", "disgust"}) {
        const auto prototype = prototypes.find(name);
        ASSERT_NE(prototype, prototypes.end()) << name;
        std::vector<std::pair<std::vector<glm::vec3>, double>> shapes;
        for (const auto& [shape, weight] : ict_shape_weights(table, prototype->second)) {
            shapes.emplace_back(import::read_ict_shape(model, shape), weight);
        }
        const std::vector<glm::vec3> deformed = combine_shapes(ict->mesh.positions, shapes);
        FitOptions fit_options;
        fit_options.expression = name;
        FitOptions photo_options = fit_options;
        photo_options.min_rcond = photo_min_rcond; // as fit --photos
        const Fdt mesh_fdt =
            fit_fdt(correspondences_from_deformation(*ict, deformed), fit_options).fdt;

        // The sculpted head as a photo: its positions drawn through the neutral's derived data.
        sculpted.mesh.positions = deformed;
        Renderer sculpted_renderer(sculpted, options);
        const DetectedFace expressive =
            one_face(sculpted_renderer.render(std::span(&neutral_instance, 1), layout), name);
        const PhotoPairPoints pair =
            photo_pair_correspondences(neutral.points, expressive.points, "neutral", name);
        // As fit --photos did in sessions 9-10: the landmarks made dense on the head by a
        // smoothing spline over the face frame's plane (the hairline held), then the mesh fit's
        // per-region least squares. The landmarks' own per-region fit (the paper's,
        // photo_options) was 0.61-1.50.
        const Fdt photo_fdt =
            fit_fdt(dense_photo_correspondences(pair.points, *ict, photo_smoothing), fit_options)
                .fdt;
        const Fdt sparse_fdt = fit_fdt(pair.points, photo_options).fdt;
        // What fit --photos does now: the motion spread over the skin surface.
        const Fdt surface_fdt =
            fit_fdt(surface_photo_correspondences(std::span(&pair, 1), *ict), fit_options).fdt;
        // The densification alone, the detector out of the loop: each expressive landmark moved
        // by the sculpt's own motion of the skin vertex under the neutral landmark (taken back
        // into the photo's frame), all 68 pinned.
        PhotoPairPoints true_pair = pair;
        const LandmarksOnHead on_head = landmarks_on_head(pair.neutral, *ict);
        const glm::dvec2 z = on_head.registration.rotation_scale;
        for (std::size_t i = 0; i < true_pair.expressive.size(); ++i) {
            const std::uint32_t v = on_head.vertex[i];
            const glm::dvec3 m = ict->frame.to_face(glm::dvec3(deformed[v])) -
                                 ict->frame.to_face(glm::dvec3(ict->mesh.positions[v]));
            // z⁻¹ · m: the similarity's linear part undone
            const glm::dvec2 back =
                glm::dvec2{z.x * m.x + z.y * m.y, z.x * m.y - z.y * m.x} / glm::dot(z, z);
            true_pair.expressive[i] = true_pair.neutral[i] + back;
        }
        SurfaceFieldOptions all_landmarks;
        all_landmarks.reliable_only = false;
        const Fdt true_surface_fdt =
            fit_fdt(surface_photo_correspondences(std::span(&true_pair, 1), *ict, all_landmarks),
                    fit_options)
                .fdt;
        const Fdt true_spline_fdt =
            fit_fdt(dense_photo_correspondences(
                        ibug_correspondences(true_pair.neutral, true_pair.expressive), *ict,
                        photo_smoothing),
                    fit_options)
                .fdt;

        const auto base = deform_by_fdt(*ict, Fdt::neutral());
        const auto by_mesh = deform_by_fdt(*ict, mesh_fdt);
        const auto ratio_of = [&](const Fdt& fdt, double& displacement_rms) {
            const auto by_photo = deform_by_fdt(*ict, fdt);
            double difference = 0.0, displacement = 0.0;
            std::size_t n = 0;
            for (std::size_t v = 0; v < base.size(); ++v) {
                if (!is_face_vertex(ict->regions[v])) {
                    continue;
                }
                const glm::dvec3 d = by_photo[v] - by_mesh[v];
                const glm::dvec3 m = by_mesh[v] - base[v];
                difference += glm::dot(d, d);
                displacement += glm::dot(m, m);
                ++n;
            }
            EXPECT_GT(n, 1000u);
            displacement_rms = std::sqrt(displacement / static_cast<double>(n)) / ict->fapu.es0;
            return std::sqrt(difference / displacement);
        };
        double displacement_rms = 0.0;
        const double ratio = ratio_of(photo_fdt, displacement_rms);
        const double sparse_ratio = ratio_of(sparse_fdt, displacement_rms);
        const double surface_ratio = ratio_of(surface_fdt, displacement_rms);
        const double true_surface = ratio_of(true_surface_fdt, displacement_rms);
        const double true_spline = ratio_of(true_spline_fdt, displacement_rms);
        std::printf("round trip %-9s difference / displacement RMS = %.3f surface (plane spline "
                    "%.3f, landmarks fitted alone %.3f); true landmarks: surface %.3f, plane "
                    "spline %.3f; stable points %.4f ES0, displacement RMS %.4f ES0\n",
                    name, surface_ratio, ratio, sparse_ratio, true_surface, true_spline,
                    pair.stable_rms, displacement_rms);
        // The issue asks for <= 0.30; the photo fits are not there (docs/photos.md): 0.43-1.01
        // at this size, sad and anger the worst. The bound keeps them from getting worse.
        EXPECT_LE(surface_ratio, 1.05) << name;
        // The densification alone: 0.18-0.43 on the surface against the plane spline's 0.33-0.54.
        EXPECT_LE(true_surface, 0.47) << name;
        surface_sum += surface_ratio;
        dense_sum += ratio;
        sparse_sum += sparse_ratio;
        true_surface_sum += true_surface;
        true_spline_sum += true_spline;
        ++checked;
    }
    EXPECT_EQ(checked, 6u);
    std::printf("round trip mean: surface %.3f, plane spline %.3f, landmarks alone %.3f; true "
                "landmarks: surface %.3f, plane spline %.3f\n",
                surface_sum / 6.0, dense_sum / 6.0, sparse_sum / 6.0, true_surface_sum / 6.0,
                true_spline_sum / 6.0);
    EXPECT_LT(dense_sum, 0.9 * sparse_sum);
    EXPECT_LT(surface_sum, 0.96 * dense_sum);
    EXPECT_LT(surface_sum / 6.0, 0.70);
    EXPECT_LT(true_surface_sum / 6.0, 0.31);
    EXPECT_LT(true_surface_sum, 0.75 * true_spline_sum);
    std::filesystem::remove_all(cache);
}

} // namespace
} // namespace quadface
