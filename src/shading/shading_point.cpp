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

Vec2 triangleBarycentric(const std::array<Vec3, 3>& positions, const Vec3& p) {
    const Vec3 e1 = positions[1] - positions[0], e2 = positions[2] - positions[0];
    const Vec3 n = glm::cross(e1, e2);
    const double invArea2 = 1.0 / glm::dot(n, n);
    const Vec3 local = p - positions[0];
    return {glm::dot(glm::cross(local, e2), n) * invArea2,
            glm::dot(glm::cross(e1, local), n) * invArea2};
}

void triangleSurfaceFrame(const TriangleAttributes& t, const Vec2& barycentric, const Vec3& ng,
                          ShadingPoint& point) {
    const double b1 = barycentric.x, b2 = barycentric.y, b0 = 1.0 - b1 - b2;
    point.uv = t.hasUvs ? b0 * t.uvs[0] + b1 * t.uvs[1] + b2 * t.uvs[2] : barycentric;
    const Vec3 e1 = t.positions[1] - t.positions[0], e2 = t.positions[2] - t.positions[0];
    Vec2 duv1(1.0, 0.0), duv2(0.0, 1.0);  // without uvs, uv = the barycentrics
    if (t.hasUvs) {
        duv1 = t.uvs[1] - t.uvs[0];
        duv2 = t.uvs[2] - t.uvs[0];
    }
    if (!triangleDerivatives(e1, e2, duv1, duv2, point.dpdu, point.dpdv)) {
        const Frame f = Frame::fromNormal(ng);  // any tangent frame
        point.dpdu = f.s;
        point.dpdv = f.t;
    }
    point.dndu = point.dndv = Vec3(0.0);
    if (t.hasNormals)
        triangleDerivatives(t.normals[1] - t.normals[0], t.normals[2] - t.normals[0], duv1, duv2,
                            point.dndu, point.dndv);
    // Further uv sets: their uv, and their derivative along dpdu and dpdv (set 0's du, dv),
    // through the barycentrics of those directions in the triangle's plane.
    point.uvSets = 1 + t.extraUvSets;
    if (t.extraUvSets > 0) {
        const Vec3 n = glm::cross(e1, e2);
        const double invArea2 = 1.0 / glm::dot(n, n);
        const auto barycentricOf = [&](const Vec3& d) {
            return Vec2(glm::dot(glm::cross(d, e2), n), glm::dot(glm::cross(e1, d), n)) * invArea2;
        };
        const Vec2 alongU = barycentricOf(point.dpdu), alongV = barycentricOf(point.dpdv);
        for (int k = 0; k < t.extraUvSets; ++k) {
            const std::array<Vec2, 3>& uvs = t.extraUvs[static_cast<std::size_t>(k)];
            const glm::dmat2 edges(uvs[1] - uvs[0], uvs[2] - uvs[0]);  // columns: d/db1, d/db2
            ShadingPoint::ExtraUv& extra = point.extraUvs[static_cast<std::size_t>(k)];
            extra.uv = b0 * uvs[0] + b1 * uvs[1] + b2 * uvs[2];
            extra.fromUv0 = glm::dmat2(edges * alongU, edges * alongV);
            if (!std::isfinite(invArea2)) extra.fromUv0 = glm::dmat2(0.0);
        }
    }
    point.hasTangent = t.hasTangents;
    if (t.hasTangents) {
        // The handedness is the first vertex's: a triangle's vertices agree unless it
        // straddles a mirror seam, which needs split vertices anyway.
        const Vec3 tangent = Vec3(b0 * t.tangents[0] + b1 * t.tangents[1] + b2 * t.tangents[2]);
        point.tangent = Vec4(tangent, t.tangents[0].w);
    }
    point.hasSurfaceFrame = true;
}

TextureUv textureLookupPoint(const ShadingPoint& point, int uvSet) {
    if (uvSet <= 0 || uvSet >= point.uvSets) return {point.uv, point.footprint};
    const ShadingPoint::ExtraUv& extra = point.extraUvs[static_cast<std::size_t>(uvSet - 1)];
    TextureUv t{extra.uv, point.footprint};
    for (Vec2& corner : t.footprint.corners)
        corner = extra.uv + extra.fromUv0 * (corner - point.uv);
    return t;
}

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
            TriangleAttributes t;
            t.hasUvs = !m.uvs.empty();
            t.hasNormals = !m.normals.empty();
            t.hasTangents = !m.tangents.empty();
            t.extraUvSets = std::min(static_cast<int>(m.extraUvs.size()), kMaxUvSets - 1);
            for (int k = 0; k < 3; ++k) {
                for (int set = 0; set < t.extraUvSets; ++set)
                    t.extraUvs[static_cast<std::size_t>(set)][static_cast<std::size_t>(k)] =
                        m.extraUvs[static_cast<std::size_t>(set)][tri[k]];
                t.positions[static_cast<std::size_t>(k)] = m.positions[tri[k]];
                if (t.hasUvs) t.uvs[static_cast<std::size_t>(k)] = m.uvs[tri[k]];
                if (t.hasNormals) t.normals[static_cast<std::size_t>(k)] = m.normals[tri[k]];
                if (t.hasTangents) t.tangents[static_cast<std::size_t>(k)] = m.tangents[tri[k]];
            }
            triangleSurfaceFrame(t, hit.barycentric, hit.ng, point);
            break;
        }
    }
    point.hasSurfaceFrame = true;
}

}  // namespace snell
