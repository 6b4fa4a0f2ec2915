#pragma once
// The one material evaluation and BSDF dispatch every renderer calls (docs/design.md,
// "The shading layer"). evalMaterial() turns a Material at a ShadingPoint into a Bsdf
// with every parameter resolved (a texture lookup happens there); evalBsdf, pdfBsdf and
// sampleBsdf then answer for every BSDF type, exhaustively (std::visit).
//
// Conventions (docs/design.md): wo and wi are unit, world space, pointing away from the
// surface; the geometric normal alone decides which side a direction is on
// (ShadingPoint::front); the shading normal bends directions and orients the lobes.
// evalBsdf returns f(wo, wi) |cos theta_i|: the factor that multiplies the light's
// LightSample::incident. For the lecture model that is the bracket of its formula,
// Kd (L.N) + Ks (R.V)^n, which is not a radiometric BSDF; docs/design.md says so.
#include <optional>
#include <variant>
#include <vector>

#include "snell/materials/material.h"
#include "snell/materials/pbr.h"
#include "snell/materials/reflection_model.h"
#include "snell/materials/fresnel.h"
#include "snell/materials/rough_dielectric.h"
#include "snell/materials/rough_thin_dielectric.h"
#include "snell/sampling/rng.h"
#include "snell/shading/relief.h"
#include "snell/shading/shading_point.h"
#include "snell/textures/texture_spec.h"

