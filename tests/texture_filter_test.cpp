// The texture filters of textures/texture.h at and around texels: point sampling as the
// lecture describes it (texels copied into pixels; skipped texels when far), bilinear
// against the tent-weight form of the same interpolation, the wrap modes, non-power-of-two
// and 1 x 1 images, the mip pyramid, and trilinear and EWA on their defining cases. The
// far-checkerboard comparison of all five filters is at the end.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <functional>

#include "snell/sampling/rng.h"
#include "snell/textures/texture.h"

namespace snell {
namespace {

TexelImage makeImage(int width, int height, const std::function<Vec4(int, int)>& texel) {
    TexelImage image;
    image.width = width;
    image.height = height;
    image.rgba.resize(4 * static_cast<std::size_t>(width) * height);
    for (int row = 0; row < height; ++row) {
        for (int column = 0; column < width; ++column) {
            const Vec4 t = texel(column, row);
            for (int c = 0; c < 4; ++c)
                image.rgba[4 * (static_cast<std::size_t>(row) * width + column) + c] =
                    static_cast<float>(t[c]);
        }
    }
    return image;
}

// Texel (i, r) holds (i, r, i + 10 r) and alpha 0.1 i + 0.01 r: each one recognisable.
Vec4 numbered(int column, int row) {
    return {column, row, column + 10.0 * row, 0.1 * column + 0.01 * row};
}

Color rgb(const Vec4& v) {
    return {v.r, v.g, v.b};
}

Vec4 texelOf(const TexelImage& image, int column, int row) {
    const std::size_t k = 4 * (static_cast<std::size_t>(row) * image.width + column);
    return {image.rgba[k], image.rgba[k + 1], image.rgba[k + 2], image.rgba[k + 3]};
}

// A square footprint of half-width h (in uv) around uv, corners counter-clockwise.
UvFootprint squareFootprint(const Vec2& uv, double hu, double hv) {
    UvFootprint f;
    f.corners = {uv + Vec2(-hu, -hv), uv + Vec2(hu, -hv), uv + Vec2(hu, hv), uv + Vec2(-hu, hv)};
    f.valid = true;
    return f;
}

const UvFootprint kNoFootprint{};

TEST(TextureFilter, PointAtMagnificationCopiesExactlyTheRightTexel) {
    // A 4 x 4 texture on 16 x 16 pixels (4x magnification): pixel (x, y), y counted from the
    // top like image rows, has its centre at uv = ((x + 0.5) / 16, 1 - (y + 0.5) / 16), which
    // lies in texel (x / 4, y / 4) by texture.h's cells; row 0 is at the top (v = 1).
    const ImageTexture texture(makeImage(4, 4, numbered), TextureWrap::Repeat, false);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            const Vec2 uv((x + 0.5) / 16.0, 1.0 - (y + 0.5) / 16.0);
            EXPECT_EQ(texture.lookup(uv, kNoFootprint, TextureFilter::Point),
                      rgb(numbered(x / 4, y / 4)))
                << "pixel " << x << ", " << y;
        }
    }
    // The top-left corner texel is row 0, column 0.
    EXPECT_EQ(texture.lookup(Vec2(0.01, 0.99), kNoFootprint, TextureFilter::Point),
              rgb(numbered(0, 0)));
}

TEST(TextureFilter, PointAtMinificationSkipsEveryOtherTexel) {
    // The lecture's minification: 8 texels across shown on 4 pixels, so a pixel spans two
    // texels and point sampling copies one of them. With the texel grid aligned to the pixel
    // centres (pixel p's centre at texel coordinate 2p + 0.5) it reads "pixel 0: texel 0;
    // pixel 1: texel 2; ..." as the lecture lists; with pixel p covering texels [2p, 2p + 2)
    // its centre falls on 2p + 1 and it reads the odd texels. Either way half the texels
    // never reach the image.
    const ImageTexture texture(makeImage(8, 8, numbered), TextureWrap::Repeat, false);
    for (int p = 0; p < 4; ++p) {
        const double v = 1.0 - 0.5 / 8.0;  // row 0
        EXPECT_EQ(texture.lookup(Vec2((2 * p + 0.5) / 8.0, v), kNoFootprint, TextureFilter::Point),
                  rgb(numbered(2 * p, 0)))
            << "pixel " << p;
        EXPECT_EQ(texture.lookup(Vec2((p + 0.5) / 4.0, v), kNoFootprint, TextureFilter::Point),
                  rgb(numbered(2 * p + 1, 0)))
            << "pixel " << p;
    }
    // The same along v: pixel rows q at v = 1 - (q + 0.5) / 4 read texel rows 1, 3, 5, 7.
    for (int q = 0; q < 4; ++q) {
        EXPECT_EQ(
            texture.lookup(Vec2(0.01, 1.0 - (q + 0.5) / 4.0), kNoFootprint, TextureFilter::Point),
            rgb(numbered(0, 2 * q + 1)));
    }
}

