#include "quadface/error.hpp"
#include "quadface/fit.hpp"
#include "quadface/landmarks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace quadface;

namespace {

double norm12(const QuadraticMap& m) {
    double s = 0;
    for (std::size_t c = 0; c < 12; ++c) {
        s += m.coefficient(c) * m.coefficient(c);
    }
    return std::sqrt(s);
}

double relative_error(const QuadraticMap& fit, const QuadraticMap& truth) {
    QuadraticMap d;
    for (std::size_t c = 0; c < 12; ++c) {
        d.coefficient(c) = fit.coefficient(c) - truth.coefficient(c);
    }
    return norm12(d) / norm12(truth);
}

QuadraticMap random_map(std::mt19937& rng, double amplitude) {
    std::uniform_real_distribution<double> d(-amplitude, amplitude);
    QuadraticMap m;
    for (std::size_t c = 0; c < 12; ++c) {
        m.coefficient(c) += d(rng);
    }
    return m;
}

// `n` points in a box of half-size `spread` around `centre`, moved by `map` plus Gaussian noise.
void add_samples(std::vector<Correspondence>& out, Region region, const QuadraticMap& map,
                 glm::dvec2 centre, double spread, int n, double noise, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-spread, spread);
    std::normal_distribution<double> g(0.0, noise);
    for (int i = 0; i < n; ++i) {
        const glm::dvec2 p = centre + glm::dvec2{u(rng), u(rng)};
        glm::dvec2 q = map.apply(p);
        if (noise > 0) {
            q += glm::dvec2{g(rng), g(rng)};
        }
        out.push_back(Correspondence::in_region(region, p, q));
    }
}

} // namespace

TEST(Fit, RecoversRandomCoefficientsFromNoisySamplesInEveryRegion) {
    std::mt19937 rng(2024);
    // Region centres within a face (pupil distance = 1), each region about one unit across.
    std::uniform_real_distribution<double> where(-1.0, 1.0);
    std::vector<Correspondence> points;
    std::array<QuadraticMap, region_count> truth;
    for (std::size_t r = 0; r < region_count; ++r) {
        truth[r] = random_map(rng, 0.2);
        add_samples(points, region_at(r), truth[r], {where(rng), where(rng)}, 0.5, 100, 1e-4, rng);
    }
    const FitResult result = fit_fdt(points, {});
    double worst = 0;
    for (std::size_t r = 0; r < region_count; ++r) {
        const auto& report = result.regions[r];
        EXPECT_EQ(report.model, FitModel::Quadratic) << region_name(region_at(r));
        EXPECT_EQ(report.points, 100u);
        const double err = relative_error(result.fdt.regions[r], truth[r]);
        worst = std::max(worst, err);
        EXPECT_LE(err, 1e-3) << region_name(region_at(r));
        // The residual is the noise (1e-4 per coordinate, so ~1.4e-4 in length), not zero.
        EXPECT_GT(report.residual_rms, 0.5e-4);
        EXPECT_LT(report.residual_rms, 2.5e-4);
        EXPECT_GT(report.rcond, 1e-3);
    }
    RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(Fit, CentringAndScalingKeepASmallFarRegionExact) {
    // Spread 0.05 around (2, -3): raw monomials would be nearly dependent.
    std::mt19937 rng(7);
    const QuadraticMap truth = random_map(rng, 0.3);
    std::vector<Correspondence> points;
    add_samples(points, Region::Chin, truth, {2.0, -3.0}, 0.05, 30, 0.0, rng);
    const FitResult result = fit_fdt(points);
    EXPECT_EQ(result.regions[region_index(Region::Chin)].model, FitModel::Quadratic);
    EXPECT_LT(relative_error(result.fdt.map(Region::Chin), truth), 1e-6);
    EXPECT_LT(result.regions[region_index(Region::Chin)].residual_rms, 1e-12);
}

TEST(Fit, StillPointsGiveExactlyTheIdentity) {
    std::vector<Correspondence> points;
    std::mt19937 rng(3);
    add_samples(points, Region::Nose, QuadraticMap::identity(), {0, -0.5}, 0.3, 20, 0.0, rng);
    const FitResult result = fit_fdt(points);
    const QuadraticMap& m = result.fdt.map(Region::Nose);
    for (std::size_t c = 0; c < 12; ++c) {
        EXPECT_NEAR(m.coefficient(c), QuadraticMap::identity().coefficient(c), 1e-14);
    }
}

TEST(Fit, MostlyCollinearPointsFallBackToAffineAndSaySo) {
    // Ten points on one line plus two off it: no quadratic is determined (they lie on a line
    // pair, a degenerate conic), the affine part is.
    QuadraticMap affine;
    affine.a = {0, 0, 0, 1.1, 0.2, 0.05};
    affine.b = {0, 0, 0, -0.1, 0.9, -0.02};
    std::vector<Correspondence> points;
    for (int i = 0; i < 10; ++i) {
        const glm::dvec2 p{-0.5 + 0.1 * i, 0.3 + 0.02 * i};
        points.push_back(Correspondence::in_region(Region::BrowLeft, p, affine.apply(p)));
    }
    for (const glm::dvec2 p : {glm::dvec2{0.0, 0.6}, glm::dvec2{0.3, 0.1}}) {
        points.push_back(Correspondence::in_region(Region::BrowLeft, p, affine.apply(p)));
    }
    const FitResult result = fit_fdt(points);
    const auto& report = result.regions[region_index(Region::BrowLeft)];
    EXPECT_EQ(report.model, FitModel::Affine);
    EXPECT_NE(report.note.find("quadratic ill-conditioned"), std::string::npos) << report.note;
    EXPECT_LT(relative_error(result.fdt.map(Region::BrowLeft), affine), 1e-9);
    EXPECT_NE(result.fdt.provenance.at("fit.brow_left").find("affine"), std::string::npos);
}

TEST(Fit, PointsOnACircleFallBackToAffine) {
    QuadraticMap truth;
    truth.a = {0.1, 0, 0, 1, 0, 0.01};
    std::vector<Correspondence> points;
    for (int i = 0; i < 16; ++i) {
        const double t = 2 * M_PI * i / 16;
        const glm::dvec2 p{0.5 + 0.2 * std::cos(t), -0.1 + 0.2 * std::sin(t)};
        points.push_back(Correspondence::in_region(Region::UpperEyelidLeft, p, truth.apply(p)));
    }
    const FitResult result = fit_fdt(points);
    const auto& report = result.regions[region_index(Region::UpperEyelidLeft)];
    EXPECT_EQ(report.model, FitModel::Affine);
    EXPECT_NE(report.note.find("conic"), std::string::npos) << report.note;
    for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(result.fdt.map(Region::UpperEyelidLeft).a[c], 0.0);
    }
}

