#pragma once
// The region of a texture one pixel sees: its four corners mapped to uv, in order around
// the pixel (ray differentials in the tracer, the perspective-correct uv at the pixel
// corners in the rasterizer). The quadrilateral they form is what the lecture's area
// filter integrates over; the other filters reduce it to a size or an ellipse.
#include <array>

#include "snell/core/math.h"

namespace snell {

struct UvFootprint {
    std::array<Vec2, 4> corners;  // in order around the pixel (either orientation); set if valid
    bool valid = false;           // false: nothing computed it (the filters fall back)
};

}  // namespace snell
