#include "snell/textures/texture.h"

#include <cstdio>
#include <exception>

#include "area_filter.h"
#include "mipmap.h"
#include "snell/core/error.h"
#include "snell/image/image.h"
#include "snell/image/image_file.h"
#include "texel_access.h"

namespace snell {

namespace {

// The two half-axes of a footprint (mipmap.h): half the differences of the midpoints of
// opposite edges.
void footprintAxes(const UvFootprint& footprint, Vec2& a, Vec2& b) {
    const auto& c = footprint.corners;
    a = 0.25 * ((c[1] + c[2]) - (c[3] + c[0]));
    b = 0.25 * ((c[2] + c[3]) - (c[0] + c[1]));
}

}  // namespace

TextureColorspace textureColorspaceFor(const std::string& path) {
    return imageFileIsDisplayEncoded(path, "texture") ? TextureColorspace::Srgb
                                                      : TextureColorspace::Linear;
}

TexelImage loadTexelImage(const std::string& path, TextureColorspace colorspace) {
    return loadTexelImage(path, colorspace, nullptr);
}

TexelImage loadTexelImage(const std::string& path, TextureColorspace colorspace,
                          const std::string* encoded) {
    const DecodedImage decoded =
        encoded ? decodeImageBytes(*encoded, path, "texture") : decodeImageFile(path, "texture");
    const int channels = decoded.channels;
    // Which file channels become R, G, B, A: grey (+ alpha) for one or two channels;
    // otherwise R, G, B by name (EXR sorts channels by name) or the first three, and the
    // channel the file calls alpha, if any.
    int source[3] = {0, 0, 0};
    int alphaChannel = decoded.alphaChannel;
    if (channels == 2) {
        alphaChannel = 1;
    } else if (channels >= 3) {
        for (int c = 0; c < 3; ++c) {
            const int named = decoded.channelIndex(std::string(1, "RGB"[c]));
            source[c] = named >= 0 ? named : c;
        }
        if (alphaChannel < 0 && channels >= 4) alphaChannel = 3;
    }

    TexelImage image;
    image.width = decoded.width;
    image.height = decoded.height;
    const auto texelCount = static_cast<std::size_t>(decoded.width) * decoded.height;
    image.rgba.resize(4 * texelCount);
    const bool decode = colorspace == TextureColorspace::Srgb;
    for (std::size_t p = 0; p < texelCount; ++p) {
        const float* file = &decoded.values[p * channels];
        float* texel = &image.rgba[4 * p];
        for (int c = 0; c < 3; ++c) {
            const float v = file[source[c]];
            // The exact piecewise sRGB EOTF (IEC 61966-2-1), not a 2.2 power.
            texel[c] = decode ? static_cast<float>(srgbDecode(v)) : v;
        }
        texel[3] = alphaChannel >= 0 ? file[alphaChannel] : 1.0f;  // alpha is linear
    }
    return image;
}

TexelPyramid::TexelPyramid(TexelImage image, bool mipmaps, bool withAreaTables) {
    SNELL_CHECK(image.width > 0 && image.height > 0);
    SNELL_CHECK(image.rgba.size() == 4 * static_cast<std::size_t>(image.width) * image.height);
    levels.push_back(std::move(image));
    if (withAreaTables)
        areaTables = std::make_shared<const texture_detail::AreaTables>(levels[0]);
    if (mipmaps) texture_detail::appendMipLevels(levels);
}

bool TexelPyramid::hasMipmaps() const {
    return levels.size() > 1 || (levels[0].width == 1 && levels[0].height == 1);
}

std::size_t TexelPyramid::bytes() const {
    std::size_t sum = areaTables ? areaTables->bytes() : 0;
    for (const TexelImage& level : levels) sum += level.rgba.size() * sizeof(float);
    return sum;
}

ImageTexture::ImageTexture(TexelImage image, TextureWrapUv wrap, bool mipmaps)
    : ImageTexture(std::make_shared<const TexelPyramid>(std::move(image), mipmaps, true), wrap) {}

ImageTexture::ImageTexture(std::shared_ptr<const TexelPyramid> texels, TextureWrapUv wrap)
    : wrap_(wrap), texels_(std::move(texels)) {
    SNELL_CHECK(texels_);
}

Color ImageTexture::texel(std::int64_t column, std::int64_t row) const {
    const Vec4 t = texture_detail::wrappedTexel(texels_->levels[0], column, row, wrap_);
    return {t.r, t.g, t.b};
}

int ImageTexture::width() const {
    return texels_->levels[0].width;
}

int ImageTexture::height() const {
    return texels_->levels[0].height;
}

Vec4 ImageTexture::filtered(const Vec2& uv, const UvFootprint& footprint,
                            TextureFilter filter) const {
    using namespace texture_detail;
    const std::vector<TexelImage>& levels = texels_->levels;
    const TexelImage& image = levels[0];
    if (filter == TextureFilter::Point) return pointSample(image, uv, wrap_);
    if (filter == TextureFilter::Bilinear || !footprint.valid)
        return bilinearSample(image, uv, wrap_);
    switch (filter) {
        case TextureFilter::Footprint: {
            std::array<Vec2, 4> corners;
            for (int i = 0; i < 4; ++i) {
                const Vec2& c = footprint.corners[i];
                corners[i] = Vec2(c.x * image.width, (1.0 - c.y) * image.height);
            }
            SNELL_CHECK_MSG(hasAreaTables(), "footprint filtering needs the area tables");
            if (const auto mean = texels_->areaTables->average(image, wrap_, corners))
                return *mean;
            return pointSample(image, uv, wrap_);  // no area: the texel at the point
        }
        case TextureFilter::Trilinear:
        case TextureFilter::Ewa: {
            SNELL_CHECK_MSG(hasMipmaps(), "trilinear and EWA filtering need the mip pyramid");
            Vec2 a, b;
            footprintAxes(footprint, a, b);
            return filter == TextureFilter::Trilinear ? trilinearSample(levels, uv, a, b, wrap_)
                                                      : ewaSample(levels, uv, a, b, wrap_);
        }
        case TextureFilter::Point:
        case TextureFilter::Bilinear:
            break;
    }
    return bilinearSample(image, uv, wrap_);
}

Color ImageTexture::lookup(const Vec2& uv, const UvFootprint& footprint,
                           TextureFilter filter) const {
    const Vec4 value = filtered(uv, footprint, filter);
    return {value.r, value.g, value.b};
}

double ImageTexture::lookupAlpha(const Vec2& uv, const UvFootprint& footprint,
                                 TextureFilter filter) const {
    return filtered(uv, footprint, filter).a;
}

const char* toString(TextureFilter filter) {
    switch (filter) {
        case TextureFilter::Point:
            return "point";
        case TextureFilter::Bilinear:
            return "bilinear";
        case TextureFilter::Footprint:
            return "footprint";
        case TextureFilter::Trilinear:
            return "trilinear";
        case TextureFilter::Ewa:
            return "ewa";
    }
    return "?";
}

const char* toString(TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::Repeat:
            return "repeat";
        case TextureWrap::Clamp:
            return "clamp";
        case TextureWrap::Mirror:
            return "mirror";
    }
    return "?";
}

std::string toString(const TextureWrapUv& wrap) {
    if (wrap.u == wrap.v) return toString(wrap.u);
    return std::string(toString(wrap.u)) + ", " + toString(wrap.v);
}

std::string toString(const ImageTexture& texture) {
    char megabytes[32];
    std::snprintf(megabytes, sizeof megabytes, "%.1f MB", texture.bytes() / 1e6);
    return "ImageTexture " + std::to_string(texture.width()) + "x" +
           std::to_string(texture.height()) + " " + toString(texture.wrap()) + ", " +
           (texture.hasMipmaps() ? "mip-mapped" : "no mip levels") + ", " + megabytes;
}

}  // namespace snell
