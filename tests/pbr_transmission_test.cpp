// Transmitting pbr (KHR_materials_transmission; materials/bsdf.h, PbrTransmissionBsdf): the
// mixture (1 - w) pbr(metallic') + w glass, w = (1 - metallic) transmission, metallic' =
// metallic / (1 - w), with a smooth, rough solid or rough thin-walled glass lobe
// (materials/rough_thin_dielectric.h). Tested against its own pdf (chi-square), against the
// glass and metal BSDFs it must reduce to (furnace), and in every renderer against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "chi_square.h"
#include "snell/core/error.h"
#include "snell/materials/bsdf.h"
#include "snell/materials/microfacet.h"
#include "snell/raster/rasterizer.h"
#include "snell/sampling/rng.h"
#include "test_support.h"

namespace snell {
namespace {

ShadingPoint flatPoint() {
    ShadingPoint point;
    point.ng = point.ns = Vec3(0.0, 0.0, 1.0);
    return point;
}

// The point seen from wo (front decides the solid glass's side).
ShadingPoint pointSeenFrom(const Vec3& wo) {
    ShadingPoint point = flatPoint();
    point.front = wo.z >= 0.0;
    return point;
}

// A direction at polar angle theta from +z (or from -z: `below`), azimuth 40 degrees.
Vec3 directionAt(double thetaDeg, bool below = false) {
    const double t = radians(thetaDeg), p = radians(40.0);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p),
            below ? -std::cos(t) : std::cos(t)};
}

Material pbrMaterial(double metallic, double roughness, double transmission, bool thin,
                     const Color& base = Color(0.8, 0.6, 0.4)) {
    PbrMaterial p;
    p.baseColor = base;
    p.metallic = metallic;
    p.roughness = roughness;
    p.transmission = transmission;
    p.thinWalled = thin;
    return makeMaterial(p);
}

Bsdf bsdfOf(const Material& m, const ShadingPoint& point, BsdfScope scope = BsdfScope::Full) {
    return evalMaterial(m, point, {ReflectionModel::Physical, 1.0, scope});
}

// --- The mixture's parameters -------------------------------------------------------------

// No transmission (or a metal, whose w is 0): the plain pbr BSDF, so every renderer draws
// it bitwise as before transmission existed.
TEST(PbrTransmission, NoTransmittedShareIsThePlainPbrBsdf) {
    const ShadingPoint point = flatPoint();
    for (const auto& [metallic, transmission] : {std::pair{0.3, 0.0}, std::pair{1.0, 0.7}}) {
        const Bsdf b = bsdfOf(pbrMaterial(metallic, 0.4, transmission, false), point);
        ASSERT_TRUE(std::holds_alternative<PbrBsdf>(b)) << metallic << " " << transmission;
        EXPECT_EQ(std::get<PbrBsdf>(b).lobes.metallic, metallic);
    }
}

// w = (1 - m) t; the pbr part keeps (1 - w)(1 - m') = (1 - m)(1 - t) dielectric and
// (1 - w) m' = m metal (the glTF specification's mix(dielectric, metal, metallic) with the
// dielectric's fresnel_mix(specular, mix(diffuse, btdf, t))); eval is the sum of the parts.
TEST(PbrTransmission, MixtureWeightsFollowTheSpecification) {
    const double m = 0.3, t = 0.6, w = (1.0 - m) * t;
    const ShadingPoint point = flatPoint();
    const Bsdf b = bsdfOf(pbrMaterial(m, 0.5, t, false), point);
    ASSERT_TRUE(std::holds_alternative<PbrTransmissionBsdf>(b));
    const auto& mix = std::get<PbrTransmissionBsdf>(b);
    EXPECT_DOUBLE_EQ(mix.transmission, w);
    const double mPrime = mix.reflection.lobes.metallic;
    EXPECT_NEAR((1.0 - w) * (1.0 - mPrime), (1.0 - m) * (1.0 - t), 1e-15);
    EXPECT_NEAR((1.0 - w) * mPrime, m, 1e-15);
    EXPECT_EQ(mix.glass.tint, Color(0.8, 0.6, 0.4));  // the base colour tints what passes
    EXPECT_EQ(mix.alpha, roughnessToAlpha(0.5));
    // eval = (1 - w) pbr(m') + w rough glass, in reflection and in transmission.
    const PbrBsdf pbr = mix.reflection;
    const RoughDielectricBsdf glass{{mix.alpha, 1.5, 1.0}, mix.glass.tint};
    const Vec3 wo = directionAt(35.0);
    for (const Vec3& wi : {directionAt(20.0), directionAt(60.0), directionAt(25.0, true)}) {
        const Color expected =
            (1.0 - w) * evalBsdf(pbr, point, wo, wi) + w * evalBsdf(glass, point, wo, wi);
        const Color f = evalBsdf(b, point, wo, wi);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], expected[c], 1e-14 * (1.0 + expected[c]));
        const double pdf = (1.0 - w) * pdfBsdf(pbr, point, wo, wi) + w * pdfBsdf(glass, point, wo, wi);
        EXPECT_NEAR(pdfBsdf(b, point, wo, wi), pdf, 1e-14 * (1.0 + pdf));
    }
    // The ambient term is the pbr part's: 1 - w of it.
    EXPECT_NEAR(ambientReflectance(b).r,
                (1.0 - w) * ambientReflectance(bsdfOf(pbrMaterial(m, 0.5, 0.0, false), point)).r,
                1e-15);
}

