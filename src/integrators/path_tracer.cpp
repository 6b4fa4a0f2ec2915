#include "snell/integrators/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shadow_origin.h"
#include "snell/accel/refine.h"
#include "snell/integrators/sample_dimensions.h"
#include "snell/sampling/distribution2d.h"
#include "snell/scene/plan.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/environment.h"

namespace snell {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Veach's power heuristic (beta = 2) for a sample of density `a` against density `b`.
double powerHeuristic(double a, double b) {
    const double a2 = a * a, b2 = b * b;
    return a2 + b2 > 0.0 ? a2 / (a2 + b2) : 0.0;
}

// The environment's luminance per texel, for its sampling distribution.
std::shared_ptr<const LatLongDistribution> environmentDistribution(const Scene& scene) {
    if (!scene.environment) return nullptr;
    const TextureSpec& map = scene.textures[static_cast<std::size_t>(scene.environment->texture)];
    const int w = map.texels->width(), h = map.texels->height();
    std::vector<double> luminanceOf(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int r = 0; r < h; ++r)
        for (int i = 0; i < w; ++i)
            luminanceOf[static_cast<std::size_t>(r) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(i)] =
                luminance(map.texels->lookup({(i + 0.5) / w, 1.0 - (r + 0.5) / h}, UvFootprint{},
                                             TextureFilter::Point));
    return std::make_shared<const LatLongDistribution>(luminanceOf, w, h);
}

// A surface that reflects nothing: the local model with ka = kd = ks = kr = 0 (the usual
// emitter, emission alone). Its light samples and its BSDF sample would all give 0, so the
// path ends after its emission with the same value, sooner (docs/performance.md).
bool reflectsNothing(const Bsdf& bsdf) {
    const auto* phong = std::get_if<PhongBsdf>(&bsdf);
    return phong && phong->local.ka == Color(0.0) && phong->local.kd == Color(0.0) &&
           !(phong->local.ks > 0.0) && phong->kr == Color(0.0);
}

}  // namespace

PathTracer::PathTracer(const Scene& scene, const Accel& accel, const PathOptions& options)
    : scene_(scene),
      accel_(accel),
      options_(options),
      // The local model is always the physical one here (path_tracer.h).
      shading_{ReflectionModel::Physical, scene.outsideIor, BsdfScope::Full, &scene.textures},
      surfaceFrames_(materialsReadSurfaceFrames(scene)),
      footprints_(texturesNeedFootprints(scene)),
      environment_(environmentDistribution(scene)),
      ambient_(ambientIntensity(scene.lights)),
      directLights_(directLights(scene.lights)),
      areaLights_(areaLightSamplers(scene, /*everyEmitter=*/true)),
      areaLightOf_(scene.objects.size(), -1),
      layers_(scene, accel, shading_, surfaceFrames_ || footprints_) {
    for (std::size_t i = 0; i < areaLights_.size(); ++i)
        areaLightOf_[static_cast<std::size_t>(areaLights_[i].light().object)] = static_cast<int>(i);
    if (options_.emitters == EmitterSampling::BsdfOnly) areaLights_.clear();
    if (areaLights_.empty()) return;
    for (const AreaLightSampler& light : areaLights_) emitterExtents_.emplace_back(light);
    std::vector<double> power;
    for (const AreaLightSampler& light : areaLights_) {
        const Object& object = scene.objects[static_cast<std::size_t>(light.light().object)];
        power.push_back(
            luminance(scene.materials[static_cast<std::size_t>(object.material)].emission) *
            light.area());
    }
    // Emitters of zero power (degenerate) everywhere: choose uniformly instead.
    if (std::all_of(power.begin(), power.end(), [](double w) { return !(w > 0.0); }))
        std::fill(power.begin(), power.end(), 1.0);
    const int count = static_cast<int>(power.size());
    areaLightChoice_.emplace(std::move(power), count, 1);
}