TEST(Fit, CollinearOrTooFewPointsGiveATranslationAndSaySo) {
    std::vector<Correspondence> points;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec2 p{0.1 * i, 0.05 * i};
        points.push_back(
            Correspondence::in_region(Region::Chin, p, p + glm::dvec2{0.01, -0.02 + 0.001 * i}));
    }
    points.push_back(Correspondence::in_region(Region::Nose, {0, 0}, {0.0, 0.1}));
    points.push_back(Correspondence::in_region(Region::Nose, {0.1, 0}, {0.1, 0.12}));
    const FitResult result = fit_fdt(points);
    const auto& chin = result.regions[region_index(Region::Chin)];
    EXPECT_EQ(chin.model, FitModel::Translation);
    EXPECT_NE(chin.note.find("collinear"), std::string::npos) << chin.note;
    const QuadraticMap& m = result.fdt.map(Region::Chin);
    EXPECT_EQ(m.a[3], 1.0);
    EXPECT_EQ(m.b[4], 1.0);
    EXPECT_NEAR(m.a[5], 0.01, 1e-12);
    const auto& nose = result.regions[region_index(Region::Nose)];
    EXPECT_EQ(nose.model, FitModel::Translation);
    EXPECT_NE(nose.note.find("2 point(s)"), std::string::npos) << nose.note;
    EXPECT_NEAR(result.fdt.map(Region::Nose).b[5], 0.11, 1e-12);
    // Regions without points stay the identity and say so.
    const auto& lip = result.regions[region_index(Region::UpperLip)];
    EXPECT_EQ(lip.model, FitModel::Identity);
    EXPECT_EQ(lip.points, 0u);
    EXPECT_EQ(result.fdt.map(Region::UpperLip), QuadraticMap::identity());
    EXPECT_NE(result.fdt.provenance.at("fit.upper_lip").find("identity"), std::string::npos);
}

