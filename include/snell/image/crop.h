#pragma once
// A crop: a window of an image's pixels rendered on its own (`snell render --crop
// X0:X1,Y0:Y1`) and put back in place by `snell merge` (docs/progressive.md, "Crops").
//
// Ranges are half-open, like `--sample-range A:B`: columns X0..X1-1 and rows Y0..Y1-1, in
// pixels of the full image counted from its top-left corner. Every renderer draws a crop with
// the full image's camera, pixel footprints, per-pixel random keys (the pixel's index in the
// full image), tiles and shadow maps, so its pixels are those of the full render.
#include <cstddef>
#include <iosfwd>
#include <string>

namespace snell {

// Pixels [x0, x1) x [y0, y1).
struct PixelRect {
    int x0 = 0, x1 = 0;  // first column, one past the last
    int y0 = 0, y1 = 0;  // first row, one past the last

    static PixelRect whole(int width, int height) { return {0, width, 0, height}; }
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    std::size_t pixelCount() const {
        return empty() ? 0 : static_cast<std::size_t>(width()) * static_cast<std::size_t>(height());
    }
    bool contains(const PixelRect& inner) const {
        return inner.x0 >= x0 && inner.x1 <= x1 && inner.y0 >= y0 && inner.y1 <= y1;
    }
    bool operator==(const PixelRect&) const = default;
};

// The common pixels of two rectangles (empty() when they share none).
PixelRect intersection(const PixelRect& a, const PixelRect& b);

// "X0:X1,Y0:Y1", the form --crop reads.
std::string toString(const PixelRect& rect);
std::ostream& operator<<(std::ostream& os, const PixelRect& rect);

// UserError unless `text` is "X0:X1,Y0:Y1" with whole numbers X0 < X1 and Y0 < Y1.
PixelRect parseCrop(const std::string& text);

// UserError unless `crop` lies inside an image of width x height pixels.
void checkCropInside(const PixelRect& crop, int width, int height);

// Where an image's pixels lie in the full image it is a crop of. EXR files store it the
// OpenEXR way (the "Technical Introduction", data and display windows): the data window is
// the crop, the display window the full image.
struct CropWindow {
    PixelRect rect;
    int fullWidth = 0, fullHeight = 0;
};

}  // namespace snell
