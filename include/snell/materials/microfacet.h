#pragma once
// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, with Smith masking.
//
// Conventions: local shading frame, z = the macro-surface normal. Directions point
// away from the surface. Every function here works on the upper side (w.z > 0);
// a caller whose direction is below the surface mirrors the configuration
// (z -> -z) first, which the GGX heightfield allows: its slope distribution is
// symmetric, so the microsurface seen from below is again a GGX surface with the
// same alpha. Microfacet normals m always have m.z >= 0.
//
// Sources:
//  - Walter, Marschner, Li, Torrance 2007, "Microfacet Models for Refraction through
//    Rough Surfaces" (EGSR), eqs. 33-34: D and G1 for GGX.
//  - Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based
//    BRDFs" (JCGT 3(2)), eqs. 72 (Lambda for GGX) and 99 (height-correlated G2).
//  - Heitz 2018, "Sampling the GGX Distribution of Visible Normals" (JCGT 7(4)):
//    sampleGgxVisibleNormal and the density D_w(m) = G1(w) max(0, w.m) D(m) / w.z.
//
// Roughness mapping: the user-facing `roughness` r in [0, 1] maps to alpha = r^2
// (Burley 2012, "Physically-Based Shading at Disney", section 5.4): perceptually more
// uniform than alpha itself. alpha is the dimensionless GGX width: the slope density
// is P22(x, y) = 1 / (pi alpha^2 (1 + (x^2 + y^2) / alpha^2)^2) (Heitz 2014 eq. 70);
// alpha = 1 is very rough.
//
// Choice of G: height-correlated, G2(o, i) = 1 / (1 + Lambda(o) + Lambda(i)), as in
// pbrt-v4 (TrowbridgeReitzDistribution::G). Heitz 2014 (section 6) shows that it is
// closer to the exact masking-shadowing of a random heightfield than the separable
// product G1(o) G1(i) of Walter 2007, which counts the correlation between masking
// and shadowing twice and so over-darkens rough surfaces (they differ by about 1% at
// alpha 0.5, more at grazing). The visible-normal sample weight G2 / G1(o) =
// (1 + Lambda(o)) / (1 + Lambda(o) + Lambda(i)) stays <= 1. We use the same form for
// reflection and transmission, as pbrt-v4 does.
#include "snell/core/math.h"

namespace snell {

// Below this alpha a surface is treated as smooth (a delta BSDF) by callers: the
// GGX lobe is narrower than ~0.1 degree, and the rough evaluation only costs
// variance there (docs/numerics.md, "Smooth limit").
inline constexpr double kSmoothAlpha = 1e-3;
// The microfacet functions clamp alpha to at least this, so that alpha^4 and
// 1/alpha^2 stay far from underflow and overflow (D(m) <= 1/(pi kMinAlpha^2) ~ 3e15).
inline constexpr double kMinAlpha = 1e-8;

inline bool effectivelySmooth(double alpha) {
    return !(alpha >= kSmoothAlpha);
}

// alpha = roughness^2, roughness clamped to [0, 1].
double roughnessToAlpha(double roughness);

// GGX normal distribution D(m) (Walter 2007 eq. 33), for unit m; 0 for m.z <= 0.
// Written as 1 / (pi alpha^2 ((m.x^2 + m.y^2) / alpha^2 + m.z^2)^2), which is the
// same for unit m and needs no tangent or cos^4 (nothing blows up at m.z -> 0).
// Normalised so that the projected area integrates to one: int D(m) m.z dm = 1.
double ggxD(const Vec3& m, double alpha);

// Smith Lambda(w) = (sqrt(1 + alpha^2 tan^2(theta)) - 1) / 2 (Heitz 2014 eq. 72),
// evaluated as t / (2 (sqrt(1 + t) + 1)) with t = alpha^2 tan^2(theta) so that small
// t keeps its digits. Depends on |w.z| only; +infinity at w.z = 0.
double ggxLambda(const Vec3& w, double alpha);

// Smith masking G1(w) = 1 / (1 + Lambda(w)); 0 at w.z = 0.
double ggxG1(const Vec3& w, double alpha);

// Height-correlated masking-shadowing G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)).
double ggxG2(const Vec3& wo, const Vec3& wi, double alpha);

// Samples a microfacet normal m visible from w (Heitz 2018, listing 1), distributed
// with density ggxVisibleNormalPdf(w, m). w is mirrored to the upper side if
// w.z < 0. The result has m.z >= 0 and w.m >= 0 (up to rounding).
Vec3 sampleGgxVisibleNormal(const Vec3& w, double alpha, const Vec2& u);

// D_w(m) = G1(w) max(0, w.m) D(m) / |w.z| (Heitz 2018 eq. 1), the density of m (per
// unit solid angle of m) produced by sampleGgxVisibleNormal, with the same mirroring
// of w when w.z < 0; 0 if w.z = 0.
double ggxVisibleNormalPdf(const Vec3& w, const Vec3& m, double alpha);

}  // namespace snell
