#include "quadface/image_io.hpp"

#include "concurrency/thread_pool.hpp"

#include "extension.hpp"
#include "oiio_module.hpp"
#include "png_writer.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <array>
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
    if (format_of(path) == Format::Png) {
        write_file_atomically(path, detail::png_bytes(image, options));
        return;
    }
    const detail::OiioApi& oiio = detail::oiio();
    write_atomically_via(path, [&](const fs::path& temp) {
        const std::string error = oiio.write_image(path.string(), temp.string(), image, options);
        if (!error.empty()) {
            throw Error(ErrorKind::Output, error);
        }
    });
}

std::string encode_png(const ImageRGBA8& image, const ImageWriteOptions& options) {
    const auto expected = static_cast<std::size_t>(image.width) *
                          static_cast<std::size_t>(image.height) * 4;
    if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected) {
        throw Error(ErrorKind::Runtime, "encode_png: inconsistent image");
    }
    return detail::png_bytes(image, options);
}

ImageRGBA8 read_image(const fs::path& path) {
    ImageRGBA8 image;
    const detail::ReadResult read = detail::oiio().read_image(path.string(), 1, UINT64_MAX, image);
    switch (read.status) {
    case detail::ReadStatus::Ok:
        return image;
    case detail::ReadStatus::Rejected:
        throw_input(path.string() + ": image has no pixels");
    case detail::ReadStatus::CannotOpen:
    case detail::ReadStatus::CannotDecode:
        break;
    }
    throw_input(path.string() + ": cannot read image: " + read.message);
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
