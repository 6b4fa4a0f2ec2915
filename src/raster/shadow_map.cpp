#include "snell/raster/shadow_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <glm/gtc/matrix_transform.hpp>
#include <limits>

#include "pipeline.h"
#include "snell/core/error.h"

namespace snell {

using raster_detail::Cull;
using raster_detail::drawTriangles;
using raster_detail::PipelineScratch;
using raster_detail::PipelineStats;
using raster_detail::Viewport;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Vec3 anyPerpendicular(const Vec3& v) {
    const Vec3 helper = std::abs(v.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    return glm::normalize(glm::cross(helper, v));
}

// Near and far planes of a perspective view from `eye` that contains the bounds.
std::pair<double, double> depthRange(const Vec3& eye, const BoundingSphere& bounds) {
    const double distance = glm::length(bounds.center - eye);
    const double far = (distance + bounds.radius) * 1.01 + 1e-6;
    const double near = std::max(far * 1e-5, (distance - bounds.radius) * 0.99);
    return {near, far};
}

DepthView perspectiveView(const Vec3& eye, const Vec3& axis, const Vec3& up, double fov, int size,
                          const BoundingSphere& bounds) {
    DepthView view;
    view.eye = eye;
    view.axis = axis;
    view.size = size;
    const auto [near, far] = depthRange(eye, bounds);
    view.clipFromWorld = glm::perspective(fov, 1.0, near, far) * glm::lookAt(eye, eye + axis, up);
    view.texelAtUnitDepth = 2.0 * std::tan(0.5 * fov) / size;
    return view;
}

// Two doubles in one register (GCC and Clang vector extensions): lane by lane IEEE arithmetic.
using Double2 = double __attribute__((vector_size(16)));

// A vertex of a depth-only view inside the frustum: its screen position and the two values
// the scanline interpolates, 1/w and depth/w (scanline.h, perspective mode).
struct DepthVertex {
    double x, y;        // pixels, y down
    double invW;        // 1 / w_clip
    double depthOverW;  // DepthView::depthOf / w_clip
};

// Fills one screen triangle into the view's depth image, keeping the nearest depth. The same
// operations, in the same order, as scanTriangle (scanline.h) with the depth as the one
// perspective-correct attribute, so the map is the one the general pipeline draws; what is
// left out is what a depth map does not read (NDC z, attribute buffers, the fragment count).
void scanDepth(const DepthVertex& a, const DepthVertex& b, const DepthVertex& c, DepthView& view) {
    const DepthVertex* v[3] = {&a, &b, &c};
    raster_detail::sortTopToBottom(v);
    const double y0 = v[0]->y, y1 = v[1]->y, y2 = v[2]->y;
    if (!(y2 > y0)) return;
    const double side = (v[1]->x - v[0]->x) * (y2 - y0) - (y1 - y0) * (v[2]->x - v[0]->x);
    if (side == 0.0) return;
    const bool shortEdgesLeft = side < 0.0;
    const int size = view.size;
    const int rowBegin = std::max(0, static_cast<int>(std::ceil(y0 - 0.5)));
    const int rowEnd = std::min(size, static_cast<int>(std::ceil(y2 - 0.5)));
    for (int row = rowBegin; row < rowEnd; ++row) {
        const double ys = row + 0.5;
        const DepthVertex* shortTop = ys < y1 ? v[0] : v[1];
        const DepthVertex* shortBottom = ys < y1 ? v[1] : v[2];
        const double tLong = (ys - v[0]->y) / (v[2]->y - v[0]->y);
        const double tShort = (ys - shortTop->y) / (shortBottom->y - shortTop->y);
        const double xLong = v[0]->x - (v[0]->x - v[2]->x) * tLong;
        const double xShort = shortTop->x - (shortTop->x - shortBottom->x) * tShort;
        const double xa = shortEdgesLeft ? xShort : xLong;
        const double xb = shortEdgesLeft ? xLong : xShort;
        const int colBegin = std::max(0, static_cast<int>(std::ceil(xa - 0.5)));
        const int colEnd = std::min(size, static_cast<int>(std::ceil(xb - 0.5)));
        if (colBegin >= colEnd) continue;
        // 1/w and depth/w where the row crosses the long and the short edge.
        const double longInvW = v[0]->invW - (v[0]->invW - v[2]->invW) * tLong;
        const double longDepth = v[0]->depthOverW - (v[0]->depthOverW - v[2]->depthOverW) * tLong;
        const double shortInvW = shortTop->invW - (shortTop->invW - shortBottom->invW) * tShort;
        const double shortDepth =
            shortTop->depthOverW - (shortTop->depthOverW - shortBottom->depthOverW) * tShort;
        const double invWA = shortEdgesLeft ? shortInvW : longInvW;
        const double invWB = shortEdgesLeft ? longInvW : shortInvW;
        const double depthA = shortEdgesLeft ? shortDepth : longDepth;
        const double depthB = shortEdgesLeft ? longDepth : shortDepth;
        const double span = xb - xa;
        const double invWStep = invWB - invWA, depthStep = depthB - depthA;
        // The row's texels in its blocks (DepthView::texelIndex): column c at out[block(c)].
        float* out = view.depth.data() + view.texelIndex(0, row);
        auto block = [](int column) {
            return static_cast<std::size_t>(((column >> 2) << 4) | (column & 3));
        };
        // Two texels at a time (SSE2 on x86-64): each lane does the scalar operations below,
        // so the stored depths are the same; the long spans of a floor halve their divisions.
        int col = colBegin;
        for (; col + 1 < colEnd; col += 2) {
            const Double2 centre = {static_cast<double>(col) + 0.5,
                                    static_cast<double>(col + 1) + 0.5};
            const Double2 t = (xb - centre) / span;
            const Double2 invW = invWB - invWStep * t;
            const Double2 depthOverW = depthB - depthStep * t;
            const Double2 w = 1.0 / invW;
            const Double2 depth = depthOverW * w;
            float& first = out[block(col)];
            float& second = out[block(col + 1)];
            first = std::min(first, static_cast<float>(depth[0]));
            second = std::min(second, static_cast<float>(depth[1]));
        }
        for (; col < colEnd; ++col) {
            const double t = (xb - (col + 0.5)) / span;  // (x_b - x_p) / (x_b - x_a)
            const double invW = invWB - invWStep * t;
            const double depthOverW = depthB - depthStep * t;
            const double w = 1.0 / invW;
            float& stored = out[block(col)];
            stored = std::min(stored, static_cast<float>(depthOverW * w));
        }
    }
}

// Runs of kClusterSize consecutive vertices and the box around each, computed once per light:
// a view whose frustum a whole run lies outside of skips transforming it (most of a cube
// map's six faces see none of a mesh that fills one of them).
constexpr std::size_t kClusterSize = 256;
struct VertexClusters {
    std::vector<Vec3> lo, hi;
};

VertexClusters vertexClusters(const RasterMesh& mesh) {
    const std::size_t count = (mesh.positions.size() + kClusterSize - 1) / kClusterSize;
    VertexClusters c;
    c.lo.resize(count);
    c.hi.resize(count);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
        Vec3 lo(kInfinity), hi(-kInfinity);
        const std::size_t end = std::min(mesh.positions.size(), (k + 1) * kClusterSize);
        for (std::size_t i = k * kClusterSize; i < end; ++i) {
            lo = glm::min(lo, mesh.positions[i]);
            hi = glm::max(hi, mesh.positions[i]);
        }
        c.lo[k] = lo;
        c.hi[k] = hi;
    });
    return c;
}

