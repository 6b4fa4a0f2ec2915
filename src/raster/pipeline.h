#pragma once
// The rasterizer's geometry stages for one triangle list (private to src/raster):
// vertex positions already in clip space -> frustum test and homogeneous clipping ->
// perspective divide and viewport mapping -> back-face culling -> scanline fill.
// Used for the camera image and for every shadow-map view.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "scanline.h"
#include "snell/raster/clip.h"

namespace snell::raster_detail {

enum class Cull { None, BackFaces };

struct Viewport {
    int width = 0, height = 0;
    int firstRow = 0,
        endRow = 1 << 30;  // only rows [firstRow, endRow) are filled (a band of the image)
    int firstColumn = 0, endColumn = 1 << 30;  // and only columns [firstColumn, endColumn)
    // The first row drawn at all (a crop's top row): the band starting there counts the
    // clipped and rejected triangles.
    int topRow = 0;
    // NDC (x right, y up, [-1, 1]) to pixels (x right, y down): pixel centres at +0.5,
    // as ProjectiveCamera::ray.
    ScreenVertex map(const Vec4& clip, const double* attributes) const {
        const double invW = 1.0 / clip.w;
        ScreenVertex s;
        s.x = (clip.x * invW + 1.0) * 0.5 * width;
        s.y = (1.0 - clip.y * invW) * 0.5 * height;
        s.z = clip.z * invW;
        s.invW = invW;
        s.attributes = attributes;
        return s;
    }
};

struct PipelineStats {
    long long trianglesIn = 0;
    long long culled = 0;     // back faces removed
    long long outside = 0;    // entirely outside one frustum plane
    long long clipped = 0;    // needed clipping
    long long fragments = 0;  // covered pixels generated (before the depth test)
    void add(const PipelineStats& o) {
        trianglesIn += o.trianglesIn;
        culled += o.culled;
        outside += o.outside;
        clipped += o.clipped;
        fragments += o.fragments;
    }
};

struct PipelineScratch {
    explicit PipelineScratch(int k) : clipper(k) { scan.reserve(k); }
    ClipPolygon clipper;
    ScanlineScratch scan;
};

// Signed area of the screen triangle times two; negative when counter-clockwise in
// NDC (y up), i.e. when the face's outward normal points toward the eye.
inline double signedArea(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

// An array whose elements start uninitialised, for buffers the vertex stage writes in full
// before anything reads them: a std::vector would first zero the tens of megabytes a
// million-vertex mesh needs, every frame and every shadow view. Grows, never shrinks.
template <typename T>
class VertexBuffer {
  public:
    void resize(std::size_t n) {
        if (n > capacity_) {
            data_ = std::make_unique_for_overwrite<T[]>(n);
            capacity_ = n;
        }
        size_ = n;
    }
    std::size_t size() const { return size_; }
    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    T& operator[](std::size_t i) { return data_[i]; }
    const T& operator[](std::size_t i) const { return data_[i]; }

  private:
    std::unique_ptr<T[]> data_;
    std::size_t size_ = 0, capacity_ = 0;
};

// The vertex stage's output for one vertex list: clip positions, frustum outcodes, and
// the screen position of every vertex inside the frustum.
struct TransformedVertices {
    VertexBuffer<Vec4> clip;
    VertexBuffer<std::uint32_t> outcodes;
    VertexBuffer<ScreenVertex> screen;  // valid where outcodes[i] == 0

    void transform(const Mat4& clipFromWorld, const std::vector<Vec3>& positions,
                   const Viewport& viewport) {
        clip.resize(positions.size());
        outcodes.resize(positions.size());
        screen.resize(positions.size());
        // Each vertex on its own: the result does not depend on how the range is split.
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 8192),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t i = range.begin(); i != range.end(); ++i) {
                                  clip[i] = clipFromWorld * Vec4(positions[i], 1.0);
                                  outcodes[i] = clipOutcode(clip[i]);
                                  if (outcodes[i] == 0) screen[i] = viewport.map(clip[i], nullptr);
                              }
                          });
    }
};

