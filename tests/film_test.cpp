// The progressive film (Welford statistics, merge, error estimate, EXR form) and the
// error metrics against a reference image.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "snell/core/error.h"
#include "snell/image/error_metrics.h"
#include "snell/image/film.h"
#include "snell/sampling/rng.h"
#include "test_support.h"

namespace snell {
namespace {

// Two-pass mean and variance, the textbook definition the running form must match.
void twoPass(const std::vector<double>& x, double& mean, double& m2) {
    mean = 0.0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    m2 = 0.0;
    for (double v : x) m2 += (v - mean) * (v - mean);
}

TEST(Film, WelfordMatchesTwoPassMeanAndVariance) {
    // A large offset with a small spread: the case where sum-of-squares forms cancel.
    SampleStream stream(1, 2, 3);
    std::vector<double> x;
    PixelStats p;
    for (int i = 0; i < 1000; ++i) {
        x.push_back(1e6 + stream.next());
        p.add(Color(x.back()));
    }
    double mean, m2;
    twoPass(x, mean, m2);
    EXPECT_EQ(p.n, 1000u);
    EXPECT_NEAR(p.mean.x, mean, 1e-9);
    EXPECT_NEAR(p.m2.x / m2, 1.0, 1e-6);
    // Standard error of the mean = sqrt(M2 / ((n - 1) n)).
    EXPECT_NEAR(std::sqrt(p.varianceOfMean().x), std::sqrt(m2 / (999.0 * 1000.0)), 1e-12);
}

TEST(Film, ChanMergeEqualsOneRunningSum) {
    SampleStream stream(4, 5, 6);
    PixelStats all, a, b;
    for (int i = 0; i < 300; ++i) {
        const Color c(stream.next(), 2.0 * stream.next(), stream.next() * stream.next());
        all.add(c);
        (i < 111 ? a : b).add(c);
    }
    PixelStats merged = a;
    merged.merge(b);
    EXPECT_EQ(merged.n, all.n);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(merged.mean[c], all.mean[c], 1e-15);
        EXPECT_NEAR(merged.m2[c] / all.m2[c], 1.0, 1e-12);
    }
    PixelStats empty;
    empty.merge(a);
    EXPECT_EQ(empty.n, a.n);
    EXPECT_EQ(empty.mean, a.mean);
}

TEST(Film, ErrorEstimateOfKnownNoise) {
    // Every pixel: uniform noise on [0, 1): variance 1/12, mean 1/2. After n samples the
    // RMSE of the mean is sqrt(1/12 / n); relative to the image mean 0.5.
    Film film(20, 10);
    const int n = 400;
    for (std::size_t p = 0; p < film.pixelCount(); ++p) {
        SampleStream stream(9, p, 0);
        for (int i = 0; i < n; ++i) film.add(p, Color(stream.next(), stream.next(), stream.next()));
    }
    const FilmError e = film.estimateError();
    const double expected = std::sqrt(1.0 / 12.0 / n);
    EXPECT_NEAR(e.rmse / expected, 1.0, 0.02);
    EXPECT_NEAR(e.imageMean, 0.5, 0.01);
    EXPECT_NEAR(e.relativeRmse, expected / 0.5, 0.02 * expected / 0.5);
    EXPECT_EQ(film.minSamples(), static_cast<std::uint32_t>(n));
    EXPECT_EQ(film.totalSamples(), film.pixelCount() * n);
    // A pixel with a single sample has no variance estimate: the image error is unknown.
    Film fresh(2, 1);
    fresh.add(0, Color(1.0));
    fresh.add(0, Color(2.0));
    fresh.add(1, Color(1.0));
    EXPECT_TRUE(std::isnan(fresh.estimateError().rmse));
}

TEST(Film, ExrRoundTripKeepsTheDoubleMeanAndCounts) {
    const std::string dir = test::makeTempDir();
    Film film(7, 5);
    for (std::size_t p = 0; p < film.pixelCount(); ++p) {
        SampleStream stream(3, p, 1);
        for (int i = 0; i < static_cast<int>(p) + 2; ++i)
            film.add(p, Color(stream.next(), 1.0 / 3.0, 1e-3 * stream.next()));
    }
    ImageMetadata metadata;
    metadata.attributes = {{"snell:sample_range", "0:9"}};
    const std::string path = dir + "/film.exr";
    writeFilm(path, film, metadata);
    ImageMetadata readBack;
    const Film copy = readFilm(path, &readBack);
    ASSERT_EQ(copy.width(), 7);
    ASSERT_EQ(copy.height(), 5);
    for (std::size_t p = 0; p < film.pixelCount(); ++p) {
        EXPECT_EQ(copy.pixel(p).n, film.pixel(p).n);
        for (int c = 0; c < 3; ++c) {
            // hi + lo float pair: ~48 bits of the double mean.
            EXPECT_NEAR(copy.pixel(p).mean[c], film.pixel(p).mean[c],
                        1e-13 * std::abs(film.pixel(p).mean[c]) + 1e-300);
            EXPECT_NEAR(copy.pixel(p).m2[c], film.pixel(p).m2[c],
                        1e-6 * film.pixel(p).m2[c] + 1e-30);
        }
    }
    bool found = false;
    for (const auto& [k, v] : readBack.attributes) found |= k == "snell:sample_range" && v == "0:9";
    EXPECT_TRUE(found);
    // The R, G, B channels are the image any reader sees.
    const Image image = readImage(path);
    EXPECT_EQ(image.pixels, film.image().pixels);

    // A plain image is no film, and the error says what is missing.
    writeImage(dir + "/plain.exr", film.image());
    try {
        readFilm(dir + "/plain.exr");
        FAIL() << "expected a UserError";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("not a partial render"), std::string::npos)
            << e.what();
    }
    // A film must be EXR.
    EXPECT_THROW(writeFilm(dir + "/film.png", film, {}), UserError);
    EXPECT_FALSE(std::filesystem::exists(dir + "/film.png"));
    std::filesystem::remove_all(dir);
}

TEST(ErrorMetrics, ClosedFormValues) {
    Image reference(2, 1), image(2, 1);
    reference.set(0, 0, Color(1.0, 1.0, 1.0));
    reference.set(1, 0, Color(0.0, 0.0, 0.0));
    image.set(0, 0, Color(1.5, 1.0, 1.0));  // one channel off by 0.5
    image.set(1, 0, Color(0.0, 0.1, 0.0));  // one channel off by 0.1 on black
    const ImageErrors e = compareToReference(image, reference);
    EXPECT_NEAR(e.rmse, std::sqrt((0.25 + 0.01) / 6.0), 1e-7);
    EXPECT_NEAR(e.mae, 0.6 / 6.0, 1e-7);
    EXPECT_NEAR(e.relativeMse,
                (0.25 / (1.0 + kRelativeMseEpsilon) + 0.01 / kRelativeMseEpsilon) / 6.0, 1e-6);
    const ImageErrors same = compareToReference(reference, reference);
    EXPECT_EQ(same.rmse, 0.0);
    EXPECT_EQ(same.relativeMse, 0.0);
    EXPECT_THROW(compareToReference(Image(3, 1), reference), UserError);
}

}  // namespace
}  // namespace snell
