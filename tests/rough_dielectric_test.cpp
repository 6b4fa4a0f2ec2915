// Statistical and closed-form tests of the GGX microfacet functions and the rough
// dielectric BSDF (Walter et al. 2007). Expected values and where they come from are
// stated at each test. Everything is deterministic (SampleStream with fixed seeds).
#include "snell/materials/rough_dielectric.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <tuple>

#include "chi_square.h"
#include "snell/materials/fresnel.h"
#include "snell/materials/microfacet.h"
#include "snell/sampling/rng.h"
#include "snell/sampling/warps.h"

namespace snell {
namespace {

constexpr double kGlassIor = 1.5;

// gtest messages cannot find snell's operator<< for glm vectors by ADL.
std::string str(const Vec3& v) {
    std::ostringstream os;
    os << v;
    return os.str();
}

// wo at polar angle thetaDeg from the normal, slightly rotated in phi so that it is
// not aligned with the chi-square cells; below the surface when inside.
Vec3 directionAt(double thetaDeg, bool inside) {
    const double theta = radians(thetaDeg), phi = 0.3;
    const Vec3 w(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    return inside ? Vec3(w.x, w.y, -w.z) : w;
}

// n(wi side) / n(wo side) for a direction pair: the radiance factor's eta.
double etaFor(const RoughDielectric& bsdf, const Vec3& wo, const Vec3& wi) {
    const double nWo = wo.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
    const double nWi = wi.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
    return nWi / nWo;
}

// --- GGX microfacet functions -----------------------------------------------------

// Normalisation of D: int D(m) cos(theta_m) dm = 1 over the hemisphere (Walter 2007
// eq. 4), integrated numerically in theta (the integrand is isotropic).
TEST(RoughDielectric, GgxDistributionProjectedAreaIsOne) {
    for (double alpha : {0.05, 0.2, 0.6, 1.0}) {
        const double integral = stat::adaptiveSimpson(
            [&](double theta) {
                const Vec3 m(std::sin(theta), 0.0, std::cos(theta));
                return 2.0 * kPi * ggxD(m, alpha) * std::cos(theta) * std::sin(theta);
            },
            0.0, kPi / 2.0, 1e-11, 64);
        EXPECT_NEAR(integral, 1.0, 1e-8) << "alpha=" << alpha;
    }
}

// The projected-area identity that defines Smith G1 (Heitz 2014 eq. 2):
// int G1(w) max(0, w.m) D(m) dm = w.z for every w; equivalently D_w integrates to 1.
TEST(RoughDielectric, VisibleNormalPdfIntegratesToOne) {
    for (double alpha : {0.05, 0.3, 1.0}) {
        for (double thetaDeg : {0.0, 45.0, 80.0, 89.0}) {
            const Vec3 w = directionAt(thetaDeg, false);
            const double integral = stat::adaptiveSimpson(
                [&](double theta) {
                    return std::sin(theta) * stat::adaptiveSimpson(
                                                 [&](double phi) {
                                                     const Vec3 m(std::sin(theta) * std::cos(phi),
                                                                  std::sin(theta) * std::sin(phi),
                                                                  std::cos(theta));
                                                     return ggxVisibleNormalPdf(w, m, alpha);
                                                 },
                                                 0.0, 2.0 * kPi, 1e-9, 16);
                },
                0.0, kPi / 2.0, 1e-9, 32);
            EXPECT_NEAR(integral, 1.0, 1e-5) << "alpha=" << alpha << " theta=" << thetaDeg;
        }
    }
}

// Closed forms: Lambda(w) = (sqrt(1 + alpha^2 tan^2) - 1) / 2 (Heitz 2014 eq. 72), and
// the roughness mapping alpha = r^2 (microfacet.h).
TEST(RoughDielectric, SmithLambdaAndRoughnessMapping) {
    for (double alpha : {1e-6, 0.1, 0.5, 1.0}) {
        for (double thetaDeg : {0.0, 10.0, 60.0, 89.9}) {
            const Vec3 w = directionAt(thetaDeg, false);
            const double t = std::tan(radians(thetaDeg));
            const double expected = (std::sqrt(1.0 + alpha * alpha * t * t) - 1.0) / 2.0;
            EXPECT_NEAR(ggxLambda(w, alpha), expected, 1e-12 * (1.0 + expected) + 1e-16);
            EXPECT_DOUBLE_EQ(ggxLambda(w, alpha), ggxLambda(directionAt(thetaDeg, true), alpha));
        }
    }
    EXPECT_EQ(ggxG1(Vec3(1, 0, 0), 0.5), 0.0);  // grazing: fully masked
    EXPECT_DOUBLE_EQ(roughnessToAlpha(0.5), 0.25);
    EXPECT_DOUBLE_EQ(roughnessToAlpha(2.0), 1.0);
    EXPECT_TRUE(effectivelySmooth(roughnessToAlpha(0.03)));  // 9e-4 < kSmoothAlpha
    EXPECT_FALSE(effectivelySmooth(roughnessToAlpha(0.04)));
}

// D in Walter 2007's own form (eq. 33): alpha^2 / (pi cos^4 (alpha^2 + tan^2)^2).
TEST(RoughDielectric, GgxDistributionMatchesWalterForm) {
    for (double alpha : {1e-3, 0.05, 0.5, 1.0}) {
        for (double thetaDeg : {0.0, 0.01, 5.0, 40.0, 85.0}) {
            const Vec3 m = directionAt(thetaDeg, false);
            const double c = std::cos(radians(thetaDeg)), t = std::tan(radians(thetaDeg));
            const double expected =
                alpha * alpha / (kPi * std::pow(c, 4) * std::pow(alpha * alpha + t * t, 2));
            EXPECT_NEAR(ggxD(m, alpha), expected, 1e-12 * expected) << alpha << " " << thetaDeg;
        }
    }
    EXPECT_EQ(ggxD(directionAt(30.0, true), 0.5), 0.0);  // normals below: none
}

// evalRoughDielectric against Walter 2007 written out independently, with absolute
// indices and Walter's own notation (i = wi, o = wo, n_i, n_o their media):
//   reflection   (eq. 20): F(i.h) D(h) G / (4 |i.n| |o.n|),  h = normalize(i + o);
//   transmission (eq. 21): |i.h| |o.h| / (|i.n| |o.n|) n_o^2 (1 - F) D G / (n_i i.h + n_o o.h)^2,
//                          h = -normalize(n_i i + n_o o) (eq. 16), the radiance form;
// with G = 1 / (1 + Lambda(i) + Lambda(o)) (height-correlated, microfacet.h) and
// Lambda = (sqrt(1 + alpha^2 tan^2) - 1) / 2. This pins the G choice, the eta
// convention and the n_o^2 radiance factor.
TEST(RoughDielectric, EvalMatchesWalterFormulas) {
    auto lambda = [](const Vec3& w, double alpha) {
        const double t2 = (1.0 - w.z * w.z) / (w.z * w.z);
        return (std::sqrt(1.0 + alpha * alpha * t2) - 1.0) / 2.0;
    };
    auto walterD = [](const Vec3& h, double alpha) {
        const double c = std::abs(h.z), t2 = (1.0 - c * c) / (c * c);
        return alpha * alpha / (kPi * std::pow(c, 4) * std::pow(alpha * alpha + t2, 2));
    };
    int checked = 0;
    for (double alpha : {0.1, 0.5}) {
        const RoughDielectric bsdf{alpha, kGlassIor, 1.1};
        for (int k = 0; k < 4000; ++k) {
            SampleStream stream(17, 0, k);
            const Vec3 o = sampleUniformSphere({stream.next(), stream.next()});
            const Vec3 i = sampleUniformSphere({stream.next(), stream.next()});
            const double nO = o.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
            const double nI = i.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
            const double G = 1.0 / (1.0 + lambda(i, alpha) + lambda(o, alpha));
            double expected;
            if ((o.z > 0.0) == (i.z > 0.0)) {
                const Vec3 h = glm::normalize(i + o);
                const double nOther = o.z > 0.0 ? bsdf.etaInside : bsdf.etaOutside;
                expected = fresnelDielectric(std::abs(glm::dot(i, h)), nOther / nO) *
                           walterD(h, alpha) * G / (4.0 * std::abs(i.z) * std::abs(o.z));
            } else {
                const Vec3 h = -glm::normalize(nI * i + nO * o);
                const double ih = glm::dot(i, h), oh = glm::dot(o, h);
                // With absolute indices, eq. 16's h is the physical microfacet normal of
                // a valid refraction (Snell's law puts it on the macro normal's side);
                // if it points down, or o or i is behind it, the pair is back-facing.
                if (!(h.z > 0.0) || !(oh * o.z > 0.0) || !(ih * i.z > 0.0)) {
                    EXPECT_EQ(evalRoughDielectric(bsdf, o, i), 0.0);
                    continue;
                }
                // Walter writes the incident side first: Fresnel at i.h with eta = n_o / n_i.
                const double T = 1.0 - fresnelDielectric(std::abs(ih), nO / nI);
                expected = std::abs(ih) * std::abs(oh) / (std::abs(i.z) * std::abs(o.z)) * nO * nO *
                           T * walterD(h, alpha) * G / std::pow(nI * ih + nO * oh, 2);
            }
            const double f = evalRoughDielectric(bsdf, o, i);
            if (expected == 0.0 && f == 0.0) continue;
            ++checked;
            EXPECT_NEAR(f, expected, 1e-6 * expected + 1e-300)
                << bsdf << " wo=" << str(o) << " wi=" << str(i);
        }
    }
    EXPECT_GT(checked, 4000);
}

// --- Chi-square of the sampler against its pdf -------------------------------------

using ChiSquareCase = std::tuple<double, double, bool>;  // alpha, theta (deg), inside
constexpr int kRoughChiSquareTests = 3 * 4 * 2;

class RoughDielectricSampler : public ::testing::TestWithParam<ChiSquareCase> {};

// H0: sampleRoughDielectric draws wi with density pdfRoughDielectric (and loses
// exactly the missing mass). Pearson's chi-square, Sidak-corrected over the grid.
TEST_P(RoughDielectricSampler, ChiSquareMatchesPdf) {
    const auto [alpha, thetaDeg, inside] = GetParam();
    const RoughDielectric bsdf{alpha, kGlassIor};
    const Vec3 wo = directionAt(thetaDeg, inside);
    stat::ChiSquareOptions options;
    options.significance = stat::sidakSignificance(0.01, kRoughChiSquareTests);
    options.seed = 1000 + static_cast<std::uint64_t>(thetaDeg) + (inside ? 500 : 0);
    const auto result = stat::chiSquareTest(
        [&](SampleStream& stream) -> std::optional<Vec3> {
            const double uc = stream.next();
            const Vec2 u{stream.next(), stream.next()};  // braces: left to right
            const auto s = sampleRoughDielectric(bsdf, wo, uc, u);
            if (!s) return std::nullopt;
            return s->wi;
        },
        [&](const Vec3& wi) { return pdfRoughDielectric(bsdf, wo, wi); }, options);
    std::printf("[chi2] alpha=%.2f theta=%2.0f %s: p=%.4f X2=%.1f dof=%d lost=%.4f%%\n", alpha,
                thetaDeg, inside ? "inside " : "outside", result.pValue, result.statistic,
                result.dof, 100.0 * result.lostSamples / options.sampleCount);
    EXPECT_TRUE(result.passed) << bsdf << " wo=" << str(wo) << ": " << result;
}

INSTANTIATE_TEST_SUITE_P(RoughDielectric, RoughDielectricSampler,
                         ::testing::Combine(::testing::Values(0.05, 0.2, 0.6),
                                            ::testing::Values(0.0, 30.0, 60.0, 80.0),
                                            ::testing::Bool()));

// --- Sample consistency and the visible-normal weight bound -------------------------

// Each sample's f and pdf equal evalRoughDielectric / pdfRoughDielectric at its wi,
// and weight = f |cos| / pdf. Heitz 2018 (sec. 3): with visible-normal sampling and
// Fresnel selection the weight is G2 / G1(wo) <= 1 for reflection and, in radiance
// mode, (G2 / G1(wo)) / etaRelative^2 for transmission; in importance mode <= 1 for both.
TEST(RoughDielectric, SamplesMatchEvalAndWeightIsBounded) {
    int checked = 0;
    for (double alpha : {0.01, 0.05, 0.2, 0.6, 1.0}) {
        for (double thetaDeg : {0.0, 30.0, 60.0, 80.0, 89.0}) {
            for (bool inside : {false, true}) {
                const RoughDielectric bsdf{alpha, kGlassIor};
                const Vec3 wo = directionAt(thetaDeg, inside);
                for (int i = 0; i < 2000; ++i) {
                    SampleStream stream(7, static_cast<std::uint64_t>(thetaDeg), i);
                    const double uc = stream.next();
                    const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                    const auto s = sampleRoughDielectric(bsdf, wo, uc, u);
                    if (!s) continue;
                    ++checked;
                    ASSERT_NEAR(glm::length(s->wi), 1.0, 1e-12);
                    ASSERT_EQ(s->isTransmission, (s->wi.z > 0.0) != (wo.z > 0.0));
                    const double f = evalRoughDielectric(bsdf, wo, s->wi);
                    const double pdf = pdfRoughDielectric(bsdf, wo, s->wi);
                    ASSERT_NEAR(s->f, f, 1e-12 * f) << *s;
                    ASSERT_NEAR(s->pdf, pdf, 1e-12 * pdf) << *s;
                    ASSERT_NEAR(s->weight, s->f * std::abs(s->wi.z) / s->pdf, 1e-12 * s->weight);
                    const double etaSq = s->etaRelative * s->etaRelative;
                    ASSERT_LE(s->weight * etaSq, 1.0 + 1e-12)
                        << bsdf << " wo=" << str(wo) << " " << *s;
                    const auto imp =
                        sampleRoughDielectric(bsdf, wo, uc, u, TransportMode::Importance);
                    ASSERT_TRUE(imp.has_value());
                    ASSERT_LE(imp->weight, 1.0 + 1e-12) << *imp;
                }
            }
        }
    }
    EXPECT_GT(checked, 90000);
}

// --- White furnace --------------------------------------------------------------------

struct FurnaceEstimate {
    double albedo = 0.0, standardError = 0.0;      // int f |cos| dwi (importance form)
    double reflected = 0.0, reflectedError = 0.0;  // its reflected part
};

// Monte Carlo estimate of int f_importance(wo, wi) |wi.z| dwi, the fraction of energy
// the surface scatters (rough_dielectric.h), as the mean of the sample weights;
// lost samples count 0. Standard errors from the sample variance.
FurnaceEstimate furnace(const RoughDielectric& bsdf, const Vec3& wo, int n, std::uint64_t seed) {
    double sum = 0.0, sum2 = 0.0, rsum = 0.0, rsum2 = 0.0;
    for (int i = 0; i < n; ++i) {
        SampleStream stream(seed, 0, i);
        const double uc = stream.next();
        const Vec2 u{stream.next(), stream.next()};  // braces: left to right
        const auto s = sampleRoughDielectric(bsdf, wo, uc, u, TransportMode::Importance);
        const double w = s ? s->weight : 0.0;
        const double r = s && !s->isTransmission ? w : 0.0;
        sum += w;
        sum2 += w * w;
        rsum += r;
        rsum2 += r * r;
    }
    FurnaceEstimate e;
    e.albedo = sum / n;
    e.standardError = std::sqrt(std::max(0.0, sum2 / n - e.albedo * e.albedo) / (n - 1));
    e.reflected = rsum / n;
    e.reflectedError = std::sqrt(std::max(0.0, rsum2 / n - e.reflected * e.reflected) / (n - 1));
    return e;
}

// Energy conservation: the scattered fraction never exceeds 1 (+ 3 standard errors);
// 200000 samples with weights in [0, 1] give a standard error below 1.2e-3. Radiance
// mode from outside also stays <= 1 (the 1/eta^2 factor is then 1/2.25 < 1).
// The measured albedos (single-scattering loss grows with alpha, docs/numerics.md, "Energy
// loss at high roughness") are printed for docs/bsdfs.md.
TEST(RoughDielectric, FurnaceNeverCreatesEnergy) {
    constexpr int n = 200000;
    for (bool inside : {false, true}) {
        for (double alpha : {0.05, 0.2, 0.6, 1.0}) {
            std::printf("[furnace] %s alpha=%.2f:", inside ? "inside " : "outside", alpha);
            for (double thetaDeg : {0.0, 30.0, 60.0, 80.0}) {
                const RoughDielectric bsdf{alpha, kGlassIor};
                const Vec3 wo = directionAt(thetaDeg, inside);
                const FurnaceEstimate e = furnace(bsdf, wo, n, 42);
                std::printf(" %2.0f deg %.4f (+-%.1e)", thetaDeg, e.albedo, e.standardError);
                EXPECT_LT(e.standardError, 1.2e-3);
                EXPECT_LE(e.albedo, 1.0 + 3.0 * e.standardError) << bsdf << " wo=" << str(wo);
                // Sanity: not everything lost. From inside at alpha = 1 about half is
                // (microfacet reflections that leave downwards, see docs/bsdfs.md).
                EXPECT_GT(e.albedo, 0.3) << bsdf << " wo=" << str(wo);
            }
            std::printf("\n");
        }
    }
}

// Smooth limit: for alpha -> 0 the rough interface becomes the smooth one, whose
// reflected fraction is fresnelDielectric(cos theta_o, eta) and whose total is R + T = 1
// (Born & Wolf 1.5.2; the importance form has no 1/eta^2). Tolerance: 4 standard
// errors (100000 samples) plus the model's own deviation, which is O(alpha^2 tan^2):
// 1 - G2/G1 ~ Lambda(wi) ~ alpha^2 tan^2(theta) / 4, and the GGX tail
// P(tan theta_m > t) = alpha^2 / (alpha^2 + t^2) sends that fraction of microfacet
// reflections below the horizon when t ~ cot(theta). We allow alpha^2 (1 + tan^2):
// 3.3e-3 at alpha = 0.01, 80 degrees (measured there from inside: 2.1e-3).
TEST(RoughDielectric, SmallAlphaMatchesSmoothDielectric) {
    constexpr int n = 100000;
    for (double alpha : {1e-3, 3e-3, 1e-2}) {
        for (double thetaDeg : {0.0, 30.0, 60.0, 80.0}) {
            for (bool inside : {false, true}) {
                const RoughDielectric bsdf{alpha, kGlassIor};
                const Vec3 wo = directionAt(thetaDeg, inside);
                const double eta = inside ? 1.0 / kGlassIor : kGlassIor;
                const double expectedR = fresnelDielectric(std::abs(wo.z), eta);
                const FurnaceEstimate e = furnace(bsdf, wo, n, 43);
                const double tan2 = (1.0 - wo.z * wo.z) / (wo.z * wo.z);
                const double modelTolerance = alpha * alpha * (1.0 + tan2);
                EXPECT_NEAR(e.albedo, 1.0, 4.0 * e.standardError + modelTolerance)
                    << bsdf << " theta=" << thetaDeg << (inside ? " inside" : " outside");
                EXPECT_NEAR(e.reflected, expectedR, 4.0 * e.reflectedError + modelTolerance)
                    << bsdf << " theta=" << thetaDeg << (inside ? " inside" : " outside");
            }
        }
    }
}

// Convergence as alpha -> 0 (docs/numerics.md, "Smooth limit").
// (1) The reflected lobe collapses onto the
// mirror direction: for GGX the mean slope is (pi / 2) alpha, so the mean angle
// between wi and the mirror direction is close to pi alpha at normal incidence and
// stays proportional to alpha elsewhere; we check angle / alpha stays in [1, 6]
// from alpha 0.1 down to 1e-4. (2) The reflected energy E_m[F(wo.m) G2 / G1] tends to
// fresnelDielectric(cos theta_o) with an error of O(alpha^2) (the first-order term of
// F(wo.m) around the mean normal averages out; what is left is second order in the
// slope): we check error <= alpha^2 (1 + tan^2 theta_o) for alpha <= 0.03 and that it
// falls at least 50x from alpha 1e-3 to 1e-4 (alpha^2: 100x). Estimated with a
// stratified 256 x 256 grid of visible-normal samples, so the quadrature noise is far
// below the error measured.
TEST(RoughDielectric, ReflectionConvergesToMirrorAsAlphaVanishes) {
    for (double thetaDeg : {0.0, 30.0, 60.0}) {
        const Vec3 wo = directionAt(thetaDeg, false);
        const Vec3 mirror = reflect(wo, Vec3(0, 0, 1));
        const double expectedR = fresnelDielectric(wo.z, kGlassIor);
        const double tan2 = (1.0 - wo.z * wo.z) / (wo.z * wo.z);
        std::printf("[convergence] theta=%2.0f:", thetaDeg);
        double errorAt1em3 = 0.0;
        for (double alpha : {0.1, 0.03, 0.01, 3e-3, 1e-3, 1e-4}) {
            const RoughDielectric bsdf{alpha, kGlassIor};
            constexpr int grid = 256;
            double angleSum = 0.0, energy = 0.0;
            int count = 0;
            for (int i = 0; i < grid; ++i) {
                for (int j = 0; j < grid; ++j) {
                    const Vec2 u((i + 0.5) / grid, (j + 0.5) / grid);
                    // uc = 0 selects reflection whenever F > 0.
                    const auto s = sampleRoughDielectric(bsdf, wo, 0.0, u);
                    if (s && !s->isTransmission) {
                        angleSum += std::acos(std::clamp(glm::dot(s->wi, mirror), -1.0, 1.0));
                        ++count;
                    }
                    const Vec3 m = sampleGgxVisibleNormal(wo, alpha, u);
                    const Vec3 wi = reflect(wo, m);
                    if (wi.z > 0.0) {
                        energy += fresnelDielectric(glm::dot(wo, m), kGlassIor) *
                                  ggxG2(wo, wi, alpha) / ggxG1(wo, alpha);
                    }
                }
            }
            const double meanAngle = angleSum / count;
            const double energyError = std::abs(energy / (grid * grid) - expectedR);
            std::printf(" a=%.0e: angle/a=%.2f dR=%.1e", alpha, meanAngle / alpha, energyError);
            EXPECT_GT(count, grid * grid * 95 / 100);  // lost: the GGX tail below the horizon
            EXPECT_GE(meanAngle / alpha, 1.0);
            EXPECT_LE(meanAngle / alpha, 6.0);
            if (alpha <= 0.03) {
                EXPECT_LE(energyError, alpha * alpha * (1.0 + tan2));
            }
            if (alpha == 1e-3) errorAt1em3 = energyError;
            if (alpha == 1e-4 && errorAt1em3 > 1e-13) {
                EXPECT_LE(energyError, errorAt1em3 / 50.0);
            }
        }
        std::printf("\n");
    }
}

// --- Reciprocity --------------------------------------------------------------------

// Reflection is symmetric, f(wo, wi) = f(wi, wo). Refraction in radiance form is not:
// Walter 2007 eq. 21 with o = wo carries n_wo^2, and the rest of the expression
// (T, D, G2, |wo.m| |wi.m| / (|wo.z| |wi.z| (n_wo wo.m + n_wi wi.m)^2)) is symmetric
// (Fresnel gives the same T from either side of a refraction pair), so
//     f(wo, wi) / n_wo^2 = f(wi, wo) / n_wi^2          (Veach 1997, sec. 5.2),
// and the importance form is the adjoint: f_importance(wo, wi) = f_radiance(wi, wo).
TEST(RoughDielectric, ReciprocityOfRadianceAndImportanceForms) {
    int reflections = 0, transmissions = 0;
    for (double alpha : {0.1, 0.4, 1.0}) {
        const RoughDielectric bsdf{alpha, kGlassIor, 1.2};  // outside medium not vacuum
        for (int i = 0; i < 20000; ++i) {
            SampleStream stream(11, 0, i);
            const Vec3 wo = sampleUniformSphere({stream.next(), stream.next()});
            const Vec3 wi = sampleUniformSphere({stream.next(), stream.next()});
            const double f = evalRoughDielectric(bsdf, wo, wi);
            const double fSwapped = evalRoughDielectric(bsdf, wi, wo);
            if (f == 0.0 && fSwapped == 0.0) continue;
            const double nWo = wo.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
            const double nWi = wi.z > 0.0 ? bsdf.etaOutside : bsdf.etaInside;
            double relTol = 1e-10;
            if ((wo.z > 0.0) == (wi.z > 0.0)) {
                ++reflections;
            } else {
                ++transmissions;
                // Near the critical angle T has an infinite slope (docs/numerics.md, "Near the
                // critical angle"): a rounding of cos(theta) by 1e-16 moves T by
                // ~1e-16 / (eta^2 cos^2(theta_t)) relative, so the tolerance widens as that
                // goes to 0.
                const Vec3 m = glm::normalize(nWo * wo + nWi * wi);
                const double c = glm::dot(wo, m), eta = nWi / nWo;
                relTol += 1e-14 / std::max(c * c + (eta - 1.0) * (eta + 1.0), 1e-30);
            }
            ASSERT_NEAR(f / (nWo * nWo), fSwapped / (nWi * nWi), relTol * f / (nWo * nWo))
                << bsdf << " wo=" << str(wo) << " wi=" << str(wi);
            const double fImportance = evalRoughDielectric(bsdf, wo, wi, TransportMode::Importance);
            ASSERT_NEAR(fImportance, fSwapped, relTol * fSwapped);
            ASSERT_NEAR(fImportance, f * std::pow(etaFor(bsdf, wo, wi), 2), 1e-12 * fImportance);
        }
    }
    EXPECT_GT(reflections, 1000);
    EXPECT_GT(transmissions, 1000);
}

// --- Limits -------------------------------------------------------------------------

// No NaN or Inf for extreme but legal inputs: alpha 1e-6 (and 0, clamped), an almost
// index-matched interface eta = 1 + 1e-7 (and exactly 1), grazing 89.999 degrees,
// exactly grazing, from both sides. Samples, eval and pdf are finite and >= 0, and
// the weight bound holds.
TEST(RoughDielectric, NoNanOrInfAtLimits) {
    int samples = 0;
    for (double alpha : {0.0, 1e-6, 1e-3, 0.5, 1.0}) {
        for (double etaInside : {kGlassIor, 1.0 + 1e-7, 1.0, 1.0 / kGlassIor}) {
            for (double thetaDeg : {0.0, 45.0, 89.999, 90.0 - 1e-9, 90.0}) {
                for (bool inside : {false, true}) {
                    const RoughDielectric bsdf{alpha, etaInside};
                    const Vec3 wo = directionAt(thetaDeg, inside);
                    for (int i = 0; i < 500; ++i) {
                        SampleStream stream(13, static_cast<std::uint64_t>(thetaDeg), i);
                        const double uc = stream.next();
                        const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                        const auto s = sampleRoughDielectric(bsdf, wo, uc, u);
                        const Vec3 wAny = sampleUniformSphere({stream.next(), stream.next()});
                        const double f = evalRoughDielectric(bsdf, wo, wAny);
                        const double pdf = pdfRoughDielectric(bsdf, wo, wAny);
                        ASSERT_TRUE(std::isfinite(f) && f >= 0.0) << bsdf << " wo=" << str(wo);
                        ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0.0) << bsdf << " wo=" << str(wo);
                        if (!s) continue;
                        ++samples;
                        ASSERT_TRUE(isFinite(s->wi) && std::isfinite(s->f) &&
                                    std::isfinite(s->pdf) && std::isfinite(s->weight))
                            << bsdf << " wo=" << str(wo) << " " << *s;
                        ASSERT_GT(s->pdf, 0.0);
                        ASSERT_LE(s->weight * s->etaRelative * s->etaRelative, 1.0 + 1e-9)
                            << bsdf << " wo=" << str(wo) << " " << *s;
                    }
                }
            }
        }
    }
    EXPECT_GT(samples, 10000);
}

// A matched interface has no rough lobe to speak of: the refracted direction is -wo
// for every microfacet, the half vector vanishes, and the BSDF reports nothing
// instead of 0/0 (callers treat it as no interface, rough_dielectric.h).
TEST(RoughDielectric, IndexMatchedInterfaceIsGuarded) {
    const RoughDielectric bsdf{0.3, 1.0};
    const Vec3 wo = directionAt(30.0, false);
    EXPECT_EQ(evalRoughDielectric(bsdf, wo, -wo), 0.0);
    EXPECT_EQ(pdfRoughDielectric(bsdf, wo, -wo), 0.0);
    EXPECT_FALSE(sampleRoughDielectric(bsdf, wo, 0.5, {0.3, 0.7}).has_value());
    EXPECT_EQ(evalRoughDielectric(bsdf, Vec3(1, 0, 0), wo), 0.0);  // wo in the plane
}

}  // namespace
}  // namespace snell
