#pragma once
// Image textures and their filters: the lecture's point sampling, bilinear filtering and
// pixel-footprint (area) filter, plus mip-mapped trilinear and EWA filtering for
// comparison (docs/textures.md).
//
// Conventions (written once, here): texture space is (u, v) with v pointing up. Texel
// row 0 of an image file is at the top (v = 1): texel (column i, row r) of a W x H image
// covers u in [i/W, (i+1)/W) and v in (1 - (r+1)/H, 1 - r/H], its centre at
// ((i + 0.5)/W, 1 - (r + 0.5)/H). Bilinear interpolation is between texel centres. Outside
// [0, 1)^2 the wrap modes map coordinates back (repeat, clamp to the edge texels, or mirror
// every other period), each axis by its own mode (TextureWrapUv: glTF's wrapS and wrapT).
// Texel values are linear RGB (and alpha, 1 when the file has none), colour not
// premultiplied by alpha unless the file stores it so (EXR).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "snell/textures/footprint.h"

namespace snell {

namespace texture_detail {
class AreaTables;  // the prefix sums of the exact area filter (src/textures/area_filter.h)
}

enum class TextureFilter {
    Point,      // the one texel containing the lookup point (the lecture's "texel copied")
    Bilinear,   // the lecture's two blends in x then one in y, between texel centres
    Footprint,  // the lecture's area filter: texels weighted by their area inside the
                // pixel's quadrilateral, exactly, divided by its area (what clipping gives,
                // computed by Green's theorem over prefix sums: docs/textures.md)
    Trilinear,  // mip-mapped: bilinear in the two levels around the footprint's size
    Ewa,        // elliptically weighted average over the mip pyramid (Heckbert 1989; pbrt-v4)
};

enum class TextureWrap { Repeat, Clamp, Mirror };

// The wrap mode of each axis of texture space: u (along a texel row, glTF's wrapS) and v
// (along a column, glTF's wrapT).
struct TextureWrapUv {
    TextureWrap u = TextureWrap::Repeat;
    TextureWrap v = TextureWrap::Repeat;

    constexpr TextureWrapUv() = default;
    // Both axes alike (a scene file's one-word "wrap"); implicit, as one mode means both.
    constexpr TextureWrapUv(TextureWrap both) : u(both), v(both) {}
    constexpr TextureWrapUv(TextureWrap uAxis, TextureWrap vAxis) : u(uAxis), v(vAxis) {}
    bool operator==(const TextureWrapUv&) const = default;
};

enum class TextureColorspace {
    Srgb,    // 8- and 16-bit files: decoded from sRGB to linear
    Linear,  // float files (EXR, HDR): taken as they are
};

// Decoded texels, linear, row 0 at the top (v = 1).
struct TexelImage {
    int width = 0, height = 0;
    std::vector<float> rgba;  // 4 floats per texel, row-major from the top row

    Color color(int column, int row) const {
        const float* t = &rgba[4 * (static_cast<std::size_t>(row) * width + column)];
        return {t[0], t[1], t[2]};
    }
    float alpha(int column, int row) const {
        return rgba[4 * (static_cast<std::size_t>(row) * width + column) + 3];
    }
};

// Reads an image file (PNG, JPEG, EXR, HDR, TIFF: image/image_file.h); `colorspace` says how
// to decode it (textureColorspaceFor gives the default). Throws UserError naming the file.
TexelImage loadTexelImage(const std::string& path, TextureColorspace colorspace);
// The same for a file held in memory (`encoded`, PNG or JPEG told by its signature); `path`
// names it in messages.
TexelImage loadTexelImage(const std::string& path, TextureColorspace colorspace,
                          const std::string* encoded);
// srgb for 8- and 16-bit integer files, linear for float files.
TextureColorspace textureColorspaceFor(const std::string& path);

// The decoded texels of one image: level 0, the mip levels after it when they were built,
// and the area filter's tables. Immutable once built, so every ImageTexture that reads the
// same image with the same colour space shares one (scene/scene_textures.h).
struct TexelPyramid {
    // `mipmaps`: build the pyramid that Trilinear and Ewa need; `areaTables`: the prefix
    // sums that Footprint needs (the plan asks for each only when a texture in use reads it:
    // scene/scene_textures.h).
    TexelPyramid(TexelImage image, bool mipmaps, bool areaTables);

    std::vector<TexelImage> levels;  // level 0 = the image; the mip pyramid after it
    std::shared_ptr<const texture_detail::AreaTables> areaTables;  // null unless asked for

    // A 1 x 1 image is its own pyramid: true for it either way.
    bool hasMipmaps() const;
    bool hasAreaTables() const { return areaTables != nullptr; }
    std::size_t bytes() const;  // texels of every level held, and the area filter's tables
};

// An image as one texture reads it: shared texels and this texture's own wrap modes.
class ImageTexture {
  public:
    // New texels from `image`, with the area tables (every filter can read it) and the mip
    // pyramid when `mipmaps`.
    ImageTexture(TexelImage image, TextureWrapUv wrap, bool mipmaps);
    // Texels another texture already holds.
    ImageTexture(std::shared_ptr<const TexelPyramid> texels, TextureWrapUv wrap);

    // The filtered value at `uv` (texture space); `footprint` corners are in the same
    // space. Without a valid footprint every filter but Point and Bilinear falls back to
    // Bilinear. Trilinear and Ewa need the pyramid, Footprint the area tables (a CHECK
    // otherwise).
    Color lookup(const Vec2& uv, const UvFootprint& footprint, TextureFilter filter) const;
    // The same for the alpha channel (decal opacity).
    double lookupAlpha(const Vec2& uv, const UvFootprint& footprint, TextureFilter filter) const;

    // Texel (column, row) of the image itself (no filter, no mip level), after the wrap mode:
    // what the lecture's emboss rule reads.
    Color texel(std::int64_t column, std::int64_t row) const;

    int width() const;
    int height() const;
    TextureWrapUv wrap() const { return wrap_; }
    bool hasMipmaps() const { return texels_->hasMipmaps(); }
    bool hasAreaTables() const { return texels_->hasAreaTables(); }
    std::size_t bytes() const { return texels_->bytes(); }  // of the shared texels
    const std::shared_ptr<const TexelPyramid>& texels() const { return texels_; }

  private:
    Vec4 filtered(const Vec2& uv, const UvFootprint& footprint, TextureFilter filter) const;

    TextureWrapUv wrap_;
    std::shared_ptr<const TexelPyramid> texels_;
};

const char* toString(TextureFilter);
const char* toString(TextureWrap);
// "repeat" when both axes agree, else "repeat, clamp" (u, then v).
std::string toString(const TextureWrapUv&);
// "ImageTexture 512x256 repeat, mip-mapped, 3.1 MB": for logs and failing tests.
std::string toString(const ImageTexture& texture);

}  // namespace snell
