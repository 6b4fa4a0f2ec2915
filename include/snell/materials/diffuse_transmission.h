#pragma once
// Diffuse transmission (milk glass, opal glass, paper, thin translucent sheets): light
// that crosses the surface leaves the far side in a cosine (Lambertian) distribution,
// whatever its incident direction; optionally part of it is diffusely reflected.
//
//   f(wo, wi) = reflectance / pi    if wo and wi are on the same side,
//               transmittance / pi  if they are on opposite sides
// (pbrt-v4 DiffuseTransmissionBxDF; Lambert's law on each side).
//
// Conventions (DESIGN.md): local shading frame, z = the outward normal; wo and wi
// point away from the surface; either may be below (wo.z < 0 means arriving from
// inside). The model is a thin scattering layer with the same medium on both sides of
// its own interface, so it has no 1/eta^2 radiance factor: f is symmetric,
// f(wo, wi) = f(wi, wo), and the same in radiance and importance transport. The
// integral of f |wi.z| over the sphere is reflectance + transmittance <= 1.
//
// Sampling picks the reflected hemisphere with probability
// reflectance / (reflectance + transmittance) and draws a cosine-weighted direction
// there, so the sample weight is exactly reflectance + transmittance.
#include <optional>
#include <string>
#include <vector>

#include "snell/materials/bsdf_sample.h"

namespace snell {

// Parameters:
//   transmittance  double  fraction of the incident power leaving the far side, in
//                          [0, 1]; default 1 (dimensionless). The material tint is
//                          applied by the caller.
//   reflectance    double  fraction diffusely reflected back, in [0, 1]; default 0
//                          (dimensionless). transmittance + reflectance <= 1.
struct DiffuseTransmission {
    double transmittance = 1.0;
    double reflectance = 0.0;
};

// Messages for contradictory or out-of-range parameters (empty when valid), for the
// scene validator to attach a file and JSON path to.
std::vector<std::string> validateDiffuseTransmission(const DiffuseTransmission& bsdf);

// f(wo, wi) (1/sr), without the cosine; 0 if either direction is in the surface plane.
double evalDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo, const Vec3& wi);

// Density (1/sr) of sampleDiffuseTransmission producing wi.
double pdfDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo, const Vec3& wi);

// uc chooses reflection vs transmission; u draws the cosine-weighted direction.
// nullopt if wo is in the surface plane or reflectance + transmittance = 0.
std::optional<BsdfSample> sampleDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo,
                                                    double uc, const Vec2& u);

std::ostream& operator<<(std::ostream& os, const DiffuseTransmission& bsdf);

}  // namespace snell
