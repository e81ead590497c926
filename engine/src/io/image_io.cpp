#include "quadface/image_io.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "extension.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace quadface {
namespace fs = std::filesystem;

ImageRGBA8::ImageRGBA8(int w, int h, std::array<std::uint8_t, 4> rgba) : width(w), height(h) {
    if (w < 0 || h < 0) {
        throw_input("image size " + std::to_string(w) + "x" + std::to_string(h) + " is negative");
    }
    pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    for (std::size_t i = 0; i < pixels.size(); i += 4) {
        std::copy(rgba.begin(), rgba.end(), pixels.begin() + static_cast<long>(i));
    }
}

namespace {

enum class Format { Png, Exr, Tiff, Jpeg };

Format format_of(const fs::path& path) {
    const std::string ext = detail::lower_extension(path);
    if (ext == ".png") {
        return Format::Png;
    }
    if (ext == ".exr") {
        return Format::Exr;
    }
    if (ext == ".tif" || ext == ".tiff") {
        return Format::Tiff;
    }
    if (ext == ".jpg" || ext == ".jpeg") {
        return Format::Jpeg;
    }
    throw_usage(path.string() + ": unknown image extension '" + ext +
                "' (use .png, .exr, .tif or .jpg)");
}

// EXR holds linear light; our pixels are sRGB-encoded 8-bit (what the raster pass writes).
float srgb_to_linear(std::uint8_t v) {
    const float c = static_cast<float>(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// PNG at the options' zlib level. At the fast levels libpng's adaptive filter choice (all five
// filters tried on every row) costs more than the compression: no filter writes a 2048² sheet
// 2.1-2.4x faster for 2 % more bytes ("Up": 1.7-1.9x, same size; docs/performance.md).
void set_png_attributes(OIIO::ImageSpec& spec, const ImageWriteOptions& options) {
    spec.attribute("png:compressionLevel", std::clamp(options.png_compression, 0, 9));
    // 0x08 is PNG_FILTER_NONE in libpng's png.h.
    if (options.png_compression <= 3) spec.attribute("png:filter", 0x08);
    spec.attribute("oiio:ColorSpace", "sRGB");
}

void write_with_oiio(const fs::path& final_path, const fs::path& temp, const ImageRGBA8& image,
                     const ImageWriteOptions& options) {
    const Format format = format_of(final_path);
    // OpenImageIO picks the writer from the name it is given; the temp name has no image
    // extension, so create from the final name and open the temp file.
    auto out = OIIO::ImageOutput::create(final_path.string());
    if (!out) {
        throw Error(ErrorKind::Output,
                    final_path.string() + ": no image writer: " + OIIO::geterror());
    }
    const int channels = format == Format::Jpeg ? 3 : 4;
    OIIO::ImageSpec spec(image.width, image.height, channels,
                         format == Format::Exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    if (channels == 4) {
        spec.alpha_channel = 3;
    }
    switch (format) {
    case Format::Png:
        set_png_attributes(spec, options);
        break;
    case Format::Jpeg:
        spec.attribute("Compression", "jpeg:" + std::to_string(options.jpeg_quality));
        spec.attribute("oiio:ColorSpace", "sRGB");
        break;
    case Format::Tiff:
        // Uncompressed: 15x faster than zip at similar sizes for the renderer's frames.
        spec.attribute("compression", "none");
        spec.attribute("oiio:ColorSpace", "sRGB");
        break;
    case Format::Exr:
        spec.attribute("compression", "zip");
        spec.attribute("oiio:ColorSpace", "Linear");
        break;
    }
    if (!out->open(temp.string(), spec)) {
        throw Error(ErrorKind::Output, final_path.string() + ": cannot write: " + out->geterror());
    }
    bool ok = false;
    const auto w = static_cast<std::size_t>(image.width);
    const auto h = static_cast<std::size_t>(image.height);
    if (format == Format::Exr) {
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
        throw Error(ErrorKind::Output, final_path.string() + ": write failed: " +
                                           (ok ? out->geterror() : write_error));
    }
}

} // namespace

void check_image_extension(const fs::path& path) { (void)format_of(path); }

void write_image(const fs::path& path, const ImageRGBA8& image, const ImageWriteOptions& options) {
    check_image_extension(path);
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<std::size_t>(image.width) *
                                   static_cast<std::size_t>(image.height) * 4) {
        throw_input(path.string() + ": image is " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " with " + std::to_string(image.pixels.size()) +
                    " bytes; expected width*height*4 > 0");
    }
    write_atomically_via(path,
                         [&](const fs::path& temp) { write_with_oiio(path, temp, image, options); });
}

std::string encode_png(const ImageRGBA8& image, const ImageWriteOptions& options) {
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
    spec.alpha_channel = 3;
    set_png_attributes(spec, options);
    if (!out->set_ioproxy(&proxy) || !out->open("frame.png", spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
        throw Error(ErrorKind::Runtime, "PNG encoding failed: " + out->geterror());
    }
    return std::string(bytes.begin(), bytes.end());
}

ImageRGBA8 read_image(const fs::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        throw_input(path.string() + ": cannot read image: " + OIIO::geterror());
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1) {
        throw_input(path.string() + ": image has no pixels");
    }
    ImageRGBA8 image(spec.width, spec.height, {0, 0, 0, 255});
    const int channels = std::min(spec.nchannels, 4);
    // Read straight into the RGBA layout; channels the file lacks keep their fill (alpha 255).
    const auto stride = static_cast<OIIO::stride_t>(4);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, image.pixels.data(), stride)) {
        throw_input(path.string() + ": cannot read image: " + in->geterror());
    }
    if (channels < 3) {
        for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
            image.pixels[i + 1] = image.pixels[i + 2] = image.pixels[i];
        }
    }
    return image;
}

