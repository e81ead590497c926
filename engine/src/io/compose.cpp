#include "quadface/compose.hpp"

#include "quadface/error.hpp"

#include "oiio_module.hpp"
#include "text_raster.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace quadface {

namespace {

void check_font(const TextStyle& style) {
    if (style.size <= 0 || style.size > 1000) {
        throw_input("text size " + std::to_string(style.size) + " is out of range [1, 1000]");
    }
    std::error_code ec;
    if (style.font.find('/') != std::string::npos && !std::filesystem::exists(style.font, ec)) {
        throw_input("font " + style.font + " not found: install the fonts-dejavu-core package");
    }
}

/// A font named by its file is drawn by FreeType here; a font name is looked up by OpenImageIO
/// in its font folders (the module).
bool font_is_file(const TextStyle& style) {
    return style.font.find('/') != std::string::npos;
}

detail::TextRequest text_request(const std::string& text, const TextStyle& style) {
    detail::TextRequest request;
    request.text = text;
    request.font = style.font;
    request.size = style.size;
    for (int c = 0; c < 4; ++c) {
        request.colour[c] = style.colour[static_cast<std::size_t>(c)] / 255.0f;
    }
    request.anchor_x = style.align == TextAlign::Left     ? detail::TextAnchorX::Left
                       : style.align == TextAlign::Centre ? detail::TextAnchorX::Centre
                                                          : detail::TextAnchorX::Right;
    request.anchor_y =
        style.anchor == TextAnchor::Top ? detail::TextAnchorY::Top : detail::TextAnchorY::Baseline;
    request.shadow = style.shadow;
    return request;
}

} // namespace

std::array<int, 2> text_extent(const std::string& text, const TextStyle& style) {
    check_font(style);
    if (text.empty()) {
        return {0, 0};
    }
    int width = 0;
    int height = 0;
    const detail::TextRequest request = text_request(text, style);
    const std::string error = font_is_file(style)
                                  ? detail::freetype_text_size(request, width, height)
                                  : detail::oiio().text_size(request, width, height);
    if (!error.empty()) {
        throw_input("cannot load font " + style.font + ": " + error);
    }
    return {width, height};
}

void draw_text(ImageRGBA8& image, int x, int y, const std::string& text, const TextStyle& style) {
    check_font(style);
    if (text.empty() || image.width <= 0 || image.height <= 0) {
        return;
    }
    const detail::TextRequest request = text_request(text, style);
    const std::string error = font_is_file(style)
                                  ? detail::freetype_render_text(image, x, y, request)
                                  : detail::oiio().render_text(image, x, y, request);
    if (!error.empty()) {
        throw_input("cannot draw text with font " + style.font + ": " + error);
    }
}

void blit(ImageRGBA8& dst, const ImageRGBA8& src, int x, int y) {
    const int x0 = std::max(0, x);
    const int y0 = std::max(0, y);
    const int x1 = std::min(dst.width, x + src.width);
    const int y1 = std::min(dst.height, y + src.height);
    if (x1 <= x0 || y1 <= y0) {
        return;
    }
    // Source (0, 0) lands on (x, y): row by row, the part of each row that lies inside dst.
    const auto bytes = static_cast<std::size_t>(x1 - x0) * 4;
    for (int row = y0; row < y1; ++row) {
        std::memcpy(dst.pixel(x0, row), src.pixel(x0 - x, row - y), bytes);
    }
}

ImageRGBA8 crop(const ImageRGBA8& image, int x, int y, int w, int h) {
    if (w <= 0 || h <= 0 || x < 0 || y < 0 || x + w > image.width || y + h > image.height) {
        throw Error(ErrorKind::Runtime, "crop: " + std::to_string(w) + "x" + std::to_string(h) +
                                            " at " + std::to_string(x) + "," +
                                            std::to_string(y) + " is outside the image");
    }
    ImageRGBA8 out(w, h);
    const auto bytes = static_cast<std::size_t>(w) * 4;
    for (int row = 0; row < h; ++row) {
        std::memcpy(out.pixel(0, row), image.pixel(x, y + row), bytes);
    }
    return out;
}

