// The lecture's light sources and reflection model in the Whitted tracer, pixel by
// pixel against the closed forms they implement (DESIGN.md, "Lights" and
// "Reflection models"; the lecture's I = Ka Ia + sum S I_l att [Kd (L.N) + Ks (R.V)^n]).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "snell/lights/light.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

// A camera 4 m above a floor (y = 0), looking straight down; 33 x 33 pixels so the
// centre pixel (16, 16) sees the world origin exactly.
std::string floorScene(const json& material, const json& lights,
                       const json& extraObjects = json::array(),
                       const std::string& model = "lecture") {
    json scene = {
        {"camera",
         {{"position", {0, 4, 0}},
          {"target", {0, 0, 0}},
          {"up", {0, 0, -1}},
          {"fov", 60},
          {"width", 33},
          {"height", 33}}},
        {"reflection_model", model},
        {"materials", {{"m", material}, {"blocker", {{"kd", 0.5}}}}},
        {"objects", json::array({{{"type", "quad"}, {"size", {40, 40}}, {"material", "m"}}})},
        {"lights", lights}};
    for (const auto& o : extraObjects) scene["objects"].push_back(o);
    return scene.dump();
}

json pointLight(const Vec3& p, double intensity, const std::string& attenuation = "inverse_square",
                double k = 1.0) {
    return {{"type", "point"},
            {"position", {p.x, p.y, p.z}},
            {"intensity", intensity},
            {"attenuation", attenuation},
            {"k", k}};
}

