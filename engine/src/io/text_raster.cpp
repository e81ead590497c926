#include "io/text_raster.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <climits>
#include <cstdint>
#include <mutex>
#include <vector>

namespace quadface::detail {
namespace {

/// FreeType's library object is not thread-safe: every use holds this lock (as OpenImageIO did).
std::mutex& freetype_mutex() {
    static std::mutex mutex;
    return mutex;
}

/// Code points of UTF-8 text; a malformed byte stands for itself.
std::vector<std::uint32_t> utf8_code_points(const std::string& text) {
    std::vector<std::uint32_t> out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto lead = static_cast<unsigned char>(text[i]);
        int extra = lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : lead >= 0xC0 ? 1 : 0;
        if (i + static_cast<std::size_t>(extra) >= text.size()) {
            extra = 0; // a sequence cut short
        }
        std::uint32_t cp = extra == 3   ? lead & 0x07u
                           : extra == 2 ? lead & 0x0Fu
                           : extra == 1 ? lead & 0x1Fu
                                        : lead;
        for (int k = 1; k <= extra; ++k) {
            cp = (cp << 6) |
                 (static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]) & 0x3Fu);
        }
        out.push_back(cp);
        i += 1 + static_cast<std::size_t>(extra);
    }
    return out;
}

/// A face at `size` pixels, closed on destruction; the caller holds freetype_mutex().
class Face {
public:
    Face(const std::string& font, int size, std::string& error) {
        static FT_Library library = nullptr;
        if (!library && FT_Init_FreeType(&library) != 0) {
            library = nullptr;
            error = "Could not initialize FreeType for font rendering";
            return;
        }
        if (FT_New_Face(library, font.c_str(), 0, &face_) != 0) {
            face_ = nullptr;
            error = "Could not set font face to \"" + font + "\"";
            return;
        }
        if (FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(size)) != 0) {
            error = "Could not set font size to " + std::to_string(size);
        }
    }
    ~Face() {
        if (face_) {
            FT_Done_Face(face_);
        }
    }
    Face(const Face&) = delete;
    Face& operator=(const Face&) = delete;
    FT_Face get() const { return face_; }

private:
    FT_Face face_ = nullptr;
};

/// Pixel rectangle [x0, x1) x [y0, y1), as OpenImageIO's ROI.
struct Box {
    int x0 = INT_MAX, x1 = INT_MIN, y0 = INT_MAX, y1 = INT_MIN;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x0 == INT_MAX; }
};

/// The union of the glyph bitmaps with one pixel of slack right and below, the pen starting at
/// (0, 0) (OpenImageIO's text_size_from_unicode).
Box glyph_box(FT_Face face, const std::vector<std::uint32_t>& text, int size) {
    Box box;
    int x = 0;
    int y = 0;
    const FT_GlyphSlot slot = face->glyph;
    for (const std::uint32_t ch : text) {
        if (ch == '\n') {
            x = 0;
            y += size;
            continue;
        }
        if (FT_Load_Char(face, ch, FT_LOAD_RENDER) != 0) {
            continue;
        }
        const int rows = static_cast<int>(slot->bitmap.rows);
        const int cols = static_cast<int>(slot->bitmap.width);
        box.y0 = std::min(box.y0, y - slot->bitmap_top);
        box.y1 = std::max(box.y1, y + rows - slot->bitmap_top + 1);
        box.x0 = std::min(box.x0, x + slot->bitmap_left);
        box.x1 = std::max(box.x1, x + cols + slot->bitmap_left + 1);
        x += static_cast<int>(slot->advance.x >> 6);
    }
    return box;
}

// OpenImageIO's 8-bit conversions: v / 255 as v * (1 / 255), and round half up with a clamp.
float from_byte(std::uint8_t v) {
    return static_cast<float>(v) * (1.0f / 255.0f);
}
std::uint8_t to_byte(float v) {
    return static_cast<std::uint8_t>(std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f));
}

} // namespace

