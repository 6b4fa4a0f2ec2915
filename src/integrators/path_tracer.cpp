#include "snell/integrators/path_tracer.h"

#include <limits>

#include "shadow_origin.h"
#include "snell/accel/refine.h"
#include "snell/scene/plan.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/environment.h"

namespace snell {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

PathTracer::PathTracer(const Scene& scene, const Accel& accel, const PathOptions& options)
    : scene_(scene),
      accel_(accel),
      options_(options),
      // The local model is always the physical one here (path_tracer.h).
      shading_{ReflectionModel::Physical, scene.outsideIor, BsdfScope::Full, &scene.textures},
      surfaceFrames_(materialsReadSurfaceFrames(scene)),
      footprints_(texturesNeedFootprints(scene)),
      ambient_(ambientIntensity(scene.lights)),
      directLights_(directLights(scene.lights)) {}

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
    for (int depth = 0;; ++depth) {
        context.counts.add(kind);
        const auto rayHit = accel_.intersect(o, d, kInfinity);
        if (!rayHit) {
            L += beta * escapedRadiance(scene_, d, corners);
            break;
        }
        const SurfaceHit hit = refineHit(scene_, o, d, *rayHit);
        const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
        const Vec3 wo = -d;
        ShadingPoint point = makeShadingPoint(scene_, hit, wo, surfaceFrames_ || footprints_);
        const CornerHits cornerHits = hitTangentPlane(corners, point);
        point.footprint = uvFootprint(cornerHits, point);
        L += beta * emittedRadiance(material, point, shading_);
        if (depth >= options_.maxDepth) break;
        const Bsdf bsdf = evalMaterial(material, point, shading_);

        // Next-event estimation toward the point, spot and distant lights, with the ambient
        // term Ka Ia of the local model (shading/direct_light.h).
        if (hasNonDeltaLobes(bsdf)) {
            const ShadowOrigins origins(accel_, point, /*terminatorFix=*/true);
            L += beta * directLight(
                            directLights_, point, bsdf, wo,
                            [&](std::size_t, const LightContribution& c) {
                                context.counts.add(RayKind::Shadow);
                                return accel_.occluded(origins(c), c.sample.wi, c.sample.distance)
                                           ? Color(0.0)
                                           : Color(1.0);
                            },
                            ambientReflectance(bsdf) * ambient_);
        }

        const BsdfScatter scatter = sampleBsdf(bsdf, point, wo, stream);
        if (scatter.status == ScatterStatus::Lost) ++context.lostSamples;
        if (scatter.status != ScatterStatus::Scattered) break;
        beta *= scatter.weight;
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
                if (stream.next() < q) break;
                beta /= 1.0 - q;
            }
        }
        if (!(maxComponent(beta) > 0.0)) break;
        o = accel_.spawnOrigin(hit.p, hit.ng, scatter.wi, hit.featureSize);
        d = scatter.wi;
    }
    return L;
}

}  // namespace snell
