#include "area_filter.h"

#include <cmath>
#include <cstdint>

#include "texel_access.h"

namespace snell::texture_detail {

namespace {

AreaTables::Strips buildStrips(const TexelImage& image, bool columns) {
    AreaTables::Strips strips;
    strips.length = columns ? image.height : image.width;
    strips.count = columns ? image.width : image.height;
    strips.alongStride = columns ? static_cast<std::size_t>(image.width) : 1;
    strips.acrossStride = columns ? 1 : static_cast<std::size_t>(image.width);
    const int block = AreaTables::kBlock;
    strips.entries = (strips.length + block - 1) / block + 1;
    const std::size_t size = static_cast<std::size_t>(strips.entries) * strips.count;
    strips.g.resize(size);
    strips.h.resize(size);
    for (int s = 0; s < strips.count; ++s) {
        const float* base = image.rgba.data() + 4 * (s * strips.acrossStride);
        Vec4 g(0.0), h(0.0);
        const std::size_t first = static_cast<std::size_t>(s) * strips.entries;
        for (int k = 0; k < strips.length; ++k) {
            if (k % block == 0) {
                strips.g[first + k / block] = g;
                strips.h[first + k / block] = h;
            }
            const float* t = base + 4 * (k * strips.alongStride);
            const Vec4 f(t[0], t[1], t[2], t[3]);
            h += g + 0.5 * f;  // ∫_k^{k+1} G = G(k) + f / 2
            g += f;
        }
        strips.g[first + strips.entries - 1] = g;
        strips.h[first + strips.entries - 1] = h;
    }
    return strips;
}

double periodOf(int n, TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::Repeat:
            return n;
        case TextureWrap::Mirror:
            return 2.0 * n;
        case TextureWrap::Clamp:
            return 0.0;
    }
    return 0.0;
}

// One strip of the texture, extended to the whole line by the wrap mode: f(x) is the texel
// of cell floor(x), G(x) = ∫_0^x f and H(x) = ∫_0^x G, in closed form for every x.
class StripLine {
  public:
    StripLine(const AreaTables::Strips& strips, const TexelImage& image, TextureWrap wrap,
              int strip)
        : strips_(strips),
          base_(image.rgba.data() + 4 * (strip * strips.acrossStride)),
          first_(static_cast<std::size_t>(strip) * strips.entries),
          wrap_(wrap),
          length_(strips.length),
          gTotal_(strips.g[first_ + strips.entries - 1]),
          hTotal_(strips.h[first_ + strips.entries - 1]) {}

    Vec4 cellValue(std::int64_t k) const { return texel(wrapIndex(k, length_, wrap_)); }

    // G and H on the whole line (H only when `withH`).
    void evaluate(double x, Vec4& g, Vec4& h, bool withH) const {
        const double n = length_;
        switch (wrap_) {
            case TextureWrap::Clamp:
                if (x < 0.0) {
                    const Vec4 f = texel(0);
                    g = x * f;
                    if (withH) h = 0.5 * x * x * f;
                } else if (x > n) {
                    const Vec4 f = texel(length_ - 1);
                    const double d = x - n;
                    g = gTotal_ + d * f;
                    if (withH) h = hTotal_ + d * gTotal_ + 0.5 * d * d * f;
                } else {
                    local(x, g, h, withH);
                }
                return;
            case TextureWrap::Repeat: {
                // Whole periods before x contribute m G_L each to G; to H, period m adds
                // ∫ (m G_L + G_local) = m L G_L + H_L.
                const double periods = x >= 0.0 && x < n ? 0.0 : std::floor(x / n);
                const double xl = std::clamp(x - periods * n, 0.0, n);
                local(xl, g, h, withH);
                if (withH)
                    h += (0.5 * periods * (periods - 1.0) * n + periods * xl) * gTotal_ +
                         periods * hTotal_;
                g += periods * gTotal_;
                return;
            }
            case TextureWrap::Mirror: {
                // Period 2L: the strip, then the strip reversed. One period adds 2 G_L to G
                // and 2 L G_L to H (by symmetry); over m periods H gains 2 L G_L m^2.
                const double periods = x >= 0.0 && x < 2.0 * n ? 0.0 : std::floor(x / (2.0 * n));
                const double xm = std::clamp(x - periods * 2.0 * n, 0.0, 2.0 * n);
                if (xm <= n) {
                    local(xm, g, h, withH);
                } else {
                    Vec4 gr(0.0), hr(0.0);
                    local(2.0 * n - xm, gr, hr, withH);
                    g = 2.0 * gTotal_ - gr;
                    if (withH) h = 2.0 * (xm - n) * gTotal_ + hr;
                }
                if (withH) h += (2.0 * n * periods * periods + 2.0 * periods * xm) * gTotal_;
                g += 2.0 * periods * gTotal_;
                return;
            }
        }
    }

