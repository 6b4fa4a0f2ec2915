#pragma once
// Snell refraction and exact unpolarised Fresnel reflectance at a dielectric interface.
//
// Conventions (DESIGN.md): directions point away from the surface; `n` is a unit
// normal on the same side as `wi` (cos(theta_i) = dot(wi, n) >= 0); eta is the
// relative index n_transmitted / n_incident. All forms are built on
// q = (eta - 1)(eta + 1) = eta^2 - 1 so that eta = 1 is exact (no bending, R = 0)
// and eta near 1 keeps its digits (docs/numerics.md, "Reflectance built on q").
#include <optional>

#include "snell/core/math.h"

namespace snell {

// eta^2 cos^2(theta_t) = cos^2(theta_i) + eta^2 - 1; total internal reflection iff < 0
// (or = 0 with eta < 1: exactly at the critical angle).
// Returns cos(theta_t) (>= 0), or nullopt on total internal reflection.
std::optional<double> cosThetaTransmitted(double cosThetaI, double eta);

// Unpolarised dielectric reflectance R = (Rs + Rp) / 2 (Born & Wolf, Principles of
// Optics, 1.5.2). cosThetaI in [0, 1]; returns 1 on total internal reflection.
double fresnelDielectric(double cosThetaI, double eta);

// The transmitted fraction of power, computed independently of R from the amplitude
// transmission coefficients t_s, t_p: T = (eta cos_t / cos_i) (t_s^2 + t_p^2) / 2.
// Used to check R + T = 1; 0 on total internal reflection.
double fresnelTransmittance(double cosThetaI, double eta);

// The refracted direction (pointing away from the surface, into the other medium) of
// wi about n, with eta = n_t / n_i; nullopt on total internal reflection.
// Incident, refracted, reflected directions and n lie in one plane (Snell's law).
std::optional<Vec3> refract(const Vec3& wi, const Vec3& n, double eta);

// The reflectance of a thin slab whose faces each reflect R, its inter-reflections summed
// incoherently: R + (1 - R)^2 R / (1 - R^2) = 2R / (1 + R) (Pharr, Jakob and Humphreys,
// "Physically Based Rendering", 4th ed., section 9.5.3, the thin dielectric); the rest, less
// the tint, passes straight through.
inline double thinSlabReflectance(double R) {
    return R < 1.0 ? 2.0 * R / (1.0 + R) : 1.0;
}

}  // namespace snell
