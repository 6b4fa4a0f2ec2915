#include "snell/materials/bsdf.h"

#include <algorithm>

#include "snell/core/error.h"
#include "snell/materials/diffuse_transmission.h"
#include "snell/materials/fresnel.h"
#include "snell/materials/microfacet.h"
#include "snell/materials/reflection_model.h"

namespace snell {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
    using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;  // clang 14 has no aggregate deduction yet

// Which side of the surface (by the geometric normal) a direction leaves on.
bool outward(const Vec3& w, const Vec3& ng) {
    return glm::dot(w, ng) > 0.0;
}

// The lobe pair of a diffuse transmitter, normalised so that the weights sum to 1: the
// sampler picks a side by them and the colour is divided by the probability of the side.
DiffuseTransmission normalisedLobes(const DiffuseTransmissionBsdf& b) {
    const double t = maxComponent(b.transmitted), r = maxComponent(b.reflected);
    return {t / (t + r), r / (t + r)};
}

// The pbr BSDF's parameters at the point.
PbrBsdf pbrBsdf(const Material& material, const PbrMaterial& m, const ShadingPoint& point,
                const ShadingContext& context) {
    PbrBsdf b;
    MetallicRoughness& lobes = b.lobes;
    lobes.baseColor =
        glm::clamp(materialColor(material, ColorSlot::BaseColor, m.baseColor, point, context) *
                       point.vertexColor,
                   0.0, 1.0);
    lobes.metallic = std::clamp(
        materialScalar(material, ColorSlot::Metallic, m.metallic, point, context), 0.0, 1.0);
    lobes.alpha = roughnessToAlpha(
        materialScalar(material, ColorSlot::Roughness, m.roughness, point, context));
    lobes.dielectricF0 = dielectricF0(m.ior);
    // glTF 2.0, occlusionTexture: 1 + strength (texture - 1), applied to the ambient term.
    double occlusion = 1.0;
    if (material.texture(ColorSlot::Occlusion) >= 0)
        occlusion =
            1.0 + m.occlusionStrength *
                      (textureColor(material, ColorSlot::Occlusion, point, context).r - 1.0);
    b.ambient = material.local.ka * lobes.baseColor * occlusion;
    return b;
}

// Transmitting pbr at the point (PbrTransmissionBsdf), or plain pbr where the transmitted
// share w = (1 - metallic) x transmission is 0 (bitwise the BSDF without transmission).
Bsdf pbrWithTransmission(const Material& material, const PbrMaterial& m,
                         const ShadingPoint& point, const ShadingContext& context) {
    PbrBsdf pbr = pbrBsdf(material, m, point, context);
    if (!m.transmits()) return pbr;
    const double transmission = std::clamp(
        materialScalar(material, ColorSlot::Transmission, m.transmission, point, context), 0.0,
        1.0);
    const double w = (1.0 - pbr.lobes.metallic) * transmission;
    if (!(w > 0.0)) return pbr;
    PbrTransmissionBsdf b;
    b.transmission = w;
    b.glass = {m.ior, context.outsideIor, pbr.lobes.baseColor, m.thinWalled};
    // metallic' = metallic / (1 - w): the metal keeps its share metallic of the whole.
    pbr.lobes.metallic = w < 1.0 ? std::clamp(pbr.lobes.metallic / (1.0 - w), 0.0, 1.0) : 0.0;
    pbr.ambient *= 1.0 - w;
    b.reflection = pbr;
    // The glass lobe is rough where Monte Carlo draws rough lobes, the roughness is not
    // effectively smooth and an interface is there: a solid or a sheet of the outside's
    // index has none, so its microfacets neither bend nor blur (the Khronos Sample Viewer's
    // roughness also vanishes at index 1).
    const double alpha = pbr.lobes.alpha;
    if (context.scope == BsdfScope::Full && !effectivelySmooth(alpha) &&
        m.ior != context.outsideIor)
        b.alpha = alpha;
    return b;
}

// The pbr BRDF's f cos in its frame (pbrFrame).
Color evalPbrLobe(const PbrBsdf& b, const ShadingPoint& point, const Vec3& wo, const Vec3& wi) {
    const Frame frame = pbrFrame(point, wo);
    const Vec3 wiLocal = frame.toLocal(wi);
    return evalPbr(b.lobes, frame.toLocal(wo), wiLocal) * std::max(0.0, wiLocal.z);
}

double pdfPbrLobe(const PbrBsdf& b, const ShadingPoint& point, const Vec3& wo, const Vec3& wi) {
    const Frame frame = pbrFrame(point, wo);
    return pdfPbr(b.lobes, frame.toLocal(wo), frame.toLocal(wi));
}

// The rough glass lobe of transmitting pbr: f (no cosine, no tint) and pdf in the frame of
// the outward shading normal, solid or thin-walled.
double evalRoughGlassLobe(const PbrTransmissionBsdf& b, const Vec3& wo, const Vec3& wi) {
    const SmoothDielectricBsdf& g = b.glass;
    if (g.thin) return evalRoughThinDielectric({b.alpha, g.ior / g.outsideIor}, wo, wi);
    return evalRoughDielectric({b.alpha, g.ior, g.outsideIor}, wo, wi);
}
double pdfRoughGlassLobe(const PbrTransmissionBsdf& b, const Vec3& wo, const Vec3& wi) {
    const SmoothDielectricBsdf& g = b.glass;
    if (g.thin) return pdfRoughThinDielectric({b.alpha, g.ior / g.outsideIor}, wo, wi);
    return pdfRoughDielectric({b.alpha, g.ior, g.outsideIor}, wo, wi);
}
std::optional<BsdfSample> sampleRoughGlassLobe(const PbrTransmissionBsdf& b, const Vec3& wo,
                                               double uc, const Vec2& u) {
    const SmoothDielectricBsdf& g = b.glass;
    if (g.thin) return sampleRoughThinDielectric({b.alpha, g.ior / g.outsideIor}, wo, uc, u);
    return sampleRoughDielectric({b.alpha, g.ior, g.outsideIor}, wo, uc, u);
}

// One sample of smooth glass, solid or thin, with the random number u: reflected with the
// Fresnel reflectance (of the slab, when thin), else refracted or passed straight on.
void sampleSmoothDielectric(const SmoothDielectricBsdf& b, const ShadingPoint& point,
                            const Vec3& wo, double u, BsdfScatter& out) {
    out.status = ScatterStatus::Scattered;
    out.delta = true;
    if (b.thin) {
        // A thin sheet: the outside on both sides; reflected by both faces together, or
        // straight on (thinSlabReflectance).
        const DielectricSplit split = splitDielectric(point, wo, b.ior / b.outsideIor);
        const double R = split.transmitted ? thinSlabReflectance(split.reflectance) : 1.0;
        if (u < R) {
            out.wi = split.reflected;
            out.weight = Color(1.0);
        } else {
            out.wi = -wo;
            out.weight = b.tint;
            out.transmission = true;
            out.etaRelative = 1.0;
        }
        return;
    }
    const double eta = point.front ? b.ior / b.outsideIor : b.outsideIor / b.ior;
    const DielectricSplit split = splitDielectric(point, wo, eta);
    if (u < split.reflectance || !split.transmitted) {
        out.wi = split.reflected;
        out.weight = Color(1.0);  // F / R
    } else {
        // Radiance crossing the interface scales by 1 / eta^2 (docs/numerics.md, "Radiance
        // across an interface"); the Fresnel weight T / (1 - R) is 1.
        out.wi = *split.transmitted;
        out.weight = b.tint / (eta * eta);
        out.transmission = true;
        out.etaRelative = eta;
    }
}

}  // namespace

