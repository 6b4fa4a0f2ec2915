#pragma once
// Surface relief (docs/relief.md): the shading normal ns of a ShadingPoint bent by a texture
// before the material is evaluated, the same way in every renderer (the tracers after the
// hit is refined, the rasterizer per fragment under Phong shading, at the vertices or the
// face centroid under Gouraud and flat shading, where textures are read too). The polygon
// stays flat, as the lecture says: ng, `front` and every side decision are those of the base
// surface, so silhouettes do not change.
//
// Conventions: n is the unbent shading normal (outward, unit); U and V are unit tangents in
// its plane along which the texel column and row increase (U along +u; V along -v, since
// rows run down the image: textures/texture.h); heights are a texture's mean channel.
//   emboss      the lecture's rule verbatim on the height map's texels:
//               x_gradient = pixel(x-1, y) - pixel(x+1, y), y_gradient = pixel(x, y-1) -
//               pixel(x, y+1), N' = normalize(N + s (U x_gradient + V y_gradient)), x, y the
//               texel of the lookup point; the normal tilts away from rising height.
//   bump        Blinn (1978): the surface displaced by s h(u, v) metres along n, its normal
//               n + s (h_u (n x Tv) + h_v (Tu x n)) / (n . (Tu x Tv)) with Tu, Tv = dpdu, dpdv
//               projected into n's plane (Blinn's small-displacement form: the h dn/du terms
//               dropped; exact for a plane). h_u, h_v are central differences over the pixel
//               footprint, so the derivative is that of the filtered height and does not
//               alias at a distance.
//   normal_map  glTF's normalTexture: texel rgb -> (2 rgb - 1) (scale, scale, 1), normalised,
//               in the frame (T, B = w n x T, n), T the mesh tangent (or dpdu) made
//               orthogonal to n, w the handedness; green = +v (OpenGL convention).
// Bump and normal maps multiply the reflected light by Chiang et al.'s shadowing factor
// (bumpShadowing); emboss is the lecture's rule and shades with N' alone.
#include <vector>

#include "snell/materials/material.h"
#include "snell/shading/shading_point.h"
#include "snell/textures/texture_spec.h"

namespace snell {

// The lecture's embossed normal normalize(n + s (U xGradient + V yGradient)).
Vec3 embossNormal(const Vec3& n, const Vec3& U, const Vec3& V, double xGradient, double yGradient,
                  double strength);

// Blinn's normal of the surface displaced by strength * h along n (above), from dh/du, dh/dv.
Vec3 bumpNormal(const Vec3& n, const Vec3& dpdu, const Vec3& dpdv, double dhdu, double dhdv,
                double strength);

// The normal a normal-map texel (rgb in [0, 1]) gives in the frame of n and `tangent` (xyz
// unit and orthogonal to n, w = +-1), with glTF's scale of x and y.
Vec3 normalMapNormal(const Vec3& n, const Vec4& tangent, const Color& texel, double scale);

// The tangent frame of the point for a normal map: the mesh's tangent when it has one, else
// dpdu, made orthogonal to ns; w = the handedness (the sign of (dpdu x dpdv) . ns without a
// mesh tangent).
Vec4 tangentFrame(const ShadingPoint& point);

// (dh/du, dh/dv) of a height texture at the point: central differences with steps from the
// footprint (its extent along u and v), or one textureDetail without one.
Vec2 heightDerivatives(const TextureSpec& texture, const ShadingPoint& point);

// Bends point.ns by the relief; nothing for ReliefMethod::None or strength 0 (the image is
// then bitwise the unbent one). Needs point.hasSurfaceFrame, and decoded texels for emboss.
// A normal bent below the geometric surface is lifted to just above it (ns stays on ng's side).
void applyReliefAt(const Relief& relief, const std::vector<TextureSpec>& textures,
                   ShadingPoint& point);
// Inline: every hit asks, and most materials have no relief.
inline void applyRelief(const Relief& relief, const std::vector<TextureSpec>& textures,
                        ShadingPoint& point) {
    if (relief.method == ReliefMethod::None || relief.strength == 0.0) return;
    applyReliefAt(relief, textures, point);
}

// Chiang, Li and Burley, "Taming the Shadow Terminator" (SIGGRAPH 2019 Talks): the bent
// normal ns lets light reach points the unbent surface (nsBase) faces away from, which shows
// as a hard terminator; the reflected light is multiplied by -G^3 + G^2 + G with
// G = min(1, (nb . wi) / ((ns . wi) (nb . ns))), both normals on wi's side. 1 unless bumped.
inline double bumpShadowing(const ShadingPoint& point, const Vec3& wi) {
    if (!point.bumped) return 1.0;
    const double side = glm::dot(wi, point.ng) >= 0.0 ? 1.0 : -1.0;
    const double cosBase = side * glm::dot(point.nsBase, wi);
    const double cosBent = side * glm::dot(point.ns, wi);
    if (!(cosBase > 0.0)) return 0.0;
    if (!(cosBent > 0.0)) return 1.0;  // the BSDF is 0 there anyway
    const double G = std::min(1.0, cosBase / (cosBent * glm::dot(point.nsBase, point.ns)));
    return G * (1.0 + G * (1.0 - G));  // -G^3 + G^2 + G
}

}  // namespace snell