// The frustum planes (outcode bits) that every point of the box is outside of, or 0.
// Plane values are affine in the world position, so the box's corners bound them; the margin
// (1e-7 of the corners' magnitude, against rounding of about 1e-15) makes sure every vertex
// inside the box also computes as outside, so its true outcode has this bit.
std::uint32_t boxOutsidePlane(const Mat4& clipFromWorld, const Vec3& lo, const Vec3& hi) {
    std::uint32_t all = 0x3f;
    for (int corner = 0; corner < 8 && all; ++corner) {
        const Vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y,
                     (corner & 4) ? hi.z : lo.z);
        const Vec4 c = clipFromWorld * Vec4(p, 1.0);
        const double margin =
            1e-7 * (std::abs(c.x) + std::abs(c.y) + std::abs(c.z) + std::abs(c.w));
        const double values[6] = {c.w + c.x, c.w - c.x, c.w + c.y, c.w - c.y, c.w + c.z, c.w - c.z};
        std::uint32_t outside = 0;
        for (int plane = 0; plane < 6; ++plane)
            if (values[plane] < -margin) outside |= 1u << plane;
        all &= outside;
    }
    return all;
}

// Draws a mesh with coverage into the view: the general pipeline with the depth and the world
// point as perspective-correct attributes, and a texel keeps the depth only where `coverage`
// says the surface is there. The depth is the attribute scanDepth computes, so an opaque texel
// of such a mesh holds the value an opaque mesh would put there.
void renderCoverage(DepthView& view, const RasterMesh& mesh, std::size_t m,
                    const ShadowCoverage& coverage) {
    const Viewport viewport{view.size, view.size};
    raster_detail::TransformedVertices vertices;
    vertices.transform(view.clipFromWorld, mesh.positions, viewport);
    constexpr int k = 4;  // depth, p
    std::vector<double> attributes(mesh.positions.size() * k);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3& p = mesh.positions[i];
        double* a = attributes.data() + i * k;
        a[0] = view.depthOf(p), a[1] = p.x, a[2] = p.y, a[3] = p.z;
    }
    PipelineScratch scratch(k);
    PipelineStats stats;
    drawTriangles(
        vertices, mesh.triangles, mesh.triangles.size(), [](std::size_t i) { return i; },
        attributes.data(), nullptr, k, true, Cull::None, viewport, scratch, stats,
        [&](int x, int y, double, const double* a, int triangle, bool) {
            float& stored = view.depth[view.texelIndex(x, y)];
            const auto depth = static_cast<float>(a[0]);
            if (depth < stored && coverage(m, triangle, Vec3(a[1], a[2], a[3]))) stored = depth;
        });
}

