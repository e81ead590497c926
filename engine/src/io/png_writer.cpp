#include "io/png_writer.hpp"

#include "quadface/error.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <new>
#include <vector>

namespace quadface::detail {
namespace {

struct PngSink {
    std::string* bytes = nullptr;
    bool out_of_memory = false;
    char error[160] = {};
};

void sink_append(png_structp png, png_bytep data, png_size_t size) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    if (sink->out_of_memory) {
        return;
    }
    try {
        sink->bytes->append(reinterpret_cast<const char*>(data), size);
    } catch (const std::bad_alloc&) {
        sink->out_of_memory = true; // reported after libpng returns (no longjmp out of a catch)
    }
}

void sink_flush(png_structp) {}

[[noreturn]] void sink_error(png_structp png, png_const_charp message) {
    auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
    std::strncpy(sink->error, message ? message : "libpng error", sizeof(sink->error) - 1);
    png_longjmp(png, 1);
}

void sink_warning(png_structp, png_const_charp) {}

// Everything libpng may longjmp out of: plain data only, so that nothing with a destructor is
// skipped.
bool translucent(const std::uint8_t* row, std::size_t bytes) {
    for (std::size_t i = 3; i < bytes; i += 4) {
        if (row[i] != 255) {
            return true;
        }
    }
    return false;
}

// OpenImageIO holds colour premultiplied by alpha and its PNG writer divides it out (PNG's alpha is
// unassociated), as f * 255 / alpha in integers; its reader multiplies it back. Rows with
// translucent pixels (text shadows on the head overlay) are written the same way, so that files
// and read_image round trips stay as they were.
const std::uint8_t* unassociated(const std::uint8_t* row, std::size_t bytes, std::uint8_t* out) {
    for (std::size_t i = 0; i < bytes; i += 4) {
        const unsigned a = row[i + 3];
        for (std::size_t c = 0; c < 3; ++c) {
            out[i + c] = a == 0 ? row[i + c]
                                : static_cast<std::uint8_t>(std::min(255u, row[i + c] * 255u / a));
        }
        out[i + 3] = row[i + 3];
    }
    return out;
}

void write_png_rows(png_structp png, png_infop info, const ImageRGBA8& image, int level,
                    std::uint8_t* scratch) {
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, level);
    // At the fast levels libpng's adaptive filter choice (all five filters tried on every row)
    // costs more than the compression: no filter writes a 2048² sheet 2.1-2.4x faster for 2 %
    // more bytes ("Up": 1.7-1.9x, same size; docs/performance.md).
    if (level <= 3) {
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    }
    // What OpenImageIO's writer adds for an sRGB image, so files stay as they were.
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    char key[] = "oiio:ColorSpace";
    char value[] = "sRGB";
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = key;
    text.text = value;
    png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    const std::size_t stride = static_cast<std::size_t>(image.width) * 4;
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t* row = image.pixels.data() + static_cast<std::size_t>(y) * stride;
        png_write_row(png, translucent(row, stride) ? unassociated(row, stride, scratch) : row);
    }
    png_write_end(png, info);
}

bool encode_png_guarded(png_structp png, png_infop info, const ImageRGBA8& image, int level,
                        std::uint8_t* scratch) {
    if (setjmp(png_jmpbuf(png))) {
        return false;
    }
    write_png_rows(png, info, image, level, scratch);
    return true;
}

} // namespace

std::string png_bytes(const ImageRGBA8& image, const ImageWriteOptions& options) {
    std::string bytes;
    // About what level 1 makes of a rendered frame; the string grows if it needs to.
    bytes.reserve(image.pixels.size() / 6 + 1024);
    PngSink sink;
    sink.bytes = &bytes;
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, sink_error, sink_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, nullptr);
        throw Error(ErrorKind::Runtime, "PNG encoding failed: libpng could not start");
    }
    png_set_write_fn(png, &sink, sink_append, sink_flush);
    std::vector<std::uint8_t> scratch(static_cast<std::size_t>(image.width) * 4);
    const bool ok = encode_png_guarded(png, info, image, std::clamp(options.png_compression, 0, 9),
                                       scratch.data());
    png_destroy_write_struct(&png, &info);
    if (sink.out_of_memory) {
        throw std::bad_alloc();
    }
    if (!ok) {
        throw Error(ErrorKind::Runtime, std::string("PNG encoding failed: ") + sink.error);
    }
    return bytes;
}

} // namespace quadface::detail