TEST(TextureFilter, PointCellsAreHalfOpenAsTextureHSays) {
    // Texel i covers u in [i/W, (i+1)/W), row r covers v in (1 - (r+1)/H, 1 - r/H].
    const ImageTexture texture(makeImage(4, 4, numbered), TextureWrap::Clamp, false);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(texture.lookup(Vec2(i / 4.0, 0.5), kNoFootprint, TextureFilter::Point).r, i);
        EXPECT_EQ(texture.lookup(Vec2(0.1, 1.0 - i / 4.0), kNoFootprint, TextureFilter::Point).g,
                  i);
    }
    // v = 1 is row 0, v = 0 the row below the last (clamped to row 3 here).
    EXPECT_EQ(texture.lookup(Vec2(0.1, 1.0), kNoFootprint, TextureFilter::Point).g, 0.0);
    EXPECT_EQ(texture.lookup(Vec2(0.1, 0.0), kNoFootprint, TextureFilter::Point).g, 3.0);
}

// Bilinear interpolation written as a sum of tent weights over texel centres, a different
// formula for the same function as the lecture's three blends: weight of texel (i, r) is
// max(0, 1 - |x - (i + 0.5)|) max(0, 1 - |y - (r + 0.5)|) with x = u W, y = (1 - v) H.
Vec4 tentBilinear(const TexelImage& image, const Vec2& uv, TextureWrap wrap) {
    const double x = uv.x * image.width, y = (1.0 - uv.y) * image.height;
    const auto wrapIndex = [&](int k, int n) {
        if (wrap == TextureWrap::Clamp) return std::clamp(k, 0, n - 1);
        if (wrap == TextureWrap::Repeat) return ((k % n) + n) % n;
        const int m = ((k % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
    };
    Vec4 sum(0.0);
    for (int r = static_cast<int>(std::floor(y)) - 2; r <= static_cast<int>(std::floor(y)) + 2;
         ++r) {
        const double wy = std::max(0.0, 1.0 - std::abs(y - (r + 0.5)));
        for (int i = static_cast<int>(std::floor(x)) - 2; i <= static_cast<int>(std::floor(x)) + 2;
             ++i) {
            const double wx = std::max(0.0, 1.0 - std::abs(x - (i + 0.5)));
            sum += wx * wy * texelOf(image, wrapIndex(i, image.width), wrapIndex(r, image.height));
        }
    }
    return sum;
}

TEST(TextureFilter, BilinearEqualsTheLerpFormulaAndTheTexelAtItsCentre) {
    const auto value = [](int i, int r) {
        return Vec4(std::sin(1.3 * i + 0.7 * r), 0.1 * i * r, (i * 7 + r * 3) % 5, 0.05 * r);
    };
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
        const TexelImage image = makeImage(5, 3, value);
        const ImageTexture texture(image, wrap, false);
        // Every pixel centre of a 37 x 23 image over uv in [-0.5, 1.5)^2 (magnified and
        // beyond the edges), and 2000 random points.
        SampleStream stream(7, 0, 0);
        for (int k = 0; k < 37 * 23 + 2000; ++k) {
            const Vec2 uv =
                k < 37 * 23
                    ? Vec2(-0.5 + 2.0 * (k % 37 + 0.5) / 37.0, -0.5 + 2.0 * (k / 37 + 0.5) / 23.0)
                    : Vec2(4.0 * stream.next() - 2.0, 4.0 * stream.next() - 2.0);
            const Vec4 expected = tentBilinear(image, uv, wrap);
            const Color got = texture.lookup(uv, kNoFootprint, TextureFilter::Bilinear);
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], expected[c], 1e-6) << uv;
            ASSERT_NEAR(texture.lookupAlpha(uv, kNoFootprint, TextureFilter::Bilinear), expected.a,
                        1e-6);
        }
        // At texel centres the texel, to rounding: (i + 0.5) / 5 is not a binary fraction, so
        // u W - 0.5 misses i by an ulp.
        for (int r = 0; r < 3; ++r) {
            for (int i = 0; i < 5; ++i) {
                const Vec2 centre((i + 0.5) / 5.0, 1.0 - (r + 0.5) / 3.0);
                const Color got = texture.lookup(centre, kNoFootprint, TextureFilter::Bilinear);
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], texelOf(image, i, r)[c], 1e-14);
            }
        }
    }
    // On a power-of-two texture the centres are exact binary fractions, and so is the result.
    const TexelImage image = makeImage(4, 8, numbered);
    const ImageTexture texture(image, TextureWrap::Repeat, false);
    for (int r = 0; r < 8; ++r) {
        for (int i = 0; i < 4; ++i) {
            const Vec2 centre((i + 0.5) / 4.0, 1.0 - (r + 0.5) / 8.0);
            EXPECT_EQ(texture.lookup(centre, kNoFootprint, TextureFilter::Bilinear),
                      rgb(texelOf(image, i, r)));
        }
    }
}