double relativeError(double a, double b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// Lambert's cosine law through the lecture's diffuse term: the centre pixel equals
// Ka Ia + I Kd cos(theta) att exactly, up to the float32 film (checked to 1e-4 relative).
TEST(WhittedLights, LambertCosineLawLectureFormula) {
    const Color ka(0.1, 0.2, 0.3), kd(0.6, 0.5, 0.4);
    const double ia = 0.2, intensity = 2.0, distance = 3.0, k = 0.5;
    for (double thetaDeg : {0.0, 25.0, 50.0, 70.0, 85.0}) {
        const double theta = radians(thetaDeg);
        const Vec3 light(distance * std::sin(theta), distance * std::cos(theta), 0.0);
        const std::string scene = floorScene(
            {{"ka", {ka.r, ka.g, ka.b}}, {"kd", {kd.r, kd.g, kd.b}}},
            {{{"type", "ambient"}, {"intensity", ia}}, pointLight(light, intensity, "lecture", k)});
        const Color expected = ka * ia + intensity * kd * std::cos(theta) / (distance + k);
        const Color got = test::renderWhittedText(scene).at(16, 16);
        for (int c = 0; c < 3; ++c)
            EXPECT_LT(relativeError(got[c], expected[c]), 1e-4)
                << thetaDeg << " deg, channel " << c;
    }
}

// Attenuation: the centre pixel under a light straight above at heights h1 and h2
// has the ratio att(h1)/att(h2): (h2/h1)^2 for inverse_square, (h2+K)/(h1+K) for lecture.
TEST(WhittedLights, AttenuationRatiosAtTwoDistances) {
    const double h1 = 1.5, h2 = 3.5, k = 2.0;
    auto centre = [&](double h, const char* attenuation) {
        const std::string scene = floorScene(
            {{"ka", 0}, {"kd", 0.5}}, json::array({pointLight({0, h, 0}, 3.0, attenuation, k)}));
        return test::renderWhittedText(scene).at(16, 16).g;
    };
    EXPECT_LT(relativeError(centre(h1, "inverse_square") / centre(h2, "inverse_square"),
                            (h2 / h1) * (h2 / h1)),
              1e-4);
    EXPECT_LT(relativeError(centre(h1, "lecture") / centre(h2, "lecture"), (h2 + k) / (h1 + k)),
              1e-4);
    EXPECT_LT(relativeError(centre(h1, "none") / centre(h2, "none"), 1.0), 1e-6);
}

// Phong specular: the brightest pixel is where the mirror direction of the light meets
// the viewer (R.V = 1), and any other pixel has Ks (R.V)^n I att.
TEST(WhittedLights, PhongHighlightPeakAndOffPeakValue) {
    const double ks = 0.8, n = 40.0, intensity = 1.0;
    const Vec3 light(1.2, 2.0, -0.6);
    const Scene scene = parseScene(floorScene({{"ka", 0}, {"kd", 0}, {"ks", ks}, {"n", n}},
                                              json::array({pointLight(light, intensity, "none")})),
                                   "test.json");
    const Image image = test::renderWhittedScene(scene);
    // The specular peak: the point of the floor on the line from the camera to the
    // light's mirror image below the floor.
    const Vec3 eye = scene.camera.position, mirrored(light.x, -light.y, light.z);
    const Vec3 peak = eye + (eye.y / (eye.y - mirrored.y)) * (mirrored - eye);
    int bestX = 0, bestY = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (image.at(x, y).r > image.at(bestX, bestY).r) bestX = x, bestY = y;
    const Vec3 brightest = test::pointOnPlaneY(scene, bestX, bestY, 0.0);
    const double pixelSize = 2.0 * eye.y * std::tan(radians(30.0)) / image.width;
    EXPECT_LT(glm::length(brightest - peak), pixelSize)
        << "peak " << peak << " brightest " << brightest;

    // Off-peak pixels on the flank of the highlight, where the value is well above
    // float32's denormal range.
    for (auto [dx, dy] : {std::pair{3, 0}, std::pair{0, -4}, std::pair{-2, 2}}) {
        const int x = bestX + dx, y = bestY + dy;
        const Vec3 p = test::pointOnPlaneY(scene, x, y, 0.0);
        const Vec3 L = glm::normalize(light - p), V = glm::normalize(eye - p), N(0, 1, 0);
        const Vec3 R = 2.0 * glm::dot(L, N) * N - L;
        const double expected = ks * std::pow(std::max(0.0, glm::dot(R, V)), n) * intensity;
        EXPECT_GT(expected, 1e-3);
        EXPECT_LT(expected, 0.9 * ks * intensity);
        EXPECT_LT(relativeError(image.at(x, y).r, expected), 1e-4) << x << "," << y;
    }
}

// Spot light straight down from height h: inside the cone the floor gets
// Kd I cone(theta) cos(theta), cone = cos^p(theta) (the lecture's rule) or the
// KHR_lights_punctual ramp; outside the cutoff nothing (no ambient here).
TEST(WhittedLights, SpotConeBothFalloffRules) {
    const double h = 2.0, intensity = 5.0, p = 6.0, cutoff = 30.0, inner = 10.0, kd = 0.5;
    for (const std::string rule : {"lecture", "gltf"}) {
        const json spot = {
            {"type", "spot"},         {"position", {0, h, 0}}, {"direction", {0, -1, 0}},
            {"intensity", intensity}, {"cutoff", cutoff},      {"exponent", p},
            {"falloff", rule},        {"inner_cone", inner},   {"attenuation", "none"}};
        const Scene scene =
            parseScene(floorScene({{"ka", 0}, {"kd", kd}}, json::array({spot})), "test.json");
        const Image image = test::renderWhittedScene(scene);
        int inside = 0, outside = 0;
        for (int x = 16; x < 33; ++x) {
            const Vec3 q = test::pointOnPlaneY(scene, x, 16, 0.0);
            const double cosTheta = h / std::sqrt(h * h + q.x * q.x + q.z * q.z);
            double cone = 0.0;
            if (cosTheta >= std::cos(radians(cutoff))) {
                if (rule == "lecture") {
                    cone = std::pow(cosTheta, p);
                } else {  // KHR_lights_punctual, "Inner and Outer Cone Angles"
                    const double scale =
                        1.0 / (std::cos(radians(inner)) - std::cos(radians(cutoff)));
                    const double t =
                        std::clamp((cosTheta - std::cos(radians(cutoff))) * scale, 0.0, 1.0);
                    cone = t * t;
                }
            }
            const double got = image.at(x, 16).r;
            if (cone > 0.0) {
                ++inside;
                EXPECT_LT(relativeError(got, kd * intensity * cone * cosTheta), 1e-4)
                    << rule << " x=" << x;
            } else {
                ++outside;
                EXPECT_EQ(got, 0.0) << rule << " x=" << x;
            }
        }
        EXPECT_GT(inside, 3) << rule;
        EXPECT_GT(outside, 3) << rule;
    }
}

// A distant light delivers the same irradiance at any distance: the floor and the top
// of a box 1.5 m closer to the light receive the same Kd E cos(theta).
TEST(WhittedLights, DistantLightSameIrradianceAtAnyDistance) {
    const Vec3 direction(0.3, -1, 0.2);
    const std::string scene =
        floorScene({{"ka", 0}, {"kd", 0.5}},
                   json::array({{{"type", "distant"},
                                 {"direction", {direction.x, direction.y, direction.z}},
                                 {"irradiance", 2}}}),
                   json::array({{{"type", "box"},
                                 {"size", {1.5, 3, 1.5}},
                                 {"material", "m"},
                                 {"transform", {{"translate", {1.6, 0, 1.6}}}}}}));
    const Image image = test::renderWhittedText(scene);
    const double expected = 0.5 * 2.0 / glm::length(direction);
    EXPECT_LT(relativeError(image.at(16, 16).r, expected), 1e-4);  // floor at the origin
    EXPECT_LT(relativeError(image.at(28, 28).r, expected), 1e-4);  // box top, y = 1.5
}

// Width in pixels of the dark run along row y.
int shadowWidth(const Image& image, int y, double threshold) {
    int width = 0;
    for (int x = 0; x < image.width; ++x) width += image.at(x, y).r < threshold;
    return width;
}

// Parallel rays give a shadow with parallel edges: a long tilted bar lit by a distant
// light casts a shadow of the same width at every row; a point light's converges
// (the central projection of two parallel lines not parallel to the floor meets).
TEST(WhittedLights, DistantShadowHasParallelEdges) {
    const json bar = {{"type", "box"},
                      {"size", {0.4, 0.4, 6}},
                      {"material", "blocker"},
                      {"transform", {{"rotate", {15, 0, 0}}, {"translate", {0, 1.5, 0}}}}};
    auto render = [&](const json& light) {
        Scene scene = parseScene(
            floorScene({{"ka", 0}, {"kd", 0.5}}, json::array({light}), json::array({bar})),
            "test.json");
        scene.camera.width = scene.camera.height = 129;
        return test::renderWhittedScene(scene);
    };
    // Rows 30 and 98 look at the floor near the two ends of the bar; the light is slanted
    // enough that the bar never hides its own shadow from the camera.
    const Image distant =
        render({{"type", "distant"}, {"direction", {1.0, -1, -0.4}}, {"irradiance", 1}});
    const double lit = 0.5 / glm::length(Vec3(1.0, -1, -0.4));
    const int top = shadowWidth(distant, 30, 0.5 * lit),
              bottom = shadowWidth(distant, 98, 0.5 * lit);
    EXPECT_GT(top, 5);
    EXPECT_LE(std::abs(top - bottom), 1) << top << " vs " << bottom;

    const Image point = render(pointLight({-1.5, 3, 2.5}, 4.0));
    EXPECT_GT(std::abs(shadowWidth(point, 30, 0.01) - shadowWidth(point, 98, 0.01)), 3);
}

// A point in the shadow of one light still gets the others plus ambient, exactly:
// Ka Ia + Kd I2 cos(theta2) / r2^2 where light 1 is blocked by a sphere.
TEST(WhittedLights, ShadowOfOneLightKeepsTheOthers) {
    const double ia = 0.25, i1 = 3.0, i2 = 2.0, radius = 0.3;
    const Vec3 l1(0.8, 3, 0), l2(-2, 2, 0), centre(0.4, 1.5, 0);
    const Scene scene = parseScene(
        floorScene(
            {{"ka", 0.2}, {"kd", 0.6}},
            {{{"type", "ambient"}, {"intensity", ia}}, pointLight(l1, i1), pointLight(l2, i2)},
            json::array({{{"type", "sphere"},
                          {"center", {centre.x, centre.y, centre.z}},
                          {"radius", radius},
                          {"material", "blocker"}}})),
        "test.json");
    const Image image = test::renderWhittedScene(scene);
    // Closest approach of the segment from -> to to the sphere centre, minus the radius.
    auto clearance = [&](const Vec3& from, const Vec3& to) {
        const Vec3 d = to - from;
        const double s = std::clamp(glm::dot(centre - from, d) / glm::dot(d, d), 0.0, 1.0);
        return glm::length(from + s * d - centre) - radius;
    };
    int checked = 0;
    for (int y = 0; y < 33; ++y) {
        for (int x = 0; x < 33; ++x) {
            const Vec3 p = test::pointOnPlaneY(scene, x, y, 0.0);
            // Clearly seen by the camera and by light 2, clearly hidden from light 1.
            if (clearance(scene.camera.position, p) < 0.05 || clearance(p, l2) < 0.05 ||
                clearance(p, l1) > -0.05)
                continue;
            const Vec3 toL2 = l2 - p;
            const double r2 = glm::length(toL2);
            const double expected = 0.2 * ia + 0.6 * i2 * (toL2.y / r2) / (r2 * r2);
            EXPECT_LT(relativeError(image.at(x, y).r, expected), 1e-4) << x << "," << y;
            ++checked;
        }
    }
    EXPECT_GT(checked, 3);
}

// The physical model: a Lambertian pixel equals rho/pi * I cos(theta) / r^2.
TEST(WhittedLights, PhysicalLambertianIsRhoOverPi) {
    const double rho = 0.7, intensity = 5.0, distance = 2.5, theta = radians(35.0);
    const std::string scene = floorScene(
        {{"ka", 0}, {"kd", rho}},
        json::array(
            {pointLight({distance * std::sin(theta), distance * std::cos(theta), 0}, intensity)}),
        json::array(), "physical");
    const double expected = rho / kPi * intensity * std::cos(theta) / (distance * distance);
    EXPECT_LT(relativeError(test::renderWhittedText(scene).at(16, 16).r, expected), 1e-4);
}

// Mirror: a floor with kd = 0 and mirror reflectance kr shows kr times the background.
TEST(WhittedLights, MirrorReflectsWithItsReflectance) {
    for (double kr : {1.0, 0.5}) {
        json scene = json::parse(floorScene({{"ka", 0}, {"kd", 0}, {"kr", kr}}, json::array()));
        scene["background"] = {0.2, 0.4, 0.6};
        const Color centre = test::renderWhittedText(scene.dump()).at(16, 16);
        EXPECT_NEAR(centre.b, 0.6 * kr, 1e-6) << kr;
        EXPECT_NEAR(centre.r, 0.2 * kr, 1e-6) << kr;
    }
}

}  // namespace
}  // namespace snell