namespace snell {

// The lecture's local terms under the scene's reflection model, plus an ideal mirror.
// Its Kd and Ks lobes are evaluated for direct light only (Whitted's model: no diffuse
// interreflection); its one scattering lobe is the mirror kr.
struct PhongBsdf {
    ReflectionModel model = ReflectionModel::Lecture;
    LocalTerms local;
    Color kr{0.0};
};

// A smooth interface into glass of index `ior` from a medium of index `outsideIor`;
// refracted light is tinted. Only delta lobes.
struct SmoothDielectricBsdf {
    double ior = 1.5;
    double outsideIor = 1.0;
    Color tint{1.0};
    bool thin = false;  // GlassMaterial::thinWalled: transmitted light goes straight on
};


// A GGX microfacet interface (materials/rough_dielectric.h); refracted light is tinted.
struct RoughDielectricBsdf {
    RoughDielectric interface { 0.09, 1.5, 1.0 };
    Color tint{1.0};
};

// Lambertian transmission and reflection (materials/diffuse_transmission.h), in colour.
struct DiffuseTransmissionBsdf {
    Color transmitted{0.8};
    Color reflected{0.0};
};

// The glTF metallic-roughness BRDF (materials/pbr.h), in the frame of the shading normal on
// the viewer's side (the geometric one where the shading normal faces away from the viewer).
// The same in every scope: the rasterizer and the Whitted tracer evaluate it for direct
// light; Whitted also traces the mirror of a smooth surface; Monte Carlo samples it.
struct PbrBsdf {
    MetallicRoughness lobes;
    Color ambient{0.0};  // reflectance of the ambient light: ka x base colour x occlusion
};

// glTF's metallic-roughness material with KHR_materials_transmission, as the specification
// writes it: dielectric = fresnel_mix(specular_brdf, mix(diffuse_brdf, specular_btdf x
// baseColor, transmission)), material = mix(dielectric, metal, metallic). That is the mixture
//     (1 - w) pbr(metallic') + w glass,   w = (1 - metallic) transmission,
//     metallic' = metallic / (1 - w)
// ((1 - w)(1 - metallic') = (1 - metallic)(1 - transmission): the diffuse part's share; the
// metal keeps metallic), with `glass` a dielectric interface whose transmitted light is
// tinted by the base colour (docs/bsdfs.md, "Transmitting pbr"). The glass lobe is smooth
// (delta) below effectivelySmooth roughness and in the scopes without rough lobes, else
// GGX; solid (RoughDielectric, the medium inside) or thin-walled (RoughThinDielectric).
// Monte Carlo picks the glass lobe with probability w; eval and pdf are the mixture's.
struct PbrTransmissionBsdf {
    PbrBsdf reflection;        // metallic' in its lobes; ambient already times 1 - w
    double transmission = 0.0;  // w, in (0, 1]
    SmoothDielectricBsdf glass;  // ior, outside index, tint (base colour), thin
    double alpha = 0.0;          // the glass lobe's GGX alpha; 0: smooth
    bool rough() const { return alpha > 0.0; }
};

using Bsdf = std::variant<PhongBsdf, SmoothDielectricBsdf, RoughDielectricBsdf,
                          DiffuseTransmissionBsdf, PbrBsdf, PbrTransmissionBsdf>;

// What a renderer can trace decides what a material becomes (the plan reports it).
enum class BsdfScope {
    Local,     // no rays (the rasterizer): every material is drawn by its local terms (pbr by
               // its BRDF, which needs no rays either)
    Specular,  // ideal reflection and refraction (Whitted): rough glass becomes smooth glass
    Full,      // Monte Carlo: every lobe
};

struct ShadingContext {
    ReflectionModel model = ReflectionModel::Lecture;
    double outsideIor = 1.0;  // Scene::outsideIor
    BsdfScope scope = BsdfScope::Full;
    const std::vector<TextureSpec>* textures = nullptr;  // Scene::textures, decoded
};

// The BSDF of `material` at `point`. Rough glass becomes smooth glass where the microfacet
// lobe is a delta (effectivelySmooth roughness) or the interface is index-matched, and
// under BsdfScope::Specular.
Bsdf evalMaterialAt(const Material& material, const ShadingPoint& point,
                    const ShadingContext& context);
// Inline for the common case, an untextured opaque material without vertex colours (every
// hit asks); the rest in evalMaterialAt.
inline Bsdf evalMaterial(const Material& material, const ShadingPoint& point,
                         const ShadingContext& context) {
    const auto* opaque = material.as<OpaqueMaterial>();
    if (opaque && context.scope != BsdfScope::Local && !material.textured() &&
        point.vertexColor == Color(1.0))
        return PhongBsdf{context.model, material.local, opaque->kr};
    return evalMaterialAt(material, point, context);
}

// The texture of a colour-valued key at the point (out of line; materialColor calls it).
Color textureColor(const Material& material, ColorSlot slot, const ShadingPoint& point,
                   const ShadingContext& context);

// The value of a colour-valued key at the point: its constant times its texture, if any.
// Inline: every hit asks for several, and most are constants.
inline Color materialColor(const Material& material, ColorSlot slot, const Color& constant,
                           const ShadingPoint& point, const ShadingContext& context) {
    if (material.texture(slot) < 0) return constant;
    return constant * textureColor(material, slot, point, context);
}

// The texture part of materialOpacity (out of line).
double textureOpacity(const Material& material, const ShadingPoint& point,
                      const ShadingContext& context);

// The material's coverage at the point, in [0, 1]: its constant opacity times the alpha of
// its opacity texture, if any, times the vertex alpha when the material reads it, and then
// thresholded by its cutoff, if any (0 or 1: glTF's MASK). Every renderer asks this one
// function (the tracer to weight the surface against the rays that pass it, the rasterizer
// to blend the fragment or discard it).
inline double materialOpacity(const Material& material, const ShadingPoint& point,
                              const ShadingContext& context) {
    double alpha = material.opacity;
    if (material.opacityTexture >= 0) alpha *= textureOpacity(material, point, context);
    if (material.opacityFromVertexAlpha) alpha *= point.vertexAlpha;
    if (material.opacityCutoff > 0.0) return alpha >= material.opacityCutoff ? 1.0 : 0.0;
    return alpha;
}

// Radiance emitted by the surface toward the viewer, W/(sr m^2).
inline Color emittedRadiance(const Material& material, const ShadingPoint& point,
                             const ShadingContext& context) {
    return materialColor(material, ColorSlot::Emission, material.emission, point, context);
}

// The value of a scalar key (metallic, roughness, occlusion) at the point: its constant times
// the one channel of its texture, if any.
inline double materialScalar(const Material& material, ColorSlot slot, double constant,
                             const ShadingPoint& point, const ShadingContext& context) {
    if (material.texture(slot) < 0) return constant;
    return constant * textureColor(material, slot, point, context).r;
}

// Ka, the reflectance of ambient light (the local model and pbr; 0 for the other types).
inline Color ambientReflectance(const Bsdf& bsdf) {
    if (const auto* phong = std::get_if<PhongBsdf>(&bsdf)) return phong->local.ka;
    if (const auto* pbr = std::get_if<PbrBsdf>(&bsdf)) return pbr->ambient;
    if (const auto* t = std::get_if<PbrTransmissionBsdf>(&bsdf)) return t->reflection.ambient;
    return Color(0.0);
}

// Whether evalBsdf can be non-zero (some lobe is not a delta), and whether light arriving
// from the far side of the surface can reach wo through it.
inline bool hasNonDeltaLobes(const Bsdf& bsdf) {
    if (const auto* t = std::get_if<PbrTransmissionBsdf>(&bsdf))
        return t->transmission < 1.0 || t->rough();
    return !std::holds_alternative<SmoothDielectricBsdf>(bsdf);
}
inline bool transmitsDiffusely(const Bsdf& bsdf) {
    if (const auto* t = std::get_if<PbrTransmissionBsdf>(&bsdf)) return t->rough();
    return std::holds_alternative<RoughDielectricBsdf>(bsdf) ||
           std::holds_alternative<DiffuseTransmissionBsdf>(bsdf);
}

// The frame of a pbr BSDF at the point seen from wo (PbrBsdf above).
Frame pbrFrame(const ShadingPoint& point, const Vec3& wo);

// The reflectance of the ideal mirror lobe toward mirrorDirection(point, wo): the local
// model's kr, or the Fresnel reflectance F(wo.n) of a smooth pbr surface (times 1 - w for
// transmitting pbr); 0 for the others (glass, and the glass lobe of transmitting pbr,
// reflect through splitDielectric).
Color pbrBsdfMirrorReflectance(const PbrBsdf& bsdf, const ShadingPoint& point, const Vec3& wo);
// Inline for the local model (every Whitted hit asks); pbr out of line.
inline Color mirrorReflectance(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo) {
    if (const auto* phong = std::get_if<PhongBsdf>(&bsdf)) return phong->kr;
    if (const auto* pbr = std::get_if<PbrBsdf>(&bsdf))
        return pbrBsdfMirrorReflectance(*pbr, point, wo);
    if (const auto* t = std::get_if<PbrTransmissionBsdf>(&bsdf))
        return (1.0 - t->transmission) * pbrBsdfMirrorReflectance(t->reflection, point, wo);
    return Color(0.0);
}

// The smooth glass lobe that a ray tracer follows with rays (Whitted) and its weight: all of
// SmoothDielectricBsdf, or w of transmitting pbr whose glass lobe is smooth; else null.
struct SmoothGlassLobe {
    const SmoothDielectricBsdf* glass = nullptr;
    double weight = 0.0;
};
inline SmoothGlassLobe smoothGlassLobe(const Bsdf& bsdf) {
    if (const auto* g = std::get_if<SmoothDielectricBsdf>(&bsdf)) return {g, 1.0};
    if (const auto* t = std::get_if<PbrTransmissionBsdf>(&bsdf); t && !t->rough())
        return {&t->glass, t->transmission};
    return {};
}

// The lobes of the rough and diffuse transmitters and of pbr, transmitting or not (out of
// line; evalBsdf calls it).
Color evalTransmittingBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo,
                           const Vec3& wi);