  private:
    Vec4 texel(int k) const {
        const float* t = base_ + 4 * (k * strips_.alongStride);
        return {t[0], t[1], t[2], t[3]};
    }

    // G and H at the integer k in [0, L]: the stored prefix of the nearer block boundary,
    // plus or minus the texels in between (at most kBlock / 2 of them).
    void atInteger(int k, Vec4& g, Vec4& h, bool withH) const {
        if (k >= length_) {
            g = gTotal_;
            h = hTotal_;
            return;
        }
        const int block = AreaTables::kBlock;
        const int below = k / block;
        const int above = std::min((below + 1) * block, length_);
        if (k - below * block <= above - k) {
            // Forward from the boundary below: H(i + 1) = H(i) + G(i) + f_i / 2.
            g = strips_.g[first_ + below];
            if (withH) h = strips_.h[first_ + below];
            for (int i = below * block; i < k; ++i) {
                const Vec4 f = texel(i);
                if (withH) h += g + 0.5 * f;
                g += f;
            }
            return;
        }
        // Backward from the boundary above (or the strip's end): G(i) = G(i + 1) - f_i,
        // H(i) = H(i + 1) - G(i) - f_i / 2.
        const std::size_t entry = above == length_ ? strips_.entries - 1 : below + 1;
        g = strips_.g[first_ + entry];
        if (withH) h = strips_.h[first_ + entry];
        for (int i = above - 1; i >= k; --i) {
            const Vec4 f = texel(i);
            g -= f;
            if (withH) h -= g + 0.5 * f;
        }
    }

    // Within [0, L]: in cell k, G is linear and H quadratic in t = x - k.
    void local(double x, Vec4& g, Vec4& h, bool withH) const {
        const int k = std::min(static_cast<int>(x), length_ - 1);
        const double t = x - k;
        Vec4 gk(0.0), hk(0.0);
        atInteger(k, gk, hk, withH);
        const Vec4 f = texel(k);
        g = gk + t * f;
        if (withH) h = hk + t * gk + 0.5 * t * t * f;
    }

    const AreaTables::Strips& strips_;
    const float* base_;
    std::size_t first_;
    TextureWrap wrap_;
    int length_;
    Vec4 gTotal_, hTotal_;
};

// ∮ G dc around a polygon, in (along, across) coordinates where the strips are the rows
// across = const: the edges are cut at the strip boundaries and each piece contributes
// dc x (the mean of G along the piece).
//
// For a small quad (`relative`: it spans at most kRelativeCells cells along), G is taken
// relative to aRef, an integer at or below every along coordinate, and summed from there
// texel by texel: subtracting a constant per strip does not change the closed line integral
// of dc, and it keeps G as small as the quad, so that a footprint of 1e-9 texels keeps its
// digits. A larger quad reads G from the prefix tables (relative to the strip's start, which
// the caller has moved into the first period).
class LineIntegral {
  public:
    static constexpr std::int64_t kRelativeCells = 8;

    // `alongWrap` extends each strip, `acrossWrap` the sequence of strips.
    LineIntegral(const AreaTables::Strips& strips, const TexelImage& image, TextureWrap alongWrap,
                 TextureWrap acrossWrap, std::int64_t aRef, bool relative)
        : strips_(strips),
          image_(image),
          alongWrap_(alongWrap),
          acrossWrap_(acrossWrap),
          aRef_(aRef),
          relative_(relative) {}

    Vec4 polygon(const Vec2* points, int count) const {
        Vec4 sum(0.0);
        for (int i = 0; i < count; ++i) sum += edge(points[i], points[(i + 1) % count]);
        return sum;
    }

  private:
    Vec4 edge(const Vec2& p0, const Vec2& p1) const {
        if (p0.y == p1.y) return Vec4(0.0);  // dc = 0
        const double cLow = std::min(p0.y, p1.y), cHigh = std::max(p0.y, p1.y);
        const double aLow = std::min(p0.x, p1.x), aHigh = std::max(p0.x, p1.x);
        const double slope = (p1.x - p0.x) / (p1.y - p0.y);
        const auto alongAt = [&](double c) {
            if (c == p0.y) return p0.x;
            if (c == p1.y) return p1.x;
            return std::clamp(p0.x + (c - p0.y) * slope, aLow, aHigh);
        };
        const double sign = p1.y > p0.y ? 1.0 : -1.0;
        Vec4 sum(0.0);
        const std::int64_t jFirst = static_cast<std::int64_t>(std::floor(cLow));
        const std::int64_t jLast = static_cast<std::int64_t>(std::ceil(cHigh)) - 1;
        for (std::int64_t j = jFirst; j <= jLast; ++j) {
            const double c0 = std::max(cLow, static_cast<double>(j));
            const double c1 = std::min(cHigh, static_cast<double>(j + 1));
            if (c1 <= c0) continue;
            const StripLine line(strips_, image_, alongWrap_,
                                 wrapIndex(j, strips_.count, acrossWrap_));
            sum += (sign * (c1 - c0)) * meanG(line, alongAt(c0), alongAt(c1));
        }
        return sum;
    }

