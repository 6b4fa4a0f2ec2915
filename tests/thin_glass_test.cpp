// Thin-walled glass ("thin_walled": true, glTF transmission without a volume): a sheet whose two
// faces reflect R' = 2R / (1 + R) of the Fresnel R together and pass the rest straight on,
// tinted (materials/bsdf.h, thinSlabReflectance). Expected values: an emitter of radiance 1
// seen head-on through a sheet of index 1.5 (R = ((n - 1)/(n + 1))^2 = 0.04) and
// transmittance 0.6 shows (1 - R') 0.6 = 0.553846; a solid glass quad (no far face) would
// leave the ray inside the glass, and a sheet that refracted it would move the emitter's edge.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "snell/camera/camera.h"
#include "snell/core/error.h"
#include "snell/integrators/path_tracer.h"
#include "test_support.h"

namespace snell {
namespace {

// A 2 x 2 m sheet at z = 0 in front of an 8 x 6 m emitter at z = -1 (radiance 1, reflecting
// nothing), seen from (0, 0, 4), no lights.
std::string sheetScene(const std::string& sheetExtra) {
    return R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov": 45,
                          "width": 64, "height": 48},
      "materials": {"wall": {"ka": 0, "kd": 0, "emission": 1},
                    "sheet": {"type": "glass", "ior": 1.5, "transmittance": 0.6)" +
           sheetExtra + R"(}},
      "lights": [],
      "objects": [
        {"type": "quad", "size": [8, 6], "material": "wall",
         "transform": {"rotate": [90, 0, 0], "translate": [0, 0, -1]}},
        {"type": "quad", "size": [2, 2], "material": "sheet",
         "transform": {"rotate": [90, 0, 0]}}]})";
}

const Material& sheetOf(const Scene& scene) {
    for (const Material& m : scene.materials)
        if (m.name == "sheet") return m;
    throw std::runtime_error("no sheet material");
}

const double kR = 0.04, kSheetR = 2.0 * kR / (1.0 + kR), kThrough = (1.0 - kSheetR) * 0.6;

TEST(ThinGlass, WhittedPassesTheSheetsTransmittanceExactly) {
    const Scene scene = parseScene(sheetScene(R"(, "thin_walled": true)"), "sheet.json");
    ASSERT_TRUE(sheetOf(scene).thinGlass());
    const Image image = test::renderWhittedScene(scene, 1);
    // The centre pixels see the sheet within 1 degree of its normal: R changes by < 1e-6.
    for (int y = 22; y < 26; ++y)
        for (int x = 30; x < 34; ++x) EXPECT_NEAR(image.at(x, y).r, kThrough, 2e-6);
    // Solid glass in the same place keeps the ray inside (it never finds a far face), so the
    // test can fail: the emitter is not seen through it as through the sheet.
    const Image solid = test::renderWhittedScene(parseScene(sheetScene(""), "solid.json"), 1);
    EXPECT_GT(std::abs(solid.at(32, 24).r - kThrough), 0.05);
}

TEST(ThinGlass, MonteCarloReflectsOrPassesWithTheSheetsProbabilities) {
    const Scene scene = parseScene(sheetScene(R"(, "thin_walled": true)"), "sheet.json");
    const Accel accel(scene);
    const PathTracer tracer(scene, accel);
    const ProjectiveCamera camera(scene.camera);
    const int n = 4000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        SampleStream stream(11, 0, static_cast<std::uint64_t>(i));
        PathContext context;
        sum +=
            tracer.radiance(camera.position, camera.ray(32.0, 24.0).direction, stream, context).r;
    }
    // Each path passes with probability 1 - R' (weight 0.6) or is reflected to the black
    // surroundings: the mean is (1 - R') 0.6, its standard error 0.6 sqrt(R'(1 - R') / n).
    const double standardError = 0.6 * std::sqrt(kSheetR * (1.0 - kSheetR) / n);
    EXPECT_NEAR(sum / n, kThrough, 4.0 * standardError);
}

TEST(ThinGlass, KeysAreChecked) {
    EXPECT_FALSE(sheetOf(parseScene(sheetScene(""), "s.json")).thinGlass());
    // Rough glass cannot be thin (snell's sheet is smooth), and a sheet has no inside to absorb.
    EXPECT_THROW(parseScene(R"({"materials": {"m": {"type": "rough_glass", "thin_walled": true}},
                                "objects": [{"type": "sphere", "material": "m"}]})",
                            "r.json"),
                 UserError);
    EXPECT_THROW(parseScene(R"({"materials": {"m": {"type": "glass", "thin_walled": true,
                                                    "attenuation_color": 0.5}},
                                "objects": [{"type": "sphere", "material": "m"}]})",
                            "a.json"),
                 UserError);
    EXPECT_THROW(parseScene(R"({"materials": {"m": {"kd": 0.5, "thin_walled": true}},
                                "objects": [{"type": "sphere", "material": "m"}]})",
                            "o.json"),
                 UserError);
}

}  // namespace
}  // namespace snell
