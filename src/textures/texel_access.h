#pragma once
// Texel fetches with the wrap modes, and the bilinear blend, shared by the filters of
// textures/texture.h (whose header states the uv and texel-row conventions).
//
// Texel space: x = u W, y = (1 - v) H, so texel (column i, row r) is the cell
// [i, i+1) x [r, r+1) and its centre is (i + 0.5, r + 0.5). y grows downwards, with the
// rows of the file.
#include <cmath>
#include <cstdint>

#include "snell/textures/texture.h"

namespace snell::texture_detail {

// The texel index (0 <= index < n) that the wrap mode maps cell k to. Repeat: period n;
// clamp: the edge cells extend outwards; mirror: period 2n, every other copy reflected
// (cells n .. 2n-1 read n-1 .. 0).
inline int wrapIndex(std::int64_t k, int n, TextureWrap wrap) {
    if (k >= 0 && k < n) return static_cast<int>(k);  // inside: no division
    switch (wrap) {
        case TextureWrap::Repeat: {
            const std::int64_t m = k % n;
            return static_cast<int>(m < 0 ? m + n : m);
        }
        case TextureWrap::Clamp:
            return static_cast<int>(std::clamp<std::int64_t>(k, 0, n - 1));
        case TextureWrap::Mirror: {
            const std::int64_t period = 2 * static_cast<std::int64_t>(n);
            std::int64_t m = k % period;
            if (m < 0) m += period;
            return static_cast<int>(m < n ? m : period - 1 - m);
        }
    }
    return 0;
}

// floor(x) as a cell index; non-finite or huge coordinates (a bug upstream, or a footprint
// at infinity) land in cell 0 rather than in undefined behaviour.
inline std::int64_t cellOf(double x) {
    constexpr double kLimit = 4.0e18;
    if (!(std::abs(x) < kLimit)) return 0;
    return static_cast<std::int64_t>(std::floor(x));
}

inline Vec4 texelAt(const TexelImage& image, int column, int row) {
    const float* t = &image.rgba[4 * (static_cast<std::size_t>(row) * image.width + column)];
    return {t[0], t[1], t[2], t[3]};
}

// Texel of cell (i, r) after wrapping: columns by the u mode, rows by the v mode.
inline Vec4 wrappedTexel(const TexelImage& image, std::int64_t i, std::int64_t r,
                         const TextureWrapUv& wrap) {
    return texelAt(image, wrapIndex(i, image.width, wrap.u), wrapIndex(r, image.height, wrap.v));
}

// The point filter: the texel whose half-open cell contains uv (texture.h).
inline Vec4 pointSample(const TexelImage& image, const Vec2& uv, const TextureWrapUv& wrap) {
    return wrappedTexel(image, cellOf(uv.x * image.width), cellOf((1.0 - uv.y) * image.height),
                        wrap);
}

// The lecture's bilinear filter between texel centres: two blends of texel pairs in x (the
// upper and the lower row), then one blend of the two results in y. In texel space the
// centres sit at half-integers, so the blend weights are the fractional parts of
// (x - 0.5, y - 0.5).
inline Vec4 bilinearSample(const TexelImage& image, const Vec2& uv, const TextureWrapUv& wrap) {
    const double x = uv.x * image.width - 0.5;
    const double y = (1.0 - uv.y) * image.height - 0.5;
    const std::int64_t i = cellOf(x), r = cellOf(y);
    const double fx = std::isfinite(x) ? x - std::floor(x) : 0.0;
    const double fy = std::isfinite(y) ? y - std::floor(y) : 0.0;
    const Vec4 upperLeft = wrappedTexel(image, i, r, wrap);
    const Vec4 upperRight = wrappedTexel(image, i + 1, r, wrap);
    const Vec4 lowerLeft = wrappedTexel(image, i, r + 1, wrap);
    const Vec4 lowerRight = wrappedTexel(image, i + 1, r + 1, wrap);
    const Vec4 upper = upperLeft + fx * (upperRight - upperLeft);
    const Vec4 lower = lowerLeft + fx * (lowerRight - lowerLeft);
    return upper + fy * (lower - upper);
}

}  // namespace snell::texture_detail
