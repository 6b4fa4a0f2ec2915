// The Owen-scrambled Sobol sampler (sampling/sobol.h, sampling/rng.h): its nets, the
// uniformity and independence of its scrambled values, and what its stratification saves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "chi_square.h"
#include "snell/integrators/sample_dimensions.h"
#include "snell/sampling/rng.h"
#include "snell/sampling/sobol.h"

namespace snell {
namespace {

// Sobol's first two dimensions at small indices, from their definitions: dimension 0 is the
// radical inverse (0, 1/2, 1/4, 3/4, 1/8, ...), dimension 1 the Pascal matrix mod 2
// (0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8: Joe & Kuo's table, m = 1, 3, 5, 15).
TEST(Sobol, FirstPointsOfTheUnscrambledSequence) {
    const double d0[] = {0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
    const double d1[] = {0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (std::uint32_t i = 0; i < 8; ++i) {
        EXPECT_EQ(sobol::toUnit(sobol::dimension0(i)), d0[i]) << i;
        EXPECT_EQ(sobol::toUnit(sobol::dimension1(i)), d1[i]) << i;
    }
    // Every index bit set: digit j is sum_m C(m, j) = C(32, j + 1) mod 2 (the hockey stick
    // identity; Lucas: odd only for j + 1 = 32), so only the last digit, 2^-32.
    EXPECT_EQ(sobol::dimension1(0xffffffffu), 1u);
    EXPECT_EQ(sobol::dimension1(0x80000000u), 0xffffffffu);  // the direction number v_32
    EXPECT_EQ(sobol::dimension1(0x00010000u), 0x80008000u);  // v_17: row 16 of Pascal mod 2
}

// Whether points[i] for i < n (n = 2^k) form a (0,k,2)-net in base 2: every elementary
// interval [a 2^-j, (a+1) 2^-j) x [b 2^-(k-j), (b+1) 2^-(k-j)) holds exactly one point
// (Niederreiter 1992, def. 4.1). Exact: the values are multiples of 2^-32.
bool isNet(const std::vector<std::pair<double, double>>& points, int k) {
    const std::size_t n = std::size_t{1} << k;
    for (int j = 0; j <= k; ++j) {
        const double sx = std::ldexp(1.0, j), sy = std::ldexp(1.0, k - j);
        std::vector<int> count(n, 0);
        for (std::size_t i = 0; i < n; ++i) {
            const auto cx = static_cast<std::size_t>(points[i].first * sx);
            const auto cy = static_cast<std::size_t>(points[i].second * sy);
            if (++count[cy * static_cast<std::size_t>(sx) + cx] > 1) return false;
        }
    }
    return true;
}

std::vector<std::pair<double, double>> pairPoints(std::uint64_t seed, std::uint64_t pixel,
                                                  std::uint64_t dimension, std::uint64_t begin,
                                                  std::size_t n) {
    std::vector<std::pair<double, double>> points;
    for (std::uint64_t i = begin; i < begin + n; ++i) {
        SampleStream s(seed, pixel, i, SamplerType::Sobol);
        s.seek(dimension);
        const double x = s.next();
        points.emplace_back(x, s.next());
    }
    return points;
}

// The first 2^k samples of a pixel are a (0,k,2)-net in every dimension pair (Burley 2020,
// sec. 4: the nested-uniform shuffle maps the first 2^k indices onto an aligned block of 2^k
// Sobol indices, itself a net, and Owen scrambling keeps nets). So is every later aligned
// block of 2^k samples (what a --sample-range part of a power-of-two size holds).
TEST(Sobol, FirstPowerOfTwoSamplesOfEachPairAreANet) {
    for (std::uint64_t pixel : {0ull, 1ull, 777ull})
        for (std::uint64_t dimension :
             {dims::kPixel, dims::atBounce(0, dims::kRoulette),
              dims::atBounce(0, dims::kBsdfDirection), dims::atBounce(3, dims::kLightPosition),
              dims::atBounce(40, dims::kEnvironment)}) {
            const auto points = pairPoints(9, pixel, dimension, 0, 1024);
            for (int k = 0; k <= 10; ++k)
                EXPECT_TRUE(isNet(points, k))
                    << "pixel " << pixel << ", dimensions " << dimension << ", 2^" << k;
            EXPECT_TRUE(isNet(pairPoints(9, pixel, dimension, 256, 256), 8))
                << "samples 256..511, dimension " << dimension;
        }
    // Independent numbers are not: 16 white-noise points almost never form a net (the chance
    // that 16 points fill the 4x4 grid alone is 16!/16^16 ~ 1e-6).
    std::vector<std::pair<double, double>> white;
    for (std::uint64_t i = 0; i < 16; ++i) {
        SampleStream s(9, 0, i);
        const double x = s.next();
        white.emplace_back(x, s.next());
    }
    EXPECT_FALSE(isNet(white, 4));
}

// Pearson's chi-square p-value of counts against a uniform expectation.
double uniformPValue(const std::vector<int>& counts, double total) {
    const double expected = total / static_cast<double>(counts.size());
    double x2 = 0.0;
    for (int c : counts) x2 += (c - expected) * (c - expected) / expected;
    return stat::chiSquarePValue(x2, static_cast<int>(counts.size()) - 1);
}

// Owen scrambling makes every point uniform over the square (Owen 1995, prop. 2), and the
// pairs and pixels are scrambled independently: across pixels, one sample's values of a pair
// are uniform in 2D (16x16 cells), and two different pairs are independent (a 2D histogram of
// dimension 2j against dimension 2j+2). 40000 pixels, 156 expected per cell; Sidak-corrected
// level 1e-3 over the tests run here.
TEST(Sobol, ScrambledValuesAreUniformAndPairsIndependentAcrossPixels) {
    constexpr int kPixels = 40000, kCells = 16;
    const double level = stat::sidakSignificance(1e-3, 3 * 3);
    for (std::uint64_t sample : {0ull, 1ull, 37ull}) {
        std::vector<int> pair(kCells * kCells, 0), across(kCells * kCells, 0), line(256, 0);
        for (int p = 0; p < kPixels; ++p) {
            SampleStream s(4, static_cast<std::uint64_t>(p), sample, SamplerType::Sobol);
            s.seek(dims::atBounce(1, dims::kBsdfDirection));
            const double x = s.next(), y = s.next(), z = s.next();  // z: the next pair's first
            pair[static_cast<int>(y * kCells) * kCells + static_cast<int>(x * kCells)]++;
            across[static_cast<int>(z * kCells) * kCells + static_cast<int>(x * kCells)]++;
            line[static_cast<int>(x * 256)]++;
        }
        EXPECT_GT(uniformPValue(pair, kPixels), level) << "sample " << sample;
        EXPECT_GT(uniformPValue(across, kPixels), level) << "sample " << sample;
        EXPECT_GT(uniformPValue(line, kPixels), level) << "sample " << sample;
    }
}

// What stratification buys: the mean of 256 samples of a smooth integrand, f(x, y) = x e^x y
// (integral 1/2: int_0^1 x e^x dx = 1, int_0^1 y dy = 1/2), has a
// variance of order N^-3 under Owen scrambling (Owen 1997, "Scrambled net variance for
// integrals of smooth functions") against N^-1 for independent samples; at N = 256 the
// measured ratio is 6400. Over 500 pixels each, the test asks for at least 100.
TEST(Sobol, StratificationReducesTheErrorOfASmoothIntegral) {
    auto mse = [](SamplerType type) {
        double sum = 0.0;
        for (std::uint64_t p = 0; p < 500; ++p) {
            double mean = 0.0;
            for (std::uint64_t i = 0; i < 256; ++i) {
                SampleStream s(2, p, i, type);
                s.seek(dims::atBounce(2, dims::kBsdfDirection));
                const double x = s.next(), y = s.next();
                mean += x * std::exp(x) * y / 256.0;
            }
            sum += (mean - 0.5) * (mean - 0.5);
        }
        return sum / 500.0;
    };
    const double independent = mse(SamplerType::Independent), sobol = mse(SamplerType::Sobol);
    std::printf("MSE of a smooth 2D integral at 256 spp: independent %.3g, sobol %.3g (%.0fx)\n",
                independent, sobol, independent / sobol);
    EXPECT_GT(independent / sobol, 100.0);
}

// A stream seeks to any dimension and gives the same value as walking to it; the sub-stream
// of a dimension is independent of the sampler and stays within [0, 1).
TEST(Sobol, SeekingEqualsWalkingAndValuesStayBelowOne) {
    for (SamplerType type : {SamplerType::Independent, SamplerType::Sobol}) {
        SampleStream walk(1, 2, 3, type), jump(1, 2, 3, type);
        std::vector<double> walked;
        for (int d = 0; d < 50; ++d) walked.push_back(walk.next());
        for (int d = 49; d >= 0; --d) {
            jump.seek(static_cast<std::uint64_t>(d));
            EXPECT_EQ(jump.next(), walked[static_cast<std::size_t>(d)]) << toString(type) << d;
        }
        EXPECT_EQ(SampleStream(1, 2, 3, type).independentStream(6).next(),
                  SampleStream(1, 2, 3, SamplerType::Independent).independentStream(6).next());
    }
    // The largest 32-bit fraction maps below 1.
    EXPECT_LT(sobol::toUnit(0xffffffffu), 1.0);
}

}  // namespace
}  // namespace snell
