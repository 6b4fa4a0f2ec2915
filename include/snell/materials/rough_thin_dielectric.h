#pragma once
// A rough thin-walled dielectric sheet: glTF KHR_materials_transmission without
// KHR_materials_volume, with roughness (docs/bsdfs.md, "Transmitting pbr").
//
// The sheet is a GGX microsurface (microfacet.h) whose every microfacet is a thin slab of
// index ratio eta: a microfacet m seen from wo reflects wo about m with the slab's
// reflectance R = thinSlabReflectance(F(wo.m)) (fresnel.h: both faces, inter-reflections
// summed), and passes the rest through. A thin slab does not bend what it passes, so the
// transmitted direction is the microfacet reflection mirrored through the sheet's plane:
// the reflection lobe's shape, on the far side. This is the thin-walled BTDF of the
// KHR_materials_transmission specification ("Transmission BTDF": the half vector is taken
// with the light direction mirrored to the viewer's side), with the exact Fresnel of a slab
// in place of Schlick's. In the smooth limit it is the thin glass of materials/bsdf.h
// (SmoothDielectricBsdf::thin): a mirror of weight 2R/(1+R) and -wo with the rest.
//
// Conventions as rough_dielectric.h: local frame, z the outward normal; wo.z < 0 means the
// viewer is on the inner side, which is the same sheet mirrored (the outside is on both
// sides). f alone, without the cosine; no tint (the caller tints the transmitted part).
//
//   reflection   (wi.z wo.z > 0):  f = R(wo.h) D(h) G2(wo, wi) / (4 |wo.z| |wi.z|), h = norm(wo + wi)
//   transmission (wi.z wo.z < 0):  the same with wi mirrored, wi' = (wi.x, wi.y, -wi.z), and
//                                  1 - R in place of R.
// Energy: int f |cos| dwi = the GGX reflection albedo with F = 1, <= 1 (single scattering).
#include <optional>

#include "snell/materials/bsdf_sample.h"

namespace snell {

struct RoughThinDielectric {
    double alpha;      // GGX width, > 0
    double eta = 1.5;  // the slab's index over the outside's, > 0
};

double evalRoughThinDielectric(const RoughThinDielectric& sheet, const Vec3& wo, const Vec3& wi);

// The density of sampleRoughThinDielectric's wi (1/sr): the visible-normal density of the
// reflection lobe (Heitz 2018) times the probability R or 1 - R of the side.
double pdfRoughThinDielectric(const RoughThinDielectric& sheet, const Vec3& wo, const Vec3& wi);

// Samples a visible normal (u), reflects wo in it, and keeps the reflection with probability
// R (uc decides) or mirrors it to the far side. Weight G2 / G1(wo) <= 1 either way; nullopt
// when wo lies in the plane or the microfacet reflection leaves below the surface.
std::optional<BsdfSample> sampleRoughThinDielectric(const RoughThinDielectric& sheet,
                                                    const Vec3& wo, double uc, const Vec2& u);

}  // namespace snell