Color PathTracer::misLight(const LightSample& sample, const ShadingPoint& point, const Bsdf& bsdf,
                           const Vec3& wo, const ShadowOrigins& origins, PathContext& context,
                           bool weighted) const {
    if (blockedByItself(point, sample.wi, sample.distance)) return Color(0.0);  // cheaper first
    const auto c = lightContribution(sample, point, bsdf, wo);
    if (!c) return Color(0.0);
    const Vec3 origin = origins(*c);
    const Color T = shadowTransmittance(origin, sample.wi, origins.reach(*c, origin), context);
    if (!(maxComponent(T) > 0.0)) return Color(0.0);
    if (!weighted) return T * c->value;
    return T * c->value * powerHeuristic(sample.pdf, pdfBsdf(bsdf, point, wo, sample.wi));
}

namespace {

// The object a shading point lies on when it is closed, convex and opaque (a sphere or box
// whose material lets no light through its surface), else nullptr.
const Object* closedOpaqueObject(const Scene& scene, const ShadingPoint& point) {
    const Object& object = scene.objects[static_cast<std::size_t>(point.object)];
    if (object.shape != ShapeType::Sphere && object.shape != ShapeType::Box) return nullptr;
    if (scene.materials[static_cast<std::size_t>(object.material)].partlyTransparent())
        return nullptr;
    return &object;
}

}  // namespace

bool PathTracer::blockedByItself(const ShadingPoint& point, const Vec3& wi, double distance) const {
    if (!(glm::dot(wi, point.ng) < 0.0)) return false;  // leaves the object: trace it
    const Object* closed = closedOpaqueObject(scene_, point);
    if (!closed) return false;
    const Object& object = *closed;
    double exit = kInfinity;  // from point.p along wi to where the ray leaves the object
    switch (object.shape) {
        case ShapeType::Sphere:  // the chord 2 r cos(theta) from a point on the sphere
            exit = -2.0 * object.sphere.radius * glm::dot(wi, point.ng);
            break;
        case ShapeType::Box: {  // the nearest slab exit, in the box's frame
            const Box& box = object.box;
            const Vec3 p = glm::transpose(box.axes) * (point.p - box.center);
            const Vec3 d = glm::transpose(box.axes) * wi;
            for (int i = 0; i < 3; ++i)
                if (d[i] != 0.0)
                    exit = std::min(exit,
                                    ((d[i] > 0.0 ? 1.0 : -1.0) * box.halfExtents[i] - p[i]) / d[i]);
            break;
        }
        case ShapeType::Quad:
        case ShapeType::Mesh:
            return false;  // not known to be closed and convex (closedOpaqueObject)
    }
    // A light beyond the exit (with a margin for the point's rounding) is blocked by the
    // object's own far side; a light inside the object is left to the shadow ray.
    return exit * (1.0 + 1e-6) + 1e-9 < distance;
}

bool PathTracer::emitterBehindItself(const ShadingPoint& point,
                                     const AreaLightSampler& light) const {
    if (light.light().object == point.object) return false;
    const Object* object = closedOpaqueObject(scene_, point);
    if (!object) return false;
    const Vec3 centre = 0.5 * (light.boundsMin() + light.boundsMax());
    const Vec3 half = 0.5 * (light.boundsMax() - light.boundsMin());
    // Every emitter point q has dot(q - p, ng) < 0, so wi enters the object (blockedByItself):
    // the largest dot over the emitter's box is dot(centre - p, ng) + dot(half, |ng|).
    if (!(glm::dot(centre - point.p, point.ng) + glm::dot(half, glm::abs(point.ng)) < 0.0))
        return false;
    // And every q lies outside the object, so beyond its far side. The margin, 1e-3 of a bound
    // on |q - p|, exceeds the gap by which a shadow ray stops short of the emitter (1e-4 of
    // the distance, area_light.cpp), so this is what tracing the ray would find.
    const double objectSize = object->shape == ShapeType::Sphere
                                  ? object->sphere.radius
                                  : glm::length(object->box.halfExtents);
    const Vec3 objectCentre =
        object->shape == ShapeType::Sphere ? object->sphere.center : object->box.center;
    const double margin =
        1e-3 * (glm::length(half) + glm::length(centre - objectCentre) + objectSize);
    if (object->shape == ShapeType::Sphere) {  // the emitter's box misses the ball
        const Vec3 nearest = glm::clamp(objectCentre, light.boundsMin(), light.boundsMax());
        return glm::length(nearest - objectCentre) > object->sphere.radius + margin;
    }
    // A box: some face plane has the whole emitter box beyond it.
    const Box& box = object->box;
    for (int axis = 0; axis < 3; ++axis) {
        const Vec3 a = box.axes[axis];
        const double offset = glm::dot(centre - box.center, a);
        const double reach = glm::dot(half, glm::abs(a));
        if (offset - reach > box.halfExtents[axis] + margin ||
            offset + reach < -box.halfExtents[axis] - margin)
            return true;
    }
    return false;
}

