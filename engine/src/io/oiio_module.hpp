#pragma once
// OpenImageIO as a module loaded on first use (engine/oiio/oiio_module.cpp, libquadface_oiio.so).
// Linked into the process, libOpenImageIO pulls in ~240 shared libraries (FFmpeg, GDAL, OpenCV,
// OpenVDB, GStreamer, ...) whose loading and relocation cost every process ~0.35 s of CPU before
// main() (docs/performance.md, "Start-up and page faults"); the commands that render and write
// PNG (crowd, sheet, render, play, turntable, dataset, serve) never need it. PNG is written
// through libpng (png_writer.hpp) and labels through FreeType (text_raster.hpp) directly; reading
// images, EXR, TIFF and JPEG, and fonts given by name go through this module.
//
// The module and the engine are built together by the same compiler, so the table passes C++
// types; no exception crosses it: a function reports failure as a non-empty message.
#include "quadface/image_io.hpp"

#include <cstdint>
#include <string>

namespace quadface::detail {

/// Bumped whenever the table below changes, so a stale module is refused instead of misused.
inline constexpr int oiio_module_abi = 1;

/// How read_image_file ended.
enum class ReadStatus {
    Ok,
    CannotOpen,   ///< not a file OpenImageIO can open; message holds its error
    Rejected,     ///< the header fails the size limits; width / height say what it holds
    CannotDecode, ///< the pixels could not be read; message holds the error
};

struct ReadResult {
    ReadStatus status = ReadStatus::Ok;
    int width = 0;
    int height = 0;
    std::string message;
};

/// Text placement (OpenImageIO's TextAlignX / TextAlignY).
enum class TextAnchorX { Left, Centre, Right };
enum class TextAnchorY { Top, Baseline };

struct TextRequest {
    std::string text;
    std::string font;
    int size = 20;
    float colour[4] = {1, 1, 1, 1};
    TextAnchorX anchor_x = TextAnchorX::Left;
    TextAnchorY anchor_y = TextAnchorY::Top;
    int shadow = 0; ///< OpenImageIO's shadow width in pixels
};

struct OiioApi {
    int abi;
    /// Writes `image` into `temp` in the format OpenImageIO picks for `final_path`'s extension
    /// (EXR half float in linear light, TIFF uncompressed, JPEG at options.jpeg_quality without
    /// alpha). The message names final_path.
    std::string (*write_image)(const std::string& final_path, const std::string& temp,
                               const ImageRGBA8& image, const ImageWriteOptions& options);
    /// Reads an 8-bit RGBA image (missing alpha 255, grey copied to RGB) when its header has at
    /// least `min_side` pixels on both sides, at most `max_pixels` pixels and a channel.
    ReadResult (*read_image)(const std::string& path, int min_side, std::uint64_t max_pixels,
                             ImageRGBA8& out);
    /// Width and height of one line of text; a message when the font cannot be loaded.
    std::string (*text_size)(const TextRequest& request, int& width, int& height);
    /// Draws the text "over" the image in place.
    std::string (*render_text)(ImageRGBA8& image, int x, int y, const TextRequest& request);
};

/// The module's table, loaded on the first call (thread-safe); Error(Runtime) naming the module
/// and the loader's message when it cannot be loaded.
const OiioApi& oiio();

} // namespace quadface::detail
