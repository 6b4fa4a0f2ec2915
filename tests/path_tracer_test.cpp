// The Monte Carlo path tracer: white furnaces (closed-form 1), rough -> smooth
// convergence, agreement with the Whitted tracer for smooth glass, no NaN at tiny
// roughness.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "snell/image/error_metrics.h"
#include "snell/integrators/progressive.h"
#include "snell/materials/microfacet.h"
#include "test_support.h"

namespace snell {
namespace {

ProgressiveResult renderMc(const Scene& scene, std::uint64_t spp, std::uint64_t seed = 1,
                           int threads = 2) {
    const Accel accel(scene);
    ProgressiveOptions options;
    options.threads = threads;
    options.seed = seed;
    options.maxSpp = spp;
    options.maxPassSpp = 1 << 20;
    return renderProgressive(scene, accel, options);
}

Scene sceneFile(const std::string& name, int width, int height) {
    Scene scene = loadScene(std::string(SNELL_SOURCE_DIR) + "/scenes/" + name);
    scene.camera.width = width;
    scene.camera.height = height;
    return scene;
}

// A sphere in a uniform white environment (background radiance 1, no lights).
std::string furnace(const std::string& material) {
    return R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov": 30, "width": 16, "height": 16},
               "background": 1.0,
               "materials": {"m": )" +
           material + R"(},
               "objects": [{"type": "sphere", "radius": 1, "material": "m"}]})";
}

double imageMean(const Image& image) {
    double sum = 0.0;
    for (float v : image.pixels) sum += v;
    return sum / static_cast<double>(image.pixels.size());
}

TEST(PathTracer, SmoothGlassWhiteFurnaceIsExactlyOne) {
    // Reflection keeps the weight 1; refraction in and out multiplies 1/eta^2 by eta^2: a
    // lossless dielectric in a uniform environment returns the environment.
    const ProgressiveResult r =
        renderMc(parseScene(furnace(R"({"type": "glass", "ior": 1.5})"), "f.json"), 16);
    for (float v : r.film.image().pixels) EXPECT_NEAR(v, 1.0, 1e-6);
    EXPECT_EQ(r.nonFiniteSamples, 0u);
}

TEST(PathTracer, DiffuseTransmissionWhiteFurnaceIsExactlyOne) {
    // transmittance + reflectance = 1 per channel: every sample carries weight 1.
    const ProgressiveResult r = renderMc(
        parseScene(
            furnace(
                R"({"type": "diffuse_transmission", "transmittance": 0.6, "reflectance": 0.4})"),
            "f.json"),
        16);
    for (float v : r.film.image().pixels) EXPECT_NEAR(v, 1.0, 1e-6);
}

TEST(PathTracer, RoughGlassWhiteFurnaceLosesOnlyMicrofacetEnergy) {
    // Single-scattering GGX loses energy (docs/numerics.md, "Energy loss at high
    // roughness"; docs/bsdfs.md): the image is <= 1 everywhere and darker with roughness.
    // The bounds follow the single-interface albedos of tests/rough_dielectric_test.cpp (at
    // alpha 0.36 about 0.95 from outside and 0.8 from inside, and a path crosses at least
    // twice); the sphere covers ~74% of the image, the rest is background at exactly 1.
    // Measured: 0.996, 0.958, 0.757 (64 spp).
    double previous = 1.0;
    const double lowest[] = {0.99, 0.95, 0.70};
    int index = 0;
    for (double roughness : {0.1, 0.3, 0.6}) {
        const ProgressiveResult r =
            renderMc(parseScene(furnace(R"({"type": "rough_glass", "ior": 1.5, "roughness": )" +
                                        std::to_string(roughness) + "}"),
                                "f.json"),
                     64);
        const Image image = r.film.image();
        double maxValue = 0.0;
        for (float v : image.pixels) maxValue = std::max(maxValue, static_cast<double>(v));
        const double mean = imageMean(image);
        EXPECT_LE(maxValue, 1.0 + 1e-6) << "roughness " << roughness;  // sample weights <= 1 (VNDF)
        EXPECT_LE(mean, previous + 1e-3) << "roughness " << roughness;
        EXPECT_GT(mean, lowest[index++]) << "roughness " << roughness;
        std::printf("rough glass furnace: roughness %.1f image mean %.4f\n", roughness, mean);
        EXPECT_EQ(r.nonFiniteSamples, 0u);
        previous = mean;
    }
}