void render(DepthView& view, const std::vector<RasterMesh>& meshes,
            const std::vector<Caster>& casters, const std::vector<VertexClusters>& clusters,
            const ShadowCoverage& coverage) {
    view.blocksPerRow = (view.size + 3) / 4;
    view.depth.assign(static_cast<std::size_t>(view.blocksPerRow) * view.blocksPerRow * 16,
                      std::numeric_limits<float>::infinity());
    const Viewport viewport{view.size, view.size};
    raster_detail::VertexBuffer<DepthVertex> vertices;
    raster_detail::VertexBuffer<std::uint32_t> outcodes;
    // Triangles that cross a frustum plane go through the general pipeline one at a time,
    // with their three vertices transformed again (the same bits).
    PipelineScratch scratch(1);
    PipelineStats stats;
    raster_detail::TransformedVertices corners;
    corners.clip.resize(3);
    corners.outcodes.resize(3);
    corners.screen.resize(3);
    const std::vector<glm::uvec3> cornerTriangle = {glm::uvec3(0, 1, 2)};
    double cornerDepths[3];
    auto keepNearest = [&](int x, int y, double, const double* a, int, bool) {
        float& stored = view.depth[view.texelIndex(x, y)];
        stored = std::min(stored, static_cast<float>(a[0]));
    };
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        if (casters[m] == Caster::None) continue;
        const RasterMesh& mesh = meshes[m];
        if (casters[m] == Caster::Coverage) {
            renderCoverage(view, mesh, m, coverage);
            continue;
        }
        const std::size_t n = mesh.positions.size();
        vertices.resize(n);
        outcodes.resize(n);
        // A vertex of a cluster outside the frustum gets the cluster's planes only: a part of
        // its true outcode, which is all the triangle loop below needs to reject or clip.
        const VertexClusters& cluster = clusters[m];
        std::vector<std::uint32_t> clusterOutside(cluster.lo.size());
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, cluster.lo.size(), 16),
            [&](const tbb::blocked_range<std::size_t>& range) {
                for (std::size_t k = range.begin(); k != range.end(); ++k) {
                    const std::size_t begin = k * kClusterSize;
                    const std::size_t end = std::min(n, begin + kClusterSize);
                    const std::uint32_t outside =
                        boxOutsidePlane(view.clipFromWorld, cluster.lo[k], cluster.hi[k]);
                    clusterOutside[k] = outside;
                    if (outside) {
                        std::fill(&outcodes[begin], &outcodes[begin] + (end - begin), outside);
                        continue;
                    }
                    for (std::size_t i = begin; i < end; ++i) {
                        const Vec4 clip = view.clipFromWorld * Vec4(mesh.positions[i], 1.0);
                        outcodes[i] = clipOutcode(clip);
                        if (outcodes[i] != 0) continue;
                        const auto s = viewport.map(clip, nullptr);
                        vertices[i] = {s.x, s.y, s.invW, view.depthOf(mesh.positions[i]) * s.invW};
                    }
                }
            });
        // Every cluster outside one same plane: every triangle would be rejected.
        std::uint32_t outsideAll = 0x3f;
        for (const std::uint32_t outside : clusterOutside) outsideAll &= outside;
        if (outsideAll != 0 && !clusterOutside.empty()) continue;
        // Both faces are drawn: the normal offset, not culling, keeps surfaces from
        // shadowing themselves, and open meshes have no back to rely on. The nearest depth
        // does not depend on the order the triangles are drawn in.
        for (const glm::uvec3& tri : mesh.triangles) {
            const std::uint32_t c0 = outcodes[tri.x], c1 = outcodes[tri.y], c2 = outcodes[tri.z];
            if (c0 & c1 & c2) continue;
            if ((c0 | c1 | c2) == 0) {
                scanDepth(vertices[tri.x], vertices[tri.y], vertices[tri.z], view);
                continue;
            }
            // The true outcodes (a skipped cluster stored part of them); drawTriangles
            // rejects the triangle if they share a plane, as it would have.
            for (int k = 0; k < 3; ++k) {
                const Vec3& p = mesh.positions[tri[k]];
                const auto c = static_cast<std::size_t>(k);
                corners.clip[c] = view.clipFromWorld * Vec4(p, 1.0);
                corners.outcodes[c] = clipOutcode(corners.clip[c]);
                cornerDepths[k] = view.depthOf(p);
            }
            drawTriangles(
                corners, cornerTriangle, 1, [](std::size_t i) { return i; }, cornerDepths, nullptr,
                1, true, Cull::None, viewport, scratch, stats, keepNearest);
        }
    }
}

}  // namespace