TEST(Fit, AZeroWeightOutlierIsIgnoredAndWeightsMatter) {
    std::mt19937 rng(11);
    const QuadraticMap truth = random_map(rng, 0.1);
    std::vector<Correspondence> points;
    add_samples(points, Region::CheekLeft, truth, {0.6, -0.8}, 0.3, 15, 0.0, rng);
    const FitResult clean = fit_fdt(points);
    auto outlier = Correspondence::in_region(Region::CheekLeft, {0.6, -0.8}, {5.0, 5.0}, 0.0);
    points.push_back(outlier);
    const FitResult ignored = fit_fdt(points);
    EXPECT_EQ(ignored.regions[region_index(Region::CheekLeft)].points, 15u);
    EXPECT_LT(relative_error(ignored.fdt.map(Region::CheekLeft), truth), 1e-9);
    EXPECT_EQ(ignored.fdt.map(Region::CheekLeft), clean.fdt.map(Region::CheekLeft));
    points.back().weight = 1.0;
    const FitResult counted = fit_fdt(points);
    EXPECT_GT(relative_error(counted.fdt.map(Region::CheekLeft), truth), 0.05);
    EXPECT_GT(counted.regions[region_index(Region::CheekLeft)].residual_max, 0.5);
}

TEST(Fit, SoftRegionWeightsFeedEveryRegionTheyName) {
    std::mt19937 rng(5);
    const QuadraticMap truth = random_map(rng, 0.1);
    std::vector<Correspondence> points;
    add_samples(points, Region::MouthCornerLeft, truth, {0.4, -1.4}, 0.2, 12, 0.0, rng);
    for (auto& c : points) {
        c.region_weights[region_index(Region::CheekLeft)] = 0.5;
    }
    const FitResult result = fit_fdt(points);
    EXPECT_EQ(result.regions[region_index(Region::CheekLeft)].points, 12u);
    EXPECT_NEAR(result.regions[region_index(Region::CheekLeft)].weight_sum, 6.0, 1e-12);
    EXPECT_LT(relative_error(result.fdt.map(Region::CheekLeft), truth), 1e-9);
}

TEST(Fit, RejectsNonFiniteCoordinatesAndBadWeightsNamingThePoint) {
    std::vector<Correspondence> points{Correspondence::in_region(
        Region::Chin, {std::numeric_limits<double>::quiet_NaN(), 0}, {0, 0}, 1.0, "4.1")};
    try {
        fit_fdt(points);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find("4.1"), std::string::npos);
    }
    points[0].neutral = {0, 0};
    points[0].weight = -1;
    EXPECT_THROW(fit_fdt(points), Error);
    points[0].weight = 1;
    points[0].region_weights[0] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(fit_fdt(points), Error);
}

TEST(Fit, ProvenanceRecordsMethodSourceAndResiduals) {
    std::mt19937 rng(1);
    std::vector<Correspondence> points;
    add_samples(points, Region::LowerLip, random_map(rng, 0.1), {0, -1.5}, 0.3, 10, 0.0, rng);
    FitOptions options;
    options.expression = "smile";
    options.source = "smile.json";
    const FitResult result = fit_fdt(points, options);
    EXPECT_EQ(result.fdt.expression, "smile");
    EXPECT_EQ(result.fdt.provenance.at("source"), "smile.json");
    EXPECT_NE(result.fdt.provenance.at("method").find("least squares"), std::string::npos);
    EXPECT_NE(result.fdt.provenance.at("fit.lower_lip").find("residual rms"), std::string::npos);
    EXPECT_EQ(result.fdt.provenance.at("models"),
              "1 quadratic, 0 affine, 0 translation, 15 identity");
}

// ---- FDP regions and iBUG landmarks ------------------------------------------------------------

TEST(Landmarks, FdpIdsAndRegions) {
    EXPECT_EQ(FdpId::parse("4.1"), (FdpId{4, 1}));
    EXPECT_EQ(FdpId::parse("9.15"), (FdpId{9, 15}));
    EXPECT_FALSE(FdpId::parse("4.7"));
    EXPECT_FALSE(FdpId::parse("12.1"));
    EXPECT_FALSE(FdpId::parse("4."));
    EXPECT_FALSE(FdpId::parse("4.1x"));
    EXPECT_FALSE(FdpId::parse("a.b"));
    EXPECT_EQ(regions_of_fdp({4, 1}),
              (std::vector<Region>{Region::ForeheadLeft, Region::BrowLeft, Region::Nose}));
    EXPECT_EQ(regions_of_fdp({8, 3}),
              (std::vector<Region>{Region::CheekLeft, Region::MouthCornerLeft}));
    EXPECT_TRUE(regions_of_fdp({3, 5}).empty()) << "pupils belong to no region";
    // Odd indices are on the left: every left-side FDP names only left or midline regions.
    for (int index = 1; index <= 6; index += 2) {
        for (const Region r : regions_of_fdp({4, static_cast<std::uint8_t>(index)})) {
            EXPECT_NE(region_name(r).find("right"), 0u);
            EXPECT_EQ(region_name(r).find("_right"), std::string_view::npos);
        }
    }
}