TEST(PathTracer, TinyRoughnessIsFiniteAndBounded) {
    // Just above the smooth threshold (alpha = 1.0e-3) the lobes are extremely narrow:
    // no NaN, no fireflies beyond the furnace value.
    const double roughness = std::sqrt(kSmoothAlpha) * 1.0001;
    const ProgressiveResult r =
        renderMc(parseScene(furnace(R"({"type": "rough_glass", "ior": 1.5, "roughness": )" +
                                    std::to_string(roughness) + "}"),
                            "f.json"),
                 32);
    EXPECT_EQ(r.nonFiniteSamples, 0u);
    for (float v : r.film.image().pixels) EXPECT_LE(v, 1.0 + 1e-6);
}

TEST(PathTracer, IndexMatchedRoughGlassIsInvisible) {
    // eta = 1: no interface at all, whatever the roughness.
    Scene scene =
        parseScene(furnace(R"({"type": "rough_glass", "ior": 1.0, "roughness": 0.5})"), "f.json");
    for (float v : renderMc(scene, 8).film.image().pixels) EXPECT_NEAR(v, 1.0, 1e-6);
}

TEST(PathTracer, RoughnessToZeroConvergesToSmoothGlass) {
    // RMSE of the rough plate against the smooth plate (a 4096-spp reference) falls as
    // the roughness does; below the smooth threshold the two estimators are the same code
    // path with the same random numbers, so the images are bitwise equal.
    Scene smooth = sceneFile("frosted_plate_smooth.json", 40, 40);
    const Image reference = renderMc(smooth, 1024, 99).film.image();
    Scene rough = sceneFile("frosted_plate.json", 40, 40);
    const int glass = rough.objects.back().material;
    std::vector<double> errors;
    for (double roughness : {0.3, 0.1, 0.04}) {
        rough.materials[static_cast<std::size_t>(glass)].as<RoughGlassMaterial>()->roughness =
            roughness;
        errors.push_back(compareToReference(renderMc(rough, 256).film.image(), reference).rmse);
    }
    // The noise floor: the smooth estimator at 256 spp against the same reference.
    const double noise = compareToReference(renderMc(smooth, 256).film.image(), reference).rmse;
    std::printf("rough vs smooth RMSE: r=0.3 %.4g, r=0.1 %.4g, r=0.04 %.4g; smooth noise %.4g\n",
                errors[0], errors[1], errors[2], noise);
    EXPECT_GT(errors[0], errors[1]);
    EXPECT_GT(errors[1], errors[2]);
    EXPECT_LT(errors[2], 1.5 * noise);  // at r = 0.04 (alpha 1.6e-3) within noise of smooth
    EXPECT_GT(errors[0], 3.0 * noise);  // and r = 0.3 is visibly different

    rough.materials[static_cast<std::size_t>(glass)].as<RoughGlassMaterial>()->roughness =
        0.01;  // alpha 1e-4: smooth
    const Image tiny = renderMc(rough, 16).film.image();
    const Image same = renderMc(smooth, 16).film.image();
    EXPECT_EQ(
        0, std::memcmp(tiny.pixels.data(), same.pixels.data(), tiny.pixels.size() * sizeof(float)));
}