std::string freetype_text_size(const TextRequest& request, int& width, int& height) {
    std::lock_guard lock(freetype_mutex());
    std::string error;
    const Face face(request.font, request.size, error);
    if (!error.empty()) {
        return error;
    }
    const Box box = glyph_box(face.get(), utf8_code_points(request.text), request.size);
    width = box.empty() ? 0 : box.width();
    height = box.empty() ? 0 : box.height();
    return {};
}

std::string freetype_render_text(ImageRGBA8& image, int x, int y, const TextRequest& request) {
    std::lock_guard lock(freetype_mutex());
    std::string error;
    const Face face(request.font, request.size, error);
    if (!error.empty()) {
        return error;
    }
    const std::vector<std::uint32_t> text = utf8_code_points(request.text);
    Box box = glyph_box(face.get(), text, request.size);
    if (box.empty()) {
        return {};
    }
    if (request.anchor_x == TextAnchorX::Right) {
        x -= box.width();
    } else if (request.anchor_x == TextAnchorX::Centre) {
        x -= box.width() / 2 + box.x0;
    }
    if (request.anchor_y == TextAnchorY::Top) {
        y += box.height();
    }
    const int shadow = std::max(request.shadow, 0);
    box.x0 += x - shadow;
    box.x1 += x + shadow;
    box.y0 += y - shadow;
    box.y1 += y + shadow;

    // Coverage of the text box, glyph by glyph (a later glyph's pixels replace an earlier one's).
    const int bw = box.width();
    const int bh = box.height();
    std::vector<float> coverage(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh), 0.0f);
    const auto at = [&](int px, int py) -> float& {
        return coverage[static_cast<std::size_t>(py - box.y0) * static_cast<std::size_t>(bw) +
                        static_cast<std::size_t>(px - box.x0)];
    };
    const FT_GlyphSlot slot = face.get()->glyph;
    const int origin_x = x;
    for (const std::uint32_t ch : text) {
        if (ch == '\n') {
            x = origin_x;
            y += request.size;
            continue;
        }
        if (FT_Load_Char(face.get(), ch, FT_LOAD_RENDER) != 0) {
            continue;
        }
        for (int j = 0; j < static_cast<int>(slot->bitmap.rows); ++j) {
            const int ry = y + j - slot->bitmap_top;
            for (int i = 0; i < static_cast<int>(slot->bitmap.width); ++i) {
                const int rx = x + i + slot->bitmap_left;
                at(rx, ry) = slot->bitmap.buffer[slot->bitmap.pitch * j + i] / 255.0f;
            }
        }
        x += static_cast<int>(slot->advance.x >> 6);
    }

    // The blend's alpha: the coverage, or for a shadow its maximum over a (2s+1)² square.
    std::vector<float> alpha = coverage;
    if (shadow > 0) {
        for (int py = box.y0; py < box.y1; ++py) {
            for (int px = box.x0; px < box.x1; ++px) {
                float m = 0.0f;
                for (int qy = std::max(py - shadow, box.y0);
                     qy <= std::min(py + shadow, box.y1 - 1); ++qy) {
                    for (int qx = std::max(px - shadow, box.x0);
                         qx <= std::min(px + shadow, box.x1 - 1); ++qx) {
                        m = std::max(m, at(qx, qy));
                    }
                }
                alpha[static_cast<std::size_t>(py - box.y0) * static_cast<std::size_t>(bw) +
                      static_cast<std::size_t>(px - box.x0)] = m;
            }
        }
    }

    const float text_alpha = request.colour[3];
    for (int py = std::max(box.y0, 0); py < std::min(box.y1, image.height); ++py) {
        for (int px = std::max(box.x0, 0); px < std::min(box.x1, image.width); ++px) {
            const std::size_t k =
                static_cast<std::size_t>(py - box.y0) * static_cast<std::size_t>(bw) +
                static_cast<std::size_t>(px - box.x0);
            const float value = coverage[k];
            const float a = alpha[k] * text_alpha;
            std::uint8_t* out = image.pixel(px, py);
            for (int c = 0; c < 4; ++c) {
                out[c] = to_byte(value * request.colour[c] + (1.0f - a) * from_byte(out[c]));
            }
        }
    }
    return {};
}

} // namespace quadface::detail
