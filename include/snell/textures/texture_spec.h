#pragma once
// A texture as a scene uses it: what the scene file says (an image file, the checker
// pattern or procedural noise, filter, wrap, uv transform), and its texels once the plan has
// decoded them.
// A texture multiplies the constant of the material key that references it
// (materials/material.h, ColorSlot); lookupTexture() is the one lookup every renderer
// calls, through evalMaterial.
//
// Texture space: uv' = R(uvRotation) (uv * uvScale) + uvOffset, R the counter-clockwise
// rotation, uv the surface's own parameterisation
// (ShadingPoint::uv); then textures/texture.h's conventions (v up, texel row 0 at v = 1).
// The checker is c0 where floor(u') + floor(v') is even and c1 where odd: as texels, a 2x2
// image repeated every two cells, so every filter treats it like any image. Noise
// (textures/noise.h) is lerp(c0, c1, value): evaluated analytically at the point, band-limited
// by the footprint, unless it is baked to a texel grid over [0, 1)^2 of texture space, which
// then behaves as an image (filters, wrap, the emboss rule's texels).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snell/textures/noise.h"
#include "snell/textures/texture.h"

namespace snell {

// The uv sets a surface point carries at most: 2, as glTF asks of viewers (its TEXCOORD_0 and
// TEXCOORD_1, or whichever two sets one material's textures read).
inline constexpr int kMaxUvSets = 2;

struct TextureSpec {
    enum class Source { Image, Checker, Noise };
    Source source = Source::Image;
    std::string file;  // Image: the path, resolved against the scene file's folder
    TextureColorspace colorspace = TextureColorspace::Srgb;  // Image: how to decode it
    std::array<Color, 2> colors{Color(0.0), Color(1.0)};     // Checker, Noise: c0, c1
    NoiseParameters noise;                                   // Noise
    std::array<int, 2> bake{0, 0};  // Noise: texels W, H of the baked grid; 0: analytic
    TextureFilter filter = TextureFilter::Bilinear;
    TextureWrapUv wrap;  // per axis; repeat by default
    Vec2 uvScale{1.0}, uvOffset{0.0};
    double uvRotation = 0.0;  // radians, counter-clockwise in (u, v) (KHR_texture_transform)
    // Which of the surface's uv sets places it: 0 is ShadingPoint::uv (Mesh::uvs), k > 0 a
    // mesh's further set Mesh::extraUvs[k - 1] (glTF's texCoord: docs/gltf.md). A surface
    // without set k reads set 0. Relief textures read set 0 (their tangent frame's).
    int uvSet = 0;
    // -1: the texture is a colour; 0..3: a scalar key reads this channel (R, G, B, A) of it,
    // as a grey colour (glTF packs metallic in B, roughness in G, occlusion in R).
    int channel = -1;
    // Image: the encoded file when it is not on disk (a glTF data URI or GLB buffer view);
    // `file` then only names it.
    std::shared_ptr<const std::string> encoded;
    std::string origin;  // where the scene defines it, e.g. "materials.floor.kd"
    std::shared_ptr<const ImageTexture> texels;  // null until decodeTextures()

    // Noise read at the point, not from texels.
    bool analytic() const { return source == Source::Noise && bake[0] == 0; }
    // uv -> uv' (above).
    Vec2 textureUv(const Vec2& uv) const;

    bool needsMipmaps() const {
        return !analytic() && (filter == TextureFilter::Trilinear || filter == TextureFilter::Ewa);
    }
    bool needsAreaTables() const { return !analytic() && filter == TextureFilter::Footprint; }
    // Analytic noise reads the footprint to band-limit itself.
    bool needsFootprint() const {
        return analytic() || (filter != TextureFilter::Point && filter != TextureFilter::Bilinear);
    }
};

// The texture value at a surface point with uv and (optionally) its footprint, both in the
// surface's uv space. The texture must have been decoded.
Color lookupTexture(const TextureSpec& texture, const Vec2& uv, const UvFootprint& footprint);

// The height a texture gives at the point: the mean of its three channels (a grey map's value).
double lookupHeight(const TextureSpec& texture, const Vec2& uv, const UvFootprint& footprint);

// Texture space from the surface's uv: uv' = uv * textureUvScale + textureUvOffset (the
// checker's texels, 2 cells wide, are folded in).
Vec2 textureUvScale(const TextureSpec& texture);
Vec2 textureUvOffset(const TextureSpec& texture);

// The smallest detail a texture holds, as a texture-space (du, dv): one texel of an image,
// baked noise or the checker; an eighth of the finest octave of analytic noise. The step of
// finite differences where no footprint says more.
Vec2 textureDetail(const TextureSpec& texture);
// The same lookup of the texture's alpha channel (1 where the image has none): a material's
// opacity (materials/bsdf.h, materialOpacity).
double lookupTextureAlpha(const TextureSpec& texture, const Vec2& uv, const UvFootprint& footprint);

// The 2x2 texels of the checker pattern (see above).
TexelImage checkerTexels(const Color& c0, const Color& c1);
// Noise baked to spec.bake texels: texel (i, r) holds the value at its centre, band-limited
// to the grid (a footprint one texel wide).
TexelImage bakeNoiseTexels(const TextureSpec& spec);

}  // namespace snell