TEST(TextureFilter, WrapModesAtAndBeyondTheEdges) {
    // A 4 x 4 texture; u = -0.1, 1.1, 1.9, 2.3 lie in cells -1, 4, 7, 9. Repeat takes them
    // modulo 4; clamp to [0, 3]; mirror reflects every other copy (cells 4..7 read 3..0).
    const ImageTexture repeat(makeImage(4, 4, numbered), TextureWrap::Repeat, false);
    const ImageTexture clamp(makeImage(4, 4, numbered), TextureWrap::Clamp, false);
    const ImageTexture mirror(makeImage(4, 4, numbered), TextureWrap::Mirror, false);
    struct Case {
        double u;
        int repeat, clamp, mirror;
    };
    for (const Case& c : {Case{-0.1, 3, 0, 0}, Case{1.1, 0, 3, 3}, Case{1.9, 3, 3, 0},
                          Case{2.3, 1, 3, 1}, Case{-1.1, 3, 0, 3}, Case{1.0, 0, 3, 3}}) {
        const Vec2 uv(c.u, 0.9);  // row 0
        EXPECT_EQ(repeat.lookup(uv, kNoFootprint, TextureFilter::Point).r, c.repeat) << c.u;
        EXPECT_EQ(clamp.lookup(uv, kNoFootprint, TextureFilter::Point).r, c.clamp) << c.u;
        EXPECT_EQ(mirror.lookup(uv, kNoFootprint, TextureFilter::Point).r, c.mirror) << c.u;
        // The same along v: v = 1 - u puts the point in row "u W".
        const Vec2 vu(0.1, 1.0 - c.u);
        EXPECT_EQ(repeat.lookup(vu, kNoFootprint, TextureFilter::Point).g, c.repeat) << c.u;
        EXPECT_EQ(clamp.lookup(vu, kNoFootprint, TextureFilter::Point).g, c.clamp) << c.u;
        EXPECT_EQ(mirror.lookup(vu, kNoFootprint, TextureFilter::Point).g, c.mirror) << c.u;
    }
    // Bilinear on the edge u = 0 (texel coordinate 0, halfway between the centres of cells
    // -1 and 0): repeat blends texels 3 and 0, clamp and mirror read texel 0 twice.
    const Vec2 edge(0.0, 1.0 - 0.5 / 4.0);
    EXPECT_DOUBLE_EQ(repeat.lookup(edge, kNoFootprint, TextureFilter::Bilinear).r, 1.5);
    EXPECT_DOUBLE_EQ(clamp.lookup(edge, kNoFootprint, TextureFilter::Bilinear).r, 0.0);
    EXPECT_DOUBLE_EQ(mirror.lookup(edge, kNoFootprint, TextureFilter::Bilinear).r, 0.0);
    // Far beyond: clamp holds the edge texel, repeat and mirror are periodic (4 and 8 texels).
    EXPECT_EQ(clamp.lookup(Vec2(-50.3, 73.2), kNoFootprint, TextureFilter::Bilinear),
              rgb(numbered(0, 0)));
    EXPECT_EQ(repeat.lookup(Vec2(1000.3, -999.6), kNoFootprint, TextureFilter::Point),
              repeat.lookup(Vec2(0.3, 0.4), kNoFootprint, TextureFilter::Point));
    EXPECT_EQ(mirror.lookup(Vec2(1000.3, -999.6), kNoFootprint, TextureFilter::Point),
              mirror.lookup(Vec2(0.3, 0.4), kNoFootprint, TextureFilter::Point));
    EXPECT_EQ(mirror.lookup(Vec2(1001.3, 0.4), kNoFootprint, TextureFilter::Point),
              mirror.lookup(Vec2(0.7, 0.4), kNoFootprint, TextureFilter::Point));
}

