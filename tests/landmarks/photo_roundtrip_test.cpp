// Issue 21, the round trip: ICT's sculpted expressions (recipe (a) of the default FDTs) rendered
// as photos, an FDT fitted from each neutral / expressive photo pair's landmarks, compared with
// the FDT fitted from the sculpted mesh itself. Both deform the neutral head; over the face
// vertices the RMS of their difference is to stay within 30 % of the mesh FDT's displacement RMS
// (the target, not met yet: see the bound below).
#include "support/deform_by_fdt.hpp"
#include "unit/head_fixture.hpp"

#include "import.hpp"

#include "quadface/appearance.hpp"
#include "quadface/deform.hpp"
#include "quadface/face_landmarks.hpp"
#include "quadface/facs_prototypes.hpp"
#include "quadface/fdt_recipes.hpp"
#include "quadface/fit.hpp"
#include "quadface/landmark_tracking.hpp"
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
    HeadAsset painted = *ict;
    if (std::getenv("QF_PAINT"))
        paint_albedo(painted, AppearanceOptions{}, "ict");
    Renderer renderer(painted, options);
    const FrameLayout layout{640, 640, 1};
    const HeadInstance neutral_instance;
    const ImageRGBA8 neutral_photo = renderer.render(std::span(&neutral_instance, 1), layout);
    const DetectedFace neutral = one_face(neutral_photo, "neutral photo");
    HeadAsset sculpted = painted;

    struct Diag {
        std::string name;
        Fdt mesh_fdt;
        PhotoPairPoints pair, true_pair;
        std::vector<glm::dvec2> same_camera, up_e;
    };
    std::vector<Diag> diags;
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
        const ImageRGBA8 expressive_photo =
            sculpted_renderer.render(std::span(&neutral_instance, 1), layout);
        const DetectedFace expressive = one_face(expressive_photo, name);
        if (std::getenv("QF_DUMP")) {
            write_image(std::string("/tmp/quadface-q21-") + name + ".png", expressive_photo);
            write_image("/tmp/quadface-q21-neutral.png", neutral_photo);
        }
        PhotoPairPoints pair =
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
        // DIAGNOSTIC: tracked landmarks
        std::vector<std::size_t> all(68);
        for (std::size_t i = 0; i < 68; ++i)
            all[i] = i;
        std::array<glm::dvec2, 68> start = expressive.points;
        if (std::getenv("QF_START_NEUTRAL"))
            start = neutral.points;
        LandmarkTrackingOptions topt;
        if (const char* r = std::getenv("QF_RADIUS"))
            topt.patch_radius = std::atof(r);
        if (const char* r = std::getenv("QF_LEVELS"))
            topt.levels = std::atoi(r);
        if (const char* r = std::getenv("QF_MINCORR"))
            topt.min_correlation = std::atof(r);
        if (const char* r = std::getenv("QF_MAXCORR"))
            topt.max_correction = std::atof(r);
        const TrackedLandmarks tracked =
            track_landmarks(neutral_photo, expressive_photo, neutral.points, start, all, topt);
        if (std::string(name) == "smile") {
            std::array<glm::dvec2, 68> off = neutral.points;
            for (auto& q : off)
                q += glm::dvec2(3.0,
                                std::getenv("QF_OFF") ? std::atof(std::getenv("QF_OFF")) : -3.0);
            const TrackedLandmarks self =
                track_landmarks(neutral_photo, neutral_photo, neutral.points, off, all, topt);
            double e = 0;
            int k = 0;
            for (std::size_t i = 0; i < 68; ++i) {
                const glm::dvec2 d = self.points[i] - neutral.points[i];
                e += glm::dot(d, d);
                k += self.tracked[i];
            }
            std::printf("SELF rms %.3f px kept %d\n", std::sqrt(e / 68.0), k);
            for (std::size_t i = 17; i < 60; i += 3)
                std::printf("  self %zu err %.2f corr %.3f\n", i,
                            glm::length(self.points[i] - neutral.points[i]), self.correlation[i]);
        }
        PhotoPairPoints tracked_pair =
            photo_pair_correspondences(neutral.points, tracked.points, "neutral", name);
        if (std::getenv("QF_SAMECAM")) {
            std::vector<glm::dvec2> up_n(68);
            for (std::size_t i = 0; i < 68; ++i)
                up_n[i] = {neutral.points[i].x, -neutral.points[i].y};
            const Similarity2 f = fit_similarity(up_n, tracked_pair.neutral);
            for (std::size_t i = 0; i < 68; ++i)
                tracked_pair.expressive[i] =
                    f.apply(glm::dvec2{tracked.points[i].x, -tracked.points[i].y});
            PhotoPairPoints same = pair;
            for (std::size_t i = 0; i < 68; ++i)
                same.expressive[i] =
                    f.apply(glm::dvec2{expressive.points[i].x, -expressive.points[i].y});
            pair = same;
        }
        const Fdt tracked_fdt =
            fit_fdt(surface_photo_correspondences(std::span(&tracked_pair, 1), *ict), fit_options)
                .fdt;
        {
            const char* groups[] = {"jaw", "brows", "nose", "eyes", "outer lips", "inner lips"};
            const std::size_t bounds[] = {0, 17, 27, 36, 48, 60, 68};
            for (int gi = 0; gi < 6; ++gi) {
                double det = 0, trk = 0, tru = 0;
                int kept = 0;
                double corr = 0;
                for (std::size_t i = bounds[gi]; i < bounds[gi + 1]; ++i) {
                    const glm::dvec2 t = true_pair.expressive[i] - pair.neutral[i];
                    const glm::dvec2 a = pair.expressive[i] - true_pair.expressive[i];
                    const glm::dvec2 b = tracked_pair.expressive[i] - true_pair.expressive[i];
                    tru += glm::dot(t, t);
                    det += glm::dot(a, a);
                    trk += glm::dot(b, b);
                    kept += tracked.tracked[i];
                    corr += tracked.correlation[i];
                }
                std::printf("  %-10s %-10s true move %.4f detected err %.4f tracked err %.4f kept "
                            "%d corr %.3f\n",
                            name, groups[gi], std::sqrt(tru / double(bounds[gi + 1] - bounds[gi])),
                            std::sqrt(det / double(bounds[gi + 1] - bounds[gi])),
                            std::sqrt(trk / double(bounds[gi + 1] - bounds[gi])), kept,
                            corr / double(bounds[gi + 1] - bounds[gi]));
            }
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

        std::vector<glm::dvec2> same_camera(68);
        {
            std::vector<glm::dvec2> up_n(68), up_e(68);
            for (std::size_t i = 0; i < 68; ++i) {
                up_n[i] = {neutral.points[i].x, -neutral.points[i].y};
                up_e[i] = {expressive.points[i].x, -expressive.points[i].y};
            }
            const Similarity2 f = fit_similarity(up_n, pair.neutral);
            for (std::size_t i = 0; i < 68; ++i)
                same_camera[i] = f.apply(up_e[i]);
        }
        std::vector<glm::dvec2> up_e(68);
        for (std::size_t i = 0; i < 68; ++i)
            up_e[i] = {expressive.points[i].x, -expressive.points[i].y};
        diags.push_back({name, mesh_fdt, pair, true_pair, same_camera, up_e});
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
        const double tracked_ratio = ratio_of(tracked_fdt, displacement_rms);
        std::printf("round trip %-9s TRACKED %.3f\n", name, tracked_ratio);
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
    {
        const std::size_t bounds[] = {0, 17, 27, 36, 48, 60, 68};
        const auto group_of = [&](std::size_t i) {
            int g = 0;
            while (i >= bounds[g + 1])
                ++g;
            return g;
        };
        const auto base = deform_by_fdt(*ict, Fdt::neutral());
        const std::vector<std::vector<std::size_t>> sets = {
            {36, 39, 42, 45, 27, 28, 29, 30},
            {36, 39, 42, 45, 29, 30},
            {36, 39, 42, 45, 28, 29, 30},
            {36, 39, 42, 45},
            {0, 16, 36, 39, 42, 45, 27, 28, 29, 30},
            {39, 42, 27, 28, 29, 30},
            {36, 39, 42, 45, 30},
            {0, 1, 15, 16, 36, 39, 42, 45, 28, 29, 30},
            {36, 39, 42, 45, 28, 29, 30, 31, 33, 35}};
        for (int mode = 11; mode < 11 + int(sets.size()); ++mode) {
            double sum = 0;
            for (std::size_t e = 0; e < diags.size(); ++e) {
                // gains from the others (mode 0,1) or all (mode 2,3); per group (0,2) or per
                // landmark (1,3)
                std::vector<glm::dvec2> num(68, glm::dvec2(0)), den(68, glm::dvec2(1e-12));
                for (std::size_t o = 0; o < diags.size(); ++o) {
                    if (o == e && mode < 2)
                        continue;
                    for (std::size_t i = 0; i < 68; ++i) {
                        const glm::dvec2 d = diags[o].pair.expressive[i] - diags[o].pair.neutral[i];
                        const glm::dvec2 t =
                            diags[o].true_pair.expressive[i] - diags[o].true_pair.neutral[i];
                        const std::size_t k =
                            (mode % 2 == 0) ? static_cast<std::size_t>(group_of(i)) : i;
                        num[k] += d * t;
                        den[k] += d * d;
                    }
                }
                PhotoPairPoints c = diags[e].pair;
                for (std::size_t i = 0; i < 68; ++i) {
                    if (mode >= 11) {
                        if (i == 0) {
                            std::vector<glm::dvec2> from, to;
                            for (const std::size_t k : sets[std::size_t(mode - 11)]) {
                                from.push_back(diags[e].up_e[k]);
                                to.push_back(diags[e].pair.neutral[k]);
                            }
                            const Similarity2 f = fit_similarity(from, to);
                            for (std::size_t k = 0; k < 68; ++k)
                                c.expressive[k] = f.apply(diags[e].up_e[k]);
                        }
                        continue;
                    }
                    if (mode == 10) {
                        c.expressive[i] = diags[e].same_camera[i];
                        continue;
                    }
                    if (mode >= 4) {
                        if (group_of(i) == mode - 4)
                            c.expressive[i] = diags[e].true_pair.expressive[i];
                        continue;
                    }
                    const std::size_t k =
                        (mode % 2 == 0) ? static_cast<std::size_t>(group_of(i)) : i;
                    const glm::dvec2 g =
                        glm::clamp(num[k] / den[k], glm::dvec2(0.0), glm::dvec2(4.0));
                    c.expressive[i] = c.neutral[i] + g * (c.expressive[i] - c.neutral[i]);
                    if (e == 0 && (mode % 2 == 0) && i == bounds[group_of(i)])
                        std::printf("mode %d group %d gain %.2f %.2f\n", mode, group_of(i), g.x,
                                    g.y);
                }
                const Fdt f =
                    fit_fdt(surface_photo_correspondences(std::span(&c, 1), *ict), FitOptions{})
                        .fdt;
                const auto by_mesh = deform_by_fdt(*ict, diags[e].mesh_fdt);
                const auto by_photo = deform_by_fdt(*ict, f);
                double difference = 0, displacement = 0;
                for (std::size_t v = 0; v < base.size(); ++v) {
                    if (!is_face_vertex(ict->regions[v]))
                        continue;
                    const glm::dvec3 d = by_photo[v] - by_mesh[v];
                    const glm::dvec3 m = by_mesh[v] - base[v];
                    difference += glm::dot(d, d);
                    displacement += glm::dot(m, m);
                }
                const double r = std::sqrt(difference / displacement);
                sum += r;
                std::printf("GAIN mode %d %-9s %.3f\n", mode, diags[e].name.c_str(), r);
            }
            std::printf("GAIN mode %d mean %.3f\n", mode, sum / 6.0);
        }
    }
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