Frame pbrFrame(const ShadingPoint& point, const Vec3& wo) {
    const Vec3 n = point.shadingNormal();
    return Frame::fromNormal(glm::dot(n, wo) > 0.0 ? n : point.sideNormal());
}

Color pbrBsdfMirrorReflectance(const PbrBsdf& bsdf, const ShadingPoint& point, const Vec3& wo) {
    return pbrMirrorReflectance(bsdf.lobes, pbrFrame(point, wo).toLocal(wo));
}

Color textureColor(const Material& material, ColorSlot slot, const ShadingPoint& point,
                   const ShadingContext& context) {
    const int t = material.texture(slot);
    SNELL_CHECK(t >= 0 && context.textures && point.hasSurfaceFrame);
    const TextureSpec& texture = (*context.textures)[static_cast<std::size_t>(t)];
    const TextureUv at = textureLookupPoint(point, texture.uvSet);
    return lookupTexture(texture, at.uv, at.footprint);
}

double textureOpacity(const Material& material, const ShadingPoint& point,
                      const ShadingContext& context) {
    SNELL_CHECK(material.opacityTexture >= 0 && context.textures && point.hasSurfaceFrame);
    const TextureSpec& texture =
        (*context.textures)[static_cast<std::size_t>(material.opacityTexture)];
    const TextureUv at = textureLookupPoint(point, texture.uvSet);
    const double alpha = lookupTextureAlpha(texture, at.uv, at.footprint);
    return std::clamp(alpha, 0.0, 1.0);
}

