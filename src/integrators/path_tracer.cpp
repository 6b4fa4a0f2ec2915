#include "snell/integrators/path_tracer.h"

#include <limits>

#include "snell/accel/refine.h"
#include "snell/lights/light_eval.h"
#include "snell/materials/diffuse_transmission.h"
#include "snell/materials/fresnel.h"
#include "snell/materials/microfacet.h"
#include "snell/materials/reflection_model.h"
#include "snell/materials/rough_dielectric.h"

namespace snell {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Which side of the surface (by the geometric normal) a direction leaves on.
bool outward(const Vec3& w, const Vec3& ng) {
    return glm::dot(w, ng) > 0.0;
}

}  // namespace

PathTracer::PathTracer(const Scene& scene, const Accel& accel, const PathOptions& options)
    : scene_(scene), accel_(accel), options_(options), ambient_(ambientIntensity(scene.lights)) {
    for (const Light& l : scene.lights)
        if (l.type != LightType::Ambient) directLights_.push_back(&l);
}

template <typename Bsdf>
Color PathTracer::nextEvent(const Vec3& p, const Vec3& ng, double featureSize, Bsdf&& f,
                            PathContext& context) const {
    Color L(0.0);
    for (const Light* light : directLights_) {
        const auto sample = illuminate(*light, p);
        if (!sample) continue;
        const Color value = f(sample->wi);
        if (!(maxComponent(value) > 0.0)) continue;
        // The shadow ray leaves on the side the light is on: through the surface for a
        // light on the far side of rough or milk glass.
        const Vec3 o = accel_.spawnOrigin(p, ng, sample->wi, featureSize);
        const double distance =
            light->type == LightType::Distant ? kInfinity : glm::length(light->position - o);
        context.counts.add(RayKind::Shadow);
        if (accel_.occluded(o, sample->wi, distance)) continue;
        L += value * sample->incident;
    }
    return L;
}

