// Progressive rendering: 1/sqrt(N) convergence, the error estimate against the true
// error, determinism across thread counts, stopping rules, adaptive sampling, SIGINT.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "snell/image/film.h"
#include "snell/integrators/progressive.h"
#include "test_support.h"

namespace snell {
namespace {

Scene testScene(int width, int height, const std::string& name = "frosted_plate.json") {
    Scene scene = loadScene(std::string(SNELL_SOURCE_DIR) + "/scenes/" + name);
    scene.camera.width = width;
    scene.camera.height = height;
    return scene;
}

ProgressiveResult render(const Scene& scene, ProgressiveOptions options) {
    const Accel accel(scene);
    return renderProgressive(scene, accel, options);
}

bool sameFilm(const Film& a, const Film& b) {
    if (a.pixelCount() != b.pixelCount()) return false;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
        const PixelStats &p = a.pixel(i), &q = b.pixel(i);
        if (p.n != q.n || std::memcmp(&p.mean, &q.mean, sizeof p.mean) != 0 ||
            std::memcmp(&p.m2, &q.m2, sizeof p.m2) != 0)
            return false;
    }
    return true;
}

// One render to 1024 spp against a 16384-spp reference of the same 24x18 frosted plate
// (an independent seed) serves two checks:
//  - the estimated RMSE over 16..1024 spp has log-log slope -1/2 within 0.08 (measured
//    -0.499);
//  - the estimated RMSE agrees with the true RMSE against the reference within a
//    factor of 1.5 either way at every pass from 16 spp on. The reference's own noise
//    inflates the true RMSE by sqrt(1 + 1024/16384) = 1.03 at the end (docs/numerics.md,
//    "Noise of the reference").
//  Without the scene's point light: its next-event estimate through the narrow GGX lobes
//  (a delta light, which no MIS can help) gives rare samples ~100 times the image mean,
//  and whether one falls into the 32..128 spp passes depends on the seed's realisation
//  (seed 2 breaks the slope before emitter sampling too; seed 1 after it, whose light
//  samples shift the random sequence). Without it the estimated RMSE falls smoothly at
//  seeds 1 to 6 (measured at 24x18, 16..256 spp) and the checker seen through the glass
//  remains the integrand.
// The estimate assumes independent samples, so the check runs with the independent
// sampler. Sobol samples are stratified: their true error is lower than the estimate
// (measured 0.43-0.57 times it over 16..1024 spp); the last loop asks for below 0.8, which
// a sampler that did not stratify (a ratio near 1) would miss.
TEST(Progressive, ErrorFallsAsOneOverSqrtSppAndEstimateMatchesTruth) {
    Scene scene = testScene(24, 18);
    scene.lights.clear();
    ProgressiveOptions referenceOptions;
    referenceOptions.seed = 12345;
    referenceOptions.maxSpp = 16384;
    referenceOptions.maxPassSpp = 1 << 20;
    referenceOptions.threads = 2;
    const Image reference = render(scene, referenceOptions).film.image();

    ProgressiveOptions options;
    options.sampler = SamplerType::Independent;
    options.seed = 1;
    options.maxSpp = 1024;
    options.maxPassSpp = 1 << 20;  // passes double: 1, 2, 4, ..., 1024 spp in all
    options.threads = 2;
    options.reference = &reference;
    const ProgressiveResult result = render(scene, options);
    std::vector<double> spp, estimated;
    for (const PassReport& r : result.passes) {
        if (r.spp < 16) continue;
        ASSERT_TRUE(r.truth.has_value());
        spp.push_back(r.spp);
        estimated.push_back(r.estimate.rmse);
        const double factor = r.truth->rmse / r.estimate.rmse;
        std::printf("spp %6.0f  estimated RMSE %.5f  true RMSE %.5f  true/estimated %.3f\n", r.spp,
                    r.estimate.rmse, r.truth->rmse, factor);
        EXPECT_GT(factor, 1.0 / 1.5) << "at " << r.spp << " spp";
        EXPECT_LT(factor, 1.5) << "at " << r.spp << " spp";
    }
    ASSERT_EQ(spp.size(), 7u);  // 16, 32, ..., 1024
    const double slope = logLogSlope(spp, estimated);
    std::printf("estimated RMSE slope over 16..1024 spp: %.4f (ideal -0.5)\n", slope);
    EXPECT_NEAR(slope, -0.5, 0.08);

    options.sampler = SamplerType::Sobol;
    for (const PassReport& r : render(scene, options).passes) {
        if (r.spp < 16) continue;
        const double factor = r.truth->rmse / r.estimate.rmse;
        std::printf("sobol: spp %6.0f  true/estimated %.3f\n", r.spp, factor);
        EXPECT_LT(factor, 0.8) << "sobol at " << r.spp << " spp";
    }
}

// Bitwise equal films at one and two threads and for any pass schedule.
void expectSameFilmAtAnyThreadCountAndSchedule(SamplerType sampler) {
    SCOPED_TRACE(toString(sampler));
    const Scene scene = testScene(37, 23, "frosted_sphere.json");  // not a multiple of the tile
    ProgressiveOptions options;
    options.sampler = sampler;
    options.seed = 5;
    options.maxSpp = 12;
    options.threads = 1;
    const ProgressiveResult one = render(scene, options);
    options.threads = 2;
    const ProgressiveResult two = render(scene, options);
    EXPECT_TRUE(sameFilm(one.film, two.film));
    // And the pass schedule does not matter either: one pass of 12 equals 1+2+4+5.
    options.maxPassSpp = 1 << 20;
    ProgressiveOptions single = options;
    single.maxSpp = 12;
    EXPECT_TRUE(sameFilm(render(scene, single).film, one.film));
    options.seed = 6;
    EXPECT_FALSE(sameFilm(render(scene, options).film, one.film));
}

TEST(Progressive, BitwiseIdenticalWithOneAndTwoThreads) {
    for (SamplerType sampler : {SamplerType::Sobol, SamplerType::Independent})
        expectSameFilmAtAnyThreadCountAndSchedule(sampler);
}

TEST(Progressive, SampleRangeHoldsExactlyThoseSamples) {
    const Scene scene = testScene(8, 6);
    ProgressiveOptions options;
    options.sampleBegin = 40;
    options.maxSpp = 24;
    const ProgressiveResult r = render(scene, options);
    EXPECT_EQ(r.sampleBegin, 40u);
    EXPECT_EQ(r.sampleEnd, 64u);
    EXPECT_EQ(r.film.minSamples(), 24u);
    EXPECT_EQ(r.film.totalSamples(), 24u * 8u * 6u);
    EXPECT_EQ(r.stopReason, StopReason::SampleCount);
}

TEST(Progressive, StopsAtTheTargetError) {
    const Scene scene = testScene(16, 12);
    ProgressiveOptions options;
    options.maxSpp = 1 << 20;
    options.targetError = 0.05;
    const ProgressiveResult r = render(scene, options);
    EXPECT_EQ(r.stopReason, StopReason::TargetError);
    EXPECT_LE(r.passes.back().estimate.relativeRmse, 0.05);
    // The pass sizes aim at the target by 1/sqrt(N): no large overshoot.
    EXPECT_GT(r.passes.back().estimate.relativeRmse, 0.03);
}

TEST(Progressive, StopsAtTheTimeLimit) {
    const Scene scene = testScene(32, 24);
    ProgressiveOptions options;
    options.maxSpp = 1 << 20;
    options.timeLimit = 0.3;
    const ProgressiveResult r = render(scene, options);
    EXPECT_EQ(r.stopReason, StopReason::TimeLimit);
    EXPECT_LT(r.seconds, 0.6);
    EXPECT_GT(r.passes.back().spp, 1.0);
}

TEST(Progressive, CancelStopsAfterTheCurrentPass) {
    const Scene scene = testScene(8, 6);
    std::atomic<bool> cancel{true};
    ProgressiveOptions options;
    options.maxSpp = 1000;
    options.cancel = &cancel;
    const ProgressiveResult r = render(scene, options);
    EXPECT_EQ(r.stopReason, StopReason::Cancelled);
    EXPECT_EQ(r.passes.size(), 1u);
    EXPECT_EQ(r.film.minSamples(), 1u);
}

TEST(Progressive, AdaptiveSamplingSpendsSamplesWhereTheVarianceIs) {
    // The frosted plate: the directly seen emissive backdrop has zero variance, the glass
    // most of it. At the same total sample count, adaptive sampling gives the glass more
    // samples and its estimated error is lower; the estimate stays honest (it tracks the
    // true error against a reference as well as uniform sampling does).
    const Scene scene = testScene(24, 18);
    ProgressiveOptions referenceOptions;
    referenceOptions.seed = 777;
    referenceOptions.maxSpp = 8192;
    referenceOptions.maxPassSpp = 1 << 20;
    const Image reference = render(scene, referenceOptions).film.image();

    ProgressiveOptions options;
    options.maxSpp = 256;
    options.reference = &reference;
    const ProgressiveResult uniform = render(scene, options);
    options.adaptive = true;
    const ProgressiveResult adaptive = render(scene, options);
    EXPECT_EQ(adaptive.sampleEnd, 0u);  // no common sample range
    const PassReport& u = uniform.passes.back();
    const PassReport& a = adaptive.passes.back();
    std::printf("uniform: %.1f spp est %.5f true %.5f; adaptive: %.1f spp est %.5f true %.5f\n",
                u.spp, u.estimate.rmse, u.truth->rmse, a.spp, a.estimate.rmse, a.truth->rmse);
    EXPECT_NEAR(a.spp, u.spp, 0.05 * u.spp);
    EXPECT_LT(a.estimate.rmse, u.estimate.rmse);
    EXPECT_LT(a.truth->rmse, u.truth->rmse * 1.05);
    EXPECT_NEAR(a.truth->rmse / a.estimate.rmse, 1.0, 0.5);
    std::uint32_t least = ~0u, most = 0;
    for (std::size_t i = 0; i < adaptive.film.pixelCount(); ++i) {
        least = std::min(least, adaptive.film.pixel(i).n);
        most = std::max(most, adaptive.film.pixel(i).n);
    }
    EXPECT_GE(least, 16u);      // the uniform warm-up plus the uniform share
    EXPECT_GT(most, 2 * 256u);  // the noisiest pixels got well above the average
}

// SIGINT and SIGTERM during a Monte Carlo render: tests/interrupt_test.cpp.

TEST(ProgressiveCli, LogHasOneRowPerPassAndTheReferenceColumns) {
    const std::string dir = test::makeTempDir();
    const std::string scene = std::string(SNELL_SOURCE_DIR) + "/scenes/frosted_sphere.json";
    auto ref = test::runSnell("render " + scene + " --width 16 --height 12 --spp 64 --seed 9 -o " +
                              dir + "/ref.exr");
    ASSERT_EQ(ref.exitCode, 0) << ref.output;
    auto run = test::runSnell("render " + scene + " --width 16 --height 12 --spp 16 --log " + dir +
                              "/log.csv --reference " + dir + "/ref.exr -o " + dir + "/out.png");
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_NE(run.output.find("summary: 16.00 spp"), std::string::npos) << run.output;
    std::FILE* f = std::fopen((dir + "/log.csv").c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::vector<std::string> lines;
    char line[1024];
    while (std::fgets(line, sizeof line, f)) lines.emplace_back(line);
    std::fclose(f);
    ASSERT_EQ(lines.size(), 1u + 5u);  // header + passes of 1, 1, 2, 4, 8 spp
    EXPECT_EQ(lines[0], passLogHeader(true) + "\n");
    EXPECT_EQ(std::count(lines.back().begin(), lines.back().end(), ','), 8);
    // Monte Carlo options on a scene without stochastic materials need --mode mc.
    auto bad = test::runSnell("render --time-limit 1 -o " + dir + "/x.png");
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.output.find("--mode mc"), std::string::npos) << bad.output;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace snell
