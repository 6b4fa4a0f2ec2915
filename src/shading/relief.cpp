#include "snell/shading/relief.h"

#include <cmath>

#include "snell/core/error.h"

namespace snell {

namespace {

// v with its component along the unit n removed, normalised; a tangent of n if v has none.
Vec3 tangentIn(const Vec3& v, const Vec3& n) {
    const Vec3 t = v - n * glm::dot(n, v);
    const double length = glm::length(t);
    if (!(length > 1e-300)) return Frame::fromNormal(n).s;
    return t / length;
}

// The texel value of a height map (the mean of its channels).
double texelHeight(const ImageTexture& image, std::int64_t column, std::int64_t row) {
    const Color c = image.texel(column, row);
    return (c.r + c.g + c.b) / 3.0;
}

// floor(x) as a texel index; non-finite or huge coordinates go to texel 0.
std::int64_t texelIndex(double x) {
    if (!(std::abs(x) < 4.0e18)) return 0;
    return static_cast<std::int64_t>(std::floor(x));
}

}  // namespace

Vec3 embossNormal(const Vec3& n, const Vec3& U, const Vec3& V, double xGradient, double yGradient,
                  double strength) {
    return glm::normalize(n + strength * (U * xGradient + V * yGradient));
}

Vec3 bumpNormal(const Vec3& n, const Vec3& dpdu, const Vec3& dpdv, double dhdu, double dhdv,
                double strength) {
    const Vec3 tu = dpdu - n * glm::dot(n, dpdu), tv = dpdv - n * glm::dot(n, dpdv);
    const double area = glm::dot(n, glm::cross(tu, tv));  // signed: a mirrored uv map flips it
    if (!(std::abs(area) > 1e-300)) return n;
    return glm::normalize(n + (strength / area) *
                                  (dhdu * glm::cross(n, tv) + dhdv * glm::cross(tu, n)));
}

Vec3 normalMapNormal(const Vec3& n, const Vec4& tangent, const Color& texel, double scale) {
    const Vec3 t(tangent);
    const Vec3 b = tangent.w * glm::cross(n, t);
    const Vec3 local = (2.0 * texel - 1.0) * Vec3(scale, scale, 1.0);
    const Vec3 bent = t * local.x + b * local.y + n * local.z;
    const double length = glm::length(bent);
    return length > 0.0 ? bent / length : n;
}

Vec4 tangentFrame(const ShadingPoint& point) {
    const Vec3& n = point.ns;
    if (point.hasTangent)
        return Vec4(tangentIn(Vec3(point.tangent), n), point.tangent.w < 0.0 ? -1.0 : 1.0);
    const double w = glm::dot(glm::cross(point.dpdu, point.dpdv), n) < 0.0 ? -1.0 : 1.0;
    return Vec4(tangentIn(point.dpdu, n), w);
}

Vec2 heightDerivatives(const TextureSpec& texture, const ShadingPoint& point) {
    Vec2 step(0.0);
    const UvFootprint& footprint = point.footprint;
    if (footprint.valid) {
        // The footprint's half-axes (docs/textures.md); their u and v extents together are
        // the pixel's extent along u and v (pbrt-v4's du = (|du/dx| + |du/dy|) / 2 per side).
        const auto& c = footprint.corners;
        const Vec2 a = 0.25 * ((c[1] + c[2]) - (c[3] + c[0]));
        const Vec2 b = 0.25 * ((c[2] + c[3]) - (c[0] + c[1]));
        step = glm::abs(a) + glm::abs(b);
    }
    const Vec2 detail = textureDetail(texture) / textureUvScale(texture);
    for (int k = 0; k < 2; ++k)
        if (!(step[k] > 0.0) || !std::isfinite(step[k])) step[k] = detail[k];
    auto height = [&](const Vec2& offset) {
        UvFootprint shifted = footprint;
        for (Vec2& corner : shifted.corners) corner += offset;
        return lookupHeight(texture, point.uv + offset, shifted);
    };
    const Vec2 du(step.x, 0.0), dv(0.0, step.y);
    return {(height(du) - height(-du)) / (2.0 * step.x),
            (height(dv) - height(-dv)) / (2.0 * step.y)};
}

void applyReliefAt(const Relief& relief, const std::vector<TextureSpec>& textures,
                   ShadingPoint& point) {
    SNELL_CHECK(point.hasSurfaceFrame && relief.texture >= 0);
    const TextureSpec& texture = textures[static_cast<std::size_t>(relief.texture)];
    const Vec3 n = point.ns;
    Vec3 bent = n;
    switch (relief.method) {
        case ReliefMethod::Emboss: {
            SNELL_CHECK_MSG(texture.texels, "emboss reads texels");
            const ImageTexture& image = *texture.texels;
            const Vec2 t = point.uv * textureUvScale(texture) + textureUvOffset(texture);
            const std::int64_t x = texelIndex(t.x * image.width());
            const std::int64_t y = texelIndex((1.0 - t.y) * image.height());
            const double xGradient = texelHeight(image, x - 1, y) - texelHeight(image, x + 1, y);
            const double yGradient = texelHeight(image, x, y - 1) - texelHeight(image, x, y + 1);
            const Vec3 U = tangentIn(point.dpdu, n), V = -tangentIn(point.dpdv, n);
            bent = embossNormal(n, U, V, xGradient, yGradient, relief.strength);
            break;
        }
        case ReliefMethod::Bump: {
            const Vec2 dh = heightDerivatives(texture, point);
            bent = bumpNormal(n, point.dpdu, point.dpdv, dh.x, dh.y, relief.strength);
            point.bumped = true;
            break;
        }
        case ReliefMethod::NormalMap:
            bent =
                normalMapNormal(n, tangentFrame(point),
                                lookupTexture(texture, point.uv, point.footprint), relief.strength);
            point.bumped = true;
            break;
        case ReliefMethod::None:
            return;
    }
    if (!(std::isfinite(bent.x) && std::isfinite(bent.y) && std::isfinite(bent.z))) {
        point.bumped = false;
        return;
    }
    // ns stays on ng's side (shading_point.h): a normal bent below the surface is lifted to
    // a grazing one just above it.
    constexpr double kMinCos = 1e-3;
    const double cosGeometric = glm::dot(bent, point.ng);
    if (cosGeometric < kMinCos) bent = glm::normalize(bent + point.ng * (kMinCos - cosGeometric));
    point.nsBase = n;
    point.ns = bent;
}

}  // namespace snell
