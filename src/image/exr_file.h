#pragma once
// OpenEXR files through the OpenEXR library (private to image/; image/image_file.h is the
// interface).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "snell/image/image_file.h"

namespace snell {

inline bool hasExrSignature(const unsigned char* bytes, std::size_t size) {
    return size >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 &&
           bytes[3] == 0x01;
}

// The size of the pixel data a header declares, given to decodeExr's check before it
// allocates anything for the pixels.
struct ExrLayout {
    int width = 0, height = 0, channels = 0;
    std::uint64_t storedBytes = 0;  // width x height x the bytes of each channel's type
};

// Every channel as float32 (half and uint converted), in the file's (sorted) order, and
// every string attribute of the header. Scanline or tiled (level 0). `check`, if given, may
// throw to refuse the layout. Throws std::exception with OpenEXR's reason.
DecodedImage decodeExr(const std::string& path,
                       const std::function<void(const ExrLayout&)>& check = {});

// The header's string attributes and crop, and the data window's size when asked, without
// reading the pixels. Throws std::exception with OpenEXR's reason.
ImageMetadata decodeExrMetadata(const std::string& path, int* width = nullptr,
                                int* height = nullptr);

// A crop (metadata.crop) is written as the data window inside the full image's display window.
// Writes `channelNames.size()` float32 channels a pixel, zip-compressed, with `metadata` as
// string attributes. Throws std::exception with OpenEXR's reason.
void writeExr(const std::string& path, int width, int height,
              const std::vector<std::string>& channelNames, const float* data,
              const ImageMetadata& metadata);

}  // namespace snell
