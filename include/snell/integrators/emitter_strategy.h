#pragma once
// Which emitters a path vertex samples by next-event estimation (docs/progressive.md,
// "Light samples only where they can pay").
//
// MIS combines a light sample and the BSDF sample at every vertex with a non-delta lobe.
// Behind frosted glass the lobe is narrow and the emitter (a backdrop) large: a BSDF sample
// finds the emitter almost every time, and the light sample, uniform over the emitter's
// area, almost never lands in the lobe, so it costs a shadow ray and buys no noise
// (docs/performance.md, "Emitter sampling"). Such a vertex leaves that emitter to its BSDF
// sample alone: no light sample toward it, and the emission a BSDF sample from the vertex
// finds on it counts with weight 1. Each (vertex, emitter) pair then uses one unbiased
// estimator or the other (Veach 1997, ch. 9: the weights of each pair still sum to 1), and
// the choice depends only on the vertex (its position and BSDF) and the emitter, never on
// a sampled direction, so the image's expectation is that of MIS everywhere.
#include <cmath>

#include "snell/lights/area_light.h"
#include "snell/materials/bsdf.h"

namespace snell {

// A generous solid angle (sr) of the BSDF's widest lobe, from its parameters alone: for
// rough glass the cone holding half of the GGX reflection lobe, pi (2 alpha)^2 (half of
// the visible normals lie within tan theta_m < alpha, and reflection doubles the angle;
// refraction spreads less: by |1 - 1/eta| instead of 2). Infinity for every other BSDF:
// a diffuse lobe is wide, and the local model's and pbr's lobes are left to MIS.
double lobeSolidAngle(const Bsdf& bsdf);

// What the path tracer keeps of each emitter for the choice: its bounds and area.
struct EmitterExtent {
    Vec3 boundsMin{0.0}, boundsMax{0.0};
    Vec3 centre{0.0};
    double radius2 = 0.0;  // of the sphere around the bounds (half the diagonal, squared)
    double area = 0.0;     // m^2

    explicit EmitterExtent(const AreaLightSampler& light);
};

// An upper bound on the solid angle (sr) the emitter fills seen from p: the smaller of its
// bounding sphere's cone (2 pi from inside the sphere) and area / (distance to its box)^2.
double emitterSolidAngleBound(const EmitterExtent& emitter, const Vec3& p);

// How many times the lobe the emitter's solid angle must be for the light sample to be
// left out. 4: the lobe bound is already several times the lobe of refraction.
inline constexpr double kEmitterOverLobe = 4.0;

// Whether the vertex at p with a lobe of `lobe` sr (lobeSolidAngle) leaves `emitter` to its
// BSDF sample: the emitter fills more than kEmitterOverLobe times the lobe.
inline bool bsdfSampleSuffices(double lobe, const EmitterExtent& emitter, const Vec3& p) {
    return std::isfinite(lobe) && emitterSolidAngleBound(emitter, p) > kEmitterOverLobe * lobe;
}

}  // namespace snell