TEST(TextureFilter, OneByOneImageIsItsTexelUnderEveryFilter) {
    const Vec4 texel(0.2, 0.4, 0.8, 0.5);
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
        const ImageTexture texture(makeImage(1, 1, [&](int, int) { return texel; }), wrap, true);
        EXPECT_TRUE(texture.hasMipmaps());
        for (TextureFilter filter :
             {TextureFilter::Point, TextureFilter::Bilinear, TextureFilter::Footprint,
              TextureFilter::Trilinear, TextureFilter::Ewa}) {
            for (const Vec2& uv : {Vec2(0.5), Vec2(-3.7, 12.2), Vec2(1.0, 0.0)}) {
                for (double h : {1e-4, 0.3, 5.0}) {
                    const Color c = texture.lookup(uv, squareFootprint(uv, h, 2 * h), filter);
                    EXPECT_NEAR(c.r, 0.2, 1e-6) << toString(filter);
                    EXPECT_NEAR(c.b, 0.8, 1e-6) << toString(filter);
                    EXPECT_NEAR(texture.lookupAlpha(uv, squareFootprint(uv, h, h), filter), 0.5,
                                1e-6);
                }
            }
        }
    }
}

TEST(TextureFilter, ConstantTextureStaysConstantUnderEveryFilterAndFootprint) {
    // Each filter is a normalised weighted average, so a constant comes out unchanged.
    const ImageTexture texture(makeImage(7, 5, [](int, int) { return Vec4(0.3, 0.6, 0.9, 1.0); }),
                               TextureWrap::Mirror, true);
    SampleStream stream(3, 0, 0);
    for (int k = 0; k < 300; ++k) {
        const Vec2 uv(3.0 * stream.next() - 1.0, 3.0 * stream.next() - 1.0);
        UvFootprint f;
        const double scale = std::pow(10.0, 3.0 * stream.next() - 3.0);
        for (Vec2& c : f.corners) c = uv + scale * Vec2(stream.next() - 0.5, stream.next() - 0.5);
        f.valid = true;
        for (TextureFilter filter :
             {TextureFilter::Point, TextureFilter::Bilinear, TextureFilter::Footprint,
              TextureFilter::Trilinear, TextureFilter::Ewa}) {
            const Color c = texture.lookup(uv, f, filter);
            EXPECT_NEAR(c.g, 0.6, 1e-6) << toString(filter) << " " << uv;
        }
    }
}

// The exact mean of level 0 over [x0, x1) x [y0, y1) in texel space (fractional overlaps).
Vec4 boxMean(const TexelImage& image, double x0, double x1, double y0, double y1) {
    Vec4 sum(0.0);
    for (int r = 0; r < image.height; ++r) {
        const double wy = std::max(0.0, std::min(y1, r + 1.0) - std::max(y0, double(r)));
        for (int i = 0; i < image.width; ++i) {
            const double wx = std::max(0.0, std::min(x1, i + 1.0) - std::max(x0, double(i)));
            sum += wx * wy * texelOf(image, i, r);
        }
    }
    return sum / ((x1 - x0) * (y1 - y0));
}

