#pragma once
// Scanline filling of one screen-space triangle (private to src/raster).
//
// Screen space: x to the right, y down, in pixels; pixel (i, j) has its centre at
// (i + 0.5, j + 0.5), the same film point the ray tracer shoots through. A pixel is
// covered when its centre lies inside the triangle, or on a top or left edge (the
// top-left rule): rows run from ceil(y_top - 0.5) up to but excluding
// ceil(y_bottom - 0.5), each span from ceil(x_a - 0.5) up to but excluding
// ceil(x_b - 0.5). Every edge is evaluated from its upper endpoint to its lower one
// (ties broken by x), so two triangles sharing an edge compute bit-identical
// crossings x_a / x_b and each pixel along it is covered by exactly one of them.
//
// Interpolation follows the lecture's scanline formulas, applied to every value of
// the vertex (depth, 1/w and each attribute, each colour channel separately):
//   along an edge:      I_a = I_1 - (I_1 - I_2) (y_1 - y_s) / (y_1 - y_2)
//   along the scanline: I_p = I_b - (I_b - I_a) (x_b - x_p) / (x_b - x_a)
// In perspective-correct mode the interpolated quantities are attribute / w and
// 1 / w, and each pixel divides them back (Heckbert & Moreton 1991); in screen mode
// the attributes themselves are interpolated, as the lecture does.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace snell::raster_detail {

// No default member values: the vertex stage writes every field of every vertex it keeps,
// and its buffers of a million vertices are not zeroed first (pipeline.h, VertexBuffer).
struct ScreenVertex {
    double x, y;               // pixels, y down
    double z;                  // NDC depth in [-1, 1] (affine in screen space)
    double invW;               // 1 / w_clip
    const double* attributes;  // K values
};

// Canonical vertex order: by y, then by x, so every edge runs top to bottom (scanTriangle
// and the depth-only scanline of shadow_map.cpp, which must agree to the bit).
template <typename Vertex>
void sortTopToBottom(const Vertex* (&v)[3]) {
    auto above = [](const Vertex* a, const Vertex* b) {
        return a->y < b->y || (a->y == b->y && a->x < b->x);
    };
    if (above(v[1], v[0])) std::swap(v[0], v[1]);
    if (above(v[2], v[1])) std::swap(v[1], v[2]);
    if (above(v[1], v[0])) std::swap(v[0], v[1]);
}

// Scratch memory for one thread: the vertex values and the two edge values of a row.
struct ScanlineScratch {
    std::vector<double> values;  // 3 vertices x (2 + K)
    std::vector<double> edgeA, edgeB, pixel;
    void reserve(int k) {
        const std::size_t m = static_cast<std::size_t>(k) + 2;
        values.resize(3 * m);
        edgeA.resize(m);
        edgeB.resize(m);
        pixel.resize(m);
    }
};