namespace {

// A frontal face in image coordinates (pixels, y down), roughly the iBUG layout; the subject's
// right is the image's left. Enough structure for every region to be non-degenerate.
std::vector<glm::dvec2> synthetic_face(double cx, double cy, double s) {
    std::vector<glm::dvec2> p(68);
    const auto at = [&](std::size_t i, double x, double y) { p[i] = {cx + s * x, cy + s * y}; };
    for (std::size_t i = 0; i <= 16; ++i) { // jaw
        const double t = M_PI * (static_cast<double>(i) / 16.0);
        at(i, -1.0 * std::cos(t), 0.2 + 1.1 * std::sin(t));
    }
    for (std::size_t i = 0; i < 5; ++i) { // brows
        const double x = 0.2 + 0.15 * static_cast<double>(i);
        const double y = -0.55 - 0.08 * std::sin(M_PI * static_cast<double>(i) / 4.0);
        at(21 - i, -x, y + 0.01 * static_cast<double>(i));
        at(22 + i, x, y + 0.015 * static_cast<double>(i));
    }
    for (std::size_t i = 0; i < 4; ++i) {
        at(27 + i, 0.01 * static_cast<double>(i), -0.35 + 0.13 * static_cast<double>(i));
    }
    for (std::size_t i = 0; i < 5; ++i) {
        at(31 + i, -0.16 + 0.08 * static_cast<double>(i), 0.22 - 0.03 * (i == 2 ? -1.0 : 0.0));
    }
    const double eye[6][2] = {{-0.2, 0},   {-0.1, -0.06}, {0.05, -0.065},
                              {0.15, 0.0}, {0.05, 0.055}, {-0.1, 0.05}};
    for (std::size_t i = 0; i < 6; ++i) {
        at(36 + i, -0.45 + eye[i][0], -0.3 + eye[i][1]);
        at(42 + (i < 4 ? 3 - i : 9 - i), 0.45 - eye[i][0], -0.3 + eye[i][1]);
    }
    const double outer[12][2] = {{-0.4, 0.55}, {-0.25, 0.47}, {-0.1, 0.43},  {0.0, 0.45},
                                 {0.1, 0.43},  {0.25, 0.47},  {0.4, 0.55},   {0.27, 0.66},
                                 {0.12, 0.72}, {0.0, 0.73},   {-0.12, 0.71}, {-0.27, 0.65}};
    for (std::size_t i = 0; i < 12; ++i) {
        at(48 + i, outer[i][0], outer[i][1]);
    }
    const double inner[8][2] = {{-0.32, 0.56}, {-0.15, 0.53}, {0.0, 0.535}, {0.15, 0.525},
                                {0.32, 0.555}, {0.15, 0.6},   {0.0, 0.61},  {-0.15, 0.595}};
    for (std::size_t i = 0; i < 8; ++i) {
        at(60 + i, inner[i][0], inner[i][1]);
    }
    return p;
}

std::string pts_text(const std::vector<glm::dvec2>& p, const char* eol = "\n") {
    std::string s = std::string("version: 1") + eol + "n_points:  68" + eol + "{" + eol;
    for (const auto& q : p) {
        s += std::to_string(q.x) + " " + std::to_string(q.y) + eol;
    }
    return s + "}" + eol;
}

} // namespace