// The glass lobe is smooth where the roughness is (and in the scopes without rough lobes):
// then only the pbr part has non-delta lobes, and with w = 1 none is left.
TEST(PbrTransmission, GlassLobeFollowsRoughnessAndScope) {
    const ShadingPoint point = flatPoint();
    const Bsdf smooth = bsdfOf(pbrMaterial(0.0, 0.0, 1.0, true), point);
    EXPECT_FALSE(std::get<PbrTransmissionBsdf>(smooth).rough());
    EXPECT_FALSE(hasNonDeltaLobes(smooth));
    EXPECT_TRUE(hasNonDeltaLobes(bsdfOf(pbrMaterial(0.0, 0.0, 0.5, true), point)));
    const Material rough = pbrMaterial(0.0, 0.5, 1.0, false);
    EXPECT_TRUE(std::get<PbrTransmissionBsdf>(bsdfOf(rough, point)).rough());
    EXPECT_TRUE(transmitsDiffusely(bsdfOf(rough, point)));
    for (BsdfScope scope : {BsdfScope::Specular, BsdfScope::Local}) {
        const Bsdf b = bsdfOf(rough, point, scope);
        EXPECT_FALSE(std::get<PbrTransmissionBsdf>(b).rough());
        EXPECT_EQ(smoothGlassLobe(b).weight, 1.0);
    }
    // A rough sheet or solid of the outside's index (1 here) is no interface: light passes it
    // unbent and unblurred, so its glass lobe is the smooth one.
    for (bool thin : {true, false}) {
        Material matched = pbrMaterial(0.0, 0.5, 1.0, thin);
        matched.as<PbrMaterial>()->ior = 1.0;
        EXPECT_FALSE(std::get<PbrTransmissionBsdf>(bsdfOf(matched, point)).rough()) << thin;
        Material sheet = pbrMaterial(0.0, 0.5, 1.0, thin);
        EXPECT_TRUE(std::get<PbrTransmissionBsdf>(bsdfOf(sheet, point)).rough()) << thin;
    }
}

// --- Chi-square of the mixture's sampler against pdfBsdf ---------------------------------

// metallic, transmission, roughness, thin, theta of wo (deg), wo below the surface.
using MixCase = std::tuple<double, double, double, bool, double, bool>;
constexpr int kMixChiSquareTests = 12;

class PbrTransmissionSampler : public ::testing::TestWithParam<MixCase> {};

