#pragma once
// Warps from the unit square to directions and points, with their densities.
// Directions are in a local frame whose z axis is the normal (see Frame in core/math.h).
#include "snell/core/math.h"

namespace snell {

// Cosine-weighted hemisphere around +z (Malley's method); pdf = cos(theta) / pi.
Vec3 sampleCosineHemisphere(const Vec2& u);
inline double cosineHemispherePdf(double cosTheta) {
    return cosTheta > 0.0 ? cosTheta * kInvPi : 0.0;
}

// Uniform sphere; pdf = 1 / (4 pi).
Vec3 sampleUniformSphere(const Vec2& u);
inline constexpr double kUniformSpherePdf = 1.0 / (4.0 * kPi);

// Concentric map of the square onto the unit disk (Shirley & Chiu 1997).
Vec2 sampleConcentricDisk(const Vec2& u);

}  // namespace snell