TEST(TextureFilter, NonPowerOfTwoPyramidLevelsAreExactAreaAverages) {
    // A 5 x 3 image: levels 5x3, 2x1, 1x1. Level 1's texel (j, 0) covers level-0 texels
    // x in [2.5 j, 2.5 (j + 1)), y in [0, 3) (mipmap.h: each texel the area mean of its
    // extent), so with trilinear at a width of exactly 2 texels (level 1, no blend) at the
    // centre of level 1's texel 0, bilinear there reads that texel alone. The 1 x 1 top is
    // the mean of the whole image: huge footprints return it.
    const TexelImage image = makeImage(5, 3, [](int i, int r) {
        return Vec4(i * i + r, std::cos(i + 2.0 * r), r * 0.5, 1.0 - 0.1 * i);
    });
    const ImageTexture texture(image, TextureWrap::Clamp, true);
    const Vec4 level1Texel0 = boxMean(image, 0.0, 2.5, 0.0, 3.0);
    const Vec2 centre(0.25, 0.5);  // level 1 texel 0's centre
    // width = 2 max(|a_x| W, ...) = 2 in level-0 texels: a = (1/5, 0), b = (0, 1/3).
    const UvFootprint f = squareFootprint(centre, 1.0 / 5.0, 1.0 / 3.0);
    const Color c = texture.lookup(centre, f, TextureFilter::Trilinear);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], level1Texel0[k], 1e-6);
    const Vec4 mean = boxMean(image, 0.0, 5.0, 0.0, 3.0);
    const Color top =
        texture.lookup(centre, squareFootprint(centre, 40.0, 40.0), TextureFilter::Trilinear);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(top[k], mean[k], 1e-6);
    EXPECT_NEAR(
        texture.lookupAlpha(centre, squareFootprint(centre, 40.0, 40.0), TextureFilter::Ewa),
        mean.a, 1e-6);
    // Point and bilinear on an NPOT image: the texel under the point, the tent formula.
    // (0.61, 0.34) is in cell (floor(3.05), floor(1.98)) = (3, 1).
    EXPECT_EQ(texture.lookup(Vec2(0.61, 0.34), kNoFootprint, TextureFilter::Point),
              rgb(texelOf(image, 3, 1)));
    const Vec4 tent = tentBilinear(image, Vec2(0.61, 0.34), TextureWrap::Clamp);
    EXPECT_NEAR(texture.lookup(Vec2(0.61, 0.34), kNoFootprint, TextureFilter::Bilinear).g, tent.g,
                1e-6);
}

TEST(TextureFilter, TrilinearBlendsTheTwoLevelsAroundTheFootprintWidth) {
    // An 8 x 8 one-texel checker: level 0 is the checker, every coarser level is 0.5. At a
    // texel centre, width w (in texels) gives level log2(w): w = 1 is level 0 (the texel),
    // w = 2 is level 1 (0.5), w = sqrt 2 is halfway: (texel + 0.5) / 2.
    const ImageTexture texture(
        makeImage(8, 8, [](int i, int r) { return Vec4((i + r) % 2 == 0 ? 1.0 : 0.0); }),
        TextureWrap::Repeat, true);
    const Vec2 centre(2.5 / 8.0, 1.0 - 4.5 / 8.0);  // texel (2, 4): white
    const auto at = [&](double widthTexels, TextureFilter filter) {
        const double h = 0.5 * widthTexels / 8.0;
        return texture.lookup(centre, squareFootprint(centre, h, h), filter).r;
    };
    EXPECT_NEAR(at(1.0, TextureFilter::Trilinear), 1.0, 1e-12);
    EXPECT_NEAR(at(0.25, TextureFilter::Trilinear), 1.0, 1e-12);
    EXPECT_NEAR(at(2.0, TextureFilter::Trilinear), 0.5, 1e-7);
    EXPECT_NEAR(at(std::sqrt(2.0), TextureFilter::Trilinear), 0.75, 1e-7);
    EXPECT_NEAR(at(64.0, TextureFilter::Trilinear), 0.5, 1e-7);
    // EWA on level 0 (footprint below a texel) weights the centre texel most but blends its
    // neighbours through the one-texel reconstruction filter; above, it reads 0.5 levels.
    const double ewaSmall = at(0.5, TextureFilter::Ewa);
    EXPECT_GT(ewaSmall, 0.5);
    EXPECT_LT(ewaSmall, 1.0);
    EXPECT_NEAR(at(4.0, TextureFilter::Ewa), 0.5, 1e-7);
}

