#pragma once
// Reading snell's string metadata from an OpenImageIO spec (private to image/).
#include <OpenImageIO/imageio.h>

#include "snell/image/image.h"

namespace snell {

// Appends every string attribute of `spec` (EXR header, PNG text) to `metadata`, if given.
inline void appendStringAttributes(const OIIO::ImageSpec& spec, ImageMetadata* metadata) {
    if (!metadata) return;
    for (const auto& attribute : spec.extra_attribs)
        if (attribute.type() == OIIO::TypeDesc::STRING)
            metadata->attributes.emplace_back(attribute.name().string(), attribute.get_string());
}

}  // namespace snell