Bsdf evalMaterialAt(const Material& material, const ShadingPoint& point,
                    const ShadingContext& context) {
    auto color = [&](ColorSlot slot, const Color& constant) {
        return materialColor(material, slot, constant, point, context);
    };
    if (const auto* pbr = material.as<PbrMaterial>())
        return pbrWithTransmission(material, *pbr, point, context);
    LocalTerms local = material.local;
    if (material.textured()) {
        local.ka = color(ColorSlot::Ka, local.ka);
        local.kd = color(ColorSlot::Kd, local.kd);
    }
    local.ka *= point.vertexColor;
    local.kd *= point.vertexColor;
    if (context.scope == BsdfScope::Local) return PhongBsdf{context.model, local, Color(0.0)};
    return std::visit(Overloaded{
                          [&](const OpaqueMaterial& m) -> Bsdf {
                              return PhongBsdf{context.model, local, color(ColorSlot::Kr, m.kr)};
                          },
                          [&](const GlassMaterial& m) -> Bsdf {
                              return SmoothDielectricBsdf{m.ior, context.outsideIor,
                                                          color(ColorSlot::Transmittance, m.tint),
                                                          m.thinWalled};
                          },
                          [&](const RoughGlassMaterial& m) -> Bsdf {
                              const double alpha = roughnessToAlpha(m.roughness);
                              const Color tint = color(ColorSlot::Transmittance, m.tint);
                              if (context.scope == BsdfScope::Specular ||
                                  effectivelySmooth(alpha) || m.ior == context.outsideIor)
                                  return SmoothDielectricBsdf{m.ior, context.outsideIor, tint};
                              return RoughDielectricBsdf{{alpha, m.ior, context.outsideIor}, tint};
                          },
                          [&](const DiffuseTransmissionMaterial& m) -> Bsdf {
                              return DiffuseTransmissionBsdf{
                                  color(ColorSlot::Transmittance, m.transmittedFraction),
                                  color(ColorSlot::Reflectance, m.reflectedFraction)};
                          },
                          [&](const PbrMaterial& m) -> Bsdf {  // returned above
                              return pbrWithTransmission(material, m, point, context);
                          },
                      },
                      material.kind);
}

Color evalTransmittingBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo,
                           const Vec3& wi) {
    // The lobes that cross the surface live in the frame of the outward shading normal;
    // where that frame and the geometric normal disagree about wi's side, nothing passes.
    auto inFrame = [&](auto&& f) -> Color {
        const Frame frame = Frame::fromNormal(point.ns);
        const Vec3 wiLocal = frame.toLocal(wi);
        if ((wiLocal.z > 0.0) != outward(wi, point.ng)) return Color(0.0);
        const bool transmits = outward(wi, point.ng) != outward(wo, point.ng);
        return f(frame.toLocal(wo), wiLocal, transmits);
    };
    return std::visit(
        Overloaded{
            [&](const PhongBsdf& b) -> Color {  // evalBsdf's inline case, for completeness
                return reflectDirect(b.model, b.local, point.shadingNormal(), wo, wi, Color(1.0));
            },
            [&](const SmoothDielectricBsdf&) -> Color { return Color(0.0); },
            [&](const RoughDielectricBsdf& b) -> Color {
                return inFrame([&](const Vec3& woLocal, const Vec3& wiLocal, bool transmits) {
                    const double f = evalRoughDielectric(b.interface, woLocal, wiLocal);
                    return (transmits ? b.tint : Color(1.0)) * (f * std::abs(wiLocal.z));
                });
            },
            [&](const DiffuseTransmissionBsdf& b) -> Color {
                return inFrame([&](const Vec3&, const Vec3& wiLocal, bool transmits) {
                    return (transmits ? b.transmitted : b.reflected) *
                           (kInvPi * std::abs(wiLocal.z));
                });
            },
            [&](const PbrBsdf& b) -> Color { return evalPbrLobe(b, point, wo, wi); },
            [&](const PbrTransmissionBsdf& b) -> Color {
                // The mixture (1 - w) pbr + w glass; the smooth glass lobe is a delta (0 here).
                const double w = b.transmission;
                Color f(0.0);
                if (w < 1.0) f = (1.0 - w) * evalPbrLobe(b.reflection, point, wo, wi);
                if (b.rough())
                    f += w * inFrame([&](const Vec3& woLocal, const Vec3& wiLocal, bool transmits) {
                        return (transmits ? b.glass.tint : Color(1.0)) *
                               (evalRoughGlassLobe(b, woLocal, wiLocal) * std::abs(wiLocal.z));
                    });
                return f;
            },
        },
        bsdf);
}

double pdfBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo, const Vec3& wi) {
    const Frame frame = Frame::fromNormal(point.ns);
    return std::visit(Overloaded{
                          [&](const PhongBsdf&) { return 0.0; },  // only the mirror is sampled
                          [&](const SmoothDielectricBsdf&) { return 0.0; },
                          [&](const RoughDielectricBsdf& b) {
                              return pdfRoughDielectric(b.interface, frame.toLocal(wo),
                                                        frame.toLocal(wi));
                          },
                          [&](const DiffuseTransmissionBsdf& b) {
                              if (!(maxComponent(b.transmitted) + maxComponent(b.reflected) > 0.0))
                                  return 0.0;
                              return pdfDiffuseTransmission(normalisedLobes(b), frame.toLocal(wo),
                                                            frame.toLocal(wi));
                          },
                          [&](const PbrBsdf& b) { return pdfPbrLobe(b, point, wo, wi); },
                          [&](const PbrTransmissionBsdf& b) {
                              // The lobe choice (probability w of the glass) times each
                              // lobe's density; the smooth glass lobe has none.
                              const double w = b.transmission;
                              double pdf = 0.0;
                              if (w < 1.0)
                                  pdf = (1.0 - w) * pdfPbrLobe(b.reflection, point, wo, wi);
                              if (b.rough())
                                  pdf += w * pdfRoughGlassLobe(b, frame.toLocal(wo),
                                                               frame.toLocal(wi));
                              return pdf;
                          },
                      },
                      bsdf);
}

Vec3 mirrorDirection(const ShadingPoint& point, const Vec3& wo) {
    const Vec3 r = reflect(wo, point.shadingNormal());
    if (glm::dot(r, point.sideNormal()) > 0.0) return r;
    return reflect(wo, point.sideNormal());  // the shading normal bent it below
}

DielectricSplit splitDielectric(const ShadingPoint& point, const Vec3& wo, double eta) {
    const Vec3 sideNormal = point.sideNormal();
    Vec3 n = point.shadingNormal();
    if (glm::dot(n, wo) <= 0.0) n = sideNormal;
    DielectricSplit split;
    split.reflectance = fresnelDielectric(glm::dot(wo, n), eta);
    split.reflected = reflect(wo, n);
    if (glm::dot(split.reflected, sideNormal) <= 0.0) split.reflected = reflect(wo, sideNormal);
    if (split.reflectance >= 1.0) return split;
    split.transmitted = refract(wo, n, eta);
    if (split.transmitted && glm::dot(*split.transmitted, sideNormal) >= 0.0)
        split.transmitted = refract(wo, sideNormal, eta);  // bent back out
    return split;
}