double DepthView::depthOf(const Vec3& p) const {
    // Perspective: -z_view = w_clip; orthographic: measured from the eye placed behind the bounds.
    return glm::dot(p - eye, axis);
}

BoundingSphere boundingSphere(const std::vector<RasterMesh>& meshes) {
    // Minima and maxima are exact in any order, so the parallel reductions give the bounds
    // a serial loop would.
    using Extent = std::pair<Vec3, Vec3>;
    Extent box{Vec3(kInfinity), Vec3(-kInfinity)};
    for (const RasterMesh& m : meshes) {
        const Extent meshBox = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, m.positions.size(), 16384), box,
            [&](const tbb::blocked_range<std::size_t>& range, Extent b) {
                for (std::size_t i = range.begin(); i != range.end(); ++i) {
                    b.first = glm::min(b.first, m.positions[i]);
                    b.second = glm::max(b.second, m.positions[i]);
                }
                return b;
            },
            [](const Extent& a, const Extent& b) {
                return Extent{glm::min(a.first, b.first), glm::max(a.second, b.second)};
            });
        box = meshBox;
    }
    const Vec3 lo = box.first, hi = box.second;
    if (!(lo.x <= hi.x)) return {};
    BoundingSphere s;
    s.center = 0.5 * (lo + hi);
    for (const RasterMesh& m : meshes)
        s.radius = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, m.positions.size(), 16384), s.radius,
            [&](const tbb::blocked_range<std::size_t>& range, double radius) {
                for (std::size_t i = range.begin(); i != range.end(); ++i)
                    radius = std::max(radius, glm::length(m.positions[i] - s.center));
                return radius;
            },
            [](double a, double b) { return std::max(a, b); });
    return s;
}