// Draws the triangles triangles[triangleAt(0)], ..., triangles[triangleAt(count - 1)], in that
// order. Vertex i has attributes frontAttributes[i * k ...] (or backAttributes when the triangle is
// seen from behind and backAttributes is non-null). fragment(x, y, z, attributes, triangle,
// frontFacing) is called for every covered pixel in the viewport's band of rows and its columns.
// Statistics count a triangle in the band holding its top row (clipped and rejected ones in the
// band at the viewport's topRow).
template <typename TriangleAt, typename Fragment>
void drawTriangles(const TransformedVertices& vertices, const std::vector<glm::uvec3>& triangles,
                   std::size_t count, TriangleAt&& triangleAt, const double* frontAttributes,
                   const double* backAttributes, int k, bool perspective, Cull cull,
                   const Viewport& viewport, PipelineScratch& scratch, PipelineStats& stats,
                   Fragment&& fragment) {
    static const double kNoAttributes[1] = {0.0};
    const std::size_t stride = static_cast<std::size_t>(k);
    auto attributesOf = [&](const double* base, unsigned vertex) {
        return base ? base + vertex * stride : kNoAttributes;
    };
    const bool firstBand = viewport.firstRow <= viewport.topRow;
    const double bandTop = viewport.firstRow, bandBottom = viewport.endRow;
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t t = triangleAt(i);
        const glm::uvec3 tri = triangles[t];
        const std::uint32_t c0 = vertices.outcodes[tri.x], c1 = vertices.outcodes[tri.y],
                            c2 = vertices.outcodes[tri.z];
        if (c0 & c1 & c2) {
            if (firstBand) {
                ++stats.trianglesIn;
                ++stats.outside;
            }
            continue;
        }
        const int triangle = static_cast<int>(t);
        if ((c0 | c1 | c2) == 0) {
            // Fast path: entirely inside the frustum.
            ScreenVertex s[3] = {vertices.screen[tri.x], vertices.screen[tri.y],
                                 vertices.screen[tri.z]};
            // Rows covered are [ceil(yMin - 0.5), ceil(yMax - 0.5)): skip other bands.
            const double yMin = std::min({s[0].y, s[1].y, s[2].y});
            const double yMax = std::max({s[0].y, s[1].y, s[2].y});
            const double topRow = std::max(0.0, std::ceil(yMin - 0.5));
            if (yMax - 0.5 <= bandTop || topRow >= bandBottom) {
                continue;
            }
            const bool counts = topRow >= bandTop || firstBand;
            if (counts) ++stats.trianglesIn;
            const double area = signedArea(s[0], s[1], s[2]);
            const bool front = area < 0.0;
            if (cull == Cull::BackFaces && !front) {
                if (counts) ++stats.culled;
                continue;
            }
            const double* base = (!front && backAttributes) ? backAttributes : frontAttributes;
            for (int c = 0; c < 3; ++c) s[c].attributes = attributesOf(base, tri[c]);
            stats.fragments +=
                scanTriangle(s, k, perspective, viewport.width, viewport.height, viewport.firstRow,
                             viewport.endRow, viewport.firstColumn, viewport.endColumn,
                             scratch.scan, [&](int x, int y, double z, const double* a) {
                                 fragment(x, y, z, a, triangle, front);
                             });
            continue;
        }
        if (firstBand) ++stats.trianglesIn;
        const auto& clip = vertices.clip;
        if (firstBand) ++stats.clipped;
        // Facing is a property of the plane, decided before clipping by the sign of the
        // eye's side of it: the determinant of the clip-space (x, y, w) rows.
        const Vec4 &p0 = clip[tri.x], &p1 = clip[tri.y], &p2 = clip[tri.z];
        const double det = p0.x * (p1.y * p2.w - p2.y * p1.w) - p1.x * (p0.y * p2.w - p2.y * p0.w) +
                           p2.x * (p0.y * p1.w - p1.y * p0.w);
        const bool front = det > 0.0;
        if (det == 0.0) continue;  // seen edge-on
        if (cull == Cull::BackFaces && !front) {
            if (firstBand) ++stats.culled;
            continue;
        }
        const double* base = (!front && backAttributes) ? backAttributes : frontAttributes;
        ClipPolygon& polygon = scratch.clipper;
        polygon.reset();
        for (int c = 0; c < 3; ++c) polygon.add(clip[tri[c]], attributesOf(base, tri[c]));
        polygon.clip(c0 | c1 | c2);
        const int n = polygon.vertexCount();
        if (n < 3) continue;
        // Fan from vertex 0: its inner edges are shared by consecutive triangles of the
        // fan and walked identically, so the fill rule holds across them too.
        const ScreenVertex anchor = viewport.map(polygon.position(0), polygon.attributes(0));
        for (int v = 1; v + 1 < n; ++v) {
            const ScreenVertex s[3] = {
                anchor, viewport.map(polygon.position(v), polygon.attributes(v)),
                viewport.map(polygon.position(v + 1), polygon.attributes(v + 1))};
            stats.fragments +=
                scanTriangle(s, k, perspective, viewport.width, viewport.height, viewport.firstRow,
                             viewport.endRow, viewport.firstColumn, viewport.endColumn,
                             scratch.scan, [&](int x, int y, double z, const double* a) {
                                 fragment(x, y, z, a, triangle, front);
                             });
        }
    }
}

}  // namespace snell::raster_detail