BsdfScatter sampleBsdf(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo,
                       SampleStream& stream) {
    BsdfScatter out;
    // A sample of a lobe in the shading frame, checked against the geometric side.
    auto fromFrame = [&](const Frame& frame, const std::optional<BsdfSample>& sample) {
        if (!sample) {
            out.status = ScatterStatus::Lost;
            return false;
        }
        out.wi = frame.toWorld(sample->wi);
        if (sample->isTransmission != (outward(out.wi, point.ng) != outward(wo, point.ng))) {
            out.status = ScatterStatus::Lost;  // the shading frame bent it to the wrong side
            return false;
        }
        out.status = ScatterStatus::Scattered;
        out.pdf = sample->pdf;
        out.transmission = sample->isTransmission;
        out.etaRelative = sample->etaRelative;
        return true;
    };
    // A sample of the pbr BRDF in its frame, kept only above the face; false when lost.
    auto samplePbrLobe = [&](const PbrBsdf& b, double uc, const Vec2& u) {
        const Frame frame = pbrFrame(point, wo);
        const auto sample = samplePbr(b.lobes, frame.toLocal(wo), uc, u);
        if (!sample) {
            out.status = ScatterStatus::Lost;
            return false;
        }
        out.wi = frame.toWorld(sample->wi);
        if (!outward(out.wi, point.sideNormal())) {
            out.status = ScatterStatus::Lost;  // the shading frame sent it below the face
            return false;
        }
        out.status = ScatterStatus::Scattered;
        out.weight = sample->weight;
        out.pdf = sample->pdf;
        out.delta = sample->delta;
        return true;
    };
    std::visit(
        Overloaded{
            [&](const PhongBsdf& b) {
                if (!(maxComponent(b.kr) > 0.0)) return;
                out.status = ScatterStatus::Scattered;
                out.wi = mirrorDirection(point, wo);
                out.weight = b.kr;
                out.delta = true;
            },
            [&](const SmoothDielectricBsdf& b) {
                sampleSmoothDielectric(b, point, wo, stream.next(), out);
            },
            [&](const RoughDielectricBsdf& b) {
                const Frame frame = Frame::fromNormal(point.ns);  // ns is on ng's side
                const double uc = stream.next();
                const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                const auto sample = sampleRoughDielectric(b.interface, frame.toLocal(wo), uc, u);
                if (!fromFrame(frame, sample)) return;
                out.weight = sample->weight * (sample->isTransmission ? b.tint : Color(1.0)) *
                             bumpShadowing(point, out.wi);
            },
            [&](const DiffuseTransmissionBsdf& b) {
                if (!(maxComponent(b.transmitted) + maxComponent(b.reflected) > 0.0)) return;
                const DiffuseTransmission lobes = normalisedLobes(b);
                const Frame frame = Frame::fromNormal(point.ns);
                const double uc = stream.next();
                const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                const auto sample = sampleDiffuseTransmission(lobes, frame.toLocal(wo), uc, u);
                if (!fromFrame(frame, sample)) return;
                out.weight = (sample->isTransmission ? b.transmitted / lobes.transmittance
                                                     : b.reflected / lobes.reflectance) *
                             bumpShadowing(point, out.wi);
            },
            [&](const PbrBsdf& b) {
                const double uc = stream.next();
                const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                samplePbrLobe(b, uc, u);
            },
            [&](const PbrTransmissionBsdf& b) {
                // The glass lobe with probability w, the pbr BRDF otherwise: uc picks the lobe
                // and, rescaled to [0, 1), makes that lobe's own choice.
                const double uc = stream.next();
                const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                const double w = b.transmission;
                if (uc < w) {
                    if (!b.rough()) {
                        // A delta lobe: chosen with probability w, weighing w: the glass's weight.
                        sampleSmoothDielectric(b.glass, point, wo, uc / w, out);
                        return;
                    }
                    const Frame frame = Frame::fromNormal(point.ns);  // ns is on ng's side
                    if (!fromFrame(frame, sampleRoughGlassLobe(b, frame.toLocal(wo), uc / w, u)))
                        return;
                } else if (!samplePbrLobe(b.reflection, (uc - w) / (1.0 - w), u) || out.delta) {
                    return;  // lost, or the pbr mirror: F / p_s, the choice (1 - w) cancels
                }
                // A direction of a non-delta lobe: the mixture's f cos over its pdf.
                out.pdf = pdfBsdf(bsdf, point, wo, out.wi);
                const Color f = evalBsdf(bsdf, point, wo, out.wi);
                if (!(out.pdf > 0.0) || !std::isfinite(out.pdf)) {
                    out.status = ScatterStatus::Lost;
                    return;
                }
                out.weight = f / out.pdf;
            },
        },
        bsdf);
    return out;
}

}  // namespace snell
