// The per-vertex choice of integrators/emitter_strategy.h: its solid-angle bounds against
// closed forms, and that leaving large emitters to the BSDF sample keeps the image's mean.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "snell/integrators/emitter_strategy.h"
#include "snell/integrators/progressive.h"
#include "snell/lights/area_light.h"
#include "test_support.h"

namespace snell {
namespace {

TEST(EmitterStrategy, LobeSolidAngleIsTheReflectionConeOfRoughGlassOnly) {
    // pi (2 alpha)^2 for rough glass (the file comment); every other BSDF keeps MIS.
    const Bsdf rough = RoughDielectricBsdf{{0.25, 1.5, 1.0}, Color(1.0)};
    EXPECT_DOUBLE_EQ(lobeSolidAngle(rough), kPi * 0.25);
    EXPECT_FALSE(std::isfinite(lobeSolidAngle(Bsdf{DiffuseTransmissionBsdf{}})));
    EXPECT_FALSE(std::isfinite(lobeSolidAngle(Bsdf{PbrBsdf{}})));
    EXPECT_FALSE(std::isfinite(lobeSolidAngle(Bsdf{PhongBsdf{}})));
}

TEST(EmitterStrategy, EmitterSolidAngleBoundHoldsAndIsTightFarAway) {
    // A square of side s in the plane z = 0, centred on the z axis: seen from height h on the
    // axis it fills Omega = 4 arcsin(s^2 / (s^2 + 4 h^2)) (the solid angle of a rectangle,
    // e.g. Mathar 2014, "Solid angle of a rectangular plate", eq. 27 for a centred view).
    const double s = 2.0;
    const Scene scene = parseScene(
        R"({"materials": {"lamp": {"emission": 1.0, "kd": 0, "ka": 0}},
            "objects": [{"type": "quad", "size": [2, 2], "material": "lamp",
                         "transform": {"rotate": [90, 0, 0]}}]})",
        "square.json");
    const std::vector<AreaLightSampler> lights = areaLightSamplers(scene, true);
    ASSERT_EQ(lights.size(), 1u);
    const EmitterExtent square(lights[0]);
    for (double h : {0.05, 0.5, 2.0, 20.0}) {
        const double exact = 4.0 * std::asin(s * s / (s * s + 4.0 * h * h));
        for (double side : {1.0, -1.0}) {  // two-sided emission: either face
            const double bound = emitterSolidAngleBound(square, Vec3(0.0, 0.0, side * h));
            EXPECT_GE(bound, exact * (1.0 - 1e-12)) << "h " << h;
            EXPECT_LE(bound, 2.0 * kPi + 1e-12) << "h " << h;
            if (h >= 20.0) {
                EXPECT_NEAR(bound / exact, 1.0, 0.01) << "far: A / h^2";
            }
        }
    }
}

// A frosted pane (roughness 0.5, alpha 0.25: lobe bound pi/4 sr) in front of a large backdrop
// 0.5 m behind it, which fills more than 4 times that from the pane (so the pane leaves it to
// the BSDF sample), and a small bright lamp between them, which fills less (so it keeps its
// light samples). Through the pane the camera sees both.
const char* kPaneScene = R"({
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov": 30, "width": 12, "height": 12},
  "materials": {
    "backdrop": {"emission": [0.9, 0.7, 0.5], "kd": 0, "ka": 0},
    "lamp": {"emission": [20, 10, 5], "kd": 0, "ka": 0},
    "pane": {"type": "rough_glass", "ior": 1.5, "roughness": 0.5}},
  "objects": [
    {"type": "quad", "transform": {"rotate": [90, 0, 0]}, "size": [3, 3], "material": "pane"},
    {"type": "quad", "transform": {"translate": [0, 0, -0.5], "rotate": [90, 0, 0]}, "size": [6, 6], "material": "backdrop"},
    {"type": "quad", "transform": {"translate": [0.3, 0.2, -0.3], "rotate": [80, 0, 0]}, "size": [0.2, 0.2], "material": "lamp"}]})";

