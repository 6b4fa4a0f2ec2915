#include "snell/integrators/whitted.h"

#include <algorithm>
#include <chrono>
#include <limits>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

#include "snell/lights/light_eval.h"
#include "snell/materials/fresnel.h"
#include "snell/materials/reflection_model.h"

namespace snell {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}

std::uint64_t readTicks() {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

WhittedIntegrator::KindTimer::KindTimer(TraceContext& c, RayKind k) : context(c), kind(k) {
    if (!context.timed) return;
    savedChildTicks = context.childTicks;
    context.childTicks = 0;
    start = readTicks();
}

WhittedIntegrator::KindTimer::~KindTimer() {
    if (!context.timed) return;
    const std::uint64_t total = readTicks() - start;
    context.ticksByKind[static_cast<int>(kind)] += total - std::min(total, context.childTicks);
    context.childTicks = savedChildTicks + total;
}

WhittedIntegrator::WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan)
    : scene_(scene), accel_(accel), plan_(plan), ambient_(ambientIntensity(scene.lights)) {
    for (const Light& l : scene.lights)
        if (l.type != LightType::Ambient) directLights_.push_back(&l);
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, TraceContext& context) const {
    return trace(origin, dir, RayKind::Primary, 0, Color(1.0), context);
}

Color WhittedIntegrator::trace(const Vec3& origin, const Vec3& dir, RayKind kind, int depth,
                               const Color& throughput, TraceContext& context) const {
    const KindTimer timer(context, kind);
    context.counts.add(kind);
    if (context.recorded) context.recorded->push_back({origin, dir, kInfinity, false, static_cast<int>(kind)});
    const auto rayHit = accel_.intersect(origin, dir, kInfinity);
    if (!rayHit) return scene_.background;

    const SurfaceHit hit = refineHit(scene_, origin, dir, *rayHit);
    const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
    const Vec3 wo = -dir;
    Color L = material.emission;
    if (material.type == MaterialType::Dielectric) {
        return L + dielectric(hit, material, wo, depth, throughput, context);
    }
    // Opaque surfaces are shaded on the side the ray arrives from: the geometric normal
    // decides the side, the shading normal is flipped with it (DESIGN.md, Conventions).
    const bool front = glm::dot(hit.ng, wo) >= 0.0;
    const Vec3 sideNormal = front ? hit.ng : -hit.ng;
    const Vec3 n = front ? hit.ns : -hit.ns;
    L += directLight(hit, material, wo, n, sideNormal, context);

    const Color mirrorThroughput = throughput * material.kr;
    if (plan_.mirrorReflection && depth < scene_.limits.maxDepth &&
        maxComponent(mirrorThroughput) > scene_.limits.minContribution) {
        Vec3 r = reflect(wo, n);
        if (glm::dot(r, sideNormal) <= 0.0) r = reflect(wo, sideNormal);  // shading normal bent it below
        const Vec3 o = accel_.spawnOrigin(hit.p, sideNormal, r, hit.featureSize);
        L += material.kr * trace(o, r, RayKind::Reflection, depth + 1, mirrorThroughput, context);
    }
    return L;
}

Color WhittedIntegrator::directLight(const SurfaceHit& hit, const Material& material, const Vec3& wo,
                                     const Vec3& n, const Vec3& sideNormal, TraceContext& context) const {
    Color L = reflectAmbient(material, ambient_);
    for (const Light* light : directLights_) {
        const auto sample = illuminate(*light, hit.p);
        if (!sample || glm::dot(sample->wi, sideNormal) <= 0.0 || glm::dot(sample->wi, n) <= 0.0) continue;
        const Vec3 o = accel_.spawnOrigin(hit.p, sideNormal, sample->wi, hit.featureSize);
        const double distance = light->type == LightType::Distant ? kInfinity : glm::length(light->position - o);
        if (!visible(o, sample->wi, distance, context)) continue;
        L += reflectDirect(scene_.model, material, n, wo, sample->wi, sample->incident);
    }
    return L;
}

bool WhittedIntegrator::visible(const Vec3& origin, const Vec3& dir, double distance, TraceContext& context) const {
    const KindTimer timer(context, RayKind::Shadow);
    context.counts.add(RayKind::Shadow);
    if (context.recorded) context.recorded->push_back({origin, dir, distance, true, static_cast<int>(RayKind::Shadow)});
    return !accel_.occluded(origin, dir, distance);
}

Color WhittedIntegrator::dielectric(const SurfaceHit& hit, const Material& material, const Vec3& wo, int depth,
                                    const Color& throughput, TraceContext& context) const {
    if (!plan_.refraction || depth >= scene_.limits.maxDepth) return Color(0.0);
    // Entering when the ray arrives on the outward side of the geometric normal.
    const bool entering = glm::dot(hit.ng, wo) > 0.0;
    const Vec3 n = entering ? hit.ng : -hit.ng;  // on the side of wo
    const double eta = entering ? material.ior / scene_.outsideIor : scene_.outsideIor / material.ior;
    const double cosI = glm::dot(wo, n);
    const double R = fresnelDielectric(cosI, eta);
    Color L(0.0);
    const Color reflectedThroughput = throughput * R;
    if (maxComponent(reflectedThroughput) > scene_.limits.minContribution) {
        const Vec3 r = reflect(wo, n);
        const Vec3 o = accel_.spawnOrigin(hit.p, n, r, hit.featureSize);
        L += R * trace(o, r, RayKind::Reflection, depth + 1, reflectedThroughput, context);
    }
    if (R < 1.0) {
        const auto t = refract(wo, n, eta);
        // Radiance crossing the interface scales by T / eta^2 (NUMERICS.md, Fresnel).
        const Color weight = material.transmittance * ((1.0 - R) / (eta * eta));
        const Color refractedThroughput = throughput * weight;
        if (t && maxComponent(refractedThroughput) > scene_.limits.minContribution) {
            const Vec3 o = accel_.spawnOrigin(hit.p, n, *t, hit.featureSize);
            L += weight * trace(o, *t, RayKind::Refraction, depth + 1, refractedThroughput, context);
        }
    }
    return L;
}

}  // namespace snell
