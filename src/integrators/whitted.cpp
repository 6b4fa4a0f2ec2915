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
// A hit on the surface a ray just left, closer than this many spawn offsets, is a self-hit.
constexpr double kSelfHitOffsets = 16.0;
// At most this many glass faces let one shadow ray through, and this many faces merge into
// one interface: beyond that the scene is degenerate and the ray is treated as blocked.
constexpr int kMaxShadowSurfaces = 64;
constexpr int kMaxCoincidentFaces = 4;
// The direction of the probe that finds the media around a point: not along any axis, so
// it does not run along the faces of axis-aligned boxes.
const Vec3 kMediaProbeDir =
    glm::normalize(Vec3(0.2672612, 0.5345225, 0.8017837) + Vec3(1e-3, -2e-3, 0.0));

bool isDielectric(const Material& m) {
    return m.type == MaterialType::Dielectric;
}
}  // namespace

bool MediumStack::contains(int object) const {
    for (int i = 0; i < size; ++i)
        if (entries[static_cast<std::size_t>(i)].object == object) return true;
    return false;
}

MediumStack MediumStack::entered(int object, double ior) const {
    MediumStack out = *this;
    if (out.size == kCapacity) {  // drop the outermost: the innermost media decide
        std::copy(out.entries.begin() + 1, out.entries.end(), out.entries.begin());
        --out.size;
    }
    out.entries[static_cast<std::size_t>(out.size++)] = {object, ior};
    return out;
}

MediumStack MediumStack::left(int object) const {
    MediumStack out = *this;
    for (int i = out.size - 1; i >= 0; --i) {
        if (out.entries[static_cast<std::size_t>(i)].object != object) continue;
        std::copy(out.entries.begin() + i + 1, out.entries.begin() + out.size,
                  out.entries.begin() + i);
        --out.size;
        break;
    }
    return out;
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

WhittedIntegrator::WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan,
                                     const WhittedOptions& options)
    : scene_(scene),
      accel_(accel),
      plan_(plan),
      options_(options),
      ambient_(ambientIntensity(scene.lights)) {
    for (const Light& l : scene.lights)
        if (l.type != LightType::Ambient) directLights_.push_back(&l);
    for (const Object& o : scene.objects) {
        const Material& m = scene.materials[static_cast<std::size_t>(o.material)];
        if (!isDielectric(m)) continue;
        ++dielectricObjects_;
        anyShadowTransmission_ |= m.shadowTransmission;
    }
    // Coincident faces are within a few spawn offsets of each other; a margin of 1e-4 of
    // the pair's size plus its distance from the BVH frame is far more than that.
    touchesOtherDielectric_.assign(scene.objects.size(), false);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (!isDielectric(scene.materials[static_cast<std::size_t>(scene.objects[i].material)]))
            continue;
        const Bounds bi = objectBounds(scene.objects[i]);
        for (std::size_t j = 0; j < scene.objects.size(); ++j) {
            if (j == i ||
                !isDielectric(scene.materials[static_cast<std::size_t>(scene.objects[j].material)]))
                continue;
            Bounds pair = bi;
            pair.grow(objectBounds(scene.objects[j]));
            const double scale = glm::length(pair.hi - pair.lo) +
                                 glm::length(glm::max(glm::abs(pair.lo - accel.frameOrigin()),
                                                      glm::abs(pair.hi - accel.frameOrigin())));
            if (bi.touches(objectBounds(scene.objects[j]), 1e-4 * scale))
                touchesOtherDielectric_[i] = true;
        }
    }
    cameraMedia_ = mediaAt(scene.camera.position);
}

