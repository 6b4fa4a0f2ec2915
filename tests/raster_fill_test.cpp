// Rasterization: the scanline fill rule (no gaps, no overlaps on shared edges),
// homogeneous clipping, and the near plane against the ray tracer.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "snell/raster/clip.h"
#include "snell/raster/rasterizer.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

// A square [-1, 1]^2 in the plane z = 0, facing +z, as an n x n grid of quads whose
// interior vertices are jittered (so edges have every slope), 2 triangles each.
json gridMesh(int n, double jitter) {
    json positions = json::array(), indices = json::array();
    std::uint64_t state = 12345;
    auto random = [&] {  // a small LCG: deterministic jitter
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) - 0.5;
    };
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
            if (i > 0 && i < n && j > 0 && j < n) {
                x += jitter * 2.0 / n * random();
                y += jitter * 2.0 / n * random();
            }
            positions.push_back({x, y, 0.0});
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            // Alternate the diagonal so both orientations of shared edges occur.
            if ((i + j) % 2 == 0)
                indices.insert(indices.end(), {a, b, c, a, c, d});
            else
                indices.insert(indices.end(), {a, b, d, b, c, d});
        }
    }
    return {{"type", "mesh"}, {"positions", positions}, {"indices", indices}};
}

Scene squareScene(const json& mesh, int width, int height) {
    const json scene = {{"camera",
                         {{"position", {0.1, -0.05, 3.0}},
                          {"target", {0, 0, 0}},
                          {"fov", 45},
                          {"width", width},
                          {"height", height}}},
                        {"objects", json::array({mesh})},
                        {"lights", json::array({{{"type", "ambient"}, {"intensity", 1.0}}})}};
    return parseScene(scene.dump(), "square.json");
}

RasterResult coverage(const Scene& scene) {
    RasterOptions options;
    options.recordCoverage = true;
    options.shadows = false;
    return renderRaster(scene, options);
}

// Many small triangles sharing edges cover exactly the pixels the two-triangle square
// covers, each exactly once: shared edges are neither skipped nor drawn twice.
TEST(RasterFill, SharedEdgesCoverEachPixelExactlyOnce) {
    const int width = 211, height = 157;
    const Scene fine = squareScene(gridMesh(40, 0.6), width, height);
    const Scene coarse = squareScene(gridMesh(1, 0.0), width, height);
    const RasterResult a = coverage(fine), b = coverage(coarse);
    EXPECT_EQ(fine.objects[0].mesh.triangles.size(), 3200u);
    long long covered = 0, twice = 0, gaps = 0, outside = 0;
    for (std::size_t i = 0; i < a.fragmentCount.size(); ++i) {
        covered += a.fragmentCount[i] > 0;
        twice += a.fragmentCount[i] > 1;
        gaps += b.fragmentCount[i] == 1 && a.fragmentCount[i] == 0;
        outside += b.fragmentCount[i] == 0 && a.fragmentCount[i] > 0;
        ASSERT_LE(b.fragmentCount[i], 1u);
    }
    EXPECT_GT(covered, width * height / 4);
    EXPECT_EQ(twice, 0);
    EXPECT_EQ(gaps, 0);
    EXPECT_EQ(outside, 0);
}

// Triangles that cross the image border are clipped by the frustum planes; the fill
// rule still holds across the clipped edges.
TEST(RasterFill, ClippedAtTheImageBorderStillCoversOnce) {
    Scene scene = squareScene(gridMesh(24, 0.6), 120, 90);
    scene.camera.position = Vec3(0.2, 0.1, 1.2);  // the square overflows the view on every side
    scene.camera.target = Vec3(0.2, 0.1, 0.0);
    const RasterResult r = coverage(scene);
    EXPECT_GT(r.stats.clipped, 0);
    for (std::uint32_t count : r.fragmentCount) ASSERT_EQ(count, 1u);
}

TEST(RasterClip, TriangleAcrossTheNearPlaneBecomesAQuadInsideTheFrustum) {
    ClipPolygon polygon(1);
    const double a0 = 0.0, a1 = 1.0, a2 = 2.0;
    // w = -z_view for a perspective camera; the first vertex is behind the eye (w < 0).
    polygon.add(Vec4(0.0, 0.0, -2.0, -1.0), &a0);
    polygon.add(Vec4(0.2, 0.1, 1.0, 2.0), &a1);
    polygon.add(Vec4(-0.2, 0.3, 1.0, 2.0), &a2);
    std::uint32_t planes = 0;
    for (int i = 0; i < 3; ++i) planes |= clipOutcode(polygon.position(i));
    polygon.clip(planes);
    ASSERT_EQ(polygon.vertexCount(), 4);
    for (int i = 0; i < polygon.vertexCount(); ++i) {
        const Vec4& p = polygon.position(i);
        EXPECT_GE(p.z + p.w, -1e-12) << i;
        EXPECT_GT(p.w, 0.0) << i;
        // The attribute follows the same parameter as the position: here a = 1 + (w - 2) * ...
        const double a = polygon.attributes(i)[0];
        EXPECT_GE(a, 0.0);
        EXPECT_LE(a, 2.0);
    }
}

// A floor that reaches behind the camera crosses the near plane (and the eye plane,
// w = 0): after homogeneous clipping the raster image equals the ray-traced one.
TEST(RasterFill, NearPlaneClippingMatchesTheRayTracer) {
    const json sceneJson = {
        {"camera",
         {{"position", {0.3, 1.0, 0.0}},
          {"target", {0.0, 0.6, -4.0}},
          {"fov", 50},
          {"width", 96},
          {"height", 72}}},
        {"reflection_model", "lecture"},
        {"materials", {{"floor", {{"ka", 0.2}, {"kd", 0.6}, {"ks", 0.3}, {"n", 8}}}}},
        {"objects", json::array({{{"type", "quad"},
                                  {"size", {8, 30}},
                                  {"material", "floor"},
                                  {"transform", {{"rotate", {0, 20, 0}}}}}})},
        {"lights", json::array({{{"type", "ambient"}, {"intensity", 0.5}},
                                {{"type", "point"}, {"position", {1, 3, -2}}, {"intensity", 6}}})}};
    const Scene scene = parseScene(sceneJson.dump(), "near.json");
    RasterOptions options;
    options.zNear =
        0.5;  // the floor under the camera starts 1 m below the eye: it crosses this plane
    options.shadows = false;
    options.recordCoverage = true;
    const RasterResult raster = renderRaster(scene, options);
    const Image traced = test::renderWhittedScene(scene);
    EXPECT_GT(raster.stats.clipped, 0);
    // Compare every pixel whose 3x3 neighbourhood is all floor in the raster image: the
    // outline of the finite quad is a silhouette, where one sample per pixel may differ.
    auto floorAt = [&](int x, int y) {
        return raster.objectIds[static_cast<std::size_t>(y) * traced.width + x] == 0;
    };
    int compared = 0, differing = 0;
    double worst = 0.0;
    for (int y = 1; y + 1 < traced.height; ++y) {
        for (int x = 1; x + 1 < traced.width; ++x) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) interior = interior && floorAt(x + dx, y + dy);
            if (!interior) continue;
            const Color a = raster.image.at(x, y), b = traced.at(x, y);
            const double d = maxComponent(glm::abs(a - b)) / std::max(maxComponent(b), 1e-3);
            worst = std::max(worst, d);
            ++compared;
            differing += d > 1e-4;
        }
    }
    EXPECT_GT(compared, traced.width * traced.height / 3);
    EXPECT_EQ(differing, 0) << "worst relative difference " << worst << " over " << compared
                            << " pixels";
}

}  // namespace
}  // namespace snell
