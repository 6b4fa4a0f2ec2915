#include "mipmap.h"

#include <array>
#include <cmath>
#include <utility>

#include "snell/core/error.h"
#include "texel_access.h"

namespace snell::texture_detail {

namespace {

struct Tap {
    int index;
    double weight;
};

// The exact box filter from n cells to m = max(1, floor(n / 2)) cells of a line: output
// cell j covers input [j s, (j + 1) s), s = n / m, each input cell weighted by its overlap.
std::vector<std::vector<Tap>> boxTaps(int n, int m) {
    std::vector<std::vector<Tap>> taps(m);
    const double s = static_cast<double>(n) / m;
    for (int j = 0; j < m; ++j) {
        const double x0 = j * s, x1 = (j + 1) * s;
        for (int i = static_cast<int>(std::floor(x0)); i < n && i < x1; ++i) {
            const double overlap = std::min(x1, i + 1.0) - std::max(x0, static_cast<double>(i));
            if (overlap > 0.0) taps[j].push_back({i, overlap / s});
        }
    }
    return taps;
}

TexelImage reduce(const TexelImage& in, bool alongX) {
    const int n = alongX ? in.width : in.height;
    const int m = std::max(1, n / 2);
    TexelImage out;
    out.width = alongX ? m : in.width;
    out.height = alongX ? in.height : m;
    out.rgba.assign(4 * static_cast<std::size_t>(out.width) * out.height, 0.0f);
    const auto taps = boxTaps(n, m);
    for (int row = 0; row < out.height; ++row) {
        for (int column = 0; column < out.width; ++column) {
            Vec4 sum(0.0);
            for (const Tap& tap : taps[alongX ? column : row]) {
                sum += tap.weight *
                       (alongX ? texelAt(in, tap.index, row) : texelAt(in, column, tap.index));
            }
            float* t = &out.rgba[4 * (static_cast<std::size_t>(row) * out.width + column)];
            for (int c = 0; c < 4; ++c) t[c] = static_cast<float>(sum[c]);
        }
    }
    return out;
}

// pbrt-v4's EWA weight, exp(-alpha r^2) - exp(-alpha) with alpha = 2, tabulated over r^2 in
// [0, 1]: the Gaussian falls to 0 at the ellipse's edge.
constexpr int kWeightTableSize = 128;
const std::array<double, kWeightTableSize>& ewaWeights() {
    static const std::array<double, kWeightTableSize> table = [] {
        std::array<double, kWeightTableSize> t{};
        constexpr double alpha = 2.0;
        for (int i = 0; i < kWeightTableSize; ++i) {
            const double r2 = static_cast<double>(i) / (kWeightTableSize - 1);
            t[i] = std::exp(-alpha * r2) - std::exp(-alpha);
        }
        return t;
    }();
    return table;
}

// EWA over one level; `major`, `minor` are the ellipse's half-axes in level-0 texels (y down).
Vec4 ewaLevel(const std::vector<TexelImage>& levels, int level, const Vec2& uv, Vec2 major,
              Vec2 minor, const TextureWrapUv& wrap) {
    if (level >= static_cast<int>(levels.size()) - 1) return texelAt(levels.back(), 0, 0);
    const TexelImage& image = levels[level];
    const Vec2 toLevel(static_cast<double>(image.width) / levels[0].width,
                       static_cast<double>(image.height) / levels[0].height);
    major *= toLevel;
    minor *= toLevel;
    const double s = uv.x * image.width - 0.5;
    const double t = (1.0 - uv.y) * image.height - 0.5;

    // The implicit ellipse A x^2 + B x y + C y^2 < 1 whose conjugate half-diameters are
    // major and minor, widened by one texel (the "+ 1": a unit-radius reconstruction filter,
    // so that a footprint narrower than a texel still covers texel centres). Heckbert 1989,
    // section 3.5.5; pbrt-v4 MIPMap::EWA.
    double A = minor.y * minor.y + major.y * major.y + 1.0;
    double B = -2.0 * (major.x * major.y + minor.x * minor.y);
    double C = major.x * major.x + minor.x * minor.x + 1.0;
    const double invF = 1.0 / (A * C - 0.25 * B * B);
    A *= invF;
    B *= invF;
    C *= invF;

    // Its bounding box in texel space.
    const double det = 4.0 * A * C - B * B;
    const double halfWidth = 2.0 * std::sqrt(std::max(0.0, det * C)) / det;
    const double halfHeight = 2.0 * std::sqrt(std::max(0.0, det * A)) / det;
    const auto s0 = static_cast<std::int64_t>(std::ceil(s - halfWidth));
    const auto s1 = static_cast<std::int64_t>(std::floor(s + halfWidth));
    const auto t0 = static_cast<std::int64_t>(std::ceil(t - halfHeight));
    const auto t1 = static_cast<std::int64_t>(std::floor(t + halfHeight));

    const auto& weights = ewaWeights();
    Vec4 sum(0.0);
    double weightSum = 0.0;
    for (std::int64_t it = t0; it <= t1; ++it) {
        const double dt = static_cast<double>(it) - t;
        for (std::int64_t is = s0; is <= s1; ++is) {
            const double ds = static_cast<double>(is) - s;
            const double r2 = A * ds * ds + B * ds * dt + C * dt * dt;
            if (r2 >= 1.0) continue;
            const int index =
                std::min(static_cast<int>(r2 * kWeightTableSize), kWeightTableSize - 1);
            const double w = weights[index];
            sum += w * wrappedTexel(image, is, it, wrap);
            weightSum += w;
        }
    }
    // The ellipse holds at least the unit disk around (s, t), hence a texel centre with
    // r^2 < 1/2 and a positive weight; the guard is for rounding only.
    if (!(weightSum > 0.0)) return bilinearSample(image, uv, wrap);
    return sum / weightSum;
}

}  // namespace

void appendMipLevels(std::vector<TexelImage>& levels) {
    SNELL_CHECK(levels.size() == 1 && levels[0].width > 0 && levels[0].height > 0);
    while (levels.back().width > 1 || levels.back().height > 1) {
        TexelImage next = reduce(levels.back(), true);
        levels.push_back(reduce(next, false));
    }
}

Vec4 trilinearSample(const std::vector<TexelImage>& levels, const Vec2& uv, const Vec2& a,
                     const Vec2& b, const TextureWrapUv& wrap) {
    const double w = levels[0].width, h = levels[0].height;
    const double width = 2.0 * std::max({std::abs(a.x) * w, std::abs(a.y) * h, std::abs(b.x) * w,
                                         std::abs(b.y) * h});
    const double top = static_cast<double>(levels.size()) - 1.0;
    // Level 0 at magnification (width of a texel or less); NaN widths land there too.
    const double level = width > 1.0 ? std::min(std::log2(width), top) : 0.0;
    const int lower = static_cast<int>(std::floor(level));
    const Vec4 value = bilinearSample(levels[lower], uv, wrap);
    const double t = level - lower;
    if (t == 0.0) return value;
    return value + t * (bilinearSample(levels[lower + 1], uv, wrap) - value);
}

Vec4 ewaSample(const std::vector<TexelImage>& levels, const Vec2& uv, const Vec2& a, const Vec2& b,
               const TextureWrapUv& wrap) {
    const double w = levels[0].width, h = levels[0].height;
    Vec2 major(a.x * w, -a.y * h), minor(b.x * w, -b.y * h);  // texel space, y down
    if (glm::dot(major, major) < glm::dot(minor, minor)) std::swap(major, minor);
    const double majorLength = glm::length(major);
    double minorLength = glm::length(minor);
    if (!std::isfinite(majorLength)) return bilinearSample(levels[0], uv, wrap);
    // Clamp the eccentricity: a very thin ellipse would cover a long line of texels of a
    // fine level; widening its minor axis moves the lookup to a coarser level instead.
    if (minorLength > 0.0 && minorLength * kMaxAnisotropy < majorLength) {
        const double scale = majorLength / (minorLength * kMaxAnisotropy);
        minor *= scale;
        minorLength *= scale;
    }
    if (minorLength == 0.0) return bilinearSample(levels[0], uv, wrap);
    const double top = static_cast<double>(levels.size()) - 1.0;
    const double lod = std::clamp(std::log2(minorLength), 0.0, top);
    const int lower = static_cast<int>(std::floor(lod));
    const Vec4 value = ewaLevel(levels, lower, uv, major, minor, wrap);
    const double t = lod - lower;
    if (t == 0.0) return value;
    return value + t * (ewaLevel(levels, lower + 1, uv, major, minor, wrap) - value);
}

}  // namespace snell::texture_detail
