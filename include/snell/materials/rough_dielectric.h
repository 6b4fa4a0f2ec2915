#pragma once
// Rough dielectric interface (frosted glass): Walter, Marschner, Li, Torrance 2007,
// "Microfacet Models for Refraction through Rough Surfaces" (EGSR), with the GGX
// distribution, height-correlated Smith G2 and visible-normal sampling of
// microfacet.h, and the exact unpolarised Fresnel reflectance at each microfacet.
//
// Conventions (DESIGN.md): local shading frame, z = the outward geometric normal;
// wo and wi point away from the surface, so wo.z < 0 means the path arrives from
// inside the object. etaInside is the object's index (`ior`), etaOutside the
// surrounding medium's. At a crossing, eta = n_transmitted / n_incident.
//
// The value returned is f alone (no cosine factor), as in pbrt-v4. By default it is
// the radiance BSDF (TransportMode::Radiance): the transmitted part carries the
// factor 1 / etaRelative^2 = (n_wo / n_wi)^2 by which radiance scales across the
// interface (pbrt-v4 DielectricBxDF::f, Walter 2007 eq. 21 with o = wo). With that
// factor the radiance BTDF is not symmetric; it obeys
//     f(wo, wi) / n_wo^2 = f(wi, wo) / n_wi^2   (Veach 1997, PhD thesis, sec. 5.2),
// and the importance BTDF is its adjoint: f_importance(wo, wi) = f_radiance(wi, wo).
// Energy is conserved by the importance form: int f_importance(wo, wi) |wi.z| dwi <= 1.
//
// Callers treat effectivelySmooth(alpha) surfaces as smooth (specular) glass, and an
// index-matched interface (etaInside == etaOutside) as no interface: here both are
// only guarded, never NaN: the rough lobe of a matched interface collapses onto -wo
// and is returned as 0 / nullopt.
#include <optional>

#include "snell/materials/bsdf_sample.h"

namespace snell {

// Parameters (all dimensionless):
//   alpha       double  GGX width, = roughnessToAlpha(roughness); > 0, typically <= 1.
//   etaInside   double  refractive index inside the object (`ior`), > 0, e.g. 1.5.
//   etaOutside  double  refractive index of the surrounding medium, > 0; default 1.0.
struct RoughDielectric {
    double alpha;
    double etaInside;
    double etaOutside = 1.0;
};

// f(wo, wi) (1/sr), without the cosine. 0 if either direction lies in the surface
// plane, if the microfacet configuration is back-facing, or when the generalised
// half vector is degenerate (index-matched interface and wi = -wo).
double evalRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo, const Vec3& wi,
                           TransportMode mode = TransportMode::Radiance);

// The density (1/sr) with which sampleRoughDielectric produces wi. It integrates to
// less than one over the sphere: samples whose microfacet reflection or refraction
// leaves on the wrong side are discarded (single-scattering energy loss).
double pdfRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo, const Vec3& wi);

// Samples a visible microfacet normal (Heitz 2018), then reflection with probability
// F(wo.m) and refraction otherwise (uc decides). The sample weight f |cos| / pdf is
// G2 / G1(wo) <= 1 for reflection and (G2 / G1(wo)) / etaRelative^2 for transmission
// in radiance mode (G2 / G1(wo) <= 1 in importance mode). nullopt when the sample is
// lost: wo in the surface plane, the reflected or refracted direction on the wrong
// side of the macro surface, or a degenerate half vector.
std::optional<BsdfSample> sampleRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo,
                                                double uc, const Vec2& u,
                                                TransportMode mode = TransportMode::Radiance);

std::ostream& operator<<(std::ostream& os, const RoughDielectric& bsdf);

}  // namespace snell