TEST(PathTracer, SmoothGlassAgreesWithWhitted) {
    // Opaque surfaces are shaded as in the Whitted tracer, so for smooth glass both
    // estimate the same image; the MC one has Fresnel-choice noise on top.
    Scene scene = sceneFile("frosted_sphere_smooth.json", 40, 40);
    scene.camera.samplesPerPixel = 64;
    const Image whitted = test::renderWhittedScene(scene, 2);
    const ProgressiveResult mc = renderMc(scene, 512);
    const double mean = imageMean(whitted);
    EXPECT_NEAR(imageMean(mc.film.image()) / mean, 1.0, 0.01);
    // RMSE against Whitted is within 3x the MC estimate of its own error (Whitted's
    // 64 stratified samples add a little antialiasing noise of their own).
    const ImageErrors e = compareToReference(mc.film.image(), whitted);
    EXPECT_LT(e.rmse, 3.0 * mc.film.estimateError().rmse) << e;
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// The glass ball of frosted_sphere_smooth.json as a coarse tessellated mesh: with its vertex
// normals (smooth) or without (facets).
Scene coarseGlassBall(bool smoothNormals) {
    Scene scene = sceneFile("frosted_sphere_smooth.json", 40, 40);
    Object& ball = scene.objects.back();
    ball.shape = ShapeType::Mesh;
    ball.mesh = tessellateSphere(ball.sphere, 8, 16);
    if (!smoothNormals) ball.mesh.normals.clear();
    return scene;
}

TEST(PathTracer, SmoothNormalGlassMeshAgreesWithWhitted) {
    // Both renderers bend rays at smooth glass about the interpolated shading normal
    // (splitDielectric), so on a coarse mesh with vertex normals they estimate the same
    // image. The facetted ball (no vertex normals) is the control: a renderer that used the
    // geometric normal would draw it, and it is far from the smooth one.
    Scene smooth = coarseGlassBall(true);
    smooth.camera.samplesPerPixel = 64;
    const Image whitted = test::renderWhittedScene(smooth, 2);
    const ProgressiveResult mc = renderMc(smooth, 512);
    const ImageErrors e = compareToReference(mc.film.image(), whitted);
    EXPECT_LT(e.rmse, 3.0 * mc.film.estimateError().rmse) << e;

    Scene facets = coarseGlassBall(false);
    facets.camera.samplesPerPixel = 64;
    const ImageErrors control = compareToReference(test::renderWhittedScene(facets, 2), whitted);
    EXPECT_GT(control.rmse, 10.0 * mc.film.estimateError().rmse) << control;
}

TEST(PathTracer, WhittedDrawsRoughGlassAsSmoothGlass) {
    // The Whitted tracer cannot spread a microfacet lobe; it draws rough glass as smooth
    // glass of the same index and tint (the plan says so), never black.
    Scene rough = sceneFile("frosted_sphere.json", 32, 32);
    Scene smooth = sceneFile("frosted_sphere_smooth.json", 32, 32);
    const Image a = test::renderWhittedScene(rough, 2), b = test::renderWhittedScene(smooth, 2);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
    bool noted = false;
    for (const std::string& note : rendererLimitations(rough, Renderer::Whitted))
        noted |= note.find("draws it as smooth glass") != std::string::npos;
    EXPECT_TRUE(noted);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A uniform environment map of radiance 1 (an 8x4 EXR), as a scene file's folder holds it.
std::string constantEnvironment(const std::string& dir) {
    Image map(8, 4);
    for (int r = 0; r < 4; ++r)
        for (int i = 0; i < 8; ++i) map.set(i, r, Color(1.0));
    writeImage(dir + "/white.exr", map);
    return dir + "/white.exr";
}

TEST(PathTracer, DiffuseSphereUnderAConstantEnvironmentReflectsKdTimesIt) {
    // Lambert under uniform radiance L from every direction of the hemisphere:
    // L_o = integral of kd/pi L cos = kd L (a convex sphere never sees itself). The light
    // comes only from next-event estimation toward the sampled environment (opaque surfaces
    // scatter no diffuse paths here), so this checks the map's sampling pdf as well.
    const std::string dir = test::makeTempDir();
    constantEnvironment(dir);
    const Scene scene = parseScene(
        R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov": 40, "width": 16, "height": 16},
            "reflection_model": "physical",
            "environment": {"file": "white.exr"},
            "materials": {"m": {"ka": 0, "kd": [0.5, 0.25, 0.8], "ks": 0}},
            "objects": [{"type": "sphere", "radius": 1, "material": "m"}]})",
        dir + "/furnace.json");
    const ProgressiveResult r = renderMc(scene, 256);
    const Image image = r.film.image();
    Color sum(0.0);
    int n = 0;
    for (int y = 5; y < 11; ++y)  // pixels well inside the sphere's disc
        for (int x = 5; x < 11; ++x, ++n) sum += image.at(x, y);
    const Color mean = sum / static_cast<double>(n);
    EXPECT_NEAR(mean.r, 0.5, 0.01);
    EXPECT_NEAR(mean.g, 0.25, 0.005);
    EXPECT_NEAR(mean.b, 0.8, 0.016);
    EXPECT_EQ(image.at(0, 0), Color(1.0));  // the camera sees the map itself
}

TEST(PathTracer, MilkGlassUnderAConstantEnvironmentIsAWhiteFurnace) {
    // transmittance + reflectance = 1: every direction scatters all its light, and MIS of the
    // environment samples and the BSDF samples must sum to exactly the environment (1), up
    // to noise.
    const std::string dir = test::makeTempDir();
    constantEnvironment(dir);
    const Scene scene = parseScene(
        R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov": 20, "width": 16, "height": 16},
            "environment": {"file": "white.exr"},
            "materials": {"m": {"type": "diffuse_transmission", "transmittance": 0.6, "reflectance": 0.4}},
            "objects": [{"type": "sphere", "radius": 1, "material": "m"}]})",
        dir + "/milk.json");
    const Image image = renderMc(scene, 256).film.image();
    double sum = 0.0;
    for (float v : image.pixels) sum += v;
    EXPECT_NEAR(sum / static_cast<double>(image.pixels.size()), 1.0, 0.01);
}

}  // namespace
}  // namespace snell
