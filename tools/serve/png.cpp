// In-memory PNG for HTTP replies (image_io.hpp writes files; a reply needs bytes).
#include "serve.hpp"

#include "quadface/error.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>

namespace quadface::serve {

std::string encode_png(const ImageRGBA8& image, int compression) {
    const auto expected = static_cast<std::size_t>(image.width) *
                          static_cast<std::size_t>(image.height) * 4;
    if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected) {
        throw Error(ErrorKind::Runtime, "encode_png: inconsistent image");
    }
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    auto out = OIIO::ImageOutput::create("frame.png");
    if (!out) {
        throw Error(ErrorKind::Runtime, "OpenImageIO has no PNG writer");
    }
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", std::clamp(compression, 0, 9));
    spec.attribute("oiio:ColorSpace", "sRGB");
    if (!out->set_ioproxy(&proxy) || !out->open("frame.png", spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
        throw Error(ErrorKind::Runtime, "PNG encoding failed: " + out->geterror());
    }
    return std::string(bytes.begin(), bytes.end());
}

} // namespace quadface::serve
