#include "snell/integrators/whitted.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "bench_probe.h"
#include "shadow_origin.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/environment.h"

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

// Glass or transmitting pbr bounding a medium (a thin-walled sheet has none inside).
bool isDielectric(const Material& m) {
    return m.boundsMedium();
}

// Beer-Lambert transmittance exp(-sigma_a t) of the innermost medium of `media` over a path
// of length t (KHR_materials_volume; GlassMaterial::absorption).
Color mediumTransmittance(const Scene& scene, const MediumStack& media, double t) {
    if (media.size == 0) return Color(1.0);
    const int object = media.entries[static_cast<std::size_t>(media.size - 1)].object;
    const Material& m = scene.materials[static_cast<std::size_t>(
        scene.objects[static_cast<std::size_t>(object)].material)];
    if (!m.boundsMedium()) return Color(1.0);
    const Color absorption = m.mediumAbsorption();
    if (!(maxComponent(absorption) > 0.0)) return Color(1.0);
    return glm::exp(-absorption * t);
}
}  // namespace

WhittedIntegrator::WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan,
                                     const WhittedOptions& options)
    : scene_(scene),
      accel_(accel),
      plan_(plan),
      options_(options),
      shading_{scene.model, scene.outsideIor, BsdfScope::Specular, &scene.textures},
      ambient_(ambientIntensity(scene.lights)),
      directLights_(directLights(scene.lights)),
      areaLights_(areaLightSamplers(scene, /*everyEmitter=*/false)),
      layers_(scene, accel, shading_, plan.surfaceFrames || plan.footprints) {
    for (const Object& o : scene.objects) {
        const Material& m = scene.materials[static_cast<std::size_t>(o.material)];
        if (const GlassMaterial* glass = m.glass())
            anyShadowTransmission_ |= glass->shadowTransmission;
        if (isDielectric(m)) ++dielectricObjects_;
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
            if (mayCoincide(bi, objectBounds(scene.objects[j]), accel.frameOrigin()))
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
        media = media.entered(*it, m.mediumIor());
    }
    return media;
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, TraceContext& context,
                                  const PixelCorners& corners) const {
    // Bound by reference: a conditional of the cached stack and mediaAt()'s value would copy
    // the stack for every camera ray.
    if (origin == scene_.camera.position)
        return radiance(origin, dir, cameraMedia_, context, corners);
    return radiance(origin, dir, mediaAt(origin), context, corners);
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, const MediumStack& media,
                                  TraceContext& context, const PixelCorners& corners) const {
    Ray ray;
    ray.origin = origin;
    ray.dir = dir;
    if (plan_.footprints && corners.valid) ray.corners = &corners;
    if (context.bench)
        return trace(ray, RayKind::Primary, 0, Color(1.0), media, context, *context.bench);
    NoProbe probe;
    return trace(ray, RayKind::Primary, 0, Color(1.0), media, context, probe);
}

Color WhittedIntegrator::transmission(const Vec3& origin, const Vec3& dir, double distance,
                                      TraceContext& context) const {
    NoProbe probe;
    return transmission(origin, dir, distance, context, probe);
}