ImageRGBA8 compose_sheet(const std::vector<ImageRGBA8>& tiles, int rows, int columns,
                         const std::vector<std::string>& row_labels,
                         const std::vector<std::string>& column_labels, const SheetLayout& layout) {
    if (rows <= 0 || columns <= 0 ||
        tiles.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns)) {
        throw_input("sheet: " + std::to_string(tiles.size()) + " tiles for a " +
                    std::to_string(rows) + "x" + std::to_string(columns) + " grid");
    }
    if (!row_labels.empty() && row_labels.size() != static_cast<std::size_t>(rows)) {
        throw_input("sheet: " + std::to_string(row_labels.size()) + " row labels for " +
                    std::to_string(rows) + " rows");
    }
    if (!column_labels.empty() && column_labels.size() != static_cast<std::size_t>(columns)) {
        throw_input("sheet: " + std::to_string(column_labels.size()) + " column labels for " +
                    std::to_string(columns) + " columns");
    }
    if (layout.pad < 0 || layout.pad > 4096) {
        throw_input("sheet: padding " + std::to_string(layout.pad) + " is out of range [0, 4096]");
    }
    const int tw = tiles.front().width;
    const int th = tiles.front().height;
    for (const auto& tile : tiles) {
        if (tile.width != tw || tile.height != th) {
            throw_input("sheet: tiles differ in size");
        }
    }
    // The label band is as tall as the font's line (extent of a string with ascenders and
    // descenders), so every row of labels lines up whatever its letters.
    const int line_h = text_extent("Hgjy", layout.label).at(1);
    int label_w = 0;
    for (const auto& label : row_labels) {
        label_w = std::max(label_w, text_extent(label, layout.label)[0]);
    }
    const int left = layout.pad + (label_w > 0 ? label_w + layout.pad : 0);
    const int title_h = layout.title.empty() ? 0 : text_extent("Hgjy", layout.title_style)[1];
    const int title_band = title_h > 0 ? title_h + layout.pad : 0;
    const int column_band = column_labels.empty() ? 0 : line_h + layout.pad / 2;
    const int top = layout.pad + title_band + column_band;
    const int width = left + columns * tw + (columns - 1) * layout.pad + layout.pad;
    const int height = top + rows * th + (rows - 1) * layout.pad + layout.pad;

    ImageRGBA8 sheet(width, height, layout.background);
    if (!layout.title.empty()) {
        draw_text(sheet, left, layout.pad, layout.title, layout.title_style);
    }
    for (int c = 0; c < columns; ++c) {
        const int x = left + c * (tw + layout.pad);
        if (!column_labels.empty()) {
            TextStyle style = layout.label;
            style.align = TextAlign::Centre;
            draw_text(sheet, x + tw / 2, layout.pad + title_band,
                      column_labels[static_cast<std::size_t>(c)], style);
        }
    }
    for (int r = 0; r < rows; ++r) {
        const int y = top + r * (th + layout.pad);
        if (!row_labels.empty()) {
            TextStyle style = layout.label;
            style.align = TextAlign::Right;
            draw_text(sheet, left - layout.pad, y + (th - line_h) / 2,
                      row_labels[static_cast<std::size_t>(r)], style);
        }
        for (int c = 0; c < columns; ++c) {
            blit(sheet,
                 tiles[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                       static_cast<std::size_t>(c)],
                 left + c * (tw + layout.pad), y);
        }
    }
    return sheet;
}

ImageRGBA8 tile_images(const std::vector<ImageRGBA8>& tiles, int columns, Rgba background) {
    if (tiles.empty() || columns <= 0) {
        throw_input("tiling: no tiles or no columns");
    }
    const int tw = tiles.front().width;
    const int th = tiles.front().height;
    const int count = static_cast<int>(tiles.size());
    const int cols = std::min(columns, count);
    const int rows = (count + cols - 1) / cols;
    ImageRGBA8 out(cols * tw, rows * th, background);
    for (int i = 0; i < count; ++i) {
        const auto& tile = tiles[static_cast<std::size_t>(i)];
        if (tile.width != tw || tile.height != th) {
            throw_input("tiling: tiles differ in size");
        }
        blit(out, tile, (i % cols) * tw, (i / cols) * th);
    }
    return out;
}

} // namespace quadface