bool PathTracer::leftToBsdfSample(int light, const Vec3& from, double lobe) const {
    return options_.emitters == EmitterSampling::Mis &&
           bsdfSampleSuffices(lobe, emitterExtents_[static_cast<std::size_t>(light)], from);
}

Color PathTracer::areaLights(const ShadingPoint& point, const Bsdf& bsdf, double lobe,
                             const Vec3& wo, const ShadowOrigins& origins, SampleStream& stream,
                             PathContext& context) const {
    // With a few emitters, first ask whether the vertex leaves every one of them to its
    // BSDF sample (behind frosted glass it does): then nothing is drawn at all.
    constexpr std::size_t kFewEmitters = 8;
    if (std::isfinite(lobe) && areaLights_.size() <= kFewEmitters) {
        bool everyLeft = true;
        for (std::size_t i = 0; i < areaLights_.size() && everyLeft; ++i)
            everyLeft = leftToBsdfSample(static_cast<int>(i), point.p, lobe);
        if (everyLeft) return Color(0.0);
    }
    const double uChoice = stream.next();
    const int chosen = areaLightChoice_->sample({uChoice, 0.5}).column;
    // The BSDF sample alone finds this emitter here, with weight 1 (emitterHitWeight).
    if (leftToBsdfSample(chosen, point.p, lobe)) return Color(0.0);
    const AreaLightSampler& light = areaLights_[static_cast<std::size_t>(chosen)];
    if (emitterBehindItself(point, light)) return Color(0.0);
    const double u0 = stream.next(), u1 = stream.next();  // the dimensions after uChoice
    auto sample = sampleLi(light, scene_, shading_, point.p, {u0, u1});
    if (!sample) return Color(0.0);
    sample->pdf *= areaLightChoice_->cellProbability(chosen, 0);
    return misLight(*sample, point, bsdf, wo, origins, context,
                    options_.emitters != EmitterSampling::LightsOnly);
}

double PathTracer::emitterHitWeight(const SurfaceHit& hit, const Vec3& from, double scatterPdf,
                                    double lobe) const {
    if (!(scatterPdf > 0.0)) return 1.0;  // from the camera or a delta lobe: no light sample
    const int light = areaLightOf_[static_cast<std::size_t>(hit.object)];
    if (light < 0) return 1.0;
    switch (options_.emitters) {
        case EmitterSampling::Mis:
            if (leftToBsdfSample(light, from, lobe)) return 1.0;  // no light sample toward it
            [[fallthrough]];
        case EmitterSampling::MisEveryVertex:
            return powerHeuristic(scatterPdf, areaLightChoice_->cellProbability(light, 0) *
                                                  areaLights_[static_cast<std::size_t>(light)].pdf(
                                                      from, hit.p, hit.ng));
        case EmitterSampling::LightsOnly:
            return 0.0;
        case EmitterSampling::BsdfOnly:
            return 1.0;
    }
    return 1.0;
}