MediumStack WhittedIntegrator::mediaAt(const Vec3& p) const {
    MediumStack media;
    media.outsideIor = scene_.outsideIor;
    if (dielectricObjects_ == 0) return media;
    // Walk a ray from p to infinity: a face it leaves without having entered it bounds an
    // object around p. The innermost such object is left first.
    std::vector<int> enteredOnTheWay, containing;
    Vec3 o = p;
    for (int i = 0; i < 4 * kMaxShadowSurfaces; ++i) {
        const auto rayHit = accel_.intersect(o, kMediaProbeDir, kInfinity);
        if (!rayHit) break;
        const SurfaceHit hit = refineHit(scene_, o, kMediaProbeDir, *rayHit);
        if (isDielectric(scene_.materials[static_cast<std::size_t>(hit.material)])) {
            if (glm::dot(hit.ng, kMediaProbeDir) < 0.0) {
                enteredOnTheWay.push_back(hit.object);
            } else if (auto it =
                           std::find(enteredOnTheWay.begin(), enteredOnTheWay.end(), hit.object);
                       it != enteredOnTheWay.end()) {
                enteredOnTheWay.erase(it);
            } else if (std::find(containing.begin(), containing.end(), hit.object) ==
                       containing.end()) {
                containing.push_back(hit.object);
            }
        }
        o = accel_.spawnOrigin(hit.p, hit.ng, kMediaProbeDir, hit.featureSize);
    }
    for (auto it = containing.rbegin(); it != containing.rend(); ++it) {
        const Material& m = scene_.materials[static_cast<std::size_t>(
            scene_.objects[static_cast<std::size_t>(*it)].material)];
        media = media.entered(*it, m.ior);
    }
    return media;
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir,
                                  TraceContext& context) const {
    return radiance(origin, dir, origin == scene_.camera.position ? cameraMedia_ : mediaAt(origin),
                    context);
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, const MediumStack& media,
                                  TraceContext& context) const {
    Ray ray;
    ray.origin = origin;
    ray.dir = dir;
    return trace(ray, RayKind::Primary, 0, Color(1.0), media, context);
}

WhittedIntegrator::Ray WhittedIntegrator::spawn(const SurfaceHit& hit, const Vec3& point,
                                                const Vec3& sideNormal, const Vec3& dir) const {
    Ray ray;
    ray.origin = accel_.spawnOrigin(point, sideNormal, dir, hit.featureSize);
    ray.dir = dir;
    ray.fromObject = hit.object;
    ray.fromPrimitive = hit.primitive;
    ray.fromPoint = point;
    ray.offset = accel_.spawnOffset(point, hit.featureSize);
    return ray;
}

bool WhittedIntegrator::isSelfHit(const Ray& ray, const SurfaceHit& hit) const {
    if (ray.fromObject != hit.object) return false;
    const Object& object = scene_.objects[static_cast<std::size_t>(hit.object)];
    // A straight ray that leaves a plane never meets that plane again.
    switch (object.shape) {
        case ShapeType::Quad:
            return true;
        case ShapeType::Box:
            // Only its own face: near an edge the ray may meet the next face within a few
            // offsets, and that hit is real (the faces are flat and meet at right angles).
            return ray.fromPrimitive / 2 == hit.primitive / 2;
        case ShapeType::Mesh:
            if (ray.fromPrimitive == hit.primitive) return true;
            break;
        case ShapeType::Sphere:
            break;
    }
    return glm::length(hit.p - ray.fromPoint) <= kSelfHitOffsets * ray.offset;
}

Color WhittedIntegrator::trace(const Ray& ray, RayKind kind, int depth, const Color& throughput,
                               const MediumStack& media, TraceContext& context) const {
    const KindTimer timer(context, kind);
    context.counts.add(kind);
    if (context.recorded)
        context.recorded->push_back(
            {ray.origin, ray.dir, kInfinity, false, static_cast<int>(kind)});
    const auto rayHit = accel_.intersect(ray.origin, ray.dir, kInfinity);
    if (!rayHit) return scene_.background;

    const SurfaceHit hit = refineHit(scene_, ray.origin, ray.dir, *rayHit);
    if (isSelfHit(ray, hit)) ++context.selfHits;
    const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
    const Vec3 wo = -ray.dir;
    Color L = material.emission;
    if (isDielectric(material))
        return L + dielectric(ray, hit, material, depth, throughput, media, context);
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
        if (glm::dot(r, sideNormal) <= 0.0)
            r = reflect(wo, sideNormal);  // shading normal bent it below
        L += material.kr * trace(spawn(hit, hit.p, sideNormal, r), RayKind::Reflection, depth + 1,
                                 mirrorThroughput, media, context);
    }
    return L;
}