Color PathTracer::radiance(const Vec3& origin, const Vec3& dir, SampleStream& stream,
                           PathContext& context) const {
    Color L(0.0);
    Color beta(1.0);        // path throughput
    double etaScale = 1.0;  // product of eta^2 over refractions: undoes 1/eta^2 for roulette
    Vec3 o = origin, d = dir;
    RayKind kind = RayKind::Primary;
    for (int depth = 0;; ++depth) {
        context.counts.add(kind);
        const auto rayHit = accel_.intersect(o, d, kInfinity);
        if (!rayHit) {
            L += beta * scene_.background;
            break;
        }
        const SurfaceHit hit = refineHit(scene_, o, d, *rayHit);
        const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
        const Vec3 wo = -d;
        L += beta * material.emission;
        if (depth >= options_.maxDepth) break;
        const bool woOutside = outward(wo, hit.ng);
        Vec3 wi(0.0);

        const double alpha = roughnessToAlpha(material.roughness);
        const bool matched = material.ior == scene_.outsideIor;
        const bool smoothGlass = material.type == MaterialType::Dielectric ||
                                 (material.type == MaterialType::RoughDielectric &&
                                  (effectivelySmooth(alpha) || matched));
        if (material.type == MaterialType::Opaque) {
            const Vec3 sideNormal = woOutside ? hit.ng : -hit.ng;
            const Vec3 n = woOutside ? hit.ns : -hit.ns;
            Color direct = reflectAmbient(material, ambient_);
            direct += nextEvent(
                hit.p, hit.ng, hit.featureSize,
                [&](const Vec3& w) {
                    if (glm::dot(w, sideNormal) <= 0.0) return Color(0.0);
                    return reflectDirect(ReflectionModel::Physical, material, n, wo, w, Color(1.0));
                },
                context);
            L += beta * direct;
            if (!(maxComponent(material.kr) > 0.0)) break;
            wi = reflect(wo, n);
            if (glm::dot(wi, sideNormal) <= 0.0) wi = reflect(wo, sideNormal);
            beta *= material.kr;
            kind = RayKind::Reflection;
        } else if (smoothGlass) {
            const Vec3 n = woOutside ? hit.ng : -hit.ng;  // on the side of wo
            const double eta =
                woOutside ? material.ior / scene_.outsideIor : scene_.outsideIor / material.ior;
            const double R = fresnelDielectric(glm::dot(wo, n), eta);
            const auto t = refract(wo, n, eta);
            if (stream.next() < R || !t) {
                wi = reflect(wo, n);
                kind = RayKind::Reflection;
            } else {
                wi = *t;
                // Radiance crossing the interface scales by 1 / eta^2 (NUMERICS.md, Fresnel);
                // the Fresnel weight T / (1 - R) is 1 because refraction was chosen by 1 - R.
                beta *= material.transmittance / (eta * eta);
                etaScale *= eta * eta;
                kind = RayKind::Refraction;
            }
        } else if (material.type == MaterialType::RoughDielectric) {
            const Frame frame = Frame::fromNormal(hit.ns);  // ns is on the side of ng (outward)
            const Vec3 woLocal = frame.toLocal(wo);
            const RoughDielectric bsdf{alpha, material.ior, scene_.outsideIor};
            L += beta * nextEvent(
                            hit.p, hit.ng, hit.featureSize,
                            [&](const Vec3& w) {
                                const Vec3 wiLocal = frame.toLocal(w);
                                // The shading frame must agree with the geometric side.
                                if ((wiLocal.z > 0.0) != outward(w, hit.ng)) return Color(0.0);
                                const bool transmits = outward(w, hit.ng) != woOutside;
                                const double f = evalRoughDielectric(bsdf, woLocal, wiLocal);
                                return (transmits ? material.transmittance : Color(1.0)) *
                                       (f * std::abs(wiLocal.z));
                            },
                            context);
            const double uc = stream.next();
            const Vec2 u(stream.next(), stream.next());
            const auto sample = sampleRoughDielectric(bsdf, woLocal, uc, u);
            if (!sample) {
                ++context.lostSamples;
                break;
            }
            wi = frame.toWorld(sample->wi);
            if (sample->isTransmission != (outward(wi, hit.ng) != woOutside)) {
                ++context.lostSamples;  // the shading frame bent the sample to the wrong side
                break;
            }
            beta *= sample->weight * (sample->isTransmission ? material.transmittance : Color(1.0));
            if (sample->isTransmission) etaScale *= sample->etaRelative * sample->etaRelative;
            kind = sample->isTransmission ? RayKind::Refraction : RayKind::Reflection;
        } else {  // DiffuseTransmission
            const Color& T = material.transmittance;
            const Color& Rd = material.reflectance;
            const double tWeight = maxComponent(T), rWeight = maxComponent(Rd);
            if (!(tWeight + rWeight > 0.0)) break;
            const Frame frame = Frame::fromNormal(hit.ns);
            L += beta * nextEvent(
                            hit.p, hit.ng, hit.featureSize,
                            [&](const Vec3& w) {
                                const Vec3 wiLocal = frame.toLocal(w);
                                if ((wiLocal.z > 0.0) != outward(w, hit.ng)) return Color(0.0);
                                const bool transmits = outward(w, hit.ng) != woOutside;
                                return (transmits ? T : Rd) * (kInvPi * std::abs(wiLocal.z));
                            },
                            context);
            // Sample a normalised lobe pair (weights summing to 1) and apply the colour
            // divided by the probability of the side chosen.
            const DiffuseTransmission lobes{tWeight / (tWeight + rWeight),
                                            rWeight / (tWeight + rWeight)};
            const double uc = stream.next();
            const Vec2 u(stream.next(), stream.next());
            const auto sample = sampleDiffuseTransmission(lobes, frame.toLocal(wo), uc, u);
            if (!sample) {
                ++context.lostSamples;
                break;
            }
            wi = frame.toWorld(sample->wi);
            if (sample->isTransmission != (outward(wi, hit.ng) != woOutside)) {
                ++context.lostSamples;
                break;
            }
            beta *= sample->isTransmission ? T / lobes.transmittance : Rd / lobes.reflectance;
            kind = sample->isTransmission ? RayKind::Refraction : RayKind::Reflection;
        }

        if (depth + 1 >= options_.rouletteDepth) {
            // Russian roulette on the throughput without the radiance scaling by eta^2.
            const double rr = maxComponent(beta * etaScale);
            if (rr < 1.0) {
                const double q = std::max(0.0, 1.0 - rr);
                if (stream.next() < q) break;
                beta /= 1.0 - q;
            }
        }
        if (!(maxComponent(beta) > 0.0)) break;
        o = accel_.spawnOrigin(hit.p, hit.ng, wi, hit.featureSize);
        d = wi;
    }
    return L;
}

}  // namespace snell