Color PathTracer::environmentLight(const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo,
                                   const ShadowOrigins& origins, SampleStream& stream,
                                   PathContext& context) const {
    const double u0 = stream.next(), u1 = stream.next();
    const LatLongSample s = environment_->sample({u0, u1});
    if (!(s.pdf > 0.0)) return Color(0.0);
    LightSample sample;
    sample.wi = scene_.environment->worldFromMap * s.direction;
    sample.distance = kInfinity;
    sample.delta = false;
    sample.pdf = s.pdf;
    sample.incident = escapedRadiance(scene_, sample.wi);
    return misLight(sample, point, bsdf, wo, origins, context);
}

Color PathTracer::shadowTransmittance(const Vec3& origin, const Vec3& dir, double distance,
                                      PathContext& context) const {
    if (!layers_.anyTransparent()) {
        context.counts.add(RayKind::Shadow);
        return accel_.occluded(origin, dir, distance) ? Color(0.0) : Color(1.0);
    }
    // Partly transparent surfaces pass light times 1 - opacity; glass blocks shadow rays here
    // (it is reached by paths instead).
    int rays = 0;
    const Color T = layers_.shadowTransmittance(origin, dir, distance, false, rays);
    for (; rays > 0; --rays) context.counts.add(RayKind::Shadow);
    return T;
}

