#pragma once
// An RGB float image and its files: EXR is linear float32, PNG is sRGB-encoded 8-bit
// (clamped after encoding). Files are written to a temporary name in the same folder
// and renamed, so a failure never leaves a truncated image behind.
#include <string>
#include <vector>

#include <optional>

#include "snell/core/math.h"
#include "snell/image/crop.h"
#include "snell/image/tone_map.h"

namespace snell {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> pixels;  // linear RGB, row-major from the top-left, 3 floats a pixel

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 3, 0.0f) {}

    Color at(int x, int y) const {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
        return {pixels[i], pixels[i + 1], pixels[i + 2]};
    }
    void set(int x, int y, const Color& c) {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
        pixels[i] = static_cast<float>(c.r);
        pixels[i + 1] = static_cast<float>(c.g);
        pixels[i + 2] = static_cast<float>(c.b);
    }
};

// The pixels of `rect` (inside the image; checked).
Image cropImage(const Image& image, const PixelRect& rect);

// Extra string attributes stored in the file's metadata (EXR header, PNG text), and where
// the image lies in the full image when it is a crop.
struct ImageMetadata {
    std::vector<std::pair<std::string, std::string>> attributes;
    // EXR: written as the data window inside the display window, read back from them (set
    // when the data window is not the display window). PNG: not stored; a crop's PNG holds
    // just its pixels.
    std::optional<CropWindow> crop = std::nullopt;
};

// The format follows the extension (.png or .exr, case-insensitive); anything else, an
// unwritable folder or a failing write is a UserError and leaves no file behind.
void writeImage(const std::string& path, const Image& image, const ImageMetadata& metadata = {});

// The pixels a PNG of `image` shows: each through displayColor (image/tone_map.h).
Image displayImage(const Image& image, const DisplayTransform& display);

// Records a non-identity display transform in `metadata` (snell:exposure, snell:tonemap,
// snell:display saying whether the pixels went through it); nothing for the identity.
void recordDisplayTransform(const DisplayTransform& display, bool applied, ImageMetadata& metadata);

// Whether `path` names a PNG (the format the display transform applies to).
bool isDisplayImagePath(const std::string& path);

// What an image shows in the file `path`: displayImage for a PNG, the linear image for an
// EXR (figures transform their rendered panels with it, not their labels or difference panels).
Image displayImageFor(const std::string& path, const Image& image, const DisplayTransform& display);

// A rendered image: a PNG gets displayImage(image), an EXR the linear values; both record
// the settings. Every renderer's output goes through here.
void writeRender(const std::string& path, const Image& image, const DisplayTransform& display,
                 ImageMetadata metadata = {});

// Writes `channelNames.size()` float channels a pixel (row-major from the top-left) to an
// EXR, through a temporary file and a rename like writeImage; for data beyond RGB.
void writeExrChannels(const std::string& path, int width, int height,
                      const std::vector<std::string>& channelNames, const std::vector<float>& data,
                      const ImageMetadata& metadata = {});

// Reads any image file (image/image_file.h) as linear float RGB: R, G, B by name, else grey;
// integer formats (PNG, JPEG) are decoded from sRGB.
Image readImage(const std::string& path, ImageMetadata* metadata = nullptr);

// The metadata of the EXR file at `path` (its string attributes and crop window), and the
// size of the pixels it holds when `width` and `height` are given, without decoding its
// pixels; a UserError naming the file when it is not a readable EXR.
ImageMetadata readExrMetadata(const std::string& path, int* width = nullptr, int* height = nullptr);

// Checks, before a long render, that `path` has a known extension and its folder is writable.
void checkWritableImagePath(const std::string& path);

double srgbEncode(double linear);
double srgbDecode(double encoded);

}  // namespace snell
