#include "snell/accel/refine.h"

#include <algorithm>

namespace snell {

namespace {

// Ray-sphere roots with the cancellation-free discriminant of Haines et al.,
// "Precision Improvements for Ray/Sphere Intersection" (Ray Tracing Gems, ch. 7).
double sphereDistance(const Sphere& s, const Vec3& o, const Vec3& d, double tApprox) {
    const Vec3 f = o - s.center;
    const double b = -glm::dot(f, d);
    const Vec3 closest = f + b * d;  // from the centre to the point of closest approach
    const double discriminant = s.radius * s.radius - glm::dot(closest, closest);
    if (discriminant < 0.0) return b;  // Embree grazed it in float: take the tangent point
    const double q = b + std::copysign(std::sqrt(discriminant), b);
    const double c = glm::dot(f, f) - s.radius * s.radius;
    const double t0 = q != 0.0 ? c / q : 0.0;
    const double t1 = q;
    return std::abs(t0 - tApprox) < std::abs(t1 - tApprox) ? t0 : t1;
}

double planeDistance(const Vec3& n, const Vec3& pointOnPlane, const Vec3& o, const Vec3& d,
                     double tApprox) {
    const double denom = glm::dot(n, d);
    if (denom == 0.0) return tApprox;
    return glm::dot(n, pointOnPlane - o) / denom;
}

// Box face k: axis k / 2, negative side for even k (the order of tessellateBox).
Vec3 boxFaceNormal(const Box& box, int face) {
    return (face % 2 == 0 ? -1.0 : 1.0) * box.axes[face / 2];
}

}  // namespace

double refineDistance(const Object& object, int primitive, const Vec3& origin, const Vec3& dir,
                      double tApprox) {
    switch (object.shape) {
        case ShapeType::Sphere:
            return sphereDistance(object.sphere, origin, dir, tApprox);
        case ShapeType::Box: {
            const int face = primitive / 2;
            const Vec3 n = boxFaceNormal(object.box, face);
            // Relative to the box centre, so a box far from the origin keeps its digits.
            const double denom = glm::dot(n, dir);
            if (denom == 0.0) return tApprox;
            return (object.box.halfExtents[face / 2] - glm::dot(n, origin - object.box.center)) /
                   denom;
        }
        case ShapeType::Quad:
            return planeDistance(glm::cross(object.quad.edgeU, object.quad.edgeV),
                                 object.quad.corner, origin, dir, tApprox);
        case ShapeType::Mesh: {
            const glm::uvec3 tri = object.mesh.triangles[static_cast<std::size_t>(primitive)];
            const Vec3& v0 = object.mesh.positions[tri.x];
            const Vec3 n =
                glm::cross(object.mesh.positions[tri.y] - v0, object.mesh.positions[tri.z] - v0);
            return planeDistance(n, v0, origin, dir, tApprox);
        }
    }
    return tApprox;
}

SurfaceHit refineHit(const Scene& scene, const Vec3& origin, const Vec3& dir, const RayHit& hit) {
    const Object& object = scene.objects[static_cast<std::size_t>(hit.object)];
    SurfaceHit s;
    s.object = hit.object;
    s.primitive = hit.primitive;
    s.material = object.material;
    s.t = refineDistance(object, hit.primitive, origin, dir, hit.t);
    s.p = origin + s.t * dir;
    s.pSmooth = s.p;
    switch (object.shape) {
        case ShapeType::Sphere: {
            s.ng = glm::normalize(s.p - object.sphere.center);
            s.ns = s.ng;
            s.featureSize = object.sphere.radius;
            break;
        }
        case ShapeType::Box: {
            const int face = hit.primitive / 2;
            s.ng = boxFaceNormal(object.box, face);
            s.ns = s.ng;
            s.featureSize = 2.0 * std::max({object.box.halfExtents.x, object.box.halfExtents.y,
                                            object.box.halfExtents.z});
            break;
        }
        case ShapeType::Quad: {
            const Quad& q = object.quad;
            s.ng = glm::normalize(glm::cross(q.edgeU, q.edgeV));
            s.ns = s.ng;
            s.featureSize = std::max(glm::length(q.edgeU), glm::length(q.edgeV));
            break;
        }
        case ShapeType::Mesh: {
            const Mesh& m = object.mesh;
            const glm::uvec3 tri = m.triangles[static_cast<std::size_t>(hit.primitive)];
            const Vec3 &v0 = m.positions[tri.x], &v1 = m.positions[tri.y], &v2 = m.positions[tri.z];
            const Vec3 e1 = v1 - v0, e2 = v2 - v0;
            const Vec3 n = glm::cross(e1, e2);
            s.ng = glm::normalize(n);
            // Barycentrics of the exact hit point, in double.
            const Vec3 local = s.p - v0;
            const double invArea2 = 1.0 / glm::dot(n, n);
            const double b1 = glm::dot(glm::cross(local, e2), n) * invArea2;
            const double b2 = glm::dot(glm::cross(e1, local), n) * invArea2;
            const double b0 = 1.0 - b1 - b2;
            if (!m.normals.empty()) {
                const Vec3 ns =
                    b0 * m.normals[tri.x] + b1 * m.normals[tri.y] + b2 * m.normals[tri.z];
                s.ns = glm::length(ns) > 0.0 ? glm::normalize(ns) : s.ng;
                if (glm::dot(s.ns, s.ng) < 0.0) s.ns = -s.ns;
                // Hanika's tangent-plane point: relative to the hit (not absolute), so
                // it keeps its digits far from the origin.
                auto lift = [&](const Vec3& v, const Vec3& vn) {
                    return -glm::dot(s.p - v, vn) * vn;  // from p to its tangent-plane projection
                };
                const Vec3 lifted = b0 * lift(v0, m.normals[tri.x]) +
                                    b1 * lift(v1, m.normals[tri.y]) +
                                    b2 * lift(v2, m.normals[tri.z]);
                s.pSmooth = s.p + lifted;
            } else {
                s.ns = s.ng;
            }
            s.barycentric = {b1, b2};
            // One square root: sqrt is monotonic and correctly rounded, so this is the
            // longest edge's length to the bit.
            const Vec3 e3 = v2 - v1;
            s.featureSize =
                std::sqrt(std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(e3, e3)}));
            break;
        }
    }
    return s;
}

