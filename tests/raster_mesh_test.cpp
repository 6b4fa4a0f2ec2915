// Vertex normals for the rasterizer: the lecture's averaging, weights and crease angle.
#include <gtest/gtest.h>

#include "snell/raster/raster_mesh.h"

namespace snell {
namespace {

// A regular octahedron: every vertex has four faces, symmetric about the vertex axis,
// so any of the averages gives the vertex direction itself.
struct Octahedron {
    std::vector<Vec3> positions{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    std::vector<glm::uvec3> triangles{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                      {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
};

TEST(RasterMesh, AveragedNormalsOfAnOctahedronPointAlongItsVertices) {
    const Octahedron o;
    for (VertexNormals w :
         {VertexNormals::Average, VertexNormals::AreaWeighted, VertexNormals::AngleWeighted}) {
        const RasterMesh m = averageVertexNormals(o.positions, o.triangles, w, radians(180.0));
        ASSERT_EQ(m.positions.size(), 6u) << toString(w);  // one normal per vertex: nothing split
        for (std::size_t i = 0; i < m.positions.size(); ++i)
            EXPECT_NEAR(glm::length(m.normals[i] - glm::normalize(m.positions[i])), 0.0, 1e-12)
                << toString(w);
        for (std::size_t f = 0; f < m.faceNormals.size(); ++f) {  // unit, pointing out
            const glm::uvec3 t = m.triangles[f];
            const Vec3 centroid = m.positions[t.x] + m.positions[t.y] + m.positions[t.z];
            EXPECT_NEAR(glm::dot(m.faceNormals[f], glm::normalize(centroid)), 1.0, 1e-12);
        }
    }
}

// Faces of the octahedron meet at 109.5 degrees (normals 70.5 degrees apart): under a
// 60-degree crease angle every corner keeps its own face normal, as box faces do.
TEST(RasterMesh, CreaseAngleKeepsFacesFlat) {
    const Octahedron o;
    const RasterMesh m =
        averageVertexNormals(o.positions, o.triangles, VertexNormals::Average, radians(60.0));
    EXPECT_EQ(m.positions.size(), 24u);
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(glm::length(m.normals[m.triangles[f][c]] - m.faceNormals[f]), 0.0, 1e-12);
}

// A corner where two faces of different areas meet: area weighting leans toward the
// larger face; the lecture's plain average does not.
TEST(RasterMesh, AreaWeightingFavoursTheLargerFace) {
    // Two triangles sharing the edge (0,0,0)-(0,1,0): one in the plane z = 0 (normal +z,
    // area 0.5), one folded up to the plane x = 0 (normal +x, area 2).
    const std::vector<Vec3> p{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 4}};
    const std::vector<glm::uvec3> t{{0, 2, 1}, {0, 1, 3}};
    const RasterMesh plain = averageVertexNormals(p, t, VertexNormals::Average, radians(180.0));
    const RasterMesh area = averageVertexNormals(p, t, VertexNormals::AreaWeighted, radians(180.0));
    const Vec3 nPlain = plain.normals[plain.triangles[0][0]],
               nArea = area.normals[area.triangles[0][0]];
    EXPECT_NEAR(nPlain.x, nPlain.z, 1e-12);  // (N_1 + N_2) / 2, normalised
    EXPECT_NEAR(nPlain.x, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(nArea.x / nArea.z, 4.0, 1e-9);  // weights 2 : 0.5
}

TEST(RasterMesh, ClosedSurfacesAreDetected) {
    const Octahedron o;
    EXPECT_TRUE(isClosedSurface(o.positions, o.triangles));
    std::vector<glm::uvec3> open(o.triangles.begin(), o.triangles.end() - 1);
    EXPECT_FALSE(isClosedSurface(o.positions, open));
    const Mesh sphere = tessellateSphere(Sphere{}, 6, 12);  // seam and poles repeat positions
    EXPECT_TRUE(isClosedSurface(sphere.positions, sphere.triangles));
    const Mesh quad = tessellateQuad(Quad{});
    EXPECT_FALSE(isClosedSurface(quad.positions, quad.triangles));
}

}  // namespace
}  // namespace snell