// f(wo, wi) |cos theta_i| without the delta lobes; 0 where the shading frame and the
// geometric normal disagree about wi's side; times the shadow-terminator factor of a bump or
// normal map (shading/relief.h). The local model is evaluated inline: it is the hot path of
// every renderer.
inline Color evalBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo, const Vec3& wi) {
    Color f(0.0);
    if (const auto* phong = std::get_if<PhongBsdf>(&bsdf))
        f = reflectDirect(phong->model, phong->local, point.shadingNormal(), wo, wi, Color(1.0));
    else if (!std::holds_alternative<SmoothDielectricBsdf>(bsdf))
        f = evalTransmittingBsdf(bsdf, point, wo, wi);
    if (point.bumped) f *= bumpShadowing(point, wi);
    return f;
}

// Solid-angle density with which sampleBsdf produces wi (0 for delta lobes).
double pdfBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo, const Vec3& wi);

// The ideal mirror direction of wo about the shading normal, or about the geometric normal
// where the shading normal would send it below the surface.
Vec3 mirrorDirection(const ShadingPoint& point, const Vec3& wo);

// The two directions a smooth interface with relative index eta = n_t / n_i sends wo
// into, with the Fresnel reflectance (both renderers use this one rule): the shading
// normal bends them unless it faces away from the viewer, or the result would leave on
// the wrong side, then the geometric normal does. `transmitted` is empty on total
// internal reflection.
struct DielectricSplit {
    Vec3 reflected{0.0};
    double reflectance = 1.0;  // Fresnel R; the refracted weight is (1 - R) / eta^2
    std::optional<Vec3> transmitted;
};
DielectricSplit splitDielectric(const ShadingPoint& point, const Vec3& wo, double eta);

enum class ScatterStatus {
    Scattered,  // wi and weight are set
    Absorbed,   // the BSDF has no scattering lobe here: the path ends
    Lost,       // a sample was lost (microfacet energy loss, shading and geometric sides disagree)
};

struct BsdfScatter {
    ScatterStatus status = ScatterStatus::Absorbed;
    Vec3 wi{0.0};
    Color weight{0.0};   // f |cos| / pdf, tint included
    double pdf = 0.0;    // solid angle; 0 for a delta lobe
    bool delta = false;  // an ideal mirror or refraction
    bool transmission = false;
    double etaRelative = 1.0;  // n(wi side) / n(wo side), 1 for reflection
};

// Samples a scattered direction; random numbers come from `stream` in a fixed order
// (none for the local model, one for smooth glass, three for the rough and diffuse lobes,
// pbr and transmitting pbr).
BsdfScatter sampleBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo,
                       SampleStream& stream);

}  // namespace snell
