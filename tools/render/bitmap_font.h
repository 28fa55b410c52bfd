#pragma once

// A tiny 5 x 7 pixel font for labels in pictures: capital letters (small letters are drawn as
// capitals), digits and a little punctuation; other characters are drawn as '?'.

#include <string_view>

#include "tools/render/png_image.h"

namespace haystack::tools::render {

inline constexpr int kGlyphWidth = 5;   // pixels, at scale 1
inline constexpr int kGlyphHeight = 7;  // pixels, at scale 1
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;

/// Width in pixels of `text` drawn at `scale` (each font pixel a scale x scale square).
int textWidth(std::string_view text, int scale);
/// Draws `text` with its top-left corner at pixel (x, y); clipped to the image.
void drawText(Image& image, int x, int y, std::string_view text, Rgb colour, int scale);

}  // namespace haystack::tools::render
