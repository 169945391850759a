// A tiny built-in 5x7 bitmap font (data in font.cpp, drawn for this project; no font files) and text
// drawing onto an Image. Covers space, digits, A-Z and common punctuation; lower case is drawn as
// upper case, anything else as '?'. Each glyph cell is 6 x 8 pixels (one column and row of spacing)
// times `scale`.
#pragma once
#include <string>

#include "render/image.hpp"

namespace aiw {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6, kGlyphLine = 8;

// The 7 rows of a glyph, bit 4 = leftmost column.
const uint8_t* glyph_rows(char c);
// Width and height in pixels of `text` drawn at `scale` (one line).
int text_width(const std::string& text, int scale = 1);
inline int text_height(int scale = 1) { return kGlyphHeight * scale; }
// Draws `text` with its top-left corner at (x, y), clipped to the image.
void draw_text(Image& img, int x, int y, const std::string& text, Rgb color, int scale = 1);

}  // namespace aiw