// H0: sampleBsdf draws wi with density pdfBsdf (lost samples: exactly the missing mass), for
// mixtures whose every lobe is rough (a delta lobe has no density to test).
TEST_P(PbrTransmissionSampler, ChiSquareMatchesPdf) {
    const auto [metallic, transmission, roughness, thin, thetaDeg, below] = GetParam();
    const Vec3 wo = directionAt(thetaDeg, below);
    const ShadingPoint point = pointSeenFrom(wo);
    const Bsdf b = bsdfOf(pbrMaterial(metallic, roughness, transmission, thin), point);
    ASSERT_TRUE(std::holds_alternative<PbrTransmissionBsdf>(b));
    stat::ChiSquareOptions options;
    options.significance = stat::sidakSignificance(0.01, kMixChiSquareTests);
    options.sampleCount = 100000;
    options.seed = 300 + static_cast<std::uint64_t>(thetaDeg + 100 * roughness + 1000 * metallic +
                                                    (thin ? 5000 : 0) + (below ? 9000 : 0));
    const auto result = stat::chiSquareTest(
        [&](SampleStream& stream) -> std::optional<Vec3> {
            const BsdfScatter s = sampleBsdf(b, point, wo, stream);
            if (s.status != ScatterStatus::Scattered || s.delta) return std::nullopt;
            return s.wi;
        },
        [&](const Vec3& wi) { return pdfBsdf(b, point, wo, wi); }, options);
    std::printf("[chi2] m=%.1f t=%.1f r=%.1f %s theta=%2.0f %s: p=%.4f X2=%.1f dof=%d\n",
                metallic, transmission, roughness, thin ? "thin " : "solid", thetaDeg,
                below ? "below" : "above", result.pValue, result.statistic, result.dof);
    EXPECT_TRUE(result.passed) << result;
}

INSTANTIATE_TEST_SUITE_P(
    PbrTransmission, PbrTransmissionSampler,
    ::testing::Values(MixCase{0.0, 1.0, 0.5, false, 30.0, false},
                      MixCase{0.0, 1.0, 0.5, false, 60.0, true},
                      MixCase{0.0, 1.0, 0.3, true, 30.0, false},
                      MixCase{0.0, 1.0, 0.7, true, 70.0, true},
                      MixCase{0.3, 0.6, 0.5, false, 0.0, false},
                      MixCase{0.3, 0.6, 0.5, false, 45.0, true},
                      MixCase{0.3, 0.6, 0.5, true, 45.0, false},
                      MixCase{0.3, 0.6, 0.8, true, 80.0, true},
                      MixCase{0.0, 0.5, 0.3, false, 60.0, false},
                      MixCase{0.0, 0.5, 0.3, true, 20.0, false},
                      MixCase{0.6, 1.0, 0.4, false, 50.0, false},
                      MixCase{0.6, 1.0, 0.4, true, 50.0, true}));

// --- Sample weights, pdfs, energy -------------------------------------------------------

// Every non-delta sample's weight is evalBsdf / pdf and its pdf is pdfBsdf (MIS relies on
// both); a delta sample (smooth lobes) has no pdf.
TEST(PbrTransmission, SampleWeightsAreEvalOverPdf) {
    for (const double roughness : {0.0, 0.4}) {
        for (const bool thin : {false, true}) {
            const Material m = pbrMaterial(0.2, roughness, 0.7, thin);
            int scattered = 0, delta = 0;
            for (std::uint64_t k = 0; k < 3000; ++k) {
                SampleStream stream(21, thin, k);
                const Vec3 wo = glm::normalize(Vec3(std::sin(0.3 * k), 0.4, std::cos(0.7 * k)));
                const ShadingPoint p = pointSeenFrom(wo);
                const Bsdf b = bsdfOf(m, p);
                const BsdfScatter s = sampleBsdf(b, p, wo, stream);
                if (s.status != ScatterStatus::Scattered) continue;
                ++scattered;
                if (s.delta) {
                    ++delta;
                    EXPECT_EQ(s.pdf, 0.0);
                    continue;
                }
                const Color f = evalBsdf(b, p, wo, s.wi);
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(s.weight[c] * s.pdf, f[c], 1e-9 * (1.0 + f[c]));
                EXPECT_NEAR(pdfBsdf(b, p, wo, s.wi), s.pdf, 1e-9 * (1.0 + s.pdf));
            }
            EXPECT_GT(scattered, 2000) << roughness << thin;
            // Smooth: every lobe is a delta but the pbr part's diffuse one.
            if (roughness > 0.0) {
                EXPECT_EQ(delta, 0);
            } else {
                EXPECT_GT(delta, 500);
            }
        }
    }
}

// Mean sample weight over n samples: the directional albedo (reflected + transmitted).
Color albedoEstimate(const Bsdf& b, const Vec3& wo, int n, std::uint64_t seed) {
    const ShadingPoint point = pointSeenFrom(wo);
    Color sum(0.0);
    for (int i = 0; i < n; ++i) {
        SampleStream stream(seed, 0, static_cast<std::uint64_t>(i));
        const BsdfScatter s = sampleBsdf(b, point, wo, stream);
        if (s.status == ScatterStatus::Scattered) sum += s.weight;
    }
    return sum / static_cast<double>(n);
}

