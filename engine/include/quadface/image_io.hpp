#pragma once
// Writing rendered images: one call for one file, and a worker pool so that encoding (PNG costs
// more than rendering on lavapipe: reference/lavapipe.md §5) overlaps the rendering of the next
// frame. Every file is written to a temporary name and renamed (atomic_file.hpp).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace quadface {

/// 8-bit sRGB-encoded RGBA, rows top to bottom, no padding: pixels.size() == width*height*4.
struct ImageRGBA8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;

    ImageRGBA8() = default;
    /// A width x height image filled with `rgba`.
    ImageRGBA8(int w, int h, std::array<std::uint8_t, 4> rgba = {0, 0, 0, 255});
    std::uint8_t* pixel(int x, int y) {
        return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(x)) * 4;
    }
    const std::uint8_t* pixel(int x, int y) const {
        return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(x)) * 4;
    }
};

struct ImageWriteOptions {
    /// zlib level for PNG, 0..9. 1 is ~2.4x faster than the default 6 for ~1.5x the size
    /// (reference/lavapipe.md §5: 41 ms vs 97 ms at 1024²).
    int png_compression = 1;
    int jpeg_quality = 92;
};

/// The formats written, chosen by extension: png, exr (half float, linear), tif/tiff, jpg/jpeg
/// (no alpha). Any other extension is Error(Usage) naming the path.
void check_image_extension(const std::filesystem::path& path);

/// Writes `image` to `path` atomically. Error(Output) naming the path when it cannot be written,
/// Error(Usage) for an unknown extension, Error(Input) for an inconsistent image.
void write_image(const std::filesystem::path& path, const ImageRGBA8& image,
                 const ImageWriteOptions& options = {});

/// The PNG file `write_image` writes, as bytes in memory (an HTTP reply); Error(Runtime) for an
/// inconsistent image.
std::string encode_png(const ImageRGBA8& image, const ImageWriteOptions& options = {});

/// Reads an 8-bit RGBA image (any format OpenImageIO reads; missing alpha becomes 255).
/// Error(Input) naming the path.
ImageRGBA8 read_image(const std::filesystem::path& path);

/// Image encoding beside the renderer, on the process's shared worker threads (the ones the CPU
/// deformers use), at most `threads` images at once, fed through a bounded queue. submit()
/// blocks while the queue is full, so a fast renderer cannot run ahead without bound. The first
/// failure is kept and rethrown by the next submit() or by finish(); later jobs are dropped.
class ImageWritePool {
public:
    /// `threads` 0 picks max(1, hardware threads - 1); `queue_capacity` 0 picks 2 x threads.
    explicit ImageWritePool(unsigned threads = 0, std::size_t queue_capacity = 0,
                            ImageWriteOptions options = {});
    ~ImageWritePool(); ///< finishes running writes, drops queued ones, never throws
    ImageWritePool(const ImageWritePool&) = delete;
    ImageWritePool& operator=(const ImageWritePool&) = delete;

    void submit(std::filesystem::path path, ImageRGBA8 image);
    /// Waits until every submitted image is written; rethrows the first failure.
    void finish();
    /// Drops queued images and waits for the ones being written (those complete or are removed,
    /// as every write is atomic). Does not throw.
    void cancel() noexcept;

    std::size_t written() const;
    /// The most images encoded at once.
    unsigned thread_count() const { return threads_; }

private:
    /// Shared with the tasks posted to the thread pool, which may start after this object is
    /// gone (they then find the queue empty and leave).
    struct State;
    unsigned threads_;
    std::shared_ptr<State> state_;
};

} // namespace quadface