Vec2 surfaceUv(const Object& object, const SurfaceHit& hit) {
    switch (object.shape) {
        case ShapeType::Sphere: {  // as tessellateSphere
            const double theta = std::acos(std::clamp(hit.ng.y, -1.0, 1.0));
            double phi = std::atan2(-hit.ng.z, hit.ng.x);
            if (phi < 0.0) phi += 2.0 * kPi;
            return {phi / (2.0 * kPi), 1.0 - theta / kPi};
        }
        case ShapeType::Box: {
            const int axis = hit.primitive / 4;
            const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
            const Vec3 local = hit.p - object.box.center;
            return {0.5 + 0.5 * glm::dot(local, object.box.axes[ua]) / object.box.halfExtents[ua],
                    0.5 + 0.5 * glm::dot(local, object.box.axes[va]) / object.box.halfExtents[va]};
        }
        case ShapeType::Quad: {
            const Quad& q = object.quad;
            const Vec3 local = hit.p - q.corner;
            return {glm::dot(local, q.edgeU) / glm::dot(q.edgeU, q.edgeU),
                    glm::dot(local, q.edgeV) / glm::dot(q.edgeV, q.edgeV)};
        }
        case ShapeType::Mesh: {
            const Mesh& m = object.mesh;
            if (m.uvs.empty()) return hit.barycentric;
            const glm::uvec3 tri = m.triangles[static_cast<std::size_t>(hit.primitive)];
            const double b1 = hit.barycentric.x, b2 = hit.barycentric.y;
            return (1.0 - b1 - b2) * m.uvs[tri.x] + b1 * m.uvs[tri.y] + b2 * m.uvs[tri.z];
        }
    }
    return {0.0, 0.0};
}

}  // namespace snell