    // G at the integer k: ∫_{aRef}^{k} f when relative (k - aRef is then at most
    // kRelativeCells + 1, or -1 when a crossing point rounds below aRef), else ∫_0^k f.
    Vec4 gAt(const StripLine& line, std::int64_t k) const {
        if (relative_) {
            Vec4 g(0.0);
            for (std::int64_t i = aRef_; i < k; ++i) g += line.cellValue(i);
            for (std::int64_t i = k; i < aRef_; ++i) g -= line.cellValue(i);
            return g;
        }
        Vec4 g(0.0), unused(0.0);
        line.evaluate(static_cast<double>(k), g, unused, false);
        return g;
    }

    // The mean of G (as gAt defines it) over the along interval between a0 and a1.
    Vec4 meanG(const StripLine& line, double a0, double a1) const {
        const double low = std::min(a0, a1), high = std::max(a0, a1);
        const std::int64_t kLow = static_cast<std::int64_t>(std::floor(low));
        const std::int64_t kHigh = static_cast<std::int64_t>(std::floor(high));
        if (kHigh - kLow <= 2) {
            // Few cells: G is linear in each, so its mean over a cell's part is its value at
            // that part's midpoint. This branch also serves near-vertical pieces, where a
            // difference of H divided by a tiny length would lose every digit.
            Vec4 g = gAt(line, kLow);
            if (high == low) return g + (low - kLow) * line.cellValue(kLow);
            Vec4 sum(0.0);
            for (std::int64_t k = kLow; k <= kHigh; ++k) {
                const double x0 = std::max(low, static_cast<double>(k));
                const double x1 = std::min(high, static_cast<double>(k + 1));
                const Vec4 f = line.cellValue(k);
                if (x1 > x0) sum += (x1 - x0) * (g + (0.5 * (x0 + x1) - k) * f);
                g += f;
            }
            return sum / (high - low);
        }
        // Many cells: (H(high) - H(low)) / (high - low), with high - low > 1.
        Vec4 gLow(0.0), hLow(0.0), gHigh(0.0), hHigh(0.0);
        line.evaluate(low, gLow, hLow, true);
        line.evaluate(high, gHigh, hHigh, true);
        const Vec4 mean = (hHigh - hLow) / (high - low);
        if (!relative_) return mean;
        Vec4 gRef(0.0), unused(0.0);
        line.evaluate(static_cast<double>(aRef_), gRef, unused, false);
        return mean - gRef;
    }

    const AreaTables::Strips& strips_;
    const TexelImage& image_;
    TextureWrap alongWrap_, acrossWrap_;
    std::int64_t aRef_;
    bool relative_;
};

// Twice the signed area of a polygon (shoelace), about its first point: the products are
// then as small as the polygon, not as its distance from the origin.
double twiceSignedArea(const Vec2* points, int count) {
    double sum = 0.0;
    for (int i = 1; i + 1 < count; ++i) {
        const Vec2 p = points[i] - points[0], q = points[i + 1] - points[0];
        sum += p.x * q.y - q.x * p.y;
    }
    return sum;
}

double cross(const Vec2& a, const Vec2& b) {
    return a.x * b.y - a.y * b.x;
}

// The point where segments p0p1 and q0q1 cross, when they cross properly (each one's ends
// strictly on either side of the other).
std::optional<Vec2> properCrossing(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
    const Vec2 r = p1 - p0, s = q1 - q0;
    const double q0Side = cross(r, q0 - p0), q1Side = cross(r, q1 - p0);
    const double p0Side = cross(s, p0 - q0), p1Side = cross(s, p1 - q0);
    if (!((q0Side > 0.0 && q1Side < 0.0) || (q0Side < 0.0 && q1Side > 0.0))) return std::nullopt;
    if (!((p0Side > 0.0 && p1Side < 0.0) || (p0Side < 0.0 && p1Side > 0.0))) return std::nullopt;
    const double t = p0Side / (p0Side - p1Side);
    return p0 + t * r;
}

}  // namespace

