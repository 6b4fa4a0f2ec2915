#pragma once
// Clipping polygons against the view frustum in homogeneous clip coordinates.
//
// OpenGL convention (ProjectiveCamera::clipFromView): a point (x, y, z, w) is inside when
// -w <= x <= w, -w <= y <= w and -w <= z <= w; z = -w is the near plane. Clipping
// before the perspective divide is what keeps triangles that cross the eye plane
// (w <= 0) correct (Blinn & Newell 1978; Sutherland & Hodgman 1974, one plane at a
// time). Each vertex carries K attributes, interpolated with the same parameter as
// the position, which is exact because attributes are affine in world space and clip
// coordinates are linear in it.
#include <cstdint>
#include <vector>

#include "snell/core/math.h"

namespace snell {

// Bit i set when the point is outside frustum plane i (order: -x, +x, -y, +y, near, far).
// Inline: the vertex stage calls it for every vertex of every view.
inline std::uint32_t clipOutcode(const Vec4& clip) {
    return (clip.w + clip.x < 0.0 ? 1u : 0u) | (clip.w - clip.x < 0.0 ? 2u : 0u) |
           (clip.w + clip.y < 0.0 ? 4u : 0u) | (clip.w - clip.y < 0.0 ? 8u : 0u) |
           (clip.w + clip.z < 0.0 ? 16u : 0u) | (clip.w - clip.z < 0.0 ? 32u : 0u);
}

class ClipPolygon {
  public:
    explicit ClipPolygon(int attributeCount);

    // Starts a new polygon; vertices are appended in order with add().
    void reset();
    void add(const Vec4& clip, const double* attributes);

    // Clips against the planes in `planes` (a mask of outcode bits, usually the union of
    // the vertices' outcodes). Afterwards vertexCount() may be 0 (all outside) or up to
    // 3 + 6 for a triangle. An edge is always split with its endpoints in a fixed order,
    // so two triangles sharing a clipped edge get bit-identical new vertices.
    void clip(std::uint32_t planes);

    int vertexCount() const { return static_cast<int>(polygon_.size()); }
    const Vec4& position(int i) const {
        return positions_[static_cast<std::size_t>(polygon_[static_cast<std::size_t>(i)])];
    }
    const double* attributes(int i) const {
        return attributes_.data() +
               static_cast<std::size_t>(polygon_[static_cast<std::size_t>(i)]) * k_;
    }

  private:
    int intersect(int a, int b, int plane);
    std::size_t k_;
    std::vector<Vec4> positions_;
    std::vector<double> attributes_;
    std::vector<int> polygon_, next_;
};

}  // namespace snell
