#include "snell/image/crop.h"

#include <algorithm>
#include <ostream>

#include "snell/core/error.h"

namespace snell {

PixelRect intersection(const PixelRect& a, const PixelRect& b) {
    return {std::max(a.x0, b.x0), std::min(a.x1, b.x1), std::max(a.y0, b.y0), std::min(a.y1, b.y1)};
}

std::string toString(const PixelRect& rect) {
    return std::to_string(rect.x0) + ":" + std::to_string(rect.x1) + "," + std::to_string(rect.y0) +
           ":" + std::to_string(rect.y1);
}

std::ostream& operator<<(std::ostream& os, const PixelRect& rect) {
    return os << toString(rect);
}

PixelRect parseCrop(const std::string& text) {
    const auto fail = [&]() -> PixelRect {
        throw UserError(
            "--crop: expected X0:X1,Y0:Y1 with whole numbers X0 < X1 and Y0 < Y1 (columns "
            "X0..X1-1, rows Y0..Y1-1 of the full image), got \"" +
            text + "\"");
    };
    // A whole number of at most 9 digits (image sides are far below 10^9).
    const auto whole = [](const std::string& part, int& out) {
        if (part.empty() || part.size() > 9 ||
            part.find_first_not_of("0123456789") != std::string::npos)
            return false;
        out = std::stoi(part);
        return true;
    };
    const auto range = [&](const std::string& part, int& begin, int& end) {
        const auto colon = part.find(':');
        return colon != std::string::npos && whole(part.substr(0, colon), begin) &&
               whole(part.substr(colon + 1), end);
    };
    const auto comma = text.find(',');
    if (comma == std::string::npos) return fail();
    PixelRect rect;
    if (!range(text.substr(0, comma), rect.x0, rect.x1) ||
        !range(text.substr(comma + 1), rect.y0, rect.y1))
        return fail();
    if (rect.x0 >= rect.x1 || rect.y0 >= rect.y1)
        throw UserError("--crop " + text + " is empty: X0 < X1 and Y0 < Y1 are needed (X1 and " +
                        "Y1 are one past the last column and row)");
    return rect;
}

void checkCropInside(const PixelRect& crop, int width, int height) {
    if (!PixelRect::whole(width, height).contains(crop))
        throw UserError("--crop " + toString(crop) + " reaches outside the " +
                        std::to_string(width) + "x" + std::to_string(height) +
                        " image (columns 0:" + std::to_string(width) +
                        ", rows 0:" + std::to_string(height) + ")");
}

}  // namespace snell
