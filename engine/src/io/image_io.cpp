#include "quadface/image_io.hpp"

#include "concurrency/thread_pool.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "extension.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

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

struct ImageWritePool::State {
    struct Job {
        fs::path path;
        ImageRGBA8 image;
    };
    ImageWriteOptions options;
    std::size_t capacity = 0;
    unsigned max_writers = 1;
    mutable std::mutex mutex;
    std::condition_variable has_room;
    std::condition_variable idle;
    std::deque<Job> queue;
    unsigned writers = 0; ///< pool tasks posted and not yet finished
    std::size_t running = 0;
    std::size_t written = 0;
    std::exception_ptr failure;

    /// A pool task: writes queued images until the queue is empty.
    static void drain(const std::shared_ptr<State>& state) {
        std::unique_lock lock(state->mutex);
        while (!state->queue.empty()) {
            Job job = std::move(state->queue.front());
            state->queue.pop_front();
            ++state->running;
            lock.unlock();
            state->has_room.notify_one();
            std::exception_ptr error;
            try {
                write_image(job.path, job.image, state->options);
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            --state->running;
            if (error) {
                if (!state->failure) {
                    state->failure = error;
                }
                state->queue.clear(); // a failed sequence is not worth finishing
            } else {
                ++state->written;
            }
            state->has_room.notify_all();
        }
        --state->writers;
        state->idle.notify_all();
    }
};

ImageWritePool::ImageWritePool(unsigned threads, std::size_t queue_capacity,
                               ImageWriteOptions options)
    : state_(std::make_shared<State>()) {
    if (threads == 0) {
        const unsigned hw = std::thread::hardware_concurrency();
        threads = hw > 1 ? hw - 1 : 1;
    }
    threads_ = threads;
    state_->options = options;
    state_->max_writers = threads;
    state_->capacity = queue_capacity == 0 ? 2 * static_cast<std::size_t>(threads) : queue_capacity;
}

ImageWritePool::~ImageWritePool() { cancel(); }

void ImageWritePool::submit(fs::path path, ImageRGBA8 image) {
    State& s = *state_;
    std::unique_lock lock(s.mutex);
    s.has_room.wait(lock, [&] { return s.queue.size() < s.capacity || s.failure != nullptr; });
    if (s.failure) {
        std::rethrow_exception(s.failure);
    }
    s.queue.push_back({std::move(path), std::move(image)});
    if (s.writers < s.max_writers) {
        ++s.writers;
        lock.unlock();
        ThreadPool::shared().post([state = state_] { State::drain(state); });
    }
}

void ImageWritePool::finish() {
    State& s = *state_;
    std::unique_lock lock(s.mutex);
    s.idle.wait(lock, [&] { return s.queue.empty() && s.writers == 0; });
    if (s.failure) {
        std::rethrow_exception(s.failure);
    }
}

void ImageWritePool::cancel() noexcept {
    State& s = *state_;
    std::unique_lock lock(s.mutex);
    s.queue.clear();
    s.has_room.notify_all();
    s.idle.wait(lock, [&] { return s.running == 0; });
}

std::size_t ImageWritePool::written() const {
    std::lock_guard lock(state_->mutex);
    return state_->written;
}

} // namespace quadface
