// Shadow maps against ray-traced shadows: a box on a floor under each light type.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "snell/raster/rasterizer.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

struct ShadowCase {
    const char* name;
    json light;
};

class RasterShadow : public testing::TestWithParam<ShadowCase> {};

// Every pixel where the shadow-mapped image differs from the ray-traced one (by more
// than 1e-3 relative) lies within kBand pixels of an edge of the ray-traced image (a
// shadow boundary or a silhouette): no acne on lit surfaces, no peter-panning gap at
// the box's foot wider than the band, and the shadow has the ray-traced area.
constexpr int kBand = 2;

TEST_P(RasterShadow, MatchesTheRayTracedShadowExceptAtItsEdge) {
    const json scene = {
        {"camera",
         {{"position", {1.5, 4.0, 5.0}},
          {"target", {0, 0.3, 0}},
          {"fov", 45},
          {"width", 160},
          {"height", 120}}},
        {"reflection_model", "lecture"},
        {"materials",
         {{"floor", {{"ka", 0.2}, {"kd", 0.7}}}, {"box", {{"ka", 0.2}, {"kd", {0.3, 0.4, 0.8}}}}}},
        {"objects",
         json::array({{{"type", "quad"}, {"size", {12, 12}}, {"material", "floor"}},
                      {{"type", "box"},
                       {"size", {1, 1.2, 0.8}},
                       {"material", "box"},
                       {"transform", {{"translate", {0, 0.6, 0}}, {"rotate", {0, 25, 0}}}}}})},
        {"lights", json::array({{{"type", "ambient"}, {"intensity", 0.3}}, GetParam().light})}};
    const Scene s = parseScene(scene.dump(), "shadow.json");
    RasterOptions options;
    const RasterResult raster = renderRaster(s, options);
    const Image traced = test::renderWhittedScene(s);
    const int w = traced.width, h = traced.height;

    std::vector<int> edge(static_cast<std::size_t>(w) * h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                if (x + dx >= w || y + dy >= h) continue;
                const double jump =
                    maxComponent(glm::abs(traced.at(x, y) - traced.at(x + dx, y + dy)));
                if (jump > 0.02 * std::max(maxComponent(traced.at(x, y)), 1e-3)) {
                    edge[static_cast<std::size_t>(y) * w + x] = 1;
                    edge[static_cast<std::size_t>(y + dy) * w + x + dx] = 1;
                }
            }
    auto nearEdge = [&](int x, int y) {
        for (int dy = -kBand; dy <= kBand; ++dy)
            for (int dx = -kBand; dx <= kBand; ++dx) {
                const int u = x + dx, v = y + dy;
                if (u >= 0 && v >= 0 && u < w && v < h && edge[static_cast<std::size_t>(v) * w + u])
                    return true;
            }
        return false;
    };
    // The unshadowed floor never falls to the ambient level; "in shadow" is near it.
    const double ambientFloor = 0.3 * 0.2;
    int differing = 0, farFromEdges = 0, shadowTraced = 0, shadowRaster = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Color a = raster.image.at(x, y), b = traced.at(x, y);
            shadowTraced += std::abs(b.r - ambientFloor) < 1e-4;
            shadowRaster += std::abs(a.r - ambientFloor) < 1e-4;
            if (maxComponent(glm::abs(a - b)) <= 1e-3 * std::max(maxComponent(b), 1e-3)) continue;
            ++differing;
            if (!nearEdge(x, y)) ++farFromEdges;
        }
    }
    std::printf(
        "%s: %d of %d pixels differ, %d of them more than %d px from an edge; shadow pixels traced "
        "%d, "
        "raster %d\n",
        GetParam().name, differing, w * h, farFromEdges, kBand, shadowTraced, shadowRaster);
    EXPECT_GT(shadowTraced, 300);  // the shadow is in view
    EXPECT_EQ(farFromEdges, 0);
    EXPECT_NEAR(shadowRaster, shadowTraced, 0.05 * shadowTraced);
}