ImageWritePool::ImageWritePool(unsigned threads, std::size_t queue_capacity,
                               ImageWriteOptions options)
    : options_(options) {
    if (threads == 0) {
        const unsigned hw = std::thread::hardware_concurrency();
        threads = hw > 1 ? hw - 1 : 1;
    }
    capacity_ = queue_capacity == 0 ? 2 * static_cast<std::size_t>(threads) : queue_capacity;
    workers_.reserve(threads);
    for (unsigned i = 0; i < threads; ++i) {
        workers_.emplace_back([this] { work(); });
    }
}

ImageWritePool::~ImageWritePool() {
    cancel();
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    has_work_.notify_all();
    for (auto& worker : workers_) {
        worker.join();
    }
}

void ImageWritePool::rethrow_if_failed_locked() {
    if (failure_) {
        std::rethrow_exception(failure_);
    }
}

void ImageWritePool::submit(fs::path path, ImageRGBA8 image) {
    std::unique_lock lock(mutex_);
    has_room_.wait(lock, [&] { return queue_.size() < capacity_ || failure_ != nullptr; });
    rethrow_if_failed_locked();
    queue_.push_back({std::move(path), std::move(image)});
    lock.unlock();
    has_work_.notify_one();
}

void ImageWritePool::finish() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [&] { return queue_.empty() && running_ == 0; });
    rethrow_if_failed_locked();
}

void ImageWritePool::cancel() noexcept {
    std::unique_lock lock(mutex_);
    queue_.clear();
    has_room_.notify_all();
    idle_.wait(lock, [&] { return running_ == 0; });
}

std::size_t ImageWritePool::written() const {
    std::lock_guard lock(mutex_);
    return written_;
}

void ImageWritePool::work() {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            has_work_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (queue_.empty()) {
                return;
            }
            job = std::move(queue_.front());
            queue_.pop_front();
            ++running_;
        }
        has_room_.notify_one();
        std::exception_ptr error;
        try {
            write_image(job.path, job.image, options_);
        } catch (...) {
            error = std::current_exception();
        }
        {
            std::lock_guard lock(mutex_);
            --running_;
            if (error) {
                if (!failure_) {
                    failure_ = error;
                }
                queue_.clear(); // a failed sequence is not worth finishing
            } else {
                ++written_;
            }
        }
        has_room_.notify_all();
        idle_.notify_all();
    }
}

} // namespace quadface