ShadowMap::ShadowMap(const Light& light, const std::vector<RasterMesh>& meshes,
                     const std::vector<Caster>& casters, const BoundingSphere& bounds,
                     const ShadowMapOptions& options, const ShadowCoverage& coverage)
    : options_(options) {
    SNELL_CHECK(light.type() != LightType::Ambient);
    SNELL_CHECK(options.size >= 2);
    const SpotLight* spot = light.as<SpotLight>();
    if (const auto* distant = light.as<DistantLight>()) {
        // Orthographic, along the beam, covering the bounding sphere.
        DepthView view;
        view.orthographic = true;
        view.axis = distant->direction;
        view.size = options.size;
        const double radius = std::max(bounds.radius, 1e-6) * 1.01;
        view.eye = bounds.center - view.axis * (2.0 * radius);
        view.clipFromWorld =
            glm::ortho(-radius, radius, -radius, radius, radius, 3.0 * radius) *
            glm::lookAt(view.eye, view.eye + view.axis, anyPerpendicular(view.axis));
        view.texel = 2.0 * radius / options.size;
        views_.push_back(std::move(view));
    } else if (spot && spot->cutoff <= radians(60.0)) {
        position_ = spot->position;
        const double fov = std::min(2.0 * spot->cutoff * 1.05 + radians(1.0), radians(130.0));
        views_.push_back(perspectiveView(spot->position, spot->direction,
                                         anyPerpendicular(spot->direction), fov, options.size,
                                         bounds));
    } else {
        position_ = spot ? spot->position : light.as<PointLight>()->position;
        cube_ = true;
        // Faces +x, -x, +y, -y, +z, -z, each exactly the 90-degree pyramid around its axis.
        const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        const Vec3 ups[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
        const int faceSize = std::max(2, options.size / 2);
        for (int f = 0; f < 6; ++f)
            views_.push_back(
                perspectiveView(position_, axes[f], ups[f], radians(90.0), faceSize, bounds));
    }
    std::vector<VertexClusters> clusters(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m)
        if (casters[m] == Caster::Opaque) clusters[m] = vertexClusters(meshes[m]);
    tbb::parallel_for(std::size_t{0}, views_.size(),
                      [&](std::size_t i) {
                          render(views_[i], meshes, casters, clusters, coverage);
                      });
}

const DepthView& ShadowMap::viewFor(const Vec3& p) const {
    if (!cube_) return views_[0];
    const Vec3 d = p - position_;
    const Vec3 a = glm::abs(d);
    if (a.x >= a.y && a.x >= a.z) return views_[d.x >= 0.0 ? 0 : 1];
    if (a.y >= a.z) return views_[d.y >= 0.0 ? 2 : 3];
    return views_[d.z >= 0.0 ? 4 : 5];
}

double ShadowMap::visibility(const Vec3& p, const Vec3& ng) const {
    const DepthView& first = viewFor(p);
    const double texel = first.texelFootprint(std::max(first.depthOf(p), 0.0));
    const Vec3 q = p + ng * (options_.normalOffset * texel);
    const DepthView& view = viewFor(q);
    // The rows x, y and w of clipFromWorld * (q, 1), each in glm's order of operations
    // ((m0 q.x + m1 q.y) + (m2 q.z + m3)), so the same bits without the unused z row.
    const Mat4& m = view.clipFromWorld;
    auto row = [&](int r) { return (m[0][r] * q.x + m[1][r] * q.y) + (m[2][r] * q.z + m[3][r]); };
    const double w = row(3);
    if (!(w > 0.0)) return 1.0;
    const double x = (row(0) / w + 1.0) * 0.5 * view.size;
    const double y = (1.0 - row(1) / w) * 0.5 * view.size;
    if (!(x >= 0.0 && y >= 0.0 && x < view.size && y < view.size))
        return 1.0;  // outside the map: lit
    const double stored = view.depth[view.texelIndex(static_cast<int>(x), static_cast<int>(y))];
    const double depth = view.depthOf(q);
    return depth <= stored + options_.depthBias * view.texelFootprint(depth) ? 1.0 : 0.0;
}

}  // namespace snell
