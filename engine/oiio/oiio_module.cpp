// libquadface_oiio.so: everything the engine asks of OpenImageIO, behind the table of
// io/oiio_module.hpp, so that only the processes that read images, write EXR, TIFF or JPEG, or draw
// text load OpenImageIO and its ~240 dependencies. Nothing here throws across the table.
#include "io/oiio_module.hpp"
#include "io/extension.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

namespace {

using quadface::ImageRGBA8;
using quadface::ImageWriteOptions;
namespace qd = quadface::detail;

// EXR holds linear light; our pixels are sRGB-encoded 8-bit (what the raster pass writes).
float srgb_to_linear(std::uint8_t v) {
    const float c = static_cast<float>(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::string write_image(const std::string& final_path, const std::string& temp,
                        const ImageRGBA8& image, const ImageWriteOptions& options) try {
    const std::string ext = qd::lower_extension(final_path);
    const bool exr = ext == ".exr";
    const bool jpeg = ext == ".jpg" || ext == ".jpeg";
    // OpenImageIO picks the writer from the name it is given; the temp name has no image
    // extension, so create from the final name and open the temp file.
    auto out = OIIO::ImageOutput::create(final_path);
    if (!out) {
        return final_path + ": no image writer: " + OIIO::geterror();
    }
    const int channels = jpeg ? 3 : 4;
    OIIO::ImageSpec spec(image.width, image.height, channels,
                         exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    if (channels == 4) {
        spec.alpha_channel = 3;
    }
    if (jpeg) {
        spec.attribute("Compression", "jpeg:" + std::to_string(options.jpeg_quality));
        spec.attribute("oiio:ColorSpace", "sRGB");
    } else if (exr) {
        spec.attribute("compression", "zip");
        spec.attribute("oiio:ColorSpace", "Linear");
    } else {
        // TIFF uncompressed: 15x faster than zip at similar sizes for the renderer's frames.
        spec.attribute("compression", "none");
        spec.attribute("oiio:ColorSpace", "sRGB");
    }
    if (!out->open(temp, spec)) {
        return final_path + ": cannot write: " + out->geterror();
    }
    bool ok = false;
    const auto w = static_cast<std::size_t>(image.width);
    const auto h = static_cast<std::size_t>(image.height);
    if (exr) {
        std::vector<float> linear(w * h * 4);
        for (std::size_t i = 0; i < linear.size(); ++i) {
            linear[i] = (i % 4 == 3) ? static_cast<float>(image.pixels[i]) / 255.0f
                                     : srgb_to_linear(image.pixels[i]);
        }
        ok = out->write_image(OIIO::TypeDesc::FLOAT, linear.data());
    } else if (channels == 3) {
        std::vector<std::uint8_t> rgb(w * h * 3);
        for (std::size_t p = 0; p < w * h; ++p) {
            std::copy_n(image.pixels.data() + p * 4, 3, rgb.data() + p * 3);
        }
        ok = out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
    } else {
        ok = out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data());
    }
    const std::string write_error = ok ? std::string() : out->geterror();
    if (!out->close() || !ok) {
        return final_path + ": write failed: " + (ok ? out->geterror() : write_error);
    }
    return {};
} catch (const std::exception& e) {
    return final_path + ": write failed: " + e.what();
}

qd::ReadResult read_image(const std::string& path, int min_side, std::uint64_t max_pixels,
                          ImageRGBA8& image) try {
    qd::ReadResult result;
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        result.status = qd::ReadStatus::CannotOpen;
        result.message = OIIO::geterror(); // also clears OpenImageIO's message
        return result;
    }
    const OIIO::ImageSpec& spec = in->spec();
    result.width = spec.width;
    result.height = spec.height;
    const auto pixels = static_cast<std::uint64_t>(std::max(spec.width, 0)) *
                        static_cast<std::uint64_t>(std::max(spec.height, 0));
    if (spec.width < min_side || spec.height < min_side || spec.nchannels < 1 ||
        pixels > max_pixels) {
        result.status = qd::ReadStatus::Rejected;
        return result;
    }
    image.width = spec.width;
    image.height = spec.height;
    image.pixels.assign(pixels * 4, 0);
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) {
        image.pixels[i] = 255;
    }
    const int channels = std::min(spec.nchannels, 4);
    // Read straight into the RGBA layout; channels the file lacks keep their fill (alpha 255).
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, image.pixels.data(),
                        static_cast<OIIO::stride_t>(4))) {
        result.status = qd::ReadStatus::CannotDecode;
        result.message = in->geterror();
        return result;
    }
    if (channels < 3) {
        for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
            image.pixels[i + 1] = image.pixels[i + 2] = image.pixels[i];
        }
    }
    return result;
} catch (const std::exception& e) {
    qd::ReadResult result;
    result.status = qd::ReadStatus::CannotDecode;
    result.message = e.what();
    return result;
}

std::string text_size(const qd::TextRequest& request, int& width, int& height) try {
    const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(request.text, request.size, request.font);
    if (!roi.defined()) {
        return OIIO::geterror();
    }
    width = roi.width();
    height = roi.height();
    return {};
} catch (const std::exception& e) {
    return e.what();
}

std::string render_text(ImageRGBA8& image, int x, int y, const qd::TextRequest& request) try {
    // Wrap the caller's pixels; render_text composites "over" them in place.
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 3;
    OIIO::ImageBuf buf(spec, image.pixels.data());
    const auto align_x =
        request.anchor_x == qd::TextAnchorX::Left     ? OIIO::ImageBufAlgo::TextAlignX::Left
        : request.anchor_x == qd::TextAnchorX::Centre ? OIIO::ImageBufAlgo::TextAlignX::Center
                                                      : OIIO::ImageBufAlgo::TextAlignX::Right;
    const auto align_y = request.anchor_y == qd::TextAnchorY::Top
                             ? OIIO::ImageBufAlgo::TextAlignY::Top
                             : OIIO::ImageBufAlgo::TextAlignY::Baseline;
    if (!OIIO::ImageBufAlgo::render_text(buf, x, y, request.text, request.size, request.font,
                                         request.colour, align_x, align_y, request.shadow)) {
        return buf.geterror();
    }
    return {};
} catch (const std::exception& e) {
    return e.what();
}

const qd::OiioApi api{qd::oiio_module_abi, write_image, read_image, text_size, render_text};

} // namespace

extern "C" __attribute__((visibility("default"))) const quadface::detail::OiioApi*
quadface_oiio_api() {
    return &api;
}
