#pragma once
// The scene as triangles for the rasterizer: analytic shapes are tessellated, meshes
// are taken as they are, and vertex normals are given or computed by averaging.
//
// Conventions (DESIGN.md): world space, metres; face normals point out of the object
// (counter-clockwise winding seen from outside); vertex normals are unit shading
// normals, separate from the face normal.
#include <iosfwd>
#include <vector>

#include "snell/scene/scene.h"

namespace snell {

// Where vertex normals come from.
enum class VertexNormals {
    FromMesh,  // the mesh's own normals when it has them (tessellated spheres: exact), else Average
    Average,   // the lecture's N_v = (N_1 + ... + N_k) / k over the faces at the vertex, normalised
    AreaWeighted,   // each face normal weighted by its area
    AngleWeighted,  // each face normal weighted by its angle at the vertex (Thürmer & Wüthrich
                    // 1998)
};

struct TessellationOptions {
    int sphereRings = 32;     // UV-sphere rings of an analytic sphere, >= 2
    int sphereSegments = 64;  // UV-sphere segments of an analytic sphere, >= 3
    VertexNormals normals = VertexNormals::FromMesh;
    double creaseAngle =
        radians(60.0);  // faces meeting at more than this keep separate normals, radians
};

struct RasterMesh {
    int object = -1;   // index into Scene::objects
    int material = 0;  // index into Scene::materials
    bool closed =
        false;  // a closed surface (sphere, box, or a mesh whose every edge has two faces)
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // per vertex, unit
    std::vector<Vec2> uvs;      // per vertex, the shape's parameterisation; empty if it has none
    std::vector<std::vector<Vec2>> extraUvs;  // per vertex, as Mesh::extraUvs
    // per vertex, as Mesh::tangents (normal maps); empty unless the mesh has them
    std::vector<Vec4> tangents;
    std::vector<Color> colors;  // per vertex, Mesh::colors; empty if it has none
    std::vector<glm::uvec3> triangles;
    std::vector<Vec3> faceNormals;  // per triangle, unit, from the winding
};

// Vertex normals for a triangle list by averaging face normals (`weighting` is not
// FromMesh). Vertices at the same position are welded first, so a mesh that repeats
// vertices still averages across its faces; a face contributes to a corner only when
// its normal is within `creaseAngle` of that corner's face, so box edges stay sharp.
// The result has one vertex per distinct (position, normal, uvs, colour); `uvs`, `extraUvs`
// and `colors` (one per position, or empty) are carried to the vertices.
RasterMesh averageVertexNormals(const std::vector<Vec3>& positions,
                                const std::vector<glm::uvec3>& triangles, VertexNormals weighting,
                                double creaseAngle, const std::vector<Vec2>& uvs = {},
                                const std::vector<Color>& colors = {},
                                const std::vector<std::vector<Vec2>>& extraUvs = {});

// Whether every edge (after welding equal positions) is shared by exactly two faces
// that traverse it in opposite directions.
bool isClosedSurface(const std::vector<Vec3>& positions, const std::vector<glm::uvec3>& triangles);

std::vector<RasterMesh> tessellateScene(const Scene& scene, const TessellationOptions& options);

const char* toString(VertexNormals);

}  // namespace snell
