// The piecewise-constant 2D distribution and the lat-long environment distribution
// (sampling/distribution2d.h): closed forms for the inverse-CDF warp, the mapping of
// docs/scene-format.md ("environment"), the normalisation over uv and over the sphere, and
// chi-square tests of both samplers (suite Distribution2DStat: label `stat`).
#include "snell/sampling/distribution2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "chi_square.h"
#include "snell/sampling/rng.h"
#include "snell/textures/texture.h"

namespace snell {
namespace {

// 8 x 6 weights with a zero row part, a zero cell and a bright one.
std::vector<double> testWeights() {
    std::vector<double> w(8 * 6);
    for (int r = 0; r < 6; ++r)
        for (int i = 0; i < 8; ++i) w[r * 8 + i] = 0.2 + std::fmod(0.37 * i * i + 0.61 * r, 1.0);
    w[2 * 8 + 3] = 0.0;
    w[4 * 8 + 6] = 25.0;
    for (int i = 0; i < 8; ++i) w[5 * 8 + i] = i < 4 ? 0.0 : w[5 * 8 + i];
    return w;
}

TEST(Distribution2D, InverseCdfOfOneRowIsPiecewiseLinear) {
    // Weights (1, 3) in one row: the CDF in u is u / 2 on [0, 1/2) and 1/4 + 3 (u - 1/2) / 2
    // beyond, so u.x = 1/8 maps to u = 1/4 (cell 0) and u.x = 5/8 to 3/4 (cell 1); the pdf is
    // 2 w / (w0 + w1): 1/2 and 3/2.
    const Distribution2D d({1.0, 3.0}, 2, 1);
    const auto a = d.sample(Vec2(0.125, 0.3));
    EXPECT_DOUBLE_EQ(a.uv.x, 0.25);
    EXPECT_EQ(a.column, 0);
    EXPECT_DOUBLE_EQ(a.pdf, 0.5);
    const auto b = d.sample(Vec2(0.625, 0.3));
    EXPECT_DOUBLE_EQ(b.uv.x, 0.75);
    EXPECT_EQ(b.column, 1);
    EXPECT_DOUBLE_EQ(b.pdf, 1.5);
    // One row: v = 1 - u.y (row 0 at the top, v up).
    EXPECT_DOUBLE_EQ(a.uv.y, 0.7);
}

TEST(Distribution2D, GuideTablePicksTheCellOfTheBinarySearch) {
    // The guide-table search must find the cell the plain inverse CDF defines: the first i
    // with cdf[i + 1] > u, cdf built as the constructor does (running sums over the total,
    // the last value 1). 1000 cells with runs of zero weight and one spike of 1e6, so that many
    // cells share a bucket and many buckets share a cell; u at random, at 0, just below 1 and
    // exactly on every cdf value (where the backward step of the search matters).
    const int n = 1000;
    std::vector<double> w(n);
    for (int i = 0; i < n; ++i) w[i] = (i / 37) % 3 == 0 ? 0.0 : 1.0 + (i * 7919) % 13;
    w[400] = 1e6;
    const Distribution2D d(w, n, 1);
    std::vector<double> cdf(n + 1, 0.0);
    for (int i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + w[i];
    const double sum = cdf[n];
    for (int i = 1; i <= n; ++i) cdf[i] /= sum;
    cdf[n] = 1.0;
    auto expected = [&](double u) {
        const auto above = std::upper_bound(cdf.begin() + 1, cdf.end(), u);
        return std::clamp(static_cast<int>(above - cdf.begin()) - 1, 0, n - 1);
    };
    std::vector<double> us = {0.0, std::nextafter(1.0, 0.0)};
    for (int i = 0; i <= n; ++i) {
        us.push_back(std::min(cdf[i], std::nextafter(1.0, 0.0)));
        us.push_back(std::nextafter(cdf[i], 0.0));
    }
    SampleStream stream(7, 0, 0);
    for (int k = 0; k < 20000; ++k) us.push_back(stream.next());
    for (double u : us) ASSERT_EQ(d.sample(Vec2(u, 0.5)).column, expected(u)) << "u = " << u;
}

TEST(Distribution2D, SamplesLieInTheirCellAndAgreeWithPdf) {
    const Distribution2D d(testWeights(), 8, 6);
    SampleStream stream(1, 0, 0);
    for (int k = 0; k < 20000; ++k) {
        const Vec2 u(stream.next(), stream.next());
        const Distribution2DSample s = d.sample(u);
        ASSERT_GE(s.uv.x, 0.0);
        ASSERT_LT(s.uv.x, 1.0);
        ASSERT_GT(s.uv.y, 0.0);
        ASSERT_LE(s.uv.y, 1.0);
        // The cell of uv by texture.h's half-open convention.
        EXPECT_EQ(static_cast<int>(std::floor(s.uv.x * 8)), s.column);
        EXPECT_EQ(static_cast<int>(std::floor((1.0 - s.uv.y) * 6)), s.row);
        EXPECT_GT(s.pdf, 0.0);  // zero cells are never drawn
        EXPECT_DOUBLE_EQ(d.pdf(s.uv), s.pdf);
    }
}

TEST(Distribution2D, PdfIntegratesToOneAndZeroWeightsAreUniform) {
    // Over the cells: sum of pdf x cell area (1 / (W H)); over uv by a midpoint rule on a
    // grid that refines the cells (exact for a piecewise-constant density).
    const Distribution2D d(testWeights(), 8, 6);
    double cells = 0.0;
    for (int r = 0; r < 6; ++r)
        for (int i = 0; i < 8; ++i) cells += d.cellProbability(i, r);
    EXPECT_NEAR(cells, 1.0, 1e-14);
    double integral = 0.0;
    const int n = 480;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) integral += d.pdf(Vec2((x + 0.5) / n, (y + 0.5) / n));
    EXPECT_NEAR(integral / (n * n), 1.0, 1e-12);
    EXPECT_EQ(d.pdf(Vec2(1.5, 0.5)), 0.0);

    const Distribution2D zero(std::vector<double>(12, 0.0), 4, 3);
    EXPECT_DOUBLE_EQ(zero.pdf(Vec2(0.3, 0.6)), 1.0);
    EXPECT_DOUBLE_EQ(zero.sample(Vec2(0.3, 0.6)).pdf, 1.0);
    EXPECT_EQ(toString(zero), "Distribution2D 4x3");
}

TEST(Distribution2D, LatLongMappingIsTheSceneFormats) {
    // u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = 1 - acos(d.y) / pi.
    const auto uvOf = [](const Vec3& d) { return latLongUvFromDirection(d); };
    EXPECT_NEAR(uvOf(Vec3(0, 0, -1)).x, 0.5, 1e-15);  // the image centre looks along -z
    EXPECT_NEAR(uvOf(Vec3(0, 0, -1)).y, 0.5, 1e-15);
    EXPECT_NEAR(uvOf(Vec3(1, 0, 0)).x, 0.75, 1e-15);
    EXPECT_NEAR(uvOf(Vec3(-1, 0, 0)).x, 0.25, 1e-15);
    EXPECT_NEAR(uvOf(Vec3(0, 0, 1)).x, 0.0, 1e-15);  // the seam, u = 1 read as 0
    EXPECT_NEAR(uvOf(Vec3(0, 1, 0)).y, 1.0, 1e-15);  // top row: +y
    EXPECT_NEAR(uvOf(Vec3(0, -1, 0)).y, 0.0, 1e-15);
    EXPECT_NEAR(uvOf(Vec3(0, 1, -1)).y, 0.75, 1e-15);  // 45 degrees up: row fraction 1/4
    SampleStream stream(2, 0, 0);
    for (int k = 0; k < 1000; ++k) {
        const Vec2 uv(stream.next(), 0.001 + 0.998 * stream.next());
        const Vec3 d = directionFromLatLongUv(uv);
        EXPECT_NEAR(glm::length(d), 1.0, 1e-14);
        const Vec2 back = latLongUvFromDirection(d);
        EXPECT_NEAR(back.x, uv.x, 1e-12);
        EXPECT_NEAR(back.y, uv.y, 1e-12);
    }
}

TEST(Distribution2D, LatLongOfAConstantMapIsNearlyUniformOnTheSphere) {
    // Weights sin(theta_r) at row centres theta_r = pi (r + 1/2) / H; their mean is
    // (1 / H) / sin(pi / (2 H)) (the sum of sines of an arithmetic progression), so at a row
    // centre pdf_omega = pdf_uv / (2 pi^2 sin theta_r) = H sin(pi / (2 H)) / (2 pi^2), which
    // tends to 1 / (4 pi).
    const int w = 16, h = 8;
    const LatLongDistribution d(std::vector<double>(w * h, 3.0), w, h);
    for (int r = 0; r < h; ++r) {
        const Vec2 uv(0.3, 1.0 - (r + 0.5) / h);
        EXPECT_NEAR(d.pdf(directionFromLatLongUv(uv)),
                    h * std::sin(kPi / (2 * h)) / (2 * kPi * kPi), 1e-12);
    }
    EXPECT_NEAR(h * std::sin(kPi / (2 * h)) / (2 * kPi * kPi), 1.0 / (4 * kPi), 2e-3);
}

TEST(Distribution2D, LatLongPdfIntegratesToOneOverTheSphere) {
    // Midpoint rule in (cos theta', phi') about the z axis, which the map's cells do not
    // line up with (so sin theta does not cancel cell by cell); the error is that of the
    // cells the map's edges cut, below 1e-3 at this resolution.
    const int w = 16, h = 8;
    std::vector<double> luminance(w * h);
    for (int k = 0; k < w * h; ++k) luminance[k] = 0.1 + std::fmod(0.7 * k * k, 1.3);
    const LatLongDistribution d(luminance, w, h);
    const int nt = 1000, np = 2000;
    double integral = 0.0;
    for (int t = 0; t < nt; ++t) {
        const double z = -1.0 + 2.0 * (t + 0.5) / nt;
        const double s = std::sqrt(1.0 - z * z);
        for (int p = 0; p < np; ++p) {
            const double phi = 2.0 * kPi * (p + 0.5) / np;
            integral += d.pdf(Vec3(s * std::cos(phi), s * std::sin(phi), z));
        }
    }
    EXPECT_NEAR(integral * (2.0 / nt) * (2.0 * kPi / np), 1.0, 1e-3);
}

TEST(Distribution2D, LatLongSamplesAgreeWithPdfAndFollowTheImage) {
    // From a TexelImage: luminance x sin(theta). A single bright texel takes (almost) all
    // samples; sample.pdf equals pdf(direction).
    TexelImage image;
    image.width = 8;
    image.height = 4;
    image.rgba.assign(4 * 32, 0.0f);
    for (int k = 0; k < 32; ++k) image.rgba[4 * k + 3] = 1.0f;
    const int bright = 1 * 8 + 5;  // row 1, column 5
    image.rgba[4 * bright + 0] = image.rgba[4 * bright + 1] = image.rgba[4 * bright + 2] = 1.0f;
    const LatLongDistribution d(image);
    SampleStream stream(3, 0, 0);
    for (int k = 0; k < 2000; ++k) {
        const LatLongSample s = d.sample(Vec2(stream.next(), stream.next()));
        EXPECT_EQ(static_cast<int>(std::floor(s.uv.x * 8)), 5);
        EXPECT_EQ(static_cast<int>(std::floor((1.0 - s.uv.y) * 4)), 1);
        EXPECT_NEAR(d.pdf(s.direction), s.pdf, 1e-9 * s.pdf);
        EXPECT_NEAR(glm::length(s.direction), 1.0, 1e-14);
    }
}

TEST(Distribution2DStat, UvSamplesFollowTheCellProbabilities) {
    // Pearson's chi-square over 2 x 2 sub-cells of each cell: each expects a quarter of its
    // cell's probability (uniform within the cell). Expected counts are exact.
    const Distribution2D d(testWeights(), 8, 6);
    const std::uint64_t n = 400000;
    const int sub = 2;
    std::vector<double> observed(8 * 6 * sub * sub, 0.0), expected(observed.size(), 0.0);
    for (int r = 0; r < 6; ++r)
        for (int i = 0; i < 8; ++i)
            for (int k = 0; k < sub * sub; ++k)
                expected[(r * 8 + i) * sub * sub + k] = n * d.cellProbability(i, r) / (sub * sub);
    for (std::uint64_t k = 0; k < n; ++k) {
        SampleStream stream(4, 0, k);
        const Vec2 u(stream.next(), stream.next());
        const Distribution2DSample s = d.sample(u);
        const double x = s.uv.x * 8, y = (1.0 - s.uv.y) * 6;
        const int sx = std::min(sub - 1, static_cast<int>((x - s.column) * sub));
        const int sy = std::min(sub - 1, static_cast<int>((y - s.row) * sub));
        observed[(s.row * 8 + s.column) * sub * sub + sy * sub + sx] += 1.0;
    }
    stat::ChiSquareResult result;
    result.significance = stat::sidakSignificance(0.01, 2);
    stat::detail::pearson(observed, expected, 5.0, n, result);
    EXPECT_TRUE(result.passed) << result;
}

TEST(Distribution2DStat, LatLongDirectionsFollowTheSolidAnglePdf) {
    // The project's harness (tests/chi_square.h): directions histogrammed in equal-solid-
    // angle cells about z, expected counts from integrating pdf_omega over each cell. The
    // map's top and bottom rows are dark: in them pdf_omega = pdf_uv / (2 pi^2 sin theta)
    // has an integrable singularity at the pole, which the harness's adaptive Simpson
    // overestimates (it finds 1.13 for the whole map); the full map's normalisation is
    // LatLongPdfIntegratesToOneOverTheSphere's, and its sampling UvSamplesFollow...'s.
    const int w = 16, h = 8;
    std::vector<double> luminance(w * h);
    for (int k = 0; k < w * h; ++k)
        luminance[k] = k < w || k >= w * (h - 1) ? 0.0 : 0.1 + std::fmod(0.7 * k * k, 1.3);
    const LatLongDistribution d(luminance, w, h);
    stat::ChiSquareOptions options;
    options.sampleCount = 200000;
    options.significance = stat::sidakSignificance(0.01, 2);
    options.integrationTolerance = 1e-7;  // a piecewise-constant pdf: Simpson converges slowly
    const auto result = stat::chiSquareTest(
        [&](SampleStream& stream) -> std::optional<Vec3> {
            const double u0 = stream.next(), u1 = stream.next();
            return d.sample(Vec2(u0, u1)).direction;
        },
        [&](const Vec3& direction) { return d.pdf(direction); }, options);
    EXPECT_TRUE(result.passed) << result;
    EXPECT_NEAR(result.pdfIntegral, 1.0, 1e-3);
}

}  // namespace
}  // namespace snell
