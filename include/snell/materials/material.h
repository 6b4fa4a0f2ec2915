#pragma once
// The material types and their parameters, with units and defaults written once here;
// the snell JSON and glTF loaders start from these defaults (docs/scene-format.md).
//
// Every material has an emitted radiance and the lecture's local terms (Ka, Kd, Ks, n).
// For an opaque material the local terms are its reflection model. For the glass types
// they are only what a renderer without rays (the rasterizer) draws in place of the
// refraction, and they default to zero: glass has no diffuse term of its own.
// materials/bsdf.h turns a material at a surface point into the BSDF every renderer uses.
#include <array>
#include <limits>
#include <string>
#include <variant>

#include "snell/core/math.h"

namespace snell {

// How direct light is turned into reflected light (docs/design.md, "Reflection models").
enum class ReflectionModel {
    Lecture,   // I = Ka Ia + sum S I_l att [Kd (L.N) + Ks (R.V)^n], verbatim
    Physical,  // Lambert Kd/pi + normalised Phong lobe Ks (n+2)/(2 pi) (R.V)^n, times E = I cos/r^2
};

// The lecture's local reflection terms.
struct LocalTerms {
    Color ka{0.1};           // ambient reflectance, RGB in [0, 1]
    Color kd{0.7};           // diffuse reflectance, RGB in [0, 1] (rho of the physical model)
    double ks = 0.0;         // specular reflectance, scalar in [0, 1], independent of colour
    double exponent = 32.0;  // Phong exponent n, >= 0
};

// The reflection model only, plus an optional ideal mirror.
struct OpaqueMaterial {
    Color kr{0.0};  // ideal mirror reflectance, RGB in [0, 1]
};

// Smooth glass: Snell refraction with exact Fresnel (docs/refraction.md).
struct GlassMaterial {
    double ior = 1.5;                 // index of refraction inside the object, [1, 100]
    Color tint{1.0};                  // colour multiplying refracted light, RGB in [0, 1]
    bool shadowTransmission = false;  // shadow rays pass, tinted and unrefracted (Whitted)
    // A thin sheet, not a solid (glTF transmission without KHR_materials_volume): light is
    // reflected by the sheet's two faces (Fresnel, inter-reflections summed) or passes straight
    // through, unbent and tinted; there is no medium inside, so no absorption and no index.
    bool thinWalled = false;
    // Beer-Lambert absorption inside (KHR_materials_volume): light that travels a distance d
    // through the glass keeps attenuationColor^(d / attenuationDistance) of itself.
    Color attenuationColor{1.0};  // RGB in (0, 1]: what is left after attenuationDistance
    double attenuationDistance = std::numeric_limits<double>::infinity();  // metres, > 0

