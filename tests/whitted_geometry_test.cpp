// Geometry robustness in the Whitted tracer: coplanar triangles of one surface shade as
// one surface, in the image as well as at their shared edges.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

// A 4 x 4 m floor as one quad, and as a 16 x 16 grid of coplanar triangles (many shared
// edges and vertices under the camera), lit by a point and a spot light: every pixel must
// agree to float32 rounding. A leak at an edge would show the background (0), a wrong
// face the wrong normal; either differs by far more than 1e-5.
TEST(WhittedGeometry, CoplanarTrianglesShadeAsOneSurface) {
    auto scene = [](const json& floor) {
        return json{
            {"camera",
             {{"position", {0.3, 3, 2.5}}, {"target", {0, 0, 0}}, {"width", 96}, {"height", 72}}},
            {"materials", {{"m", {{"ka", 0.1}, {"kd", 0.6}, {"ks", 0.4}, {"n", 20}}}}},
            {"objects", json::array({floor})},
            {"lights", json::array({{{"type", "ambient"}, {"intensity", 0.2}},
                                    {{"type", "point"}, {"position", {1, 2, 1}}, {"intensity", 3}},
                                    {{"type", "spot"},
                                     {"position", {-1, 3, 0}},
                                     {"direction", {0.3, -1, 0}},
                                     {"cutoff", 40},
                                     {"intensity", 5}}})}}
            .dump();
    };
    json positions = json::array(), indices = json::array();
    constexpr int kCells = 16;
    for (int j = 0; j <= kCells; ++j)
        for (int i = 0; i <= kCells; ++i)
            positions.push_back({-2.0 + 4.0 * i / kCells, 0.0, -2.0 + 4.0 * j / kCells});
    for (int j = 0; j < kCells; ++j) {
        for (int i = 0; i < kCells; ++i) {
            const int a = j * (kCells + 1) + i, b = a + 1, c = a + kCells + 1, d = c + 1;
            for (int v : {a, c, b, b, c, d}) indices.push_back(v);  // counter-clockwise from +y
        }
    }
    const Image one =
        test::renderWhittedText(scene({{"type", "quad"}, {"size", {4, 4}}, {"material", "m"}}));
    const Image grid = test::renderWhittedText(scene(
        {{"type", "mesh"}, {"positions", positions}, {"indices", indices}, {"material", "m"}}));
    int floorPixels = 0;
    for (int y = 0; y < one.height; ++y) {
        for (int x = 0; x < one.width; ++x) {
            const Color a = one.at(x, y), b = grid.at(x, y);
            floorPixels += a.r > 0.0;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(a[c], b[c], 1e-5 * std::max(1.0, a[c])) << x << "," << y;
        }
    }
    EXPECT_GT(floorPixels, one.width * one.height / 3);
}

}  // namespace
}  // namespace snell