TEST(TextureFilter, EwaStaysBoundedForNeedleFootprintsAndFallsBackWithoutOne) {
    // A needle 1000 times longer than wide: the eccentricity clamp keeps the lookup on a
    // coarse level, the result inside the texel range. Without a footprint (invalid), the
    // footprint filters fall back to bilinear (texture.h).
    const TexelImage image = makeImage(64, 64, [](int i, int r) {
        return Vec4(0.5 + 0.5 * std::sin(0.3 * i) * std::cos(0.2 * r));
    });
    const ImageTexture texture(image, TextureWrap::Repeat, true);
    UvFootprint needle;
    needle.corners = {Vec2(0.1, 0.5), Vec2(0.9, 0.5004), Vec2(0.9, 0.5012), Vec2(0.1, 0.5008)};
    needle.valid = true;
    for (TextureFilter filter :
         {TextureFilter::Footprint, TextureFilter::Trilinear, TextureFilter::Ewa}) {
        const double v = texture.lookup(Vec2(0.5, 0.5006), needle, filter).r;
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
        const Vec2 uv(0.37, 0.61);
        EXPECT_EQ(texture.lookup(uv, kNoFootprint, filter),
                  texture.lookup(uv, kNoFootprint, TextureFilter::Bilinear));
    }
}

TEST(TextureFilter, BytesAndPrinting) {
    const ImageTexture flat(makeImage(16, 8, numbered), TextureWrap::Mirror, false);
    const ImageTexture mipmapped(makeImage(16, 8, numbered), TextureWrap::Mirror, true);
    EXPECT_FALSE(flat.hasMipmaps());
    EXPECT_TRUE(mipmapped.hasMipmaps());
    // Levels 16x8, 8x4, 4x2, 2x1, 1x1: 128 + 32 + 8 + 2 + 1 texels of 16 bytes.
    EXPECT_EQ(mipmapped.bytes() - flat.bytes(), (32 + 8 + 2 + 1) * 16u);
    EXPECT_GE(flat.bytes(), 128 * 16u);
    EXPECT_EQ(toString(flat).rfind("ImageTexture 16x8 mirror", 0), 0u) << toString(flat);
    EXPECT_STREQ(toString(TextureFilter::Ewa), "ewa");
    EXPECT_STREQ(toString(TextureWrap::Clamp), "clamp");
}