    // The absorption coefficient sigma_a = -ln(attenuationColor) / attenuationDistance, 1/m.
    Color absorption() const;
    bool absorbs() const { return maxComponent(absorption()) > 0.0; }
};

// Beer-Lambert's sigma_a = -ln(color) / distance (1/m), 0 for an infinite distance: the
// absorption coefficient of glass and of transmitting pbr (KHR_materials_volume).
Color absorptionCoefficient(const Color& attenuationColor, double attenuationDistance);

// Frosted glass: a GGX microfacet interface (Walter et al. 2007) on a glass medium,
// rendered by Monte Carlo (materials/rough_dielectric.h).
struct RoughGlassMaterial : GlassMaterial {
    double roughness = 0.3;  // user-facing roughness in [0, 1]; GGX alpha = roughness^2
};

// Milk glass: a thin layer transmitting diffusely (a cosine lobe on the far side) and
// optionally reflecting diffusely; no refraction, no medium inside. Monte Carlo.
struct DiffuseTransmissionMaterial {
    Color transmittedFraction{0.8};  // diffusely transmitted fraction, RGB in [0, 1]
    Color reflectedFraction{0.0};    // diffusely reflected fraction, RGB; sum <= 1 per channel
};

// The glTF 2.0 metallic-roughness material (materials/pbr.h: the BRDF of the glTF
// specification's Appendix B). Its ambient term is local.ka times the base colour at the
// point (times the occlusion texture): ka is a fraction of the base colour here.
struct PbrMaterial {
    Color baseColor{1.0};    // linear RGB in [0, 1]; vertex colours and a texture multiply it
    double metallic = 0.0;   // in [0, 1]: 0 a dielectric, 1 a metal whose f0 is baseColor
    double roughness = 0.5;  // in [0, 1]; GGX alpha = roughness^2
    double ior = 1.5;        // the dielectric's index, [1, 100]: f0 = ((ior-1)/(ior+1))^2
    double occlusionStrength = 1.0;  // glTF occlusionTexture.strength, [0, 1]
    // KHR_materials_transmission: the fraction of the dielectric part that is transmitted
    // through a glass interface of `ior` (tinted by the base colour, GGX of `roughness`)
    // instead of being diffusely reflected, in [0, 1]; a texture (ColorSlot::Transmission,
    // its R channel) multiplies it. The BSDF is the glTF specification's mixture
    // (materials/bsdf.h, PbrTransmissionBsdf; docs/bsdfs.md).
    double transmission = 0.0;
    // With transmission: a thin sheet with the outside on both sides (glTF without
    // KHR_materials_volume), or the boundary of a solid of index `ior` whose inside absorbs
    // as GlassMaterial's does (attenuationColor, attenuationDistance).
    bool thinWalled = false;
    Color attenuationColor{1.0};  // RGB in (0, 1]
    double attenuationDistance = std::numeric_limits<double>::infinity();  // metres, > 0

    // Some point of the surface transmits (the texture can only lower the factor).
    bool transmits() const { return transmission > 0.0; }
};

// The alternatives in the order of MaterialType.
using MaterialKind = std::variant<OpaqueMaterial, GlassMaterial, RoughGlassMaterial,
                                  DiffuseTransmissionMaterial, PbrMaterial>;
enum class MaterialType { Opaque, Glass, RoughGlass, DiffuseTransmission, Pbr };
inline constexpr int kMaterialTypes = 5;

// The keys a texture can multiply (textures/texture_spec.h): the value used at a point is
// the constant here times the texture there. Transmittance is glass's tint or milk glass's
// transmitted fraction; reflectance milk glass's reflected fraction; BaseColor, Metallic,
// Roughness, Occlusion and Transmission belong to the pbr material. Metallic, Roughness,
// Occlusion and Transmission are scalar: they read one channel of their texture
// (TextureSpec::channel).
enum class ColorSlot {
    Ka,
    Kd,
    Kr,
    Emission,
    Transmittance,
    Reflectance,
    BaseColor,
    Metallic,
    Roughness,
    Occlusion,
    Transmission
};
inline constexpr int kColorSlots = 11;

// Surface relief: the shading normal perturbed by a texture before the material is
// evaluated (shading/relief.h, docs/relief.md); the geometry stays flat, so silhouettes and
// side decisions are those of the base surface.
enum class ReliefMethod {
    None,
    Emboss,     // the lecture's rule on the height map's texels
    Bump,       // Blinn (1978): the height field h(u, v) in metres times the strength
    NormalMap,  // a tangent-space normal texture (OpenGL convention, as glTF's normalTexture)
};

struct Relief {
    ReliefMethod method = ReliefMethod::None;
    int texture = -1;  // index into Scene::textures: the height map, or the normal map
    // Emboss: s of N' = N + s (U x_gradient + V y_gradient), per unit of texel difference;
    // bump: metres of displacement per unit of height; normal map: glTF's `scale` of the
    // tangent-space x and y components.
    double strength = 1.0;
};

struct Material {
    std::string name;
    MaterialKind kind = OpaqueMaterial{};
    LocalTerms local;
    Color emission{0.0};  // emitted radiance, W/(sr m^2) per channel, from both sides
    // Every object of this material is an area light in every renderer (Monte Carlo samples
    // every emitter anyway): docs/scene-format.md, "Area lights".
    bool light = false;
    // false: the rasterizer culls the surface's back faces (glTF doubleSided false); the ray
    // tracers shade whichever side a ray meets, as they do for every surface.
    bool doubleSided = true;
    // Per ColorSlot: the index into Scene::textures of the texture multiplying it, or -1.
    std::array<int, kColorSlots> textures = noTextures();
    Relief relief;  // none by default
    // Coverage of the surface, in [0, 1] (decals, cut-outs): 1 opaque, 0 absent. Where it is
    // below 1, what lies behind shows through with weight 1 - opacity (materialOpacity in
    // materials/bsdf.h; docs/scene-format.md, "opacity"). `opacityTexture` (index into
    // Scene::textures, or -1) multiplies it by an image's alpha channel.
    double opacity = 1.0;
    int opacityTexture = -1;
    // Above 0, a threshold (glTF alphaMode MASK's alphaCutoff): the coverage computed above is
    // 1 where it is >= opacityCutoff and 0 elsewhere, an all-or-nothing cut-out. 0: no threshold.
    double opacityCutoff = 0.0;
    // The coverage is also multiplied by the mesh's interpolated vertex alpha (Mesh::alphas,
    // glTF's COLOR_0 alpha under alphaMode BLEND or MASK); 1 on shapes without them.
    bool opacityFromVertexAlpha = false;