// Transmission 1, metallic 0 is the glass BSDF: with w = 1 the sampler draws the glass
// lobe with the same numbers, so sample by sample the albedo estimates agree with those of
// rough_glass (RoughDielectricBsdf) and smooth glass (SmoothDielectricBsdf) tinted by the
// base colour, from outside and from inside; from outside the albedo is at most 1 (from
// inside, radiance crossing into the rarer medium gains eta^2).
TEST(PbrTransmission, FullTransmissionIsTheGlassBsdf) {
    const Color base(0.9, 0.7, 0.5);
    for (const bool below : {false, true}) {
        for (const double theta : {10.0, 50.0, 75.0}) {
            const Vec3 wo = directionAt(theta, below);
            const ShadingPoint point = pointSeenFrom(wo);
            const Bsdf rough = bsdfOf(pbrMaterial(0.0, 0.5, 1.0, false, base), point);
            const RoughDielectricBsdf glass{{roughnessToAlpha(0.5), 1.5, 1.0}, base};
            const Color a = albedoEstimate(rough, wo, 20000, 5), g = albedoEstimate(glass, wo, 20000, 5);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], g[c], 1e-9) << theta << below;
            if (!below) {
                EXPECT_LE(maxComponent(a), 1.0);  // inside, radiance gains eta^2
            }
            const Bsdf smooth = bsdfOf(pbrMaterial(0.0, 0.0, 1.0, false, base), point);
            const SmoothDielectricBsdf smoothGlass{1.5, 1.0, base};
            const Color s = albedoEstimate(smooth, wo, 4000, 6),
                        sg = albedoEstimate(smoothGlass, wo, 4000, 6);
            for (int c = 0; c < 3; ++c) EXPECT_EQ(s[c], sg[c]) << theta << below;
        }
    }
}

// The rough thin sheet conserves what its lobe gathers: its reflected plus transmitted
// albedo (tint 1) is the albedo of the GGX lobe with F = 1, which is that of a pbr metal of
// base colour 1 (Schlick's F = 1 for f0 = 1), for any index (R only splits the lobe between
// the two sides). Midpoint quadrature over both hemispheres in (cos theta, phi); the
// split is checked too: at normal incidence the reflected part is at most R' = 2R/(1+R) of
// the metal's... and at least (R' of the most grazing microfacet) 0 of it, here within 5 %
// of R'(0) for alpha = 0.04 (the microfacets stay near the normal).
TEST(PbrTransmission, RoughThinSheetConservesTheLobesEnergy) {
    const ShadingPoint point = flatPoint();
    const int n = 600;
    for (const double roughness : {0.2, 0.6}) {
        const double alpha = roughnessToAlpha(roughness);
        const Vec3 wo = directionAt(40.0);
        const Bsdf sheet = bsdfOf(pbrMaterial(0.0, roughness, 1.0, true, Color(1.0)), point);
        PbrBsdf metal;
        metal.lobes = {Color(1.0), 1.0, alpha, 0.04};
        Color reflected(0.0), transmitted(0.0), metalAlbedo(0.0);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double u = (i + 0.5) / n, phi = 2.0 * kPi * (j + 0.5) / n;
                const double s = std::sqrt(1.0 - u * u);
                const Vec3 up(s * std::cos(phi), s * std::sin(phi), u);
                reflected += evalBsdf(sheet, point, wo, up);
                transmitted += evalBsdf(sheet, point, wo, Vec3(up.x, up.y, -up.z));
                metalAlbedo += evalBsdf(metal, point, wo, up);
            }
        const double cell = 2.0 * kPi / (static_cast<double>(n) * n);
        const double total = (reflected.r + transmitted.r) * cell, expected = metalAlbedo.r * cell;
        EXPECT_NEAR(total, expected, 1e-12 + 1e-9 * expected) << roughness;
        EXPECT_LE(total, 1.0) << roughness;
        EXPECT_GT(transmitted.r, 5.0 * reflected.r) << roughness;  // R' ~ 0.08 at ior 1.5
    }
}

// --- Every renderer ----------------------------------------------------------------------