TEST(TextureFilter, EachAxisWrapsByItsOwnMode) {
    // glTF's sampler with wrapS REPEAT and wrapT CLAMP_TO_EDGE, on the 4 x 4 numbered image
    // (texel (i, r) = (i, r, i + 10 r)), read outside [0, 1] in both axes. Columns repeat
    // (period 4), rows clamp to [0, 3]; one mode for both axes would give other texels.
    const TextureWrapUv repeatClamp(TextureWrap::Repeat, TextureWrap::Clamp);
    const ImageTexture texture(makeImage(4, 4, numbered), repeatClamp, true);
    EXPECT_EQ(toString(repeatClamp), "repeat, clamp");
    EXPECT_EQ(toString(TextureWrapUv(TextureWrap::Mirror)), "mirror");
    struct Case {
        int cellU, cellV;    // texel-space cells x = u W, y = (1 - v) H, outside the image
        int column, row;     // the texel the per-axis rule reads
    };
    for (const Case& c : {Case{5, 6, 1, 3}, Case{-3, -2, 1, 0}, Case{9, -7, 1, 0},
                          Case{-6, 11, 2, 3}, Case{14, 4, 2, 3}}) {
        // The centre of cell (cellU, cellV) in uv, and a footprint well inside the cell.
        const Vec2 uv((c.cellU + 0.5) / 4.0, 1.0 - (c.cellV + 0.5) / 4.0);
        const UvFootprint inside = squareFootprint(uv, 0.01, 0.01);
        const Color expected = rgb(numbered(c.column, c.row));
        EXPECT_EQ(texture.lookup(uv, kNoFootprint, TextureFilter::Point), expected) << uv;
        EXPECT_EQ(texture.texel(c.cellU, c.cellV), expected) << uv;
        // At a texel centre bilinear weighs one texel in u; in v, cells beyond the edge
        // clamp to the edge row and so do their neighbours (rows -1 and 4 are rows 0 and 3).
        if (c.cellV < 0 || c.cellV > 3) {
            EXPECT_EQ(texture.lookup(uv, kNoFootprint, TextureFilter::Bilinear), expected) << uv;
            // A footprint inside one cell: the area filter is that texel, trilinear at level 0
            // is bilinear.
            for (TextureFilter filter : {TextureFilter::Footprint, TextureFilter::Trilinear}) {
                const Color got = texture.lookup(uv, inside, filter);
                EXPECT_NEAR(got.b, expected.b, 1e-9) << toString(filter) << " " << uv;
            }
        }
    }
    // Every filter, any footprint: on an image whose red depends on the column only and
    // green on the row only, red reads as under repeat on both axes and green as under clamp
    // on both (each filter is a weighted sum of wrapped texels, and the mip levels keep the
    // separation). Swapping the axes' modes, or one mode for both, changes one of them.
    const auto separable = [](int column, int row) {
        return Vec4(column * column + 1.0, 3.0 * row + 0.5, 0.0, 1.0);
    };
    const ImageTexture perAxis(makeImage(8, 4, separable), repeatClamp, true);
    const ImageTexture repeat(makeImage(8, 4, separable), TextureWrap::Repeat, true);
    const ImageTexture clamp(makeImage(8, 4, separable), TextureWrap::Clamp, true);
    const ImageTexture swapped(makeImage(8, 4, separable),
                               TextureWrapUv(TextureWrap::Clamp, TextureWrap::Repeat), true);
    SampleStream stream(11, 0, 0);
    int swappedDiffers = 0;
    for (int k = 0; k < 200; ++k) {
        const Vec2 uv(6.0 * stream.next() - 3.0, 6.0 * stream.next() - 3.0);
        UvFootprint f;
        const double scale = std::pow(10.0, 2.5 * stream.next() - 2.5);
        for (Vec2& corner : f.corners)
            corner = uv + scale * Vec2(stream.next() - 0.5, stream.next() - 0.5);
        f.valid = true;
        for (TextureFilter filter :
             {TextureFilter::Point, TextureFilter::Bilinear, TextureFilter::Footprint,
              TextureFilter::Trilinear, TextureFilter::Ewa}) {
            const Color got = perAxis.lookup(uv, f, filter);
            EXPECT_NEAR(got.r, repeat.lookup(uv, f, filter).r, 1e-9 * (1.0 + got.r))
                << toString(filter) << " " << uv;
            EXPECT_NEAR(got.g, clamp.lookup(uv, f, filter).g, 1e-9 * (1.0 + got.g))
                << toString(filter) << " " << uv;
            const Color other = swapped.lookup(uv, f, filter);
            swappedDiffers += std::abs(other.r - got.r) + std::abs(other.g - got.g) > 1e-6;
        }
    }
    EXPECT_GT(swappedDiffers, 500);  // of 1000: the test sees the axes' modes
}

// ∫_0^x (-1)^floor(s) ds, the triangle wave: t on even cells, 1 - t on odd ones.
double squareWaveIntegral(double x) {
    const double cell = std::floor(x);
    const double t = x - cell;
    return std::fmod(std::abs(cell), 2.0) == 0.0 ? t : 1.0 - t;
}

// The exact mean of the checker c(x, y) = 1 where floor x + floor y is even, 0 elsewhere,
// over [x0, x1] x [y0, y1]: c = (1 + s(x) s(y)) / 2 with s = (-1)^floor, so its integral
// separates into two triangle waves.
double checkerBoxMean(double x0, double x1, double y0, double y1) {
    const double sx = squareWaveIntegral(x1) - squareWaveIntegral(x0);
    const double sy = squareWaveIntegral(y1) - squareWaveIntegral(y0);
    return 0.5 + 0.5 * sx * sy / ((x1 - x0) * (y1 - y0));
}

