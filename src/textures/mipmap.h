#pragma once
// The mip pyramid and the two filters that read it: trilinear (Williams 1983) and EWA
// (Heckbert 1989), the latter following the algorithm of pbrt-v4's MIPMap
// (src/pbrt/util/mipmap.cpp), rewritten for snell's conventions.
//
// A footprint enters as two half-axes in uv: for the pixel's quadrilateral with corners
// c0 c1 c2 c3, a = (m12 - m30) / 2 and b = (m23 - m01) / 2 with m_ij the midpoint of edge
// c_i c_j. For a parallelogram centre +- a +- b these are exactly its half-axes, and the
// ellipse they span is the one inscribed in it.
#include <vector>

#include "snell/textures/texture.h"

namespace snell::texture_detail {

// Appends levels 1, 2, ... to `levels` (which holds level 0) until a level is 1 x 1. Each
// level halves each size, rounding down (n' = max(1, floor(n / 2))), and each of its texels
// is the exact area average of the previous level over the texel's extent: for even n the
// 2 x 2 box; for odd n a 3-tap box with weights (1, 1, s - 2) / s, s = n / n', in the right
// proportions (the "polyphase box" of NPOT mip-mapping), separably in x then y.
void appendMipLevels(std::vector<TexelImage>& levels);

// Trilinear: bilinear in the two levels around log2 of the footprint's width in texels,
// width = 2 max(|a_x| W, |a_y| H, |b_x| W, |b_y| H) (pbrt-v4's MIPMap::Filter, with the
// width measured in level-0 texels per axis so that non-square images choose right).
Vec4 trilinearSample(const std::vector<TexelImage>& levels, const Vec2& uv, const Vec2& a,
                     const Vec2& b, const TextureWrapUv& wrap);

// EWA: an elliptical Gaussian, exp(-2 r^2) - exp(-2) for r < 1, over the ellipse spanned by
// a and b (plus one texel of reconstruction filter), in the two levels around log2 of the
// minor axis in texels; axes longer than kMaxAnisotropy times the minor one are clamped by
// lengthening the minor axis.
Vec4 ewaSample(const std::vector<TexelImage>& levels, const Vec2& uv, const Vec2& a, const Vec2& b,
               const TextureWrapUv& wrap);

inline constexpr double kMaxAnisotropy = 8.0;  // pbrt-v4's default

}  // namespace snell::texture_detail
