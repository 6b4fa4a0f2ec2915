// The lecture's area filter (TextureFilter::Footprint) against two references computed
// here without its method (Green's theorem over prefix sums, src/textures/area_filter.cpp):
//  - dense sampling: the mean of point-sampled texels at one jittered point in each cell of
//    a 2000 x 2000 grid over the quad's bounding box, kept where the quad contains it by the
//    even-odd rule (tolerance 1e-4: only grid cells cut by a texel or quad edge err, each
//    by at most its area, with random signs: about 1e-5 in all);
//  - clipping: each texel cell in the bounding box clipped against the quad (Sutherland-
//    Hodgman on the convex cell; a bow tie is first split into its two triangles), value x
//    clipped area / quad area, which is the lecture's definition term by term (1e-9).
#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "snell/sampling/rng.h"
#include "snell/textures/texture.h"

namespace snell {
namespace {

TexelImage makeImage(int width, int height, const std::function<Vec4(int, int)>& texel) {
    TexelImage image;
    image.width = width;
    image.height = height;
    image.rgba.resize(4 * static_cast<std::size_t>(width) * height);
    for (int row = 0; row < height; ++row) {
        for (int column = 0; column < width; ++column) {
            const Vec4 t = texel(column, row);
            for (int c = 0; c < 4; ++c)
                image.rgba[4 * (static_cast<std::size_t>(row) * width + column) + c] =
                    static_cast<float>(t[c]);
        }
    }
    return image;
}

// Distinct, irregular texel values (and alpha) so that a misplaced weight shows.
Vec4 irregular(int i, int r) {
    return {std::fmod(0.37 * i * i + 0.61 * r + 0.13 * i * r, 1.0), (i * 7 + r * 13) % 11 / 10.0,
            0.5 + 0.5 * std::sin(1.7 * i - 0.9 * r), (i + 2 * r) % 3 / 2.0};
}

UvFootprint footprintOf(const std::array<Vec2, 4>& corners) {
    UvFootprint f;
    f.corners = corners;
    f.valid = true;
    return f;
}

Vec2 centroid(const std::array<Vec2, 4>& q) {
    return 0.25 * (q[0] + q[1] + q[2] + q[3]);
}

// Even-odd rule: a point is inside when a ray from it crosses the outline an odd number of
// times. For a simple quad that is its interior, for a bow tie the union of its lobes.
bool insideEvenOdd(const std::array<Vec2, 4>& q, const Vec2& p) {
    bool inside = false;
    for (int i = 0, j = 3; i < 4; j = i++) {
        if ((q[i].y > p.y) != (q[j].y > p.y)) {
            const double x = q[j].x + (p.y - q[j].y) * (q[i].x - q[j].x) / (q[i].y - q[j].y);
            if (p.x < x) inside = !inside;
        }
    }
    return inside;
}

Vec4 denseAverage(const ImageTexture& texture, const std::array<Vec2, 4>& q, int n = 2000) {
    Vec2 low = q[0], high = q[0];
    for (const Vec2& c : q) {
        low = glm::min(low, c);
        high = glm::max(high, c);
    }
    const UvFootprint none{};
    Vec4 sum(0.0);
    long count = 0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            // Jittered within the grid cell: at fixed cell centres, every grid column that a
            // vertical texel edge cuts would fall to the same side, a bias of up to half a
            // column (2.5e-4 of the width) per texel edge.
            SampleStream stream(17, static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(x));
            const double jx = stream.next(), jy = stream.next();
            const Vec2 p = low + (high - low) * Vec2((x + jx) / n, (y + jy) / n);
            if (!insideEvenOdd(q, p)) continue;
            const Color c = texture.lookup(p, none, TextureFilter::Point);
            sum += Vec4(c, texture.lookupAlpha(p, none, TextureFilter::Point));
            ++count;
        }
    }
    return sum / static_cast<double>(count);
}