Color WhittedIntegrator::directLight(const SurfaceHit& hit, const Material& material,
                                     const Vec3& wo, const Vec3& n, const Vec3& sideNormal,
                                     TraceContext& context) const {
    Color L = reflectAmbient(material, ambient_);
    // On a smooth-shaded mesh the shading normal, not the flat triangle, says whether a light
    // is above the surface. A shadow ray from the flat triangle toward a light below its
    // plane would hit the triangle itself: the shadow terminator. Starting it at Hanika's
    // smooth-surface point lifts it clear wherever the surface is convex toward the viewer.
    const bool smooth = hit.pSmooth != hit.p;
    Vec3 shadowPoint = hit.p;
    if (smooth && options_.terminatorFix && glm::dot(hit.pSmooth - hit.p, sideNormal) > 0.0)
        shadowPoint = hit.pSmooth;
    // Offset toward the shaded side, whichever way a light lies from the flat triangle: one
    // origin serves every shadow ray of this point.
    const Vec3 o = accel_.spawnOrigin(shadowPoint, sideNormal, sideNormal, hit.featureSize);
    for (const Light* light : directLights_) {
        const auto sample = illuminate(*light, hit.p);
        if (!sample || glm::dot(sample->wi, n) <= 0.0) continue;
        if (!smooth && glm::dot(sample->wi, sideNormal) <= 0.0) continue;
        // The distance from the surface point, not the offset origin: they differ by the
        // spawn offset, far below anything that could stand between them and the light.
        const Color T = transmission(o, sample->wi, sample->distance, context);
        if (maxComponent(T) <= 0.0) continue;
        L += T * reflectDirect(scene_.model, material, n, wo, sample->wi, sample->incident);
    }
    return L;
}

Color WhittedIntegrator::transmission(const Vec3& origin, const Vec3& dir, double distance,
                                      TraceContext& context) const {
    const KindTimer timer(context, RayKind::Shadow);
    context.counts.add(RayKind::Shadow);
    if (context.recorded)
        context.recorded->push_back(
            {origin, dir, distance, true, static_cast<int>(RayKind::Shadow)});
    if (!anyShadowTransmission_) {
        if (!accel_.occluded(origin, dir, distance)) return Color(1.0);
        ++context.shadowsBlocked;
        return Color(0.0);
    }
    // Through glass that lets shadows through: hit by hit, tinting at every face, the ray
    // going on unrefracted (the lecture's look; no caustics, no Fresnel loss).
    Color T(1.0);
    Vec3 o = origin;
    for (int i = 0; i < kMaxShadowSurfaces; ++i) {
        const double remaining = distance - glm::dot(o - origin, dir);
        if (!(remaining > 0.0)) return T;
        const auto rayHit = accel_.intersect(o, dir, remaining);
        if (!rayHit) return T;
        const SurfaceHit hit = refineHit(scene_, o, dir, *rayHit);
        const Material& m = scene_.materials[static_cast<std::size_t>(hit.material)];
        if (!isDielectric(m) || !m.shadowTransmission) break;
        T *= m.transmittance;
        if (maxComponent(T) <= 0.0) break;
        o = accel_.spawnOrigin(hit.p, hit.ng, dir, hit.featureSize);
    }
    ++context.shadowsBlocked;
    return Color(0.0);
}