TEST(EmitterStrategy, TheChoiceFiresForTheBackdropAndNotForTheLamp) {
    const Scene scene = parseScene(kPaneScene, "pane.json");
    const std::vector<AreaLightSampler> lights = areaLightSamplers(scene, true);
    ASSERT_EQ(lights.size(), 2u);  // backdrop, lamp (object order)
    const double lobe = lobeSolidAngle(RoughDielectricBsdf{{0.25, 1.5, 1.0}, Color(1.0)});
    for (const Vec3& p : {Vec3(0.0), Vec3(0.5, -0.4, 0.0), Vec3(-1.2, 1.2, 0.0)}) {
        EXPECT_TRUE(bsdfSampleSuffices(lobe, EmitterExtent(lights[0]), p));
        EXPECT_FALSE(bsdfSampleSuffices(lobe, EmitterExtent(lights[1]), p));
    }
}

struct Estimate {
    double mean = 0.0;
    double standardError = 0.0;
    std::uint64_t shadowRays = 0;
};

Estimate renderMean(const Scene& scene, EmitterSampling emitters, std::uint64_t seed) {
    const Accel accel(scene);
    ProgressiveOptions options;
    options.threads = 2;
    options.seed = seed;
    options.maxSpp = 2048;
    options.maxPassSpp = 1 << 20;
    options.path.emitters = emitters;
    const ProgressiveResult r = renderProgressive(scene, accel, options);
    const Image image = r.film.image();
    double sum = 0.0;
    for (float v : image.pixels) sum += v;
    const double n = static_cast<double>(image.pixels.size());
    // As AreaLight.MisEqualsLightOnlyAndBsdfOnlyWithinNoise: the image mean's standard error
    // is at most the estimated RMSE times sqrt(3 / n) (channels of a pixel share paths).
    return {sum / n, r.passes.back().estimate.rmse * std::sqrt(3.0 / n),
            r.counts.byKind[static_cast<int>(RayKind::Shadow)]};
}

TEST(EmitterStrategy, LeavingTheBackdropToTheBsdfSampleKeepsTheMeanOfMisEverywhere) {
    // MIS at every vertex, BSDF sampling alone and the per-vertex choice are unbiased
    // estimators of the same image: their means agree within 4 combined standard errors (a
    // correct renderer fails with probability 6e-5; the seeds are fixed). A choice that left
    // out the light samples but kept the BSDF sample's MIS weight would lose the backdrop's
    // light-sampled share (measured: 0.8 % of the mean, 7 standard errors).
    const Scene scene = parseScene(kPaneScene, "pane.json");
    const Estimate chosen = renderMean(scene, EmitterSampling::Mis, 11);
    const Estimate everywhere = renderMean(scene, EmitterSampling::MisEveryVertex, 12);
    const Estimate bsdf = renderMean(scene, EmitterSampling::BsdfOnly, 13);
    auto zScore = [](const Estimate& a, const Estimate& b) {
        return std::abs(a.mean - b.mean) /
               std::sqrt(a.standardError * a.standardError + b.standardError * b.standardError);
    };
    std::printf("[choice] mean %.6f / %.6f / %.6f, standard error %.3g / %.3g / %.3g, shadow rays "
                "%llu / %llu / %llu (choice / mis everywhere / bsdf)\n",
                chosen.mean, everywhere.mean, bsdf.mean, chosen.standardError,
                everywhere.standardError, bsdf.standardError,
                static_cast<unsigned long long>(chosen.shadowRays),
                static_cast<unsigned long long>(everywhere.shadowRays),
                static_cast<unsigned long long>(bsdf.shadowRays));
    EXPECT_GT(chosen.mean, 0.1);
    EXPECT_LT(zScore(chosen, everywhere), 4.0) << chosen.mean << " vs " << everywhere.mean;
    EXPECT_LT(zScore(chosen, bsdf), 4.0) << chosen.mean << " vs " << bsdf.mean;
    // The choice fired (fewer shadow rays than MIS everywhere) and the lamp kept its light
    // samples (BSDF sampling alone traces none: the scene has no point light).
    EXPECT_EQ(bsdf.shadowRays, 0u);
    EXPECT_GT(chosen.shadowRays, 0u);
    EXPECT_LT(chosen.shadowRays, everywhere.shadowRays);
}

}  // namespace
}  // namespace snell
