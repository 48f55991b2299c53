#pragma once
// Comparing rendered images away from their text (header-only, test code):
// a frame carries a caption that changes from frame to frame (the time, the
// mode's frequency, the tip deflection), so "two frames differ" says nothing
// about the scene unless the caption's rows are left out.
#include "flexfold/render/Image.h"

#include <algorithm>
#include <cmath>

namespace flexfold {
namespace test {

/** Pixels [x0, x1) × [y0, y1) of an image (rows from the top). */
struct PixelBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/** The band across the top of a `width` × `height` image (drawn with
 * `antialiasing`) holding `lines` caption and screen-text lines as
 * OffscreenRenderer stacks them from the top-left (docs/rendering.md): a
 * margin of 6 text pixels, then 11 per line (7-pixel glyphs, 2 rows of
 * descender, 2 rows apart), a text pixel being about height / 175 image
 * pixels, at least one, in steps of 1 / antialiasing (lines that would not
 * fit the width shrink, never grow). The band spans the whole width. */
inline PixelBox captionBand(int width, int height, int antialiasing, int lines) {
    const double aa = antialiasing;
    const double k = std::max(aa, std::round(height / 175.0 * aa)) / aa;
    return PixelBox{0, 0, width, std::min(height, int(std::ceil(k * (6 + 11 * lines))))};
}

/** Number of pixels outside `box` where a and b differ (same size). */
inline long countDifferingPixelsOutside(const Image& a, const Image& b, const PixelBox& box) {
    long n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            if (!box.contains(x, y) && a.getPixel(x, y) != b.getPixel(x, y)) ++n;
    return n;
}

/** Number of pixels inside `box` where a and b differ (same size). */
inline long countDifferingPixelsInside(const Image& a, const Image& b, const PixelBox& box) {
    long n = 0;
    for (int y = std::max(0, box.y0); y < std::min(a.height, box.y1); ++y)
        for (int x = std::max(0, box.x0); x < std::min(a.width, box.x1); ++x)
            if (a.getPixel(x, y) != b.getPixel(x, y)) ++n;
    return n;
}

}  // namespace test
}  // namespace flexfold
