// The per-vertex choice of integrators/emitter_strategy.h: its solid-angle bounds against
// closed forms (that the image's mean stays that of MIS everywhere is checked with the other
// MIS tests in area_light_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "snell/integrators/emitter_strategy.h"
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

}  // namespace
}  // namespace snell