WhittedIntegrator::Interface WhittedIntegrator::crossInterface(const Ray& ray,
                                                               const SurfaceHit& hit,
                                                               const MediumStack& media,
                                                               TraceContext& context) const {
    Interface out;
    out.etaI = media.ior();
    out.beyond = media;
    out.farPoint = hit.p;
    out.featureSize = hit.featureSize;
    // Crossing one face: into its object when the ray arrives against the outward normal.
    auto cross = [&](const SurfaceHit& face, bool first) {
        const Material& m = scene_.materials[static_cast<std::size_t>(face.material)];
        out.transmittance *= m.transmittance;
        if (glm::dot(face.ng, ray.dir) < 0.0) {
            out.beyond = out.beyond.entered(face.object, m.ior);
            if (out.beyond.size == MediumStack::kCapacity && media.size == MediumStack::kCapacity)
                ++context.mediaOverflows;
        } else if (out.beyond.contains(face.object)) {
            out.beyond = out.beyond.left(face.object);
        } else if (first) {
            // Leaving an object the path was not known to be in (its start was inside glass
            // that mediaAt could not see): the ray is in that glass now.
            out.etaI = m.ior;
        }
    };
    cross(hit, true);
    if (options_.mergeCoincidentFaces &&
        touchesOtherDielectric_[static_cast<std::size_t>(hit.object)]) {
        // Another dielectric face within the ray offset of this one is the same interface:
        // glass resting on water is one glass-water face, not glass-air then air-water.
        std::array<int, kMaxCoincidentFaces + 1> ignore{hit.object};
        int ignored = 1;
        const double tolerance = 2.0 * accel_.spawnOffset(hit.p, hit.featureSize);
        for (; ignored <= kMaxCoincidentFaces; ++ignored) {
            const auto probe = accel_.intersect(
                ray.origin, ray.dir, hit.t + 2.0 * tolerance,
                std::span<const int>(ignore.data(), static_cast<std::size_t>(ignored)));
            if (!probe) break;
            const SurfaceHit other = refineHit(scene_, ray.origin, ray.dir, *probe);
            if (std::abs(other.t - hit.t) > tolerance ||
                !isDielectric(scene_.materials[static_cast<std::size_t>(other.material)]))
                break;
            cross(other, false);
            ++context.coincidentFaces;
            if (other.t > glm::dot(out.farPoint - ray.origin, ray.dir)) out.farPoint = other.p;
            out.featureSize = std::max(out.featureSize, other.featureSize);
            ignore[static_cast<std::size_t>(ignored)] = other.object;
        }
    }
    out.etaT = out.beyond.ior();
    return out;
}

Color WhittedIntegrator::dielectric(const Ray& ray, const SurfaceHit& hit, const Material& material,
                                    int depth, const Color& throughput, const MediumStack& media,
                                    TraceContext& context) const {
    (void)material;
    if (!plan_.refraction || depth >= scene_.limits.maxDepth) return Color(0.0);
    const Vec3 wo = -ray.dir;
    // The geometric normal decides the side; the shading normal (a tessellated sphere's
    // interpolated normal) bends the rays, unless it faces away from the viewer.
    const bool front = glm::dot(hit.ng, wo) > 0.0;
    const Vec3 sideNormal = front ? hit.ng : -hit.ng;  // on the side of wo
    Vec3 n = front ? hit.ns : -hit.ns;
    if (glm::dot(n, wo) <= 0.0) n = sideNormal;

    const Interface face = crossInterface(ray, hit, media, context);
    const double eta = face.etaT / face.etaI;
    Color L(0.0);
    if (eta == 1.0) {
        // Index-matched (an IOR-1 object, or a face inside a medium that outranks it): no
        // reflection, no bending, only the colour.
        const Color weight = face.transmittance;
        const Color passThroughput = throughput * weight;
        if (maxComponent(passThroughput) <= scene_.limits.minContribution) return L;
        return weight * trace(spawn(hit, face.farPoint, sideNormal, ray.dir), RayKind::Refraction,
                              depth + 1, passThroughput, face.beyond, context);
    }
    const double cosI = glm::dot(wo, n);
    const double R = fresnelDielectric(cosI, eta);
    const Color reflectedThroughput = throughput * R;
    if (maxComponent(reflectedThroughput) > scene_.limits.minContribution) {
        Vec3 r = reflect(wo, n);
        if (glm::dot(r, sideNormal) <= 0.0) r = reflect(wo, sideNormal);
        L += R * trace(spawn(hit, hit.p, sideNormal, r), RayKind::Reflection, depth + 1,
                       reflectedThroughput, media, context);
    }
    if (R >= 1.0) {
        ++context.totalInternalReflections;
        return L;
    }
    auto t = refract(wo, n, eta);
    if (t && glm::dot(*t, sideNormal) >= 0.0) t = refract(wo, sideNormal, eta);  // bent back out
    if (!t) {
        ++context.totalInternalReflections;
        return L;
    }
    // Radiance crossing the interface scales by T / eta^2 (NUMERICS.md, Fresnel).
    const Color weight = face.transmittance * ((1.0 - R) / (eta * eta));
    const Color refractedThroughput = throughput * weight;
    if (maxComponent(refractedThroughput) > scene_.limits.minContribution) {
        L += weight * trace(spawn(hit, face.farPoint, sideNormal, *t), RayKind::Refraction,
                            depth + 1, refractedThroughput, face.beyond, context);
    }
    return L;
}

}  // namespace snell
