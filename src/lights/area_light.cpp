#include "snell/lights/area_light.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "snell/core/error.h"
#include "snell/sampling/warps.h"
#include "snell/shading/shading_point.h"

namespace snell {

namespace {

constexpr double kShadowGap = 1e-4;  // of the distance to a sampled emitter point

double safeSqrt(double x) {
    return std::sqrt(std::max(0.0, x));
}

// The cone of directions a sphere fills seen from distance d > r: sin(theta_max) = r / d, and
// 1 - cos(theta_max) in the form sin^2 / (1 + cos), which does not cancel for a small cone.
struct SphereCone {
    double sin2ThetaMax = 0.0;
    double oneMinusCosThetaMax = 0.0;
};

SphereCone coneOf(const Sphere& sphere, double centerDistance) {
    SphereCone c;
    const double sinThetaMax = sphere.radius / centerDistance;
    c.sin2ThetaMax = sinThetaMax * sinThetaMax;
    c.oneMinusCosThetaMax = c.sin2ThetaMax / (1.0 + safeSqrt(1.0 - c.sin2ThetaMax));
    return c;
}

// Solid-angle density of a point chosen uniformly by area (density 1 / area) on a surface
// with normal ng, seen from ref: distance^2 / (|cos theta_light| area). Two-sided emission.
double areaToSolidAngle(const Vec3& ref, const Vec3& onLight, const Vec3& ng, double area) {
    const Vec3 d = onLight - ref;
    const double distance2 = glm::dot(d, d);
    const double cosLight = std::abs(glm::dot(ng, d)) / std::sqrt(distance2);
    return cosLight > 0.0 && area > 0.0 ? distance2 / (cosLight * area) : 0.0;
}

std::optional<EmitterPoint> towardPoint(const Vec3& ref, const Vec3& p, const Vec3& ng,
                                        double pdf) {
    EmitterPoint e;
    e.p = p;
    e.ng = ng;
    const Vec3 d = p - ref;
    e.distance = glm::length(d);
    if (!(e.distance > 0.0) || !(pdf > 0.0) || !std::isfinite(pdf)) return std::nullopt;
    e.wi = d / e.distance;
    e.pdf = pdf;
    return e;
}

}  // namespace

Vec2 rotatedHammersley(int i, int n, const Vec2& rotation) {
    std::uint32_t bits = static_cast<std::uint32_t>(i);
    bits = (bits << 16) | (bits >> 16);
    bits = ((bits & 0x55555555u) << 1) | ((bits & 0xAAAAAAAAu) >> 1);
    bits = ((bits & 0x33333333u) << 2) | ((bits & 0xCCCCCCCCu) >> 2);
    bits = ((bits & 0x0F0F0F0Fu) << 4) | ((bits & 0xF0F0F0F0u) >> 4);
    bits = ((bits & 0x00FF00FFu) << 8) | ((bits & 0xFF00FF00u) >> 8);
    const double radicalInverse = bits * 0x1.0p-32;
    const double y = radicalInverse + rotation.y;
    return {(i + rotation.x) / n, y >= 1.0 ? y - 1.0 : y};
}

AreaLightSampler::AreaLightSampler(const Scene& scene, const AreaLight& light)
    : object_(scene.objects.at(static_cast<std::size_t>(light.object))), light_(light) {
    switch (object_.shape) {
        case ShapeType::Sphere:
            area_ = 4.0 * kPi * object_.sphere.radius * object_.sphere.radius;
            centroid_ = object_.sphere.center;
            boundsMin_ = centroid_ - Vec3(object_.sphere.radius);
            boundsMax_ = centroid_ + Vec3(object_.sphere.radius);
            return;
        case ShapeType::Quad: {
            const Quad& q = object_.quad;
            area_ = glm::length(glm::cross(q.edgeU, q.edgeV));
            centroid_ = q.corner + 0.5 * (q.edgeU + q.edgeV);
            boundsMin_ = boundsMax_ = q.corner;
            for (const Vec3& p :
                 {q.corner + q.edgeU, q.corner + q.edgeV, q.corner + q.edgeU + q.edgeV}) {
                boundsMin_ = glm::min(boundsMin_, p);
                boundsMax_ = glm::max(boundsMax_, p);
            }
            return;
        }
        case ShapeType::Box:
            triangles_ = tessellateBox(object_.box);
            break;
        case ShapeType::Mesh:
            triangles_.positions = object_.mesh.positions;
            triangles_.triangles = object_.mesh.triangles;
            break;
    }
    std::vector<double> areas;
    areas.reserve(triangles_.triangles.size());
    for (const glm::uvec3& t : triangles_.triangles) {
        const Vec3 &a = triangles_.positions[t.x], &b = triangles_.positions[t.y],
                   &c = triangles_.positions[t.z];
        const double triangleArea = 0.5 * glm::length(glm::cross(b - a, c - a));
        areas.push_back(triangleArea);
        area_ += triangleArea;
        centroid_ += triangleArea * (a + b + c) / 3.0;
    }
    SNELL_CHECK(!areas.empty());
    if (area_ > 0.0) centroid_ /= area_;
    boundsMin_ = boundsMax_ = triangles_.positions[triangles_.triangles.front().x];
    for (const glm::uvec3& t : triangles_.triangles)
        for (int k = 0; k < 3; ++k) {
            boundsMin_ = glm::min(boundsMin_, triangles_.positions[t[k]]);
            boundsMax_ = glm::max(boundsMax_, triangles_.positions[t[k]]);
        }
    const int count = static_cast<int>(areas.size());
    byArea_.emplace(std::move(areas), count, 1);
}

Vec3 AreaLightSampler::onTriangle(int triangle, const Vec2& u, Vec2& barycentric) const {
    // Uniform on the triangle: b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0) (PBR 3rd ed., 13.6.5).
    const glm::uvec3 t = triangles_.triangles[static_cast<std::size_t>(triangle)];
    const double root = std::sqrt(u.x);
    const double b1 = (1.0 - u.y) * root, b2 = u.y * root;
    barycentric = {b1, b2};
    const Vec3& a = triangles_.positions[t.x];
    return a + b1 * (triangles_.positions[t.y] - a) + b2 * (triangles_.positions[t.z] - a);
}

std::optional<EmitterPoint> AreaLightSampler::sample(const Vec3& ref, const Vec2& u) const {
    switch (object_.shape) {
        case ShapeType::Sphere: {
            const Sphere& s = object_.sphere;
            const Vec3 toRef = ref - s.center;
            const double centerDistance = glm::length(toRef);
            if (centerDistance <= s.radius) {  // inside (or on): uniform by area
                const Vec3 n = sampleUniformSphere(u);
                const Vec3 p = s.center + s.radius * n;
                return towardPoint(ref, p, n, areaToSolidAngle(ref, p, n, area_));
            }
            // The cone of directions toward the sphere: theta uniform in cos, then the point
            // on the sphere that direction meets first, found by its angle alpha at the centre
            // (PBR 4th ed., section 6.2.4).
            const SphereCone cone = coneOf(s, centerDistance);
            // 1 - cos(theta) uniform in [0, 1 - cos(theta_max)]; sin^2 = (1 - cos)(1 + cos).
            const double oneMinusCosTheta = u.x * cone.oneMinusCosThetaMax;
            const double cosTheta = 1.0 - oneMinusCosTheta;
            const double sin2Theta = oneMinusCosTheta * (2.0 - oneMinusCosTheta);
            const double cosAlpha = sin2Theta / std::sqrt(cone.sin2ThetaMax) +
                                    cosTheta * safeSqrt(1.0 - sin2Theta / cone.sin2ThetaMax);
            const double sinAlpha = safeSqrt(1.0 - cosAlpha * cosAlpha);
            const double phi = 2.0 * kPi * u.y;
            const Frame frame = Frame::fromNormal(toRef / centerDistance);
            const Vec3 n = glm::normalize(
                frame.toWorld(Vec3(sinAlpha * std::cos(phi), sinAlpha * std::sin(phi), cosAlpha)));
            return towardPoint(ref, s.center + s.radius * n, n,
                               1.0 / (2.0 * kPi * cone.oneMinusCosThetaMax));
        }
        case ShapeType::Quad: {
            const Quad& q = object_.quad;
            const Vec3 p = q.corner + u.x * q.edgeU + u.y * q.edgeV;
            const Vec3 n = glm::normalize(glm::cross(q.edgeU, q.edgeV));
            auto e = towardPoint(ref, p, n, areaToSolidAngle(ref, p, n, area_));
            if (e) e->barycentric = u;
            return e;
        }
        case ShapeType::Box:
        case ShapeType::Mesh: {
            const Distribution2DSample pick = byArea_->sample({u.x, 0.5});
            // The position of u.x within the chosen triangle's cell is again uniform in [0, 1).
            const double width = byArea_->width();
            const double reused =
                std::clamp(pick.uv.x * width - pick.column, 0.0, std::nextafter(1.0, 0.0));
            Vec2 barycentric;
            const Vec3 p = onTriangle(pick.column, {reused, u.y}, barycentric);
            const glm::uvec3 t = triangles_.triangles[static_cast<std::size_t>(pick.column)];
            const Vec3 n =
                glm::normalize(glm::cross(triangles_.positions[t.y] - triangles_.positions[t.x],
                                          triangles_.positions[t.z] - triangles_.positions[t.x]));
            auto e = towardPoint(ref, p, n, areaToSolidAngle(ref, p, n, area_));
            if (e) {
                e->primitive = pick.column;
                e->barycentric = barycentric;
            }
            return e;
        }
    }
    return std::nullopt;
}

double AreaLightSampler::pdf(const Vec3& ref, const Vec3& onLight, const Vec3& ngLight) const {
    if (object_.shape == ShapeType::Sphere) {
        const double centerDistance = glm::length(ref - object_.sphere.center);
        if (centerDistance > object_.sphere.radius)
            return 1.0 / (2.0 * kPi * coneOf(object_.sphere, centerDistance).oneMinusCosThetaMax);
    }
    return areaToSolidAngle(ref, onLight, ngLight, area_);
}

std::optional<LightSample> sampleLi(const AreaLightSampler& sampler, const Scene& scene,
                                    const ShadingContext& context, const Vec3& ref, const Vec2& u) {
    const auto e = sampler.sample(ref, u);
    if (!e) return std::nullopt;
    const Object& object = scene.objects[static_cast<std::size_t>(sampler.light().object)];
    const Material& material = scene.materials[static_cast<std::size_t>(object.material)];
    LightSample s;
    s.wi = e->wi;
    // A shadow ray stops short of the emitter so that the emitter itself never blocks it: by
    // 1e-4 of the distance (pbrt-v4's ShadowEpsilon in SpawnRayTo; Embree's float sphere
    // test misplaces grazing hits by ~3e-6 of the distance), and at least by the float
    // rounding of the surface (16 float epsilons of the point's magnitude and the emitter's
    // size, twice the bound of Accel::spawnOffset).
    const double gap =
        std::max(kShadowGap * e->distance,
                 16.0 * std::numeric_limits<float>::epsilon() *
                     (std::max({std::abs(e->p.x), std::abs(e->p.y), std::abs(e->p.z)}) +
                      std::sqrt(sampler.area())));
    s.distance = e->distance - gap;
    if (!(s.distance > 0.0)) return std::nullopt;
    s.pdf = e->pdf;
    s.delta = false;
    s.incident = material.emission;
    if (material.texture(ColorSlot::Emission) >= 0) {
        // The emitter's surface point as a hit seen from ref, so the shading layer reads the
        // emission texture there (uv from the shape's parameterisation).
        SurfaceHit hit;
        hit.p = e->p;
        hit.pSmooth = e->p;
        hit.ng = e->ng;
        hit.ns = e->ng;
        hit.barycentric = e->barycentric;
        hit.object = sampler.light().object;
        hit.primitive = e->primitive;
        hit.material = object.material;
        hit.t = e->distance;
        s.incident = emittedRadiance(material, makeShadingPoint(scene, hit, -e->wi, true), context);
    }
    if (!(maxComponent(s.incident) > 0.0)) return std::nullopt;
    return s;
}

std::vector<AreaLight> areaLightsFor(const Scene& scene, bool everyEmitter) {
    std::vector<AreaLight> lights;
    std::vector<bool> named(scene.objects.size(), false);
    for (const AreaLight& l : scene.areaLights) named[static_cast<std::size_t>(l.object)] = true;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (named[i]) {
            for (const AreaLight& l : scene.areaLights)
                if (l.object == static_cast<int>(i)) lights.push_back(l);
            continue;
        }
        const Material& m = scene.materials[static_cast<std::size_t>(scene.objects[i].material)];
        // A texture only scales the constant: a zero constant emits nothing anywhere.
        if (maxComponent(m.emission) > 0.0 && (everyEmitter || m.light)) {
            AreaLight l;
            l.name = scene.objects[i].name;
            l.object = static_cast<int>(i);
            lights.push_back(l);
        }
    }
    return lights;
}

std::vector<AreaLightSampler> areaLightSamplers(const Scene& scene, bool everyEmitter) {
    std::vector<AreaLightSampler> samplers;
    for (const AreaLight& l : areaLightsFor(scene, everyEmitter)) samplers.emplace_back(scene, l);
    return samplers;
}

}  // namespace snell