// Sutherland-Hodgman: the part of `polygon` inside the half-plane keep(p) >= 0, for a
// linear keep.
std::vector<Vec2> clipHalfPlane(const std::vector<Vec2>& polygon,
                                const std::function<double(const Vec2&)>& keep) {
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Vec2& a = polygon[i];
        const Vec2& b = polygon[(i + 1) % polygon.size()];
        const double ka = keep(a), kb = keep(b);
        if (ka >= 0.0) out.push_back(a);
        if ((ka >= 0.0) != (kb >= 0.0)) out.push_back(a + (ka / (ka - kb)) * (b - a));
    }
    return out;
}

// Shoelace about the first vertex (small products for a small polygon far from 0).
double signedArea(const std::vector<Vec2>& polygon) {
    double sum = 0.0;
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
        const Vec2 a = polygon[i] - polygon[0], b = polygon[i + 1] - polygon[0];
        sum += a.x * b.y - b.x * a.y;
    }
    return 0.5 * sum;
}

std::optional<Vec2> crossing(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
    const auto cross = [](const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; };
    const Vec2 r = p1 - p0, s = q1 - q0;
    const double d = cross(r, s);
    if (d == 0.0) return std::nullopt;
    const double t = cross(q0 - p0, s) / d, u = cross(q0 - p0, r) / d;
    if (t <= 0.0 || t >= 1.0 || u <= 0.0 || u >= 1.0) return std::nullopt;
    return p0 + t * r;
}

// Sum over texel cells of value x area(cell ∩ polygon), in texel space, and the area.
void clipIntegral(const ImageTexture& texture, const std::vector<Vec2>& polygon, Vec4& sum,
                  double& area) {
    const double w = texture.width(), h = texture.height();
    std::vector<Vec2> texelSpace;
    for (const Vec2& p : polygon) texelSpace.emplace_back(p.x * w, (1.0 - p.y) * h);
    // Orientation does not matter for a simple polygon: the clipped pieces keep it, and the
    // sign cancels below.
    const double sign = signedArea(texelSpace) < 0.0 ? -1.0 : 1.0;
    Vec2 low = texelSpace[0], high = texelSpace[0];
    for (const Vec2& p : texelSpace) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const UvFootprint none{};
    for (int r = static_cast<int>(std::floor(low.y)); r < std::ceil(high.y); ++r) {
        for (int i = static_cast<int>(std::floor(low.x)); i < std::ceil(high.x); ++i) {
            std::vector<Vec2> piece = texelSpace;
            piece = clipHalfPlane(piece, [&](const Vec2& p) { return p.x - i; });
            piece = clipHalfPlane(piece, [&](const Vec2& p) { return i + 1 - p.x; });
            piece = clipHalfPlane(piece, [&](const Vec2& p) { return p.y - r; });
            piece = clipHalfPlane(piece, [&](const Vec2& p) { return r + 1 - p.y; });
            if (piece.size() < 3) continue;
            const double a = sign * signedArea(piece);
            const Vec2 centre((i + 0.5) / w, 1.0 - (r + 0.5) / h);
            const Color c = texture.lookup(centre, none, TextureFilter::Point);
            sum += a * Vec4(c, texture.lookupAlpha(centre, none, TextureFilter::Point));
            area += a;
        }
    }
}

Vec4 clippedAverage(const ImageTexture& texture, const std::array<Vec2, 4>& q) {
    Vec4 sum(0.0);
    double area = 0.0;
    if (const auto x = crossing(q[0], q[1], q[2], q[3])) {
        clipIntegral(texture, {*x, q[1], q[2]}, sum, area);
        clipIntegral(texture, {*x, q[3], q[0]}, sum, area);
    } else if (const auto y = crossing(q[1], q[2], q[3], q[0])) {
        clipIntegral(texture, {q[0], q[1], *y}, sum, area);
        clipIntegral(texture, {*y, q[2], q[3]}, sum, area);
    } else {
        clipIntegral(texture, {q[0], q[1], q[2], q[3]}, sum, area);
    }
    return sum / area;
}

Vec4 footprintValue(const ImageTexture& texture, const std::array<Vec2, 4>& q) {
    const Vec2 uv = centroid(q);
    const Color c = texture.lookup(uv, footprintOf(q), TextureFilter::Footprint);
    return {c, texture.lookupAlpha(uv, footprintOf(q), TextureFilter::Footprint)};
}

