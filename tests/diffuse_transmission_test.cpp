// Tests of the diffuse transmission (milk glass) BSDF, of the cosine-hemisphere warp
// it is built on, and of the chi-square harness itself (tests/chi_square.h).
#include "snell/materials/diffuse_transmission.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "chi_square.h"
#include "snell/sampling/rng.h"
#include "snell/sampling/warps.h"

namespace snell {
namespace {

Vec3 directionAt(double thetaDeg, bool inside) {
    const double theta = radians(thetaDeg), phi = 0.3;
    const Vec3 w(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    return inside ? Vec3(w.x, w.y, -w.z) : w;
}

// --- The chi-square harness -----------------------------------------------------------

// The p-value function against closed forms of the chi-square survival function:
// dof 2: exp(-x/2); dof 1: erfc(sqrt(x/2)); dof 4: exp(-x/2) (1 + x/2)
// (Abramowitz & Stegun 26.4.4 and 26.4.5), on both sides of the series/fraction split.
TEST(ChiSquareHarness, PValueMatchesClosedForms) {
    for (double x : {0.01, 0.5, 1.0, 2.9, 3.1, 10.0, 50.0, 200.0}) {
        const double q2 = std::exp(-x / 2.0);
        const double q1 = std::erfc(std::sqrt(x / 2.0));
        const double q4 = std::exp(-x / 2.0) * (1.0 + x / 2.0);
        EXPECT_NEAR(stat::chiSquarePValue(x, 2), q2, 1e-13 * q2 + 1e-300) << x;
        EXPECT_NEAR(stat::chiSquarePValue(x, 1), q1, 1e-12 * q1 + 1e-300) << x;
        EXPECT_NEAR(stat::chiSquarePValue(x, 4), q4, 1e-12 * q4 + 1e-300) << x;
        EXPECT_NEAR(stat::regularizedGammaP(1.5, x) + stat::regularizedGammaQ(1.5, x), 1.0, 1e-14);
    }
    // A large-dof case: the median of chi-square(k) is about k (1 - 2/(9k))^3
    // (Wilson-Hilferty), so the p-value there is close to 1/2.
    EXPECT_NEAR(stat::chiSquarePValue(500.0 * std::pow(1.0 - 2.0 / 4500.0, 3), 500), 0.5, 2e-3);
    // Sidak: 24 tests at a family level of 0.01 give 1 - 0.99^(1/24) = 4.1868e-4.
    EXPECT_NEAR(stat::sidakSignificance(0.01, 24), 1.0 - std::pow(0.99, 1.0 / 24.0), 1e-15);
}

// The harness has power: cosine-distributed samples tested against a pdf that is
// slightly wrong, (2.2 / 2 pi) cos^1.2 (normalised, 20% too steep), are rejected.
TEST(ChiSquareHarness, RejectsASlightlyWrongPdf) {
    const auto result = stat::chiSquareTest(
        [](SampleStream& s) -> std::optional<Vec3> {
            return sampleCosineHemisphere({s.next(), s.next()});
        },
        [](const Vec3& w) { return w.z > 0.0 ? 2.2 / (2.0 * kPi) * std::pow(w.z, 1.2) : 0.0; });
    EXPECT_FALSE(result.passed) << result;
    EXPECT_LT(result.pValue, 1e-6) << result;
}

// ... and a sampler that loses samples the pdf does not account for is rejected too.
TEST(ChiSquareHarness, RejectsUnaccountedLostSamples) {
    const auto result = stat::chiSquareTest(
        [](SampleStream& s) -> std::optional<Vec3> {
            if (s.next() < 0.01) return std::nullopt;  // 1% lost, pdf not scaled
            return sampleCosineHemisphere({s.next(), s.next()});
        },
        [](const Vec3& w) { return cosineHemispherePdf(w.z); });
    EXPECT_FALSE(result.passed) << result;
}

// --- Cosine hemisphere warp -------------------------------------------------------------

constexpr int kDiffuseChiSquareTests = 1 + 6;  // the cosine warp + the grid below

// H0: sampleCosineHemisphere draws with density cos(theta) / pi (warps.h).
TEST(CosineHemisphere, ChiSquareMatchesPdf) {
    stat::ChiSquareOptions options;
    options.significance = stat::sidakSignificance(0.01, kDiffuseChiSquareTests);
    const auto result = stat::chiSquareTest(
        [](SampleStream& s) -> std::optional<Vec3> {
            return sampleCosineHemisphere({s.next(), s.next()});
        },
        [](const Vec3& w) { return cosineHemispherePdf(w.z); }, options);
    std::printf("[chi2] cosine hemisphere: p=%.4f X2=%.1f dof=%d\n", result.pValue,
                result.statistic, result.dof);
    EXPECT_TRUE(result.passed) << result;
    EXPECT_NEAR(result.pdfIntegral, 1.0, 1e-6);
}

// --- Diffuse transmission ----------------------------------------------------------------

// H0: sampleDiffuseTransmission draws wi with density pdfDiffuseTransmission, for pure
// transmission, a transmission + reflection mix and pure reflection, with wo outside
// and inside.
TEST(DiffuseTransmission, ChiSquareMatchesPdf) {
    const DiffuseTransmission cases[] = {{1.0, 0.0}, {0.6, 0.3}, {0.0, 0.8}};
    std::uint64_t seed = 100;
    for (const DiffuseTransmission& bsdf : cases) {
        for (bool inside : {false, true}) {
            const Vec3 wo = directionAt(40.0, inside);
            stat::ChiSquareOptions options;
            options.significance = stat::sidakSignificance(0.01, kDiffuseChiSquareTests);
            options.seed = ++seed;
            const auto result = stat::chiSquareTest(
                [&](SampleStream& s) -> std::optional<Vec3> {
                    const double uc = s.next();
                    const auto sample =
                        sampleDiffuseTransmission(bsdf, wo, uc, {s.next(), s.next()});
                    if (!sample) return std::nullopt;
                    return sample->wi;
                },
                [&](const Vec3& wi) { return pdfDiffuseTransmission(bsdf, wo, wi); }, options);
            std::printf("[chi2] %s %s: p=%.4f X2=%.1f dof=%d\n",
                        (std::ostringstream() << bsdf).str().c_str(), inside ? "inside" : "outside",
                        result.pValue, result.statistic, result.dof);
            EXPECT_TRUE(result.passed) << bsdf << (inside ? " inside: " : " outside: ") << result;
            EXPECT_NEAR(result.pdfIntegral, 1.0, 1e-6);
        }
    }
}

// f of each sample equals evalDiffuseTransmission, pdf equals pdfDiffuseTransmission,
// wi is on the side the sample says, and the weight is exactly reflectance +
// transmittance (the white furnace value of the model, diffuse_transmission.h); the
// transmitted fraction of samples is transmittance / (reflectance + transmittance)
// within 4 binomial standard errors.
TEST(DiffuseTransmission, SamplesMatchEvalAndFurnaceIsExact) {
    const DiffuseTransmission bsdf{0.55, 0.35};
    for (bool inside : {false, true}) {
        const Vec3 wo = directionAt(70.0, inside);
        constexpr int n = 100000;
        int transmitted = 0;
        double sum = 0.0;
        for (int i = 0; i < n; ++i) {
            SampleStream s(5, inside ? 1 : 0, i);
            const double uc = s.next();
            const auto sample = sampleDiffuseTransmission(bsdf, wo, uc, {s.next(), s.next()});
            ASSERT_TRUE(sample.has_value());
            ASSERT_EQ(sample->isTransmission, (sample->wi.z > 0.0) != (wo.z > 0.0));
            ASSERT_DOUBLE_EQ(sample->f, evalDiffuseTransmission(bsdf, wo, sample->wi));
            ASSERT_DOUBLE_EQ(sample->pdf, pdfDiffuseTransmission(bsdf, wo, sample->wi));
            ASSERT_NEAR(sample->weight, sample->f * std::abs(sample->wi.z) / sample->pdf, 1e-12);
            ASSERT_DOUBLE_EQ(sample->weight, 0.9);
            transmitted += sample->isTransmission;
            sum += sample->weight;
        }
        EXPECT_NEAR(sum / n, 0.9, 1e-12);
        const double p = 0.55 / 0.9;
        EXPECT_NEAR(static_cast<double>(transmitted) / n, p, 4.0 * std::sqrt(p * (1 - p) / n));
    }
}

// Lambert on both sides: f = transmittance / pi across, reflectance / pi on the same
// side; symmetric under wo <-> wi (diffuse_transmission.h: no 1/eta^2 factor).
TEST(DiffuseTransmission, ValuesAndReciprocity) {
    const DiffuseTransmission bsdf{0.7, 0.2};
    const Vec3 up = directionAt(20.0, false), down = directionAt(65.0, true);
    EXPECT_DOUBLE_EQ(evalDiffuseTransmission(bsdf, up, down), 0.7 / kPi);
    EXPECT_DOUBLE_EQ(evalDiffuseTransmission(bsdf, down, up), 0.7 / kPi);
    EXPECT_DOUBLE_EQ(evalDiffuseTransmission(bsdf, up, directionAt(80.0, false)), 0.2 / kPi);
    EXPECT_DOUBLE_EQ(evalDiffuseTransmission(bsdf, up, Vec3(1, 0, 0)), 0.0);
    EXPECT_DOUBLE_EQ(pdfDiffuseTransmission(bsdf, up, down), (0.7 / 0.9) * std::abs(down.z) / kPi);
    EXPECT_FALSE(sampleDiffuseTransmission(bsdf, Vec3(1, 0, 0), 0.5, {0.5, 0.5}).has_value());
    EXPECT_FALSE(sampleDiffuseTransmission({0.0, 0.0}, up, 0.5, {0.5, 0.5}).has_value());
}

// Contradictory parameters are reported, valid ones are not.
TEST(DiffuseTransmission, ValidationReportsBadParameters) {
    EXPECT_TRUE(validateDiffuseTransmission({0.6, 0.4}).empty());
    EXPECT_EQ(validateDiffuseTransmission({0.8, 0.4}).size(), 1u);  // sum > 1
    EXPECT_EQ(validateDiffuseTransmission({-0.1, 1.5}).size(), 2u);
    EXPECT_EQ(validateDiffuseTransmission({std::nan(""), 0.0}).size(), 1u);
}

}  // namespace
}  // namespace snell
