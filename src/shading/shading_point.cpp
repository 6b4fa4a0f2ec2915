#include "snell/shading/shading_point.h"

namespace snell {

namespace {

// dp/du and dp/dv of a triangle from its edges and their uv extents (pbrt-v4,
// Triangle::InteractionFromIntersection) for any quantity q with edge differences e1, e2;
// false when the uv map of the triangle is degenerate.
bool triangleDerivatives(const Vec3& e1, const Vec3& e2, const Vec2& duv1, const Vec2& duv2,
                         Vec3& dqdu, Vec3& dqdv) {
    const double det = duv1.x * duv2.y - duv1.y * duv2.x;
    if (!(std::abs(det) > 1e-300)) return false;
    const double inv = 1.0 / det;
    dqdu = (duv2.y * e1 - duv1.y * e2) * inv;
    dqdv = (duv1.x * e2 - duv2.x * e1) * inv;
    return true;
}

}  // namespace

void computeSurfaceFrame(const Object& object, const SurfaceHit& hit, ShadingPoint& point) {
    point.uv = surfaceUv(object, hit);
    switch (object.shape) {
        case ShapeType::Sphere: {
            // p = c + r (sin t cos f, cos t, -sin t sin f), u = f / 2 pi, v = 1 - t / pi.
            const double r = object.sphere.radius;
            const Vec3 n = hit.ng;
            const double sinTheta = std::sqrt(std::max(0.0, n.x * n.x + n.z * n.z));
            const double phi = 2.0 * kPi * point.uv.x;
            const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
            point.dpdu = 2.0 * kPi * r * Vec3(-sinTheta * sinPhi, 0.0, -sinTheta * cosPhi);
            point.dpdv = -kPi * r * Vec3(n.y * cosPhi, -sinTheta, -n.y * sinPhi);
            point.dndu = point.dpdu / r;
            point.dndv = point.dpdv / r;
            break;
        }
        case ShapeType::Box: {
            const int axis = hit.primitive / 4;
            const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
            point.dpdu = 2.0 * object.box.halfExtents[ua] * object.box.axes[ua];
            point.dpdv = 2.0 * object.box.halfExtents[va] * object.box.axes[va];
            point.dndu = point.dndv = Vec3(0.0);
            break;
        }
        case ShapeType::Quad:
            point.dpdu = object.quad.edgeU;
            point.dpdv = object.quad.edgeV;
            point.dndu = point.dndv = Vec3(0.0);
            break;
        case ShapeType::Mesh: {
            const Mesh& m = object.mesh;
            const glm::uvec3 tri = m.triangles[static_cast<std::size_t>(hit.primitive)];
            const Vec3 e1 = m.positions[tri.y] - m.positions[tri.x];
            const Vec3 e2 = m.positions[tri.z] - m.positions[tri.x];
            Vec2 duv1(1.0, 0.0), duv2(0.0, 1.0);  // without uvs, uv = the barycentrics
            if (!m.uvs.empty()) {
                duv1 = m.uvs[tri.y] - m.uvs[tri.x];
                duv2 = m.uvs[tri.z] - m.uvs[tri.x];
            }
            if (!triangleDerivatives(e1, e2, duv1, duv2, point.dpdu, point.dpdv)) {
                const Frame f = Frame::fromNormal(hit.ng);  // any tangent frame
                point.dpdu = f.s;
                point.dpdv = f.t;
            }
            point.dndu = point.dndv = Vec3(0.0);
            if (!m.normals.empty())
                triangleDerivatives(m.normals[tri.y] - m.normals[tri.x],
                                    m.normals[tri.z] - m.normals[tri.x], duv1, duv2, point.dndu,
                                    point.dndv);
            break;
        }
    }
    point.hasSurfaceFrame = true;
}

}  // namespace snell