TEST(Landmarks, PtsParsingAndFaceFrame) {
    const auto face = synthetic_face(320, 240, 100);
    const auto parsed = parse_pts(pts_text(face, "\r\n"), "n.pts");
    ASSERT_EQ(parsed.size(), 68u);
    EXPECT_NEAR(parsed[30].x, face[30].x, 1e-6);
    EXPECT_NEAR(parsed[30].y, face[30].y, 1e-6);
    const auto f = ibug_to_face_frame(parsed, "n.pts");
    glm::dvec2 right{0.0}, left{0.0};
    for (std::size_t i = 36; i < 42; ++i) {
        right += f[i] / 6.0;
        left += f[i + 6] / 6.0;
    }
    EXPECT_NEAR(right.x, -0.5, 1e-9);
    EXPECT_NEAR(left.x, 0.5, 1e-9);
    EXPECT_NEAR(right.y, 0.0, 1e-9);
    EXPECT_GT(f[24].y, 0.0) << "brows are above the eyes (y up)";
    EXPECT_LT(f[57].y, 0.0) << "the mouth is below";
    EXPECT_GT(f[54].x, 0.0) << "landmark 54 (image right) is the subject's left mouth corner";
    EXPECT_EQ(ibug_landmark(54).fdp, (FdpId{8, 3}));

    // A mirrored image is refused rather than silently swapping left and right.
    auto mirrored = parsed;
    for (auto& q : mirrored) {
        q.x = 640 - q.x;
    }
    EXPECT_THROW(ibug_to_face_frame(mirrored, "m.pts"), Error);
}

TEST(Landmarks, ShiftedAndZoomedCopyFitsTheIdentity) {
    const auto neutral = ibug_to_face_frame(synthetic_face(320, 240, 100), "n.pts");
    const auto moved = ibug_to_face_frame(synthetic_face(200, 300, 137), "e.pts");
    const auto points = ibug_correspondences(neutral, moved);
    const FitResult result = fit_fdt(points);
    for (std::size_t r = 0; r < region_count; ++r) {
        for (std::size_t c = 0; c < 12; ++c) {
            EXPECT_NEAR(result.fdt.regions[r].coefficient(c),
                        QuadraticMap::identity().coefficient(c), 1e-9);
        }
        EXPECT_GT(result.regions[r].points, 0u) << region_name(region_at(r));
    }
}

TEST(Landmarks, RaisedMouthCornersMoveOnlyTheirRegions) {
    const auto n_img = synthetic_face(320, 240, 100);
    auto e_img = n_img;
    for (std::size_t i : {48u, 60u, 54u, 64u}) {
        e_img[i].y -= 8; // up in the image
    }
    const auto points =
        ibug_correspondences(ibug_to_face_frame(n_img, "n"), ibug_to_face_frame(e_img, "e"));
    const FitResult result = fit_fdt(points);
    const glm::dvec2 corner = ibug_to_face_frame(n_img, "n")[54];
    const glm::dvec2 moved = result.fdt.map(Region::MouthCornerLeft).apply(corner);
    EXPECT_GT(moved.y - corner.y, 0.02) << "the subject's left mouth corner rises";
    EXPECT_EQ(result.regions[region_index(Region::BrowLeft)].displacement_rms, 0.0);
    EXPECT_EQ(result.regions[region_index(Region::Chin)].displacement_rms, 0.0);
}

TEST(Landmarks, MalformedPtsFilesNameTheLine) {
    const auto face = synthetic_face(320, 240, 100);
    const std::string good = pts_text(face);
    struct Case {
        std::string text;
        std::string prefix;
        std::string word;
    };
    std::string nan = good;
    {
        const std::size_t first = nan.find("\n{\n") + 3;
        nan.replace(first, nan.find('\n', first) - first, "nan 2");
    }
    const std::vector<Case> cases{
        {"", "p.pts:1:", "empty"},
        {"version: 2\n", "p.pts:1:", "version"},
        {"version: 1\nn_points: 5\n{\n1 2\n}\n", "p.pts:2:", "68-point"},
        {"version: 1\nn_points: 68\n1 2\n", "p.pts:3:", "'{'"},
        {good.substr(0, good.find("\n", 300)), "p.pts:", "file ends after"},
        {nan, "p.pts:4:", "finite"},
        {"version: 1\nn_points: 68\n{\n1 2 3\n", "p.pts:4:", "two numbers"},
        {"version: 1\nn_points: 68\n{\n1 x\n", "p.pts:4:", "not a number"},
        {"version: 1\nn_points: 68\n{\n1 2\n}\n", "p.pts:5:", "after 1 points"},
        {good + "junk\n", "p.pts:73:", "after '}'"},
    };
    for (const auto& c : cases) {
        try {
            parse_pts(c.text, "p.pts");
            ADD_FAILURE() << "accepted: " << c.text.substr(0, 60);
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_EQ(e.kind(), ErrorKind::Input);
            EXPECT_EQ(m.rfind(c.prefix, 0), 0u) << m;
            EXPECT_NE(m.find(c.word), std::string::npos) << m;
        }
    }
}