// A 2 x 2 m pane at z = 0 in front of an 8 x 6 m emitter at z = -1 (radiance 1, reflecting
// nothing), seen from (0, 0, 4), no lights, a black background.
std::string paneScene(const std::string& pane) {
    return R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov": 45,
                          "width": 64, "height": 48},
      "materials": {"wall": {"ka": 0, "kd": 0, "emission": 1},
                    "pane": )" +
           pane + R"(},
      "lights": [],
      "objects": [
        {"type": "quad", "size": [8, 6], "material": "wall",
         "transform": {"rotate": [90, 0, 0], "translate": [0, 0, -1]}},
        {"type": "quad", "size": [2, 2], "material": "pane",
         "transform": {"rotate": [90, 0, 0]}}]})";
}

// A smooth thin-walled pane of transmission t, metallic m, base colour c, index 1.5, seen
// head-on against the emitter: only the glass lobe lets light through, w = (1 - m) t of it,
// and of that the sheet passes 1 - R' (R' = 2R/(1 + R), R = 0.04 at normal incidence), so
// the pixel is (1 - m) t (1 - R') c: 0.6 x 0.923077 c for m = 0.25, t = 0.8. Everything it
// reflects (glass lobe, pbr mirror, diffuse) sees the black surroundings. Whitted is exact;
// Monte Carlo's mean (4000 paths) is within 4 standard errors; the rasterizer draws no
// transmission (the plan says so), only the unlit pbr part: black.
TEST(PbrTransmission, ThinPaneTransmitsTheGlassLobesShare) {
    const Scene scene = parseScene(
        paneScene(R"({"type": "pbr", "base_color": [0.9, 0.6, 0.3], "metallic": 0.25,
                      "roughness": 0, "transmission": 0.8, "thin_walled": true, "ka": 0})"),
        "pane.json");
    const double R = 0.04, sheetR = 2.0 * R / (1.0 + R), w = 0.75 * 0.8;
    const Color expected = w * (1.0 - sheetR) * Color(0.9, 0.6, 0.3);
    const Image whitted = test::renderWhittedScene(scene, 1);
    // The centre pixels see the pane within 1 degree of its normal: R changes by < 1e-6.
    for (int y = 22; y < 26; ++y)
        for (int x = 30; x < 34; ++x)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(whitted.at(x, y)[c], expected[c], 2e-6);
    // The old approximation (glass tinted by c x t, the rest not drawn) would show
    // t (1 - R') c: off by the factor 1 - m.
    EXPECT_GT(std::abs(whitted.at(32, 24).r - 0.8 * (1.0 - sheetR) * 0.9), 0.1);

    const Accel accel(scene);
    const PathTracer tracer(scene, accel);
    const ProjectiveCamera camera(scene.camera);
    const int n = 4000;
    Color sum(0.0);
    for (int i = 0; i < n; ++i) {
        SampleStream stream(11, 0, static_cast<std::uint64_t>(i));
        PathContext context;
        sum += tracer.radiance(camera.position, camera.ray(32.0, 24.0).direction, stream, context);
    }
    // A path passes (weight c) with probability w (1 - R') or ends in the dark: the mean's
    // standard error is c sqrt(p (1 - p) / n), p = w (1 - R').
    const double p = w * (1.0 - sheetR);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sum[c] / n, expected[c],
                    4.0 * Color(0.9, 0.6, 0.3)[c] * std::sqrt(p * (1.0 - p) / n));

    RasterOptions options;
    const Image raster = renderRaster(scene, options).image;
    EXPECT_EQ(raster.at(32, 24), Color(0.0));
}