void expectNear(const Vec4& got, const Vec4& expected, double tolerance, const std::string& what) {
    for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(got[c], expected[c], tolerance) << what << ", channel " << c;
}

struct NamedQuad {
    const char* name;
    std::array<Vec2, 4> corners;
};

// Quads in uv on an 8 x 8 texture (a texel is 0.125 wide).
const NamedQuad kQuads[] = {
    // A pixel on a plane tilted away from the camera: a trapezoid, narrower at the top.
    {"perspective trapezoid",
     {Vec2(0.30, 0.42), Vec2(0.47, 0.40), Vec2(0.43, 0.61), Vec2(0.34, 0.60)}},
    // A rotated, sheared parallelogram about 2 x 1 texels.
    {"tilted parallelogram",
     {Vec2(0.52, 0.11), Vec2(0.74, 0.19), Vec2(0.70, 0.31), Vec2(0.48, 0.23)}},
    // Across the u = 1 and v = 0 edges at once: the wrap mode decides what is there.
    {"across the corner of the texture",
     {Vec2(0.93, 0.04), Vec2(1.09, -0.03), Vec2(1.06, -0.11), Vec2(0.91, -0.05)}},
    // Several periods (7.4 x 4.5 of them) of the texture, rotated.
    {"many periods", {Vec2(-3.3, 2.1), Vec2(3.1, -0.2), Vec2(4.1, 3.5), Vec2(-2.6, 6.2)}},
    // Non-convex (a dart): the reflex corner at c2.
    {"concave dart", {Vec2(0.2, 0.2), Vec2(0.8, 0.3), Vec2(0.45, 0.42), Vec2(0.3, 0.75)}},
    // Self-intersecting: c0c1 crosses c2c3 (a pixel straddling a fold or horizon).
    {"bow tie", {Vec2(0.1, 0.1), Vec2(0.6, 0.5), Vec2(0.62, 0.12), Vec2(0.12, 0.45)}},
    // Taller than wide (the integrator walks columns) and thin.
    {"tall sliver", {Vec2(0.50, 0.05), Vec2(0.53, 0.06), Vec2(0.56, 0.93), Vec2(0.525, 0.94)}},
    // Inside one texel, and a tiny one straddling a texel corner.
    {"inside one texel", {Vec2(0.26, 0.26), Vec2(0.27, 0.26), Vec2(0.27, 0.27), Vec2(0.26, 0.272)}},
    {"tiny across a corner",
     {Vec2(0.375 - 1e-5, 0.5 - 2e-5), Vec2(0.375 + 2e-5, 0.5 - 1e-5),
      Vec2(0.375 + 1e-5, 0.5 + 3e-5), Vec2(0.375 - 2e-5, 0.5 + 1e-5)}},
};

TEST(TextureFootprint, EqualsDenseSamplingOfTheQuadrilateral) {
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
        const ImageTexture texture(makeImage(8, 8, irregular), wrap, false);
        for (const NamedQuad& quad : kQuads) {
            const std::string name = quad.name;
            if (name.rfind("tiny", 0) == 0) continue;  // below the grid's resolution
            // Every quad with repeat; with clamp and mirror the two that leave [0, 1)^2 (4e6
            // point lookups each).
            if (wrap != TextureWrap::Repeat && name != "many periods" &&
                name != "across the corner of the texture")
                continue;
            expectNear(footprintValue(texture, quad.corners), denseAverage(texture, quad.corners),
                       1e-4, std::string(quad.name) + " / " + toString(wrap));
        }
    }
}

TEST(TextureFootprint, EqualsTexelByTexelClipping) {
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
        const ImageTexture texture(makeImage(8, 8, irregular), wrap, false);
        for (const NamedQuad& quad : kQuads) {
            expectNear(footprintValue(texture, quad.corners), clippedAverage(texture, quad.corners),
                       1e-9, std::string(quad.name) + " / " + toString(wrap));
        }
    }
}