TEST(TextureFilter, FarCheckerboardPointAliasesFootprintIsExactMipMapsAreClose) {
    // The 2 x 2 texel checker repeated, seen through pixel footprints of growing size: axis-
    // aligned squares and 4:1 rectangles (a receding floor) of side s texels, centred at
    // random points far out (u, v up to 500, i.e. 1000 texels). The reference is the box
    // filter over each footprint in closed form (checkerBoxMean), which is what the
    // lecture's area filter computes.
    const TexelImage image =
        makeImage(2, 2, [](int i, int r) { return Vec4((i + r) % 2 == 0 ? 1.0 : 0.0); });
    const ImageTexture texture(image, TextureWrap::Repeat, true);
    const TextureFilter filters[] = {TextureFilter::Point, TextureFilter::Bilinear,
                                     TextureFilter::Footprint, TextureFilter::Trilinear,
                                     TextureFilter::Ewa};
    // Not multiples of the period (2 texels), where the box mean would be 0.5 exactly.
    const double sizes[] = {0.3, 0.7, 1.3, 2.7, 5.3, 10.7, 21.3, 85.3, 341.3};
    constexpr int kPositions = 1000;
    double seconds[5] = {};
    long lookups = 0;
    std::vector<std::array<double, 5>> nanosecondsBySize;
    std::printf("far checker: RMS error against the exact box filter, per footprint size\n");
    std::printf("%10s %10s %10s %10s %10s %10s\n", "s (texels)", "point", "bilinear", "footprint",
                "trilinear", "ewa");
    for (double s : sizes) {
        double squared[5] = {}, worst[5] = {};
        int count = 0;
        SampleStream stream(11, 0, static_cast<std::uint64_t>(s * 16));
        std::vector<std::pair<Vec2, Vec2>> footprints;  // centre, half extent (texel space)
        for (int k = 0; k < kPositions; ++k) {
            const Vec2 centre(1000.0 * stream.next(), 1000.0 * stream.next());
            footprints.push_back({centre, Vec2(0.5 * s, 0.5 * s)});
            footprints.push_back({centre, Vec2(0.5 * s, 0.125 * s)});
        }
        std::vector<double> exact;
        for (const auto& [centre, half] : footprints)
            exact.push_back(checkerBoxMean(centre.x - half.x, centre.x + half.x, centre.y - half.y,
                                           centre.y + half.y));
        std::array<double, 5> nanoseconds{};
        for (int f = 0; f < 5; ++f) {
            std::vector<double> got(footprints.size());
            const auto start = std::chrono::steady_clock::now();
            for (std::size_t k = 0; k < footprints.size(); ++k) {
                // Texel space (x = 2 u, y = 2 (1 - v)) to uv.
                const Vec2 uv(footprints[k].first.x / 2.0, 1.0 - footprints[k].first.y / 2.0);
                const Vec2 half = footprints[k].second / 2.0;
                got[k] = texture.lookup(uv, squareFootprint(uv, half.x, half.y), filters[f]).r;
            }
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            seconds[f] += elapsed;
            nanoseconds[f] = 1e9 * elapsed / static_cast<double>(footprints.size());
            for (std::size_t k = 0; k < footprints.size(); ++k) {
                const double e = got[k] - exact[k];
                squared[f] += e * e;
                worst[f] = std::max(worst[f], std::abs(e));
            }
        }
        nanosecondsBySize.push_back(nanoseconds);
        count = static_cast<int>(footprints.size());
        lookups += count;
        double rms[5];
        for (int f = 0; f < 5; ++f) rms[f] = std::sqrt(squared[f] / count);
        std::printf("%10g %10.2e %10.2e %10.2e %10.2e %10.2e\n", s, rms[0], rms[1], rms[2], rms[3],
                    rms[4]);
        EXPECT_LT(worst[2], 1e-9) << "footprint is exact, s = " << s;
        if (s >= 2.0) {
            // Aliasing: point sampling returns 0 or 1 where the truth is close to 0.5.
            EXPECT_GT(rms[0], 0.4) << "point, s = " << s;
        }
        if (s >= 5.0) {
            EXPECT_LT(rms[3], 0.05) << "trilinear, s = " << s;
            EXPECT_LT(rms[4], 0.05) << "ewa, s = " << s;
        }
    }
    std::printf("ns per lookup (release build; timings are not checked)\n");
    for (std::size_t k = 0; k < nanosecondsBySize.size(); ++k) {
        std::printf("%10g", sizes[k]);
        for (int f = 0; f < 5; ++f) std::printf(" %10.1f", nanosecondsBySize[k][f]);
        std::printf("\n");
    }
    std::printf("%10s", "all");
    for (int f = 0; f < 5; ++f) std::printf(" %10.1f", 1e9 * seconds[f] / lookups);
    std::printf("\n");
}

}  // namespace
}  // namespace snell