Color PathTracer::radiance(const Vec3& origin, const Vec3& dir, SampleStream& stream,
                           PathContext& context, const PixelCorners& pixel) const {
    Color L(0.0);
    Color beta(1.0);        // path throughput
    double etaScale = 1.0;  // product of eta^2 over refractions: undoes 1/eta^2 for roulette
    Vec3 o = origin, d = dir;
    // The pixel's corner rays along the path while it scatters only by delta lobes; a rough
    // or diffuse bounce spreads the footprint beyond what four rays describe, and textures
    // seen after it are filtered without one (docs/textures.md).
    PixelCorners corners = footprints_ ? pixel : PixelCorners{};
    RayKind kind = RayKind::Primary;
    double scatterPdf = 0.0;      // solid-angle pdf of the last BSDF sample; 0 after a delta lobe
    double scatterLobe = 0.0;     // lobeSolidAngle of the BSDF that sample came from
    Vec3 scatteredFrom = origin;  // the surface point the last BSDF sample left
    for (int depth = 0;; ++depth) {
        context.counts.add(kind);
        const auto rayHit = accel_.intersect(o, d, kInfinity);
        std::optional<SurfaceHit> found;
        if (rayHit) found = refineHit(scene_, o, d, *rayHit);
        if (found && layers_.active()) {
            // Decals and opacity: the surface the path meets, passing partly transparent ones
            // stochastically (integrators/coincident_surfaces.h).
            int passes = 0;
            SampleStream coins = stream.independentStream(dims::atBounce(depth, dims::kOpacity));
            found = layers_.stochasticSurface(o, d, *found, coins, passes);
            for (; passes > 0; --passes) context.counts.add(kind);
        }
        if (!found) {
            // After a non-delta lobe the environment was also sampled directly (MIS).
            const double weight =
                environment_ && scatterPdf > 0.0
                    ? powerHeuristic(
                          scatterPdf,
                          environment_->pdf(glm::transpose(scene_.environment->worldFromMap) * d))
                    : 1.0;
            L += beta * (weight * escapedRadiance(scene_, d, corners));
            break;
        }
        const SurfaceHit& hit = *found;
        const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
        // Beer-Lambert absorption (KHR_materials_volume): a ray that meets absorbing glass (or
        // transmitting pbr) from inside has travelled through it. Nested glass is not tracked
        // here (the Whitted tracer's medium stack does), so this is exact for glass objects
        // that do not overlap.
        if (material.boundsMedium() && glm::dot(hit.ng, d) > 0.0) {
            const Color absorption = material.mediumAbsorption();
            if (maxComponent(absorption) > 0.0) beta *= glm::exp(-absorption * hit.t);
        }
        const Vec3 wo = -d;
        ShadingPoint point = makeShadingPoint(scene_, hit, wo, surfaceFrames_ || footprints_);
        const CornerHits cornerHits = hitTangentPlane(corners, point);
        point.footprint = uvFootprint(cornerHits, point);
        applyRelief(material.relief, scene_.textures, point);  // bump reads the footprint
        const Color emitted = emittedRadiance(material, point, shading_);
        if (maxComponent(emitted) > 0.0)
            L += beta * (emitterHitWeight(hit, scatteredFrom, scatterPdf, scatterLobe) * emitted);
        if (depth >= options_.maxDepth) break;
        const Bsdf bsdf = evalMaterial(material, point, shading_);
        if (reflectsNothing(bsdf)) break;
        const double lobe = lobeSolidAngle(bsdf);

        // Next-event estimation toward the point, spot and distant lights, with the ambient
        // term Ka Ia of the local model (shading/direct_light.h).
        if (hasNonDeltaLobes(bsdf)) {
            const ShadowOrigins origins(accel_, point, /*terminatorFix=*/true);
            // A light that the point's own object hides (blockedByItself: the back face of a
            // glass plate, the point light in front) adds 0 whatever the BSDF gives it: when
            // every light is hidden, only the ambient term is left, without evaluating f.
            const bool anyLightVisible =
                std::any_of(directLights_.begin(), directLights_.end(), [&](const Light* light) {
                    const auto s = sampleLi(*light, point.p);
                    return s && !blockedByItself(point, s->wi, s->distance);
                });
            if (!anyLightVisible)
                L += beta * (ambientReflectance(bsdf) * ambient_);
            else
                L += beta * directLight(
                            directLights_, point, bsdf, wo,
                            [&](std::size_t, const LightContribution& c) {
                                if (blockedByItself(point, c.sample.wi, c.sample.distance))
                                    return Color(0.0);
                                return shadowTransmittance(origins(c), c.sample.wi,
                                                           c.sample.distance, context);
                            },
                            ambientReflectance(bsdf) * ambient_);
            if (environment_) {
                stream.seek(dims::atBounce(depth, dims::kEnvironment));
                L += beta * environmentLight(point, bsdf, wo, origins, stream, context);
            }
            if (!areaLights_.empty()) {
                stream.seek(dims::atBounce(depth, dims::kLightChoice));
                L += beta * areaLights(point, bsdf, lobe, wo, origins, stream, context);
            }
        }

        stream.seek(dims::atBounce(depth, dims::kBsdfLobe));  // then kBsdfDirection
        const BsdfScatter scatter = sampleBsdf(bsdf, point, wo, stream);
        if (scatter.status == ScatterStatus::Lost) ++context.lostSamples;
        if (scatter.status != ScatterStatus::Scattered) break;
        beta *= scatter.weight;
        scatterPdf = scatter.delta ? 0.0 : scatter.pdf;
        scatterLobe = lobe;
        if (scatter.transmission) etaScale *= scatter.etaRelative * scatter.etaRelative;
        if (!scatter.delta || !corners.valid)
            corners = PixelCorners{};
        else
            corners = scatter.transmission
                          ? refractCorners(corners, cornerHits, point, scatter.etaRelative)
                          : reflectCorners(corners, cornerHits, point);
        kind = scatter.transmission ? RayKind::Refraction : RayKind::Reflection;

        if (depth + 1 >= options_.rouletteDepth) {
            // Russian roulette on the throughput without the radiance scaling by eta^2.
            const double rr = maxComponent(beta * etaScale);
            if (rr < 1.0) {
                const double q = std::max(0.0, 1.0 - rr);
                stream.seek(dims::atBounce(depth, dims::kRoulette));
                if (stream.next() < q) break;
                beta /= 1.0 - q;
            }
        }
        if (!(maxComponent(beta) > 0.0)) break;
        scatteredFrom = hit.p;
        // On the viewer's side, in front of any coincident surface (a decal's wall) too.
        const Vec3 side = point.sideNormal();
        const Vec3 from = glm::dot(scatter.wi, side) > 0.0 ? hit.p + hit.clearance * side : hit.p;
        o = accel_.spawnOrigin(from, hit.ng, scatter.wi, hit.featureSize);
        d = scatter.wi;
    }
    return L;
}

}  // namespace snell