TEST(TextureFootprint, RandomQuadsOnANonPowerOfTwoTextureEqualClipping) {
    // 300 random quads (convex, concave and bow ties, all sizes from a hundredth of a texel
    // to 3 periods, anywhere in [-3, 4]^2) on a 5 x 3 texture, each wrap mode.
    SampleStream stream(5, 0, 0);
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
        const ImageTexture texture(makeImage(5, 3, irregular), wrap, false);
        for (int k = 0; k < 100; ++k) {
            const Vec2 centre(7.0 * stream.next() - 3.0, 7.0 * stream.next() - 3.0);
            const double size = std::pow(10.0, 2.5 * stream.next() - 2.0);
            std::array<Vec2, 4> q;
            for (Vec2& c : q) c = centre + size * Vec2(stream.next() - 0.5, stream.next() - 0.5);
            expectNear(footprintValue(texture, q), clippedAverage(texture, q), 1e-9,
                       "random quad " + std::to_string(k) + " / " + toString(wrap));
        }
    }
}

TEST(TextureFootprint, IndependentOfCornerOrderAndOfWholePeriodShifts) {
    // The area filter depends on the region only: reversing or rotating the corner order
    // changes nothing, and neither does moving the quad by whole periods (repeat: 1 in uv,
    // mirror: 2) however far.
    const NamedQuad& quad = kQuads[0];
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Mirror}) {
        const ImageTexture texture(makeImage(8, 8, irregular), wrap, false);
        const Vec4 reference = footprintValue(texture, quad.corners);
        const auto& c = quad.corners;
        expectNear(footprintValue(texture, {c[3], c[2], c[1], c[0]}), reference, 1e-12, "reversed");
        expectNear(footprintValue(texture, {c[2], c[3], c[0], c[1]}), reference, 1e-12, "rotated");
        for (double shift : {2.0, -6.0, 1000.0, -123456.0}) {
            std::array<Vec2, 4> moved;
            for (int i = 0; i < 4; ++i) moved[i] = c[i] + Vec2(shift, -shift);
            // uv of 1e5 keeps about 1e-11 of absolute precision, 1e-10 texels here.
            expectNear(footprintValue(texture, moved), reference, 1e-8,
                       "shifted by " + std::to_string(shift));
        }
    }
}

TEST(TextureFootprint, ZeroAreaFallsBackToThePointFilter) {
    // Corners on one line (a pixel seeing the plane edge-on), or all equal: no area to
    // average over; the texel under uv is returned.
    const ImageTexture texture(makeImage(8, 8, irregular), TextureWrap::Repeat, false);
    const UvFootprint none{};
    const Vec2 uv(0.41, 0.77);
    const UvFootprint line =
        footprintOf({Vec2(0.2, 0.7), Vec2(0.5, 0.8), Vec2(0.8, 0.9), Vec2(0.5, 0.8)});
    const UvFootprint dot = footprintOf({uv, uv, uv, uv});
    EXPECT_EQ(texture.lookup(uv, line, TextureFilter::Footprint),
              texture.lookup(uv, none, TextureFilter::Point));
    EXPECT_EQ(texture.lookup(uv, dot, TextureFilter::Footprint),
              texture.lookup(uv, none, TextureFilter::Point));
}

TEST(TextureFootprint, HugeFootprintOfARepeatedTextureIsItsMean) {
    // A square of 200 x 200 periods of a 4 x 4 texture, aligned to the period grid: exactly
    // the mean of the texels (the integrator walks 800 texel strips).
    const TexelImage image = makeImage(4, 4, irregular);
    const ImageTexture texture(image, TextureWrap::Repeat, false);
    // The mean of the texels as stored (floats).
    Vec4 floatMean(0.0);
    for (std::size_t k = 0; k < image.rgba.size(); ++k) floatMean[k % 4] += image.rgba[k];
    floatMean /= 16.0;
    expectNear(footprintValue(texture, {Vec2(-100.0, -100.0), Vec2(100.0, -100.0),
                                        Vec2(100.0, 100.0), Vec2(-100.0, 100.0)}),
               floatMean, 1e-12, "200 x 200 periods");
}

}  // namespace
}  // namespace snell
