#pragma once
// Text through FreeType directly, for a font given as a file: the sheets' and overlays' labels
// without loading OpenImageIO (oiio_module.hpp). It draws what OpenImageIO 2.4's
// ImageBufAlgo::text_size and render_text drew, which the labels used before: the same glyph
// boxes, alignment arithmetic, drop shadow (a square dilation) and "over" blend, so the sheets keep
// their pixels.
#include "io/oiio_module.hpp"

#include <string>

namespace quadface::detail {

/// Width and height of the text's glyph boxes (one line per '\n'); {0, 0} when no glyph renders.
/// A message when the font file cannot be opened or sized.
std::string freetype_text_size(const TextRequest& request, int& width, int& height);

/// Draws the text "over" `image` (alpha = glyph coverage x colour alpha), clipped to the image.
std::string freetype_render_text(ImageRGBA8& image, int x, int y, const TextRequest& request);

} // namespace quadface::detail
