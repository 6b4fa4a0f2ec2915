#pragma once
// Comparison figures: panels side by side, each with a label drawn in a small built-in
// 5x7 bitmap font (no font files needed, so figures look the same on every machine).
#include <string>
#include <vector>

#include "snell/image/image.h"

namespace snell {

struct Panel {
    std::string label;  // drawn above the image; letters are shown upper-case
    Image image;
};

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` x `scale`
// image pixels, in `color`. Characters outside the font draw as a hollow box.
void drawText(Image& image, int x, int y, const std::string& text, const Color& color,
              int scale = 2);

// Width in image pixels of `text` drawn at `scale`.
int textWidth(const std::string& text, int scale = 2);

// The panels in one row (all the same size), separated by `gap` pixels, with a label
// strip above each, on a dark grey background.
Image composePanels(const std::vector<Panel>& panels, int gap = 8, int scale = 2);

// |a - b| per channel, times `gain` (a and b of the same size).
Image absoluteDifference(const Image& a, const Image& b, double gain = 1.0);

}  // namespace snell
