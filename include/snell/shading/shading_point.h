#pragma once
// What every renderer knows about the surface point it shades, in one struct: the
// tracer builds it from an exact hit (accel/refine.h), the rasterizer from its
// interpolated vertex attributes. Materials, textures and the direct-lighting rule
// read only this.
//
// Conventions (docs/design.md): ng is the geometric normal, unit, pointing out of the
// object; ns the shading normal (interpolated or exact), unit, on the same side as ng.
// Only ng decides which side of the surface a direction is on; `front` says whether the
// viewer (wo) is on the side ng points to. uv follows the shape's parameterisation
// (surfaceFrame below); dpdu, dpdv are the derivatives of the position with respect to
// it, dndu, dndv those of the shading normal. A relief (shading/relief.h) bends ns after the
// point is made; ng, front and the side rule never see it.
#include <array>

#include "snell/accel/refine.h"
#include "snell/textures/footprint.h"

namespace snell {

struct ShadingPoint {
    Vec3 p{0.0};   // world space, metres
    Vec3 ng{0.0};  // geometric normal, outward
    Vec3 ns{0.0};  // shading normal, on ng's side
    // Hanika's point on the smooth surface the vertex normals describe (SurfaceHit), for
    // shadow-ray origins; equal to p unless `smooth`.
    Vec3 pSmooth{0.0};
    // ns varies over the face (vertex normals): the shading normal alone says whether a
    // light is above the surface (the terminator rule, shading/direct_light.h).
    bool smooth = false;
    bool front = true;         // wo on the side ng points to
    Color vertexColor{1.0};    // the mesh's interpolated vertex colour (Mesh::colors), else 1
    double vertexAlpha = 1.0;  // the mesh's interpolated vertex alpha (Mesh::alphas), else 1
    // Set only when hasSurfaceFrame (left uninitialised otherwise: every hit makes one).
    Vec2 uv;
    Vec3 dpdu, dpdv;
    Vec3 dndu, dndv;
    bool hasSurfaceFrame = false;  // uv and the derivatives were computed
    // A mesh's interpolated vertex tangent (Mesh::tangents: xyz along +u, w the handedness),
    // when it has them: the normal map's frame. Else the frame comes from dpdu, dpdv.
    Vec4 tangent{0.0};
    bool hasTangent = false;
    // ns before a bump or normal map bent it; `bumped` turns on the shadow-terminator
    // factor of shading/relief.h in evalBsdf.
    Vec3 nsBase{0.0};
    bool bumped = false;
    UvFootprint footprint;
    // uv sets after the first (Mesh::extraUvs), set only with the surface frame: set k's uv
    // at the point and its derivative with respect to set 0's, d(uv_k) = fromUv0 d(uv), which
    // maps the footprint (textureLookupPoint).
    struct ExtraUv {
        Vec2 uv{0.0};
        glm::dmat2 fromUv0{1.0};
    };
    std::array<ExtraUv, kMaxUvSets - 1> extraUvs{};
    int uvSets = 1;  // sets with a uv here: 1 + those of extraUvs filled
    double featureSize = 0.0;  // size of the primitive, metres (ray offsets)
    double clearance = 0.0;    // SurfaceHit::clearance: coincident surfaces in front of p
    int object = -1;
    int primitive = 0;
    int material = 0;

    // The geometric and shading normals on the viewer's side.
    Vec3 sideNormal() const { return front ? ng : -ng; }
    Vec3 shadingNormal() const { return front ? ns : -ns; }
};

void computeSurfaceFrame(const Object& object, const SurfaceHit& hit, ShadingPoint& point);

// The shading point of an exact hit seen from wo. uv and its derivatives are computed only
// when `withSurfaceFrame` (the plan says whether a material reads them): the sphere's cost
// an acos and an atan2 per hit. Inline: it runs at every hit.
inline ShadingPoint makeShadingPoint(const Scene& scene, const SurfaceHit& hit, const Vec3& wo,
                                     bool withSurfaceFrame) {
    ShadingPoint s;
    s.p = hit.p;
    s.ng = hit.ng;
    s.ns = hit.ns;
    s.pSmooth = hit.pSmooth;
    s.smooth = hit.pSmooth != hit.p;
    s.front = glm::dot(hit.ng, wo) >= 0.0;
    s.featureSize = hit.featureSize;
    s.clearance = hit.clearance;
    s.object = hit.object;
    s.primitive = hit.primitive;
    s.material = hit.material;
    const Object& object = scene.objects[static_cast<std::size_t>(hit.object)];
    if (object.shape == ShapeType::Mesh) {
        s.vertexColor = meshVertexColor(object.mesh, hit.primitive, hit.barycentric);
        if (!object.mesh.alphas.empty())
            s.vertexAlpha = meshVertexAlpha(object.mesh, hit.primitive, hit.barycentric);
    }
    if (withSurfaceFrame) computeSurfaceFrame(object, hit, s);
    return s;
}

// The uv and footprint a texture reads at a point: those of its uv set (TextureSpec::uvSet),
// set 0's when the point has no such set.
struct TextureUv {
    Vec2 uv;
    UvFootprint footprint;
};
TextureUv textureLookupPoint(const ShadingPoint& point, int uvSet);

// One triangle of a mesh as the surface frame needs it.
struct TriangleAttributes {
    std::array<Vec3, 3> positions{};
    std::array<Vec2, 3> uvs{};  // unused when !hasUvs: uv is then the barycentrics (b1, b2)
    // the mesh's further uv sets (Mesh::extraUvs), `extraUvSets` of them
    std::array<std::array<Vec2, 3>, kMaxUvSets - 1> extraUvs{};
    int extraUvSets = 0;
    std::array<Vec3, 3> normals{};
    std::array<Vec4, 3> tangents{};
    bool hasUvs = false, hasNormals = false, hasTangents = false;
};

// The barycentrics (b1, b2) of p (on or near the triangle's plane), in double.
Vec2 triangleBarycentric(const std::array<Vec3, 3>& positions, const Vec3& p);

// uv, dpdu, dpdv, dndu, dndv (and the tangent, when the triangle has them) at barycentrics
// (b1, b2) of a triangle with normal ng: the tracer's mesh hits and the rasterizer's
// fragments both use this.
void triangleSurfaceFrame(const TriangleAttributes& triangle, const Vec2& barycentric,
                          const Vec3& ng, ShadingPoint& point);

// uv, dpdu, dpdv, dndu, dndv of `point` on `object` (point.p, primitive and, for meshes,
// the barycentrics in `hit`). Spheres: u = phi / 2 pi with phi = atan2(-z, x) around +y,
// v = 1 - theta / pi from the +y pole; boxes: per face, the face's next two axes;
// quads: along edgeU and edgeV from the corner; meshes: their uvs, else the barycentrics.
void computeSurfaceFrame(const Object& object, const SurfaceHit& hit, ShadingPoint& point);

}  // namespace snell
