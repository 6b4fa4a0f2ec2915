#pragma once
// The lecture's area filter, exactly: the mean of the (wrapped, piecewise-constant) texture
// over the quadrilateral a pixel maps to, that is the sum over texels of
// value x area(texel ∩ quad) / area(quad).
//
// Method (docs/textures.md, "footprint"): Green's theorem turns the area integral into a
// line integral around the quad, ∫∫ f dx dy = ∮ G(x, y) dy with G(x, y) = ∫_0^x f(s, y) ds
// the running sum along a texel row. G is constant in y within a row strip and piecewise
// linear in x, so each edge is split where it crosses a row boundary and each piece is
// integrated in closed form, from prefix sums of the row (G) and of G (H = ∫ G dx). No
// clipping and no loop over covered texels: the cost grows with the number of texel rows the
// quad spans, and the same holds with rows and columns exchanged, so the integrator walks
// columns when the quad is much taller than wide.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "snell/textures/texture.h"

namespace snell::texture_detail {

class AreaTables {
  public:
    explicit AreaTables(const TexelImage& image);

    // The mean of `image` (the one these tables were built from) over the quad whose corners
    // are given, in order, in texel space (x = u W, y = (1 - v) H). A self-intersecting
    // (bow-tie) quad counts as the two triangles its outline encloses, each positively.
    // nullopt when the quad has no area to speak of (the caller point-samples), or would
    // need more than kMaxStrips texel strips (it would take seconds; the caller
    // point-samples too).
    std::optional<Vec4> average(const TexelImage& image, const TextureWrapUv& wrap,
                                const std::array<Vec2, 4>& corners) const;

    std::size_t bytes() const;

    // Strips (rows or columns) of this many texels share one stored prefix; the texels in
    // between are summed on the fly.
    static constexpr int kBlock = 16;
    static constexpr double kMaxStrips = 16777216.0;  // 2^24

    // One direction of the image: texel k of strip s is at float offset
    // 4 (s acrossStride + k alongStride) of the texels.
    struct Strips {
        int length = 0;               // texels along a strip
        int count = 0;                // number of strips
        std::size_t alongStride = 0;  // texels between neighbours along a strip
        std::size_t acrossStride = 0;
        int entries = 0;         // per strip: at k = 0, kBlock, 2 kBlock, ... and at k = length
        std::vector<Vec4> g, h;  // G(k) = sum_{i<k} f_i and H(k) = ∫_0^k G at those k
    };

  private:
    Strips rows_, columns_;
};

}  // namespace snell::texture_detail
