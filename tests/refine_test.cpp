// Exact hit refinement (accel/refine.h) against closed forms.
#include "snell/accel/refine.h"

#include <gtest/gtest.h>

namespace snell {
namespace {

// A sphere 1e5 m from the origin: the refined distance is the analytic root, to double
// rounding of the inputs (Haines et al., Ray Tracing Gems ch. 7), whatever float t Embree gave.
TEST(Refine, SphereDistanceIsTheAnalyticRoot) {
    Object sphere;
    sphere.shape = ShapeType::Sphere;
    sphere.sphere = {Vec3(1e5, 2.0, -3.0), 0.25};
    const Vec3 origin(1e5 - 10.0, 2.1, -3.0), dir(1.0, 0.0, 0.0);
    // Along x through a chord at height 0.1: t = 10 -+ sqrt(0.25^2 - 0.1^2).
    const double half = std::sqrt(0.25 * 0.25 - 0.1 * 0.1);
    EXPECT_NEAR(refineDistance(sphere, 0, origin, dir, 9.8), 10.0 - half, 1e-12);
    EXPECT_NEAR(refineDistance(sphere, 0, origin, dir, 10.2), 10.0 + half, 1e-12);
}

// surfaceUv follows the tessellation's texture coordinates: a UV sphere's vertices and a
// quad's corners.
TEST(Refine, SurfaceUvMatchesTessellation) {
    Object sphere;
    sphere.shape = ShapeType::Sphere;
    sphere.sphere = {Vec3(0.0), 2.0};
    const Mesh mesh = tessellateSphere(sphere.sphere, 6, 12);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const double v = mesh.uvs[i].y;
        if (v == 0.0 || v == 1.0) continue;  // poles: u is arbitrary
        SurfaceHit hit;
        hit.p = mesh.positions[i];
        hit.ng = mesh.normals[i];
        const Vec2 uv = surfaceUv(sphere, hit);
        EXPECT_NEAR(uv.y, v, 1e-12) << i;
        EXPECT_NEAR(std::fmod(uv.x + 1.0 - mesh.uvs[i].x + 0.5, 1.0), 0.5, 1e-12)
            << i;  // u wraps at 1
    }
    Object quad;
    quad.shape = ShapeType::Quad;
    SurfaceHit corner;
    corner.p = quad.quad.corner + quad.quad.edgeU;
    EXPECT_EQ(surfaceUv(quad, corner), Vec2(1.0, 0.0));
}

}  // namespace
}  // namespace snell
