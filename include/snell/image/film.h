#pragma once
// The progressive film: per pixel and channel a running mean and the sum of squared
// deviations (Welford 1962), in double, and the sample count (docs/numerics.md, "Welford
// accumulation"):
//     n += 1; delta = x - mean; mean += delta / n; M2 += delta (x - mean)
// The standard error of a pixel's mean is sqrt(M2 / ((n - 1) n)).
//
// Films of disjoint sample sets merge by the pairwise update of Chan, Golub and LeVeque
// (1979): n = nA + nB, mean = mean_A + delta nB / n, M2 = M2A + M2B + delta^2 nA nB / n.
// The merged mean equals the single-run mean to a few double ulps, far below one
// float32 ulp, so the float image of a merge is within one float32 ulp of the image
// rendered at once (tests/merge_test.cpp).
//
// File form (writeFilm / readFilm): an EXR whose R, G, B channels are the mean as
// float32 (any EXR viewer shows the image) plus extra float32 channels
// `film.mean_lo.{R,G,B}` (mean - float(mean): the double mean as a float pair, ~48
// significant bits), `film.M2.{R,G,B}` and `film.n`; string metadata is stored beside
// them in the EXR header. This keeps a partial render one self-contained file.
#include <cstdint>
#include <string>
#include <vector>

#include "snell/image/image.h"

namespace snell {

struct PixelStats {
    Vec3 mean{0.0};  // running mean per channel
    Vec3 m2{0.0};    // sum of squared deviations from the mean per channel
    std::uint32_t n = 0;

    void add(const Color& x) {
        ++n;
        const Vec3 delta = x - mean;
        mean += delta / static_cast<double>(n);
        m2 += delta * (x - mean);
    }
    // Chan et al. pairwise combination.
    void merge(const PixelStats& other);
    // Variance of the per-sample values (M2 / (n - 1)); 0 below two samples.
    Vec3 sampleVariance() const { return n > 1 ? m2 / static_cast<double>(n - 1) : Vec3(0.0); }
    // Squared standard error of the mean, M2 / ((n - 1) n); 0 below two samples.
    Vec3 varianceOfMean() const {
        return n > 1 ? sampleVariance() / static_cast<double>(n) : Vec3(0.0);
    }
};

// The error of a film's image estimated from its own variance.
struct FilmError {
    // sqrt(mean over pixels and channels of the squared standard error): the expected
    // RMSE of the image against the converged image. NaN while some pixel has < 2 samples.
    double rmse = 0.0;
    // rmse / imageMean: the error relative to the image's mean value (the stopping rule
    // of --target-error). NaN if the image mean is 0 or rmse is NaN.
    double relativeRmse = 0.0;
    double imageMean = 0.0;  // mean over pixels and channels of the pixel means
    // Median over pixels of the per-pixel relative standard error (a robust companion:
    // heavy tails make the mean of variances unreliable, docs/numerics.md,
    // "Convergence and its failures").
    double medianPixelRelativeError = 0.0;
};

class Film {
  public:
    Film() = default;
    Film(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    std::size_t pixelCount() const { return pixels_.size(); }

    void add(std::size_t pixel, const Color& sample) { pixels_[pixel].add(sample); }
    PixelStats& pixel(std::size_t index) { return pixels_[index]; }
    const PixelStats& pixel(std::size_t index) const { return pixels_[index]; }

    // Adds another film's samples (same size; checked).
    void merge(const Film& other);

    std::uint64_t totalSamples() const;
    std::uint32_t minSamples() const;
    // The pixel means rounded to float32.
    Image image() const;
    FilmError estimateError() const;

  private:
    int width_ = 0;
    int height_ = 0;
    std::vector<PixelStats> pixels_;
};

// Writes the film (image and statistics channels) as EXR; UserError on failure, and no
// file is left behind (temporary name + rename).
void writeFilm(const std::string& path, const Film& film, const ImageMetadata& metadata);
// Reads a film written by writeFilm; a UserError names a file without the statistics
// channels ("not a partial render").
Film readFilm(const std::string& path, ImageMetadata* metadata = nullptr);

}  // namespace snell
