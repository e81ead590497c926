// Photos for the landmark detector: the header is checked before a pixel is decoded, so a
// 20000 x 20000 image (1.6 GB of RGBA) is refused for the price of its header.
#include "quadface/face_landmarks.hpp"

#include "quadface/error.hpp"

#include "io/oiio_module.hpp"

namespace quadface {

ImageRGBA8 read_photo(const std::filesystem::path& path, std::uint64_t max_pixels) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw_input(name + ": no such file");
    }
    ImageRGBA8 image;
    const detail::ReadResult read = detail::oiio().read_image(name, 16, max_pixels, image);
    switch (read.status) {
    case detail::ReadStatus::Ok:
        break;
    case detail::ReadStatus::CannotOpen:
        // OpenImageIO's own message is dropped: "not an image" says what the user needs.
        throw_input(name + ": not an image OpenImageIO can read");
    case detail::ReadStatus::Rejected: {
        // Refused for its size: over the budget when both sides are big enough, else too small
        // (a header without channels is reported as too small too).
        const std::string size = std::to_string(read.width) + "x" + std::to_string(read.height);
        const bool big_enough = read.width >= 16 && read.height >= 16;
        if (big_enough &&
            static_cast<std::uint64_t>(read.width) * static_cast<std::uint64_t>(read.height) >
                max_pixels) {
            throw_input(name + ": image is " + size + " pixels, over the " +
                        std::to_string(max_pixels / 1'000'000) + " Mpx a photo may have");
        }
        throw_input(name + ": image is " + size + " pixels, too small to hold a face");
    }
    case detail::ReadStatus::CannotDecode:
        throw_input(name + ": cannot decode the image: " + read.message);
    }
    return image;
}

} // namespace quadface