INSTANTIATE_TEST_SUITE_P(
    Lights, RasterShadow,
    testing::Values(
        ShadowCase{"spot",
                   {{"type", "spot"},
                    {"position", {-2.0, 4.0, -1.0}},
                    {"direction", {0.45, -1.0, 0.25}},
                    {"cutoff", 35},
                    {"exponent", 2},
                    {"intensity", 20}}},
        ShadowCase{"point",
                   {{"type", "point"}, {"position", {-2.0, 3.5, -1.5}}, {"intensity", 15}}},
        ShadowCase{"distant",
                   {{"type", "distant"}, {"direction", {0.6, -1.0, 0.4}}, {"irradiance", 0.8}}}),
    [](const testing::TestParamInfo<ShadowCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// `--interp screen` interpolates intensities linearly in screen space, as the lecture does,
// but must not move the shadows: the shadow-map lookup point is the true surface point in
// both modes. With flat shading (one colour per face, from its centroid) the two modes then
// draw the same image; only pixels whose lookup lands within rounding of the shadow map's
// depth test may differ. A floor of two large triangles seen at a grazing angle makes the
// screen-space position of its points wrong by metres, so a lookup at the screen-interpolated
// point would move the box's shadow by many pixels (measured: 564 pixels differ).
TEST(RasterShadowInterpolation, ScreenInterpolationDoesNotMoveShadows) {
    const nlohmann::json scene = {
        {"camera",
         {{"position", {0, 1.2, 6}}, {"target", {0, 0.3, 0}}, {"width", 160}, {"height", 120}}},
        {"reflection_model", "lecture"},
        {"materials", {{"floor", {{"ka", 0.2}, {"kd", 0.7}}}}},
        {"objects",
         nlohmann::json::array({{{"type", "quad"}, {"size", {40, 40}}, {"material", "floor"}},
                                {{"type", "box"},
                                 {"size", {1, 1, 1}},
                                 {"transform", {{"translate", {0, 0.5, 0}}}}}})},
        {"lights", nlohmann::json::array({{{"type", "point"}, {"position", {2, 4, -1}}}})}};
    const Scene s = parseScene(scene.dump(), "interp.json");
    RasterOptions options;
    options.shading = Shading::Flat;
    options.interpolation = Interpolation::Perspective;
    const Image perspective = renderRaster(s, options).image;
    options.interpolation = Interpolation::Screen;
    const Image screen = renderRaster(s, options).image;
    int differing = 0, shadowed = 0;
    for (int y = 0; y < screen.height; ++y)
        for (int x = 0; x < screen.width; ++x) {
            differing += perspective.at(x, y) != screen.at(x, y);
            // No ambient light: shadowed floor and the black background are exactly 0.
            shadowed += maxComponent(perspective.at(x, y)) == 0.0;
        }
    std::printf(
        "flat shading, screen vs perspective interpolation: %d pixels differ, %d in "
        "shadow\n",
        differing, shadowed);
    EXPECT_GT(shadowed, 200);  // the shadow is in the picture
    EXPECT_LE(differing, 4);   // a few pixels at most, at the shadow's edge
}

// The image and the counts do not depend on the thread count: the rows are cut into a
// different number of bands (8 per thread), the triangles binned in parallel chunks and the
// shadow views' vertices transformed in parallel, and every pixel must still come out with the
// same bits. A dense sphere mesh next to a point light crosses all six cube faces (clipped
// triangles, and clusters of vertices some faces skip), a spot light adds a perspective map.
TEST(RasterThreads, ImageDoesNotDependOnTheThreadCount) {
    const nlohmann::json scene = {
        {"camera",
         {{"position", {0, 1.5, 4.5}}, {"target", {0, 0.8, 0}}, {"width", 160}, {"height", 120}}},
        {"reflection_model", "lecture"},
        {"materials",
         {{"floor", {{"ka", 0.2}, {"kd", 0.7}}},
          {"clay", {{"ka", 0.2}, {"kd", {0.8, 0.35, 0.2}}, {"ks", 0.5}, {"n", 40}}}}},
        {"objects", nlohmann::json::array(
                        {{{"type", "quad"}, {"size", {10, 10}}, {"material", "floor"}},
                         {{"type", "mesh"},
                          {"material", "clay"},
                          {"generate", {{"shape", "sphere"}, {"rings", 40}, {"segments", 81}}},
                          {"transform", {{"translate", {0, 1.0, 0}}}}}})},
        {"lights", nlohmann::json::array({{{"type", "ambient"}, {"intensity", 0.1}},
                                          {{"type", "point"}, {"position", {1.4, 1.6, 0.9}}},
                                          {{"type", "spot"},
                                           {"position", {-2, 4, 2}},
                                           {"direction", {0.45, -1, -0.5}},
                                           {"cutoff", 30}}})}};
    const Scene s = parseScene(scene.dump(), "threads.json");
    RasterOptions options;
    options.shadowMaps.size = 256;
    options.threads = 1;
    const RasterResult one = renderRaster(s, options);
    options.threads = 3;
    const RasterResult three = renderRaster(s, options);
    int differing = 0, dark = 0;
    for (int y = 0; y < one.image.height; ++y)
        for (int x = 0; x < one.image.width; ++x) {
            differing += one.image.at(x, y) != three.image.at(x, y);
            // Floor pixels the two lights miss show only its ambient term, Ka Ia = 0.02.
            dark += std::abs(one.image.at(x, y).r - 0.02) < 1e-6;
        }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(dark, 100);  // shadows are in the picture
    EXPECT_EQ(one.stats.fragments, three.stats.fragments);
    EXPECT_EQ(one.stats.culled, three.stats.culled);
    EXPECT_EQ(one.stats.clipped, three.stats.clipped);
    EXPECT_GT(one.stats.culled, 1000);  // the far half of the sphere's 6400 triangles
}

}  // namespace
}  // namespace snell