AreaTables::AreaTables(const TexelImage& image)
    : rows_(buildStrips(image, false)), columns_(buildStrips(image, true)) {}

std::size_t AreaTables::bytes() const {
    return (rows_.g.size() + rows_.h.size() + columns_.g.size() + columns_.h.size()) * sizeof(Vec4);
}

std::optional<Vec4> AreaTables::average(const TexelImage& image, const TextureWrapUv& wrap,
                                        const std::array<Vec2, 4>& corners) const {
    Vec2 low = corners[0], high = corners[0];
    for (const Vec2& c : corners) {
        if (!std::isfinite(c.x) || !std::isfinite(c.y)) return std::nullopt;
        low = glm::min(low, c);
        high = glm::max(high, c);
    }
    const Vec2 extent = high - low;
    if (!(extent.x > 0.0 && extent.y > 0.0)) return std::nullopt;
    // Walk the direction the quad spans fewer strips of, rows (strips across y) or columns;
    // rows unless the quad is four times taller than wide, because the texels of a row are
    // adjacent in memory and those of a column are a row apart (a cache line each).
    // Coordinates become (along, across).
    const bool byRows = extent.y <= 4.0 * extent.x;
    const Strips& strips = byRows ? rows_ : columns_;
    if ((byRows ? extent.y : extent.x) > kMaxStrips) return std::nullopt;
    // Rows run along u (x), columns along v (y).
    const TextureWrap alongWrap = byRows ? wrap.u : wrap.v;
    const TextureWrap acrossWrap = byRows ? wrap.v : wrap.u;

    // Move the quad by whole periods of the wrap so that it starts in the first period: the
    // texture there is the same, and G and H stay small.
    const double alongPeriod = periodOf(strips.length, alongWrap);
    const double acrossPeriod = periodOf(strips.count, acrossWrap);
    const double alongLow = byRows ? low.x : low.y, acrossLow = byRows ? low.y : low.x;
    const double alongShift =
        alongPeriod > 0.0 ? std::floor(alongLow / alongPeriod) * alongPeriod : 0.0;
    const double acrossShift =
        acrossPeriod > 0.0 ? std::floor(acrossLow / acrossPeriod) * acrossPeriod : 0.0;
    std::array<Vec2, 4> q;
    for (int i = 0; i < 4; ++i) {
        const Vec2& c = corners[i];
        q[i] = byRows ? Vec2(c.x - alongShift, c.y - acrossShift)
                      : Vec2(c.y - alongShift, c.x - acrossShift);
    }
    const auto aRef = static_cast<std::int64_t>(std::floor(alongLow - alongShift));
    const double alongExtent = byRows ? extent.x : extent.y;
    const LineIntegral integral(strips, image, alongWrap, acrossWrap, aRef,
                                alongExtent <= LineIntegral::kRelativeCells - 1);

    // A bow tie (opposite edges crossing, as when the pixel straddles a horizon or a fold):
    // its outline winds +1 around one lobe and -1 around the other, so the plain line
    // integral would subtract them. Integrate each lobe as a triangle and count it with its
    // own orientation, i.e. the area filter over the union of the two lobes.
    std::array<Vec2, 3> lobeA, lobeB;
    bool bowTie = false;
    if (const auto x = properCrossing(q[0], q[1], q[2], q[3])) {
        lobeA = {*x, q[1], q[2]};
        lobeB = {*x, q[3], q[0]};
        bowTie = true;
    } else if (const auto y = properCrossing(q[1], q[2], q[3], q[0])) {
        lobeA = {q[0], q[1], *y};
        lobeB = {*y, q[2], q[3]};
        bowTie = true;
    }
    Vec4 sum;
    double area;
    if (bowTie) {
        const double areaA = 0.5 * twiceSignedArea(lobeA.data(), 3);
        const double areaB = 0.5 * twiceSignedArea(lobeB.data(), 3);
        sum = std::copysign(1.0, areaA) * integral.polygon(lobeA.data(), 3) +
              std::copysign(1.0, areaB) * integral.polygon(lobeB.data(), 3);
        area = std::abs(areaA) + std::abs(areaB);
    } else {
        // A simple quad, convex or not: the winding number is the same sign everywhere
        // inside, and the signs of sum and area cancel.
        sum = integral.polygon(q.data(), 4);
        area = 0.5 * twiceSignedArea(q.data(), 4);
    }
    // Zero area (a line or a point), or so little against the bounding box that the
    // quotient would be rounding noise.
    if (!(std::abs(area) > 1e-10 * extent.x * extent.y)) return std::nullopt;
    return sum / area;
}

}  // namespace snell::texture_detail
