// The one file that includes dlib (its headers are slow to compile, and CI builds twice).
#include "quadface/face_landmarks.hpp"

#include "quadface/error.hpp"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>
#include <dlib/serialize.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace quadface {

std::string default_shape_predictor_path() {
    if (const char* env = std::getenv("QUADFACE_SHAPE_PREDICTOR"); env != nullptr && *env != 0) {
        return env;
    }
    return "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
}

struct LandmarkDetector::Impl {
    dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    dlib::shape_predictor predictor;
};

LandmarkDetector::LandmarkDetector(const std::string& model_path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(model_path, ec)) {
        throw Error(ErrorKind::Runtime,
                    model_path + ": the 68-point shape predictor is missing (install "
                                 "libdlib-data, or set QUADFACE_SHAPE_PREDICTOR to the .dat file)");
    }
    // The HOG detector (deserialised from dlib's built-in model) only once the file is there.
    impl_ = std::make_unique<Impl>();
    try {
        dlib::deserialize(model_path) >> impl_->predictor;
    } catch (const std::exception& e) {
        throw Error(ErrorKind::Runtime,
                    model_path + ": not a dlib shape predictor: " + std::string(e.what()));
    }
    if (impl_->predictor.num_parts() != 68) {
        throw Error(ErrorKind::Runtime, model_path + ": the shape predictor has " +
                                            std::to_string(impl_->predictor.num_parts()) +
                                            " parts, not the 68 of iBUG");
    }
}

LandmarkDetector::~LandmarkDetector() = default;

namespace {

// iBUG's 68 points seen in a mirror: the subject's left and right swap (jaw 0-16 reversed,
// brows 17-21 with 26-22, nostrils 31-35 reversed, eyes 36-41 with 45-42 and 47-46, lips about
// their middles 51, 57, 62 and 66).
constexpr std::array<unsigned, 68> ibug_mirror = {
    16, 15, 14, 13, 12, 11, 10, 9,  8,  7,  6,  5,  4,  3,  2,  1,  0,  26, 25, 24, 23, 22, 21,
    20, 19, 18, 17, 27, 28, 29, 30, 35, 34, 33, 32, 31, 45, 44, 43, 42, 47, 46, 39, 38, 37, 36,
    41, 40, 54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 64, 63, 62, 61, 60, 67, 66, 65};

// The mean of the shape predictor's runs from the box and from boxes jittered about it, in `img`'s
// pixel-centre coordinates, on `img` and (with `mirror`) on `flipped`, its mirror image.
std::array<glm::dvec2, 68> averaged_shape(const dlib::shape_predictor& predictor,
                                          const dlib::array2d<dlib::rgb_pixel>& img,
                                          const dlib::array2d<dlib::rgb_pixel>* flipped,
                                          const dlib::rectangle& box, double jitter) {
    std::array<glm::dvec2, 68> sum{};
    double runs = 0.0;
    const double w = static_cast<double>(box.width()), h = static_cast<double>(box.height());
    const double cx = 0.5 * (static_cast<double>(box.left()) + static_cast<double>(box.right()));
    const double cy = 0.5 * (static_cast<double>(box.top()) + static_cast<double>(box.bottom()));
    const int steps = jitter > 0.0 ? 1 : 0;
    const auto width = static_cast<double>(img.nc());
    for (int ix = -steps; ix <= steps; ++ix) {
        for (int iy = -steps; iy <= steps; ++iy) {
            for (int is = -steps; is <= steps; ++is) {
                // The box's inclusive edges scaled about its centre and shifted: (0, 0, 0) is
                // the detector's box itself.
                const double s = 1.0 + jitter * is;
                const double x = cx + jitter * ix * w, y = cy + jitter * iy * h;
                const double l = x - s * (cx - static_cast<double>(box.left()));
                const double r = x + s * (static_cast<double>(box.right()) - cx);
                const long t = std::lround(y - s * (cy - static_cast<double>(box.top())));
                const long b = std::lround(y + s * (static_cast<double>(box.bottom()) - cy));
                const auto rect = [&](double left, double right) {
                    return dlib::rectangle(std::lround(left), t, std::lround(right), b);
                };
                const dlib::full_object_detection shape = predictor(img, rect(l, r));
                for (unsigned long i = 0; i < 68; ++i) {
                    sum[i] += glm::dvec2(static_cast<double>(shape.part(i).x()),
                                         static_cast<double>(shape.part(i).y()));
                }
                runs += 1.0;
                if (flipped != nullptr) {
                    // Pixel column c of the mirror is width - 1 - c of the image.
                    const dlib::full_object_detection m =
                        predictor(*flipped, rect(width - 1.0 - r, width - 1.0 - l));
                    for (unsigned long i = 0; i < 68; ++i) {
                        const auto p = m.part(ibug_mirror[i]);
                        sum[i] += glm::dvec2(width - 1.0 - static_cast<double>(p.x()),
                                             static_cast<double>(p.y()));
                    }
                    runs += 1.0;
                }
            }
        }
    }
    for (auto& p : sum) {
        p = p / runs + glm::dvec2(0.5); // dlib's points are pixel indices; +0.5 the centre
    }
    return sum;
}

dlib::array2d<dlib::rgb_pixel> to_dlib(const ImageRGBA8& image) {
    dlib::array2d<dlib::rgb_pixel> img(image.height, image.width);
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            img[y][x] = dlib::rgb_pixel(p[0], p[1], p[2]);
        }
    }
    return img;
}

} // namespace

std::vector<DetectedFace> LandmarkDetector::detect(const ImageRGBA8& image, unsigned upsample,
                                                   const LandmarkAveraging& averaging) {
    dlib::array2d<dlib::rgb_pixel> img = to_dlib(image);
    double scale = 1.0;
    for (unsigned i = 0; i < upsample; ++i) {
        dlib::pyramid_up(img);
        scale *= 2.0;
    }
    std::vector<dlib::rect_detection> found;
    impl_->detector(img, found);
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return a.detection_confidence > b.detection_confidence;
    });
    dlib::array2d<dlib::rgb_pixel> flipped;
    if (averaging.mirror && !found.empty()) {
        dlib::flip_image_left_right(img, flipped);
    }
    std::vector<DetectedFace> faces;
    faces.reserve(found.size());
    for (const auto& d : found) {
        const std::array<glm::dvec2, 68> points = averaged_shape(
            impl_->predictor, img, averaging.mirror ? &flipped : nullptr, d.rect, averaging.jitter);
        DetectedFace face;
        face.score = d.detection_confidence;
        face.box = {static_cast<double>(d.rect.left()) / scale,
                    static_cast<double>(d.rect.top()) / scale,
                    static_cast<double>(d.rect.right() + 1) / scale,
                    static_cast<double>(d.rect.bottom() + 1) / scale};
        for (std::size_t i = 0; i < 68; ++i) {
            face.points[i] = points[i] / scale;
        }
        faces.push_back(face);
    }
    return faces;
}

} // namespace quadface
