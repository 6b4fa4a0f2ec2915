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
Color reflectDirect(ReflectionModel model, const LocalTerms& material, const Vec3& n,
                    const Vec3& wo, const Vec3& wi, const Color& incident);

// The ambient term Ka * Ia (both models).
inline Color reflectAmbient(const LocalTerms& material, const Color& ambient) {
    return material.ka * ambient;
}

}  // namespace snell