// Fills the triangle, calling fragment(x, y, z, attributes) for every covered pixel
// inside [firstColumn, endColumn) x [firstRow, endRow) of the width x height screen
// (attributes already divided by 1/w in perspective mode). Returns the number of fragments.
// Degenerate (zero-area) triangles cover nothing. The window only skips pixels: a pixel's
// values do not depend on it (a crop's pixels are the full render's).
template <typename Fragment>
long long scanTriangle(const ScreenVertex (&input)[3], int k, bool perspective, int width,
                       int height, int firstRow, int endRow, int firstColumn, int endColumn,
                       ScanlineScratch& scratch, Fragment&& fragment) {
    const ScreenVertex* v[3] = {&input[0], &input[1], &input[2]};
    sortTopToBottom(v);
    const double y0 = v[0]->y, y1 = v[1]->y, y2 = v[2]->y;
    if (!(y2 > y0)) return 0;
    // Which side of the long edge v0-v2 the middle vertex lies on (y down: < 0 is left).
    const double side = (v[1]->x - v[0]->x) * (y2 - y0) - (y1 - y0) * (v[2]->x - v[0]->x);
    if (side == 0.0) return 0;
    const bool shortEdgesLeft = side < 0.0;

    const int rowBegin = std::max({0, firstRow, static_cast<int>(std::ceil(y0 - 0.5))});
    const int rowEnd = std::min({height, endRow, static_cast<int>(std::ceil(y2 - 0.5))});
    if (rowBegin >= rowEnd) return 0;

    // The vertex values are gathered only once a span is known to be non-empty: most
    // triangles of a dense mesh cover no pixel centre at all, and the rows they cross cost
    // only the two x crossings. The values then come out of the same operations as if
    // they had been gathered first.
    const std::size_t m = static_cast<std::size_t>(k) + 2;
    double* values = scratch.values.data();
    bool gathered = false;
    auto gather = [&] {
        for (int i = 0; i < 3; ++i) {
            double* out = values + i * m;
            const double scale = perspective ? v[i]->invW : 1.0;
            out[0] = v[i]->z;
            out[1] = v[i]->invW;
            for (int a = 0; a < k; ++a) out[2 + a] = v[i]->attributes[a] * scale;
        }
        gathered = true;
    };
    const double* value[3] = {values, values + m, values + 2 * m};
    double* edgeA = scratch.edgeA.data();
    double* edgeB = scratch.edgeB.data();
    double* pixel = scratch.pixel.data();

    // Where scanline ys crosses the edge from vertex `top` to vertex `bottom`: the parameter
    // t = (y_s - y_1)/(y_2 - y_1), then x and the values at t.
    auto edgeParameter = [&](int top, int bottom, double ys) {
        return (ys - v[top]->y) / (v[bottom]->y - v[top]->y);
    };
    auto edgeX = [&](int top, int bottom, double t) {
        return v[top]->x - (v[top]->x - v[bottom]->x) * t;
    };
    auto edgeValues = [&](int top, int bottom, double t, double* out) {
        const double* a = value[top];
        const double* b = value[bottom];
        for (std::size_t i = 0; i < m; ++i) out[i] = a[i] - (a[i] - b[i]) * t;
    };

    long long fragments = 0;
    for (int row = rowBegin; row < rowEnd; ++row) {
        const double ys = row + 0.5;
        const int shortTop = ys < y1 ? 0 : 1, shortBottom = ys < y1 ? 1 : 2;
        const double tLong = edgeParameter(0, 2, ys);
        const double tShort = edgeParameter(shortTop, shortBottom, ys);
        const double xLong = edgeX(0, 2, tLong);
        const double xShort = edgeX(shortTop, shortBottom, tShort);
        const double xa = shortEdgesLeft ? xShort : xLong;
        const double xb = shortEdgesLeft ? xLong : xShort;
        const int colBegin = std::max({0, firstColumn, static_cast<int>(std::ceil(xa - 0.5))});
        const int colEnd = std::min({width, endColumn, static_cast<int>(std::ceil(xb - 0.5))});
        if (colBegin >= colEnd) continue;
        if (!gathered) gather();
        edgeValues(0, 2, tLong, shortEdgesLeft ? edgeB : edgeA);
        edgeValues(shortTop, shortBottom, tShort, shortEdgesLeft ? edgeA : edgeB);
        const double span = xb - xa;
        for (int col = colBegin; col < colEnd; ++col) {
            const double s = (xb - (col + 0.5)) / span;  // (x_b - x_p) / (x_b - x_a)
            for (std::size_t i = 0; i < m; ++i) pixel[i] = edgeB[i] - (edgeB[i] - edgeA[i]) * s;
            if (perspective) {
                const double w = 1.0 / pixel[1];
                for (std::size_t i = 2; i < m; ++i) pixel[i] *= w;
            }
            fragment(col, row, pixel[0], pixel + 2);
            ++fragments;
        }
    }
    return fragments;
}

}  // namespace snell::raster_detail
