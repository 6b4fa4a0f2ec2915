#pragma once
// The lecture's reflection model and its physical counterpart, written once and
// called by every renderer through materials/bsdf.h (docs/design.md, "One Scene, two renderers").
//
// Conventions: n is the unit shading normal on the viewer's side, wo the unit
// direction to the viewer, wi the unit direction to the light (all pointing away).
#include "snell/materials/material.h"

namespace snell {

// Light reflected toward wo from one light whose `incident` (I_l * att * cone) arrives
// from wi. Lecture: incident * [Kd (L.N) + Ks (R.V)^n], R the mirror of L about N.
// Physical: incident * (L.N) * [Kd/pi + Ks (n + 2)/(2 pi) (R.V)^n] (normalised Phong,
// Lafortune & Willems 1994), so with inverse-square attenuation a Lambertian point
// gives rho/pi * I cos(theta)/r^2. Zero when the light is below the surface.
// Inline: it runs for every light at every shaded point of every renderer.
inline Color reflectDirect(ReflectionModel model, const LocalTerms& material, const Vec3& n,
                           const Vec3& wo, const Vec3& wi, const Color& incident) {
    const double cosL = glm::dot(n, wi);
    if (cosL <= 0.0) return Color(0.0);
    double specular = 0.0;
    if (material.ks > 0.0) {
        const double cosR = glm::dot(reflect(wi, n), wo);  // R.V
        if (cosR > 0.0) specular = material.ks * powExponent(cosR, material.exponent);
    }
    if (model == ReflectionModel::Lecture) return incident * (material.kd * cosL + specular);
    const double lobeNorm = (material.exponent + 2.0) / (2.0 * kPi);
    return incident * cosL * (material.kd * kInvPi + specular * lobeNorm);
}

// The ambient term Ka * Ia (both models).
inline Color reflectAmbient(const LocalTerms& material, const Color& ambient) {
    return material.ka * ambient;
}

}  // namespace snell