    static std::array<int, kColorSlots> noTextures() {
        std::array<int, kColorSlots> none;
        none.fill(-1);
        return none;
    }
    int texture(ColorSlot slot) const { return textures[static_cast<std::size_t>(slot)]; }
    bool textured() const {
        for (int t : textures)
            if (t >= 0) return true;
        return opacityTexture >= 0;
    }
    // Some point of the surface lets what lies behind it show through.
    // With a cutoff and nothing varying, the surface is either opaque or absent.
    bool partlyTransparent() const {
        if (opacityTexture >= 0 || opacityFromVertexAlpha) return true;
        return opacityCutoff > 0.0 ? opacity < opacityCutoff : opacity < 1.0;
    }

    MaterialType type() const { return static_cast<MaterialType>(kind.index()); }
    template <typename T>
    const T* as() const {
        return std::get_if<T>(&kind);
    }
    template <typename T>
    T* as() {
        return std::get_if<T>(&kind);
    }
    // The glass part of smooth and rough glass (ior, tint, shadows), else null.
    const GlassMaterial* glass() const {
        if (const auto* g = as<GlassMaterial>()) return g;
        return as<RoughGlassMaterial>();
    }
    // Smooth or rough glass: a medium with an index inside, bounded by this surface (thin-walled
    // glass included; thinGlass() tells it apart).
    bool isDielectric() const { return glass() != nullptr; }
    bool thinGlass() const { return glass() && glass()->thinWalled; }
    // The surface bounds a medium of its own index (the renderers' media and absorption):
    // glass that is not thin-walled, or transmitting pbr that is not thin-walled.
    bool boundsMedium() const {
        if (const GlassMaterial* g = glass()) return !g->thinWalled;
        const auto* p = as<PbrMaterial>();
        return p && p->transmits() && !p->thinWalled;
    }
    // Its index and Beer-Lambert absorption coefficient (1/m); only where boundsMedium().
    double mediumIor() const {
        if (const GlassMaterial* g = glass()) return g->ior;
        return as<PbrMaterial>()->ior;
    }
    Color mediumAbsorption() const {
        if (const GlassMaterial* g = glass()) return g->absorption();
        const auto* p = as<PbrMaterial>();
        return absorptionCoefficient(p->attenuationColor, p->attenuationDistance);
    }
    // The constant colour that tints light crossing into the medium: glass's tint, pbr's
    // base colour (textures are applied by the BSDF at the point).
    Color mediumTint() const {
        if (const GlassMaterial* g = glass()) return g->tint;
        return as<PbrMaterial>()->baseColor;
    }
    Color mirror() const {
        const auto* o = as<OpaqueMaterial>();
        return o ? o->kr : Color(0.0);
    }
};

// A material with the glass types' defaults (no local terms of their own).
Material makeMaterial(MaterialKind kind);

const char* toString(MaterialType);
const char* toString(ReliefMethod);
const char* toString(ReflectionModel);

}  // namespace snell
