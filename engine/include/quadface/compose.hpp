#pragma once
// Labels and sheets: text drawn with OpenImageIO's FreeType renderer in DejaVu Sans
// (fonts-dejavu-core), and a grid of equal tiles with row and column labels (the native
// equivalent of `oiiotool --mosaic:pad=N CxR`, reference/style.md §3 "Expression sheets").
#include "quadface/image_io.hpp"

#include <array>
#include <string>
#include <vector>

namespace quadface {

/// DejaVu Sans from fonts-dejavu-core. OIIO's own default font is not installed on Debian, so a
/// font is always named (reference/lavapipe.md §6 "Text").
inline constexpr const char* default_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

using Rgba = std::array<std::uint8_t, 4>;

enum class TextAlign { Left, Centre, Right };
/// What `y` of draw_text marks: the text's top edge, or its baseline.
enum class TextAnchor { Top, Baseline };

struct TextStyle {
    int size = 20;                       ///< nominal height in pixels
    Rgba colour{235, 235, 235, 255};
    TextAlign align = TextAlign::Left;
    std::string font = default_font_path;
    TextAnchor anchor = TextAnchor::Top;
    int shadow = 0; ///< a dark outline this many pixels wide (OpenImageIO's text shadow)
};

/// Width and height in pixels of `text` (one line) in `style`. Error(Input) when the font cannot
/// be loaded ("install fonts-dejavu-core").
std::array<int, 2> text_extent(const std::string& text, const TextStyle& style);

/// Draws `text` with its top edge (or baseline, by style.anchor) at `y`, anchored at `x` by
/// style.align, blending over the image.
void draw_text(ImageRGBA8& image, int x, int y, const std::string& text, const TextStyle& style);

struct SheetLayout {
    int pad = 16;                          ///< space between tiles and around the grid
    Rgba background{32, 32, 36, 255};
    TextStyle label;                       ///< row and column labels
    std::string title;                     ///< optional line above the column labels
    TextStyle title_style{
        28, {250, 250, 250, 255}, TextAlign::Left, default_font_path, TextAnchor::Top, 0};
};

/// Lays out rows x columns tiles (row-major in `tiles`, all the same size) with column labels
/// above, row labels at the left, and the title on top. Error(Input) when the counts or tile
/// sizes disagree.
ImageRGBA8 compose_sheet(const std::vector<ImageRGBA8>& tiles, int rows, int columns,
                         const std::vector<std::string>& row_labels,
                         const std::vector<std::string>& column_labels,
                         const SheetLayout& layout = {});

/// Tiles without labels or padding, row-major; the last row may be partly empty (filled with
/// `background`). Used for crowds.
ImageRGBA8 tile_images(const std::vector<ImageRGBA8>& tiles, int columns, Rgba background);

/// Copies `src` into `dst` with its top-left corner at (x, y); parts outside are clipped.
void blit(ImageRGBA8& dst, const ImageRGBA8& src, int x, int y);
/// The w x h pixels at (x, y), which must lie inside `image` (Error(Runtime) otherwise).
ImageRGBA8 crop(const ImageRGBA8& image, int x, int y, int w, int h);

} // namespace quadface
