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
        return pbrBsdf(material, *pbr, point, context);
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
                              return pbrBsdf(material, m, point, context);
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
            [&](const PbrBsdf& b) -> Color {
                const Frame frame = pbrFrame(point, wo);
                const Vec3 wiLocal = frame.toLocal(wi);
                return evalPbr(b.lobes, frame.toLocal(wo), wiLocal) * std::max(0.0, wiLocal.z);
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
                          [&](const PbrBsdf& b) {
                              const Frame pbr = pbrFrame(point, wo);
                              return pdfPbr(b.lobes, pbr.toLocal(wo), pbr.toLocal(wi));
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
                if (b.thin) {
                    // A thin sheet: the outside on both sides; reflected by both faces
                    // together, or straight on (thinSlabReflectance).
                    const DielectricSplit split = splitDielectric(point, wo, b.ior / b.outsideIor);
                    out.status = ScatterStatus::Scattered;
                    out.delta = true;
                    const double R =
                        split.transmitted ? thinSlabReflectance(split.reflectance) : 1.0;
                    if (stream.next() < R) {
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
                out.status = ScatterStatus::Scattered;
                out.delta = true;
                if (stream.next() < split.reflectance || !split.transmitted) {
                    out.wi = split.reflected;
                    out.weight = Color(1.0);  // F / R
                } else {
                    // Radiance crossing the interface scales by 1 / eta^2 (docs/numerics.md,
                    // "Radiance across an interface"); the Fresnel weight T / (1 - R) is 1.
                    out.wi = *split.transmitted;
                    out.weight = b.tint / (eta * eta);
                    out.transmission = true;
                    out.etaRelative = eta;
                }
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
                const Frame frame = pbrFrame(point, wo);
                const double uc = stream.next();
                const Vec2 u{stream.next(), stream.next()};  // braces: left to right
                const auto sample = samplePbr(b.lobes, frame.toLocal(wo), uc, u);
                if (!sample) {
                    out.status = ScatterStatus::Lost;
                    return;
                }
                out.wi = frame.toWorld(sample->wi);
                if (!outward(out.wi, point.sideNormal())) {
                    out.status = ScatterStatus::Lost;  // the shading frame sent it below the face
                    return;
                }
                out.status = ScatterStatus::Scattered;
                out.weight = sample->weight;
                out.pdf = sample->pdf;
                out.delta = sample->delta;
            },
        },
        bsdf);
    return out;
}

}  // namespace snell
