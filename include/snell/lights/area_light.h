#pragma once
// Area lights: an emissive object (quad, box, sphere or mesh) sampled as a light, so that the
// renderers can aim shadow rays at it instead of waiting for a path to hit it (docs/design.md,
// "The shading layer"; docs/scene-format.md, "Area lights").
//
// Sampling, one rule per shape, every pdf per unit solid angle at the shaded point:
//   quad, box, mesh  uniform by area (a box picks a face, a mesh a triangle, in proportion to
//                    its area: sampling/distribution2d.h with one row), converted to solid
//                    angle by distance^2 / |cos theta_light| (PBR 4th ed., section 6.1.2);
//   sphere           seen from outside, uniform over the cone of directions the sphere fills
//                    (pdf 1 / (2 pi (1 - cos theta_max)), PBR 4th ed., section 6.2.4, pbrt-v4's
//                    Sphere::Sample, with 1 - cos written sin^2 / (1 + cos) so that a small
//                    cone needs no series branch); from inside, uniform by area.
// Emission is two-sided (Material::emission, docs/design.md): a flat emitter shines from
// both faces, so |cos theta_light| is used and no face is dark.
//
// Which emitters are lights (areaLightsFor): Monte Carlo samples every emissive object, as
// pbrt and Mitsuba do, with multiple importance sampling against the BSDF, so the image is
// the same as without light sampling, only less noisy; Whitted and the rasterizer sample
// only the objects the scene names (an "area" light, or "light": true on the material), so
// the images of existing scenes do not change.
#include <optional>
#include <vector>

#include "snell/lights/light.h"
#include "snell/materials/bsdf.h"
#include "snell/sampling/distribution2d.h"
#include "snell/scene/scene.h"

namespace snell {

// A point chosen on an emitter, seen from the shaded point.
struct EmitterPoint {
    Vec3 p{0.0};            // on the emitter, world space, metres
    Vec3 ng{0.0};           // the emitter's geometric normal there, outward, unit
    Vec2 barycentric{0.0};  // meshes and boxes: (b1, b2) in the triangle `primitive`
    int primitive = 0;      // as refineHit numbers them (box: 2 face + k, mesh: triangle)
    Vec3 wi{0.0};           // unit, from the shaded point toward p
    double distance = 0.0;  // from the shaded point to p, metres
    double pdf = 0.0;       // solid-angle density of wi at the shaded point
};

class AreaLightSampler {
  public:
    AreaLightSampler(const Scene& scene, const AreaLight& light);

    // A point on the emitter chosen from `u` in [0, 1)^2 (the density in the file comment),
    // or nullopt when `ref` lies on or inside a flat emitter's plane (cos = 0) or on a sphere.
    std::optional<EmitterPoint> sample(const Vec3& ref, const Vec2& u) const;
    // The solid-angle density with which sample() from `ref` chooses the direction toward
    // `onLight`, a point of this emitter with geometric normal `ngLight`: what a path that
    // hits the emitter after a BSDF sample weighs its MIS weight with.
    double pdf(const Vec3& ref, const Vec3& onLight, const Vec3& ngLight) const;

    const AreaLight& light() const { return light_; }
    double area() const { return area_; }  // m^2
    // The area-weighted centre of the emitter's surface (the rasterizer's point light).
    Vec3 centroid() const { return centroid_; }
    // The axis-aligned box that holds the whole emitter (world space, metres).
    const Vec3& boundsMin() const { return boundsMin_; }
    const Vec3& boundsMax() const { return boundsMax_; }

  private:
    Vec3 onTriangle(int triangle, const Vec2& u, Vec2& barycentric) const;

    const Object& object_;
    AreaLight light_;
    double area_ = 0.0;
    Vec3 centroid_{0.0};
    Vec3 boundsMin_{0.0}, boundsMax_{0.0};
    Mesh triangles_;  // boxes and meshes: the triangles sampled (a box's 12, in face order)
    std::optional<Distribution2D> byArea_;  // one row: a triangle in proportion to its area
};

// The LightSample of an area light seen from `ref` (delta = false): direction, the distance
// a shadow ray may travel (to the chosen point less a gap that keeps the emitter from
// blocking it), the radiance it emits toward `ref` (the material's emission evaluated
// there through the shading layer, so a texture is read at the point), and the solid-angle
// pdf. `context` is the renderer's (for the textures).
std::optional<LightSample> sampleLi(const AreaLightSampler& sampler, const Scene& scene,
                                    const ShadingContext& context, const Vec3& ref, const Vec2& u);

// The area lights `renderer` samples (the rule in the file comment): Scene::areaLights, and
// for Monte Carlo (everyEmitter) also every other object whose material emits, with the
// default samples. In object order.
std::vector<AreaLight> areaLightsFor(const Scene& scene, bool everyEmitter);
std::vector<AreaLightSampler> areaLightSamplers(const Scene& scene, bool everyEmitter);

// The i-th of n points of a rotated Hammersley set in [0, 1)^2: ((i + rx) / n, the radical
// inverse of i in base 2 shifted by ry, mod 1). Stratified in x into n strata for every n, and
// low-discrepancy in 2D; `rotation` (Cranley-Patterson) decorrelates neighbouring points.
Vec2 rotatedHammersley(int i, int n, const Vec2& rotation);

}  // namespace snell
