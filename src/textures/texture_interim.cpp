// INTERIM: point and bilinear only, so the integration builds before the texture library
// lands; replaced by src/textures/ of the texture library (every filter, mipmaps).
#include <OpenImageIO/imageio.h>

#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/textures/texture.h"

namespace snell {

namespace {
int wrapIndex(int i, int n, TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::Repeat:
            return ((i % n) + n) % n;
        case TextureWrap::Clamp:
            return std::clamp(i, 0, n - 1);
        case TextureWrap::Mirror: {
            const int period = ((i % (2 * n)) + 2 * n) % (2 * n);
            return period < n ? period : 2 * n - 1 - period;
        }
    }
    return 0;
}
double srgbToLinear(double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}
struct Levels {
    TexelImage image;
};
std::vector<TexelImage> gImages;  // interim only
}  // namespace

TextureColorspace textureColorspaceFor(const std::string& path) {
    const std::string ext = lowercaseExtension(path);
    return (ext == ".exr" || ext == ".hdr") ? TextureColorspace::Linear : TextureColorspace::Srgb;
}

TexelImage loadTexelImage(const std::string& path, TextureColorspace colorspace) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the texture image");
    const OIIO::ImageSpec& spec = in->spec();
    TexelImage image;
    image.width = spec.width;
    image.height = spec.height;
    std::vector<float> data(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data()))
        throw UserError(SourceLocation{path, "", 0, 0}, "cannot decode the texture image");
    image.rgba.resize(static_cast<std::size_t>(spec.width) * spec.height * 4);
    for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i) {
        const float* t = &data[i * static_cast<std::size_t>(spec.nchannels)];
        for (int c = 0; c < 3; ++c) {
            double v = t[std::min(c, spec.nchannels - 1)];
            if (spec.nchannels == 2 && c > 0) v = t[0];
            image.rgba[4 * i + c] =
                static_cast<float>(colorspace == TextureColorspace::Srgb ? srgbToLinear(v) : v);
        }
        image.rgba[4 * i + 3] =
            spec.nchannels == 4 || spec.nchannels == 2 ? t[spec.nchannels - 1] : 1.0f;
    }
    return image;
}

ImageTexture::ImageTexture(TexelImage image, TextureWrap wrap, bool) : wrap_(wrap) {
    gImages.push_back(std::move(image));
    index_ = gImages.size() - 1;
}

int ImageTexture::width() const {
    return gImages[index_].width;
}
int ImageTexture::height() const {
    return gImages[index_].height;
}
bool ImageTexture::hasMipmaps() const {
    return false;
}
std::size_t ImageTexture::bytes() const {
    return gImages[index_].rgba.size() * sizeof(float);
}

Color ImageTexture::lookup(const Vec2& uv, const UvFootprint&, TextureFilter filter) const {
    const TexelImage& im = gImages[index_];
    const double x = uv.x * im.width, y = (1.0 - uv.y) * im.height;
    if (filter == TextureFilter::Point) {
        const int i = wrapIndex(static_cast<int>(std::floor(x)), im.width, wrap_);
        const int r = wrapIndex(static_cast<int>(std::floor(y)), im.height, wrap_);
        return im.color(i, r);
    }
    const double fx = x - 0.5, fy = y - 0.5;
    const int i0 = static_cast<int>(std::floor(fx)), r0 = static_cast<int>(std::floor(fy));
    const double tx = fx - i0, ty = fy - r0;
    auto at = [&](int i, int r) {
        return im.color(wrapIndex(i, im.width, wrap_), wrapIndex(r, im.height, wrap_));
    };
    const Color top = glm::mix(at(i0, r0), at(i0 + 1, r0), tx);
    const Color bottom = glm::mix(at(i0, r0 + 1), at(i0 + 1, r0 + 1), tx);
    return glm::mix(top, bottom, ty);
}

double ImageTexture::lookupAlpha(const Vec2&, const UvFootprint&, TextureFilter) const {
    return 1.0;
}

const char* toString(TextureFilter f) {
    switch (f) {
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
const char* toString(TextureWrap w) {
    return w == TextureWrap::Repeat ? "repeat" : w == TextureWrap::Clamp ? "clamp" : "mirror";
}

}  // namespace snell