WhittedIntegrator::Ray WhittedIntegrator::spawn(const SurfaceHit& hit, const Vec3& point,
                                                const Vec3& sideNormal, const Vec3& dir,
                                                const PixelCorners* corners) const {
    Ray ray;
    ray.corners = corners;
    // A ray leaving on the viewer's side starts in front of any coincident surface (a decal's
    // wall) too.
    const Vec3 from = glm::dot(dir, sideNormal) > 0.0 ? point + hit.clearance * sideNormal : point;
    ray.origin = accel_.spawnOrigin(from, sideNormal, dir, hit.featureSize);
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

template <typename Probe>
Color WhittedIntegrator::trace(const Ray& ray, RayKind kind, int depth, const Color& throughput,
                               const MediumStack& media, TraceContext& context,
                               Probe& probe) const {
    [[maybe_unused]] const auto timer = probe.time(kind);
    context.counts.add(kind);
    probe.record(ray.origin, ray.dir, kInfinity, false, kind);
    const auto rayHit = accel_.intersect(ray.origin, ray.dir, kInfinity);
    if (!rayHit) return mediumTransmittance(scene_, media, kInfinity) * escaped(ray);
    const SurfaceHit hit = refineHit(scene_, ray.origin, ray.dir, *rayHit);
    // Absorption on the way to the hit, inside absorbing glass.
    const Color absorbed = mediumTransmittance(scene_, media, hit.t);
    if (absorbed != Color(1.0))
        return absorbed *
               shadeHit(ray, kind, hit, depth, throughput * absorbed, media, context, probe);
    return shadeHit(ray, kind, hit, depth, throughput, media, context, probe);
}

template <typename Probe>
Color WhittedIntegrator::shadeHit(const Ray& ray, RayKind kind, const SurfaceHit& hit, int depth,
                                  const Color& throughput, const MediumStack& media,
                                  TraceContext& context, Probe& probe) const {
    if (isSelfHit(ray, hit)) ++context.selfHits;
    if (!layers_.active()) {
        ShadingPoint point =
            makeShadingPoint(scene_, hit, -ray.dir, plan_.surfaceFrames || plan_.footprints);
        return shade(ray, hit, point, depth, throughput, media, context, probe);
    }
    return layered(ray, kind, hit, depth, throughput, media, context, probe);
}

Color WhittedIntegrator::escaped(const Ray& ray) const {
    return scene_.environment
               ? escapedRadiance(scene_, ray.dir, ray.corners ? *ray.corners : PixelCorners{})
               : scene_.background;
}

template <typename Probe>
Color WhittedIntegrator::layered(const Ray& ray, RayKind kind, const SurfaceHit& nearest, int depth,
                                 const Color& throughput, const MediumStack& media,
                                 TraceContext& context, Probe& probe) const {
    // Decals and opacity (integrators/coincident_surfaces.h): the surfaces at this place in
    // priority order, each weighted by its opacity times what the ones before let through;
    // the rest of the ray goes on past them all, exactly (not sampled).
    Color L(0.0);
    double passing = 1.0;  // fraction of the ray not yet stopped by a surface
    Ray current = ray;
    SurfaceHit hit = nearest;
    for (int place = 0; place < kMaxShadowSurfaces; ++place) {
        const SurfaceLayers layers = layers_.at(current.origin, current.dir, hit);
        for (int i = 0; i < layers.count && passing > 0.0; ++i) {
            const SurfaceHit& h = layers.hits[static_cast<std::size_t>(i)];
            ShadingPoint point = layers_.shadingPoint(h, -current.dir);
            const double alpha = layers_.opacity(h, point);
            if (alpha > 0.0)
                L += (passing * alpha) * shade(current, h, point, depth,
                                               throughput * (passing * alpha), media, context,
                                               probe);
            passing *= 1.0 - alpha;
        }
        if (!(passing > 0.0) || maxComponent(throughput * passing) <= scene_.limits.minContribution)
            return L;
        current.origin = layers_.beyond(layers, current.dir);
        current.fromObject = -1;
        context.counts.add(kind);
        probe.record(current.origin, current.dir, kInfinity, false, kind);
        const auto next = accel_.intersect(current.origin, current.dir, kInfinity);
        if (!next) return L + passing * escaped(current);
        hit = refineHit(scene_, current.origin, current.dir, *next);
    }
    return L;
}

template <typename Probe>
Color WhittedIntegrator::shade(const Ray& ray, const SurfaceHit& hit, ShadingPoint& point,
                               int depth, const Color& throughput, const MediumStack& media,
                               TraceContext& context, Probe& probe) const {
    const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
    const Vec3 wo = -ray.dir;
    std::optional<CornerHits> cornerHits;
    if (ray.corners) {
        cornerHits = hitTangentPlane(*ray.corners, point);
        point.footprint = uvFootprint(*cornerHits, point);
    }
    applyRelief(material.relief, scene_.textures, point);  // after the footprint: bump reads it
    const Bsdf bsdf = evalMaterial(material, point, shading_);
    Color L = emittedRadiance(material, point, shading_);
    if (std::holds_alternative<SmoothDielectricBsdf>(bsdf))
        return L + dielectric(ray, hit, point, smoothGlassLobe(bsdf), Color(0.0),
                              cornerHits ? &*cornerHits : nullptr, depth, throughput, media,
                              context, probe);

    // Ambient and every light that is not shadowed (shading/direct_light.h).
    const ShadowOrigins origins(accel_, point, options_.terminatorFix);
    L += directLight(
        directLights_, point, bsdf, wo,
        [&](std::size_t, const LightContribution& c) {
            // The distance from the surface point, not the offset origin: they differ by the
            // spawn offset, far below anything that could stand between them and the light.
            return transmission(origins(c), c.sample.wi, c.sample.distance, context, probe);
        },
        ambientReflectance(bsdf) * ambient_);
    // Area lights: AreaLight::samples stratified shadow rays each (soft shadows).
    if (!areaLights_.empty())
        L += stratifiedAreaLight(
            areaLights_, scene_, shading_, point, bsdf, wo, [&](const LightContribution& c) {
                const Vec3 origin = origins(c);
                return transmission(origin, c.sample.wi, origins.reach(c, origin), context, probe);
            });

    // The ideal mirror: the local model's kr, or the Fresnel weight of a smooth pbr surface
    // (a rough one reflects only the direct light above: its lobe needs --mode mc).
    const Color kr = mirrorReflectance(bsdf, point, wo);
    // Transmitting pbr: w of what glass would refract and reflect, the pbr part's mirror
    // on the same reflected ray.
    if (const SmoothGlassLobe glass = smoothGlassLobe(bsdf); glass.glass)
        return L + dielectric(ray, hit, point, glass, kr, cornerHits ? &*cornerHits : nullptr,
                              depth, throughput, media, context, probe);
    if (!(maxComponent(kr) > 0.0)) return L;
    const Color mirrorThroughput = throughput * kr;
    if (plan_.mirrorReflection && depth < scene_.limits.maxDepth &&
        maxComponent(mirrorThroughput) > scene_.limits.minContribution) {
        std::optional<PixelCorners> mirrored;
        if (cornerHits) mirrored = reflectCorners(*ray.corners, *cornerHits, point);
        L += kr * trace(spawn(hit, hit.p, point.sideNormal(), mirrorDirection(point, wo),
                              mirrored ? &*mirrored : nullptr),
                        RayKind::Reflection, depth + 1, mirrorThroughput, media, context, probe);
    }
    return L;
}

template <typename Probe>
Color WhittedIntegrator::transmission(const Vec3& origin, const Vec3& dir, double distance,
                                      TraceContext& context, Probe& probe) const {
    [[maybe_unused]] const auto timer = probe.time(RayKind::Shadow);
    context.counts.add(RayKind::Shadow);
    probe.record(origin, dir, distance, true, RayKind::Shadow);
    if (!anyShadowTransmission_ && !layers_.anyTransparent()) {
        if (!accel_.occluded(origin, dir, distance)) return Color(1.0);
        ++context.shadowsBlocked;
        return Color(0.0);
    }
    // Through glass that lets shadows through (hit by hit, tinting at every face, the ray
    // going on unrefracted: the lecture's look; no caustics, no Fresnel loss) and partly
    // transparent surfaces (times 1 - opacity).
    int rays = 0;
    const Color T = layers_.shadowTransmittance(origin, dir, distance, true, rays);
    for (int i = 1; i < rays; ++i) context.counts.add(RayKind::Shadow);
    if (!(maxComponent(T) > 0.0)) ++context.shadowsBlocked;
    return T;
}

WhittedIntegrator::Interface WhittedIntegrator::crossInterface(const Ray& ray,
                                                               const SurfaceHit& hit,
                                                               const Color& tint,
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
        out.transmittance *= first ? tint : m.mediumTint();
        if (glm::dot(face.ng, ray.dir) < 0.0) {
            out.beyond = out.beyond.entered(face.object, m.mediumIor());
            if (out.beyond.size == MediumStack::kCapacity && media.size == MediumStack::kCapacity)
                ++context.mediaOverflows;
        } else if (out.beyond.contains(face.object)) {
            out.beyond = out.beyond.left(face.object);
        } else if (first) {
            // Leaving an object the path was not known to be in (its start was inside glass
            // that mediaAt could not see): the ray is in that glass now.
            out.etaI = m.mediumIor();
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

template <typename Probe>
Color WhittedIntegrator::dielectric(const Ray& ray, const SurfaceHit& hit,
                                    const ShadingPoint& point, const SmoothGlassLobe& lobe,
                                    const Color& alsoReflected, const CornerHits* cornerHits,
                                    int depth, const Color& throughput, const MediumStack& media,
                                    TraceContext& context, Probe& probe) const {
    if (!plan_.refraction || depth >= scene_.limits.maxDepth) return Color(0.0);
    const Vec3 wo = -ray.dir;
    const Vec3 sideNormal = point.sideNormal();
    // The reflected ray, of reflectance R, on the viewer's side.
    auto reflectedRay = [&](const Color& R, const Vec3& dir) {
        if (!(maxComponent(throughput * R) > scene_.limits.minContribution)) return Color(0.0);
        std::optional<PixelCorners> reflected;
        if (cornerHits) reflected = reflectCorners(*ray.corners, *cornerHits, point);
        return R * trace(spawn(hit, hit.p, sideNormal, dir, reflected ? &*reflected : nullptr),
                         RayKind::Reflection, depth + 1, throughput * R, media, context, probe);
    };
    if (lobe.glass->thin) {
        // A thin sheet (GlassMaterial::thinWalled): its two faces reflect thinSlabReflectance,
        // the rest goes straight on, tinted, in the same medium.
        const DielectricSplit split = splitDielectric(point, wo, lobe.glass->ior / media.ior());
        const double R =
            lobe.weight * (split.transmitted ? thinSlabReflectance(split.reflectance) : 1.0);
        const Color weight = (lobe.weight - R) * lobe.glass->tint;
        Color L = reflectedRay(R + alsoReflected, split.reflected);
        if (maxComponent(throughput * weight) > scene_.limits.minContribution)
            L += weight * trace(spawn(hit, hit.p, sideNormal, ray.dir, ray.corners),
                                RayKind::Refraction, depth + 1, throughput * weight, media, context,
                                probe);
        return L;
    }
    const Interface face = crossInterface(ray, hit, lobe.glass->tint, media, context);
    const double eta = face.etaT / face.etaI;
    if (eta == 1.0) {
        // Index-matched (an IOR-1 object, or a face inside a medium that outranks it): no
        // reflection, no bending, only the colour.
        Color L(0.0);
        if (maxComponent(alsoReflected) > 0.0)
            L = reflectedRay(alsoReflected, mirrorDirection(point, wo));
        const Color weight = lobe.weight * face.transmittance;
        const Color passThroughput = throughput * weight;
        if (maxComponent(passThroughput) <= scene_.limits.minContribution) return L;
        return L + weight * trace(spawn(hit, face.farPoint, sideNormal, ray.dir, ray.corners),
                                  RayKind::Refraction, depth + 1, passThroughput, face.beyond,
                                  context, probe);
    }
    // The shading normal bends both rays (materials/bsdf.h, splitDielectric).
    const DielectricSplit split = splitDielectric(point, wo, eta);
    const double R = lobe.weight * split.reflectance;
    Color L = reflectedRay(R + alsoReflected, split.reflected);
    if (!split.transmitted) {
        ++context.totalInternalReflections;
        return L;
    }
    // Radiance crossing the interface scales by T / eta^2 (docs/numerics.md, "Radiance
    // across an interface").
    const Color weight = face.transmittance * ((lobe.weight - R) / (eta * eta));
    const Color refractedThroughput = throughput * weight;
    if (maxComponent(refractedThroughput) > scene_.limits.minContribution) {
        std::optional<PixelCorners> refracted;
        if (cornerHits) refracted = refractCorners(*ray.corners, *cornerHits, point, eta);
        L += weight * trace(spawn(hit, face.farPoint, sideNormal, *split.transmitted,
                                  refracted ? &*refracted : nullptr),
                            RayKind::Refraction, depth + 1, refractedThroughput, face.beyond,
                            context, probe);
    }
    return L;
}

}  // namespace snell