// A pane lit head-on by a distant light (E = pi), seen head-on, roughness 1: the pbr part
// reflects (1 - w) [(1 - 0.04) c + 0.04 / 4] (tests/pbr_test.cpp's closed form for w = 0),
// and the glass lobe, drawn smooth by Whitted, reflects only the black surroundings. The
// rasterizer draws the same local part; both within 1e-6.
TEST(PbrTransmission, PbrPartIsDrawnByWhittedAndTheRasterizer) {
    const std::string scene = R"({"reflection_model": "physical",
        "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "width": 16, "height": 16,
                   "fov": 10},
        "lights": [{"type": "distant", "direction": [0, 0, -1], "irradiance": 3.141592653589793}],
        "materials": {"m": {"type": "pbr", "base_color": [0.2, 0.6, 1], "metallic": 0,
                            "roughness": 1, "transmission": 0.3}},
        "objects": [{"type": "mesh", "material": "m",
            "positions": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
            "indices": [0, 1, 2, 0, 2, 3]}]})";
    const Scene parsed = parseScene(scene, "square.json");
    const Color expected = 0.7 * ((1.0 - 0.04) * Color(0.2, 0.6, 1.0) + Color(0.04 / 4.0));
    const Image traced = test::renderWhittedScene(parsed, 1);
    RasterOptions options;
    const Image raster = renderRaster(parsed, options).image;
    for (const Image* image : {&traced, &raster})
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(image->at(8, 8)[c], expected[c], 1e-6) << c;
}

// A solid slab (a box 0.4 m thick) of smooth transmitting pbr, metallic 0, transmission t,
// base colour c, index 1.5, head-on in front of the emitter: each face passes
// T = t (1 - R) c (the glass lobe) and reflects r = t R + (1 - t) F0 = 0.04 (glass and the
// smooth pbr mirror both reflect 0.04 at normal incidence for index 1.5), so with the
// inter-reflections inside the radiance is T^2 / (1 - r^2). Whitted drops branches below a
// throughput of 1e-4: within 1e-5 here.
TEST(PbrTransmission, SolidSlabFollowsTheSeriesOfItsFaces) {
    Scene scene = parseScene(R"({
        "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "width": 8, "height": 8, "fov": 10},
        "materials": {"light": {"kd": 0, "ka": 0, "emission": 1},
                      "slab": {"type": "pbr", "base_color": [0.9, 0.8, 0.5], "metallic": 0,
                               "roughness": 0, "transmission": 0.7, "ka": 0}},
        "lights": [],
        "objects": [
            {"type": "box", "size": [4, 4, 0.4], "material": "slab"},
            {"type": "quad", "size": [10, 10], "material": "light",
             "transform": {"rotate": [90, 0, 0], "translate": [0, 0, -2]}}]})",
                             "slab.json");
    const Image image = test::renderWhittedScene(scene, 1);
    const Color T = 0.7 * (1.0 - 0.04) * Color(0.9, 0.8, 0.5);
    const double r = 0.04;
    const Color expected = T * T / (1.0 - r * r);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(4, 4)[c], expected[c], 1e-5) << c;
}

// --- snell JSON -----------------------------------------------------------------------------

const Material& paneOf(const Scene& scene) {
    for (const Material& m : scene.materials)
        if (m.name == "pane") return m;
    throw std::runtime_error("no pane material");
}

TEST(PbrTransmission, JsonKeysAndErrors) {
    const Scene scene = parseScene(
        paneScene(R"({"type": "pbr", "transmission": 0.4, "thin_walled": true})"), "p.json");
    const PbrMaterial* p = paneOf(scene).as<PbrMaterial>();
    ASSERT_TRUE(p);
    EXPECT_EQ(p->transmission, 0.4);
    EXPECT_TRUE(p->thinWalled);
    const Scene solid = parseScene(
        paneScene(R"({"type": "pbr", "transmission": 1, "attenuation_color": [0.5, 0.6, 0.7],
                      "attenuation_distance": 2})"),
        "p.json");
    EXPECT_TRUE(paneOf(solid).boundsMedium());
    EXPECT_NEAR(paneOf(solid).mediumAbsorption().r, -std::log(0.5) / 2.0, 1e-15);
    auto fails = [](const std::string& pane, const std::string& expected) {
        try {
            parseScene(paneScene(pane), "p.json");
            ADD_FAILURE() << "no error for " << pane;
        } catch (const UserError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    };
    fails(R"({"type": "pbr", "transmission": 1.5})", "transmission");
    fails(R"({"type": "pbr", "transmission": -0.1})", "transmission");
    fails(R"({"type": "pbr", "thin_walled": true})", "needs a \"transmission\"");
    fails(R"({"type": "pbr", "transmission": 0.5, "thin_walled": true,
              "attenuation_distance": 1})",
          "thin-walled");
    fails(R"({"type": "pbr", "transmission": 0.5, "transmittance": 0.5})", "base_color");
    fails(R"({"type": "glass", "transmission": 0.5})", "transmission");
}

}  // namespace
}  // namespace snell
