#pragma once
// PNG through libpng directly, the format every render command writes: OpenImageIO, which wrote
// it before, costs each process ~0.35 s of start-up (oiio_module.hpp). The files carry what
// OpenImageIO's writer put in them (sRGB, gAMA and cHRM chunks, a zero oFFs, the
// "oiio:ColorSpace" text) and the same compressed pixels.
#include "quadface/image_io.hpp"

#include <string>

namespace quadface::detail {

/// `image` (consistent: width * height * 4 bytes, both > 0) as a PNG file's bytes, at zlib level
/// options.png_compression (clamped to 0..9): no row filter at levels <= 3, libpng's adaptive
/// choice above. Error(Runtime) when libpng fails.
std::string png_bytes(const ImageRGBA8& image, const ImageWriteOptions& options);

} // namespace quadface::detail
