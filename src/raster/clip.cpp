#include "snell/raster/clip.h"

namespace snell {

namespace {

// Signed distance-like value of plane `plane`, >= 0 inside.
double planeValue(const Vec4& p, int plane) {
    switch (plane) {
        case 0:
            return p.w + p.x;
        case 1:
            return p.w - p.x;
        case 2:
            return p.w + p.y;
        case 3:
            return p.w - p.y;
        case 4:
            return p.w + p.z;  // near
        default:
            return p.w - p.z;  // far
    }
}

bool lexicographicallyLess(const Vec4& a, const Vec4& b) {
    for (int i = 0; i < 4; ++i) {
        if (a[i] != b[i]) return a[i] < b[i];
    }
    return false;
}

}  // namespace

ClipPolygon::ClipPolygon(int attributeCount) : k_(static_cast<std::size_t>(attributeCount)) {}

void ClipPolygon::reset() {
    positions_.clear();
    attributes_.clear();
    polygon_.clear();
}

void ClipPolygon::add(const Vec4& clip, const double* attributes) {
    polygon_.push_back(static_cast<int>(positions_.size()));
    positions_.push_back(clip);
    attributes_.insert(attributes_.end(), attributes, attributes + k_);
}

int ClipPolygon::intersect(int a, int b, int plane) {
    // Split from the lexicographically smaller endpoint so the result does not depend
    // on which triangle (and so which direction) the edge is walked in.
    if (lexicographicallyLess(positions_[static_cast<std::size_t>(b)],
                              positions_[static_cast<std::size_t>(a)]))
        std::swap(a, b);
    const Vec4 pa = positions_[static_cast<std::size_t>(a)];
    const Vec4 pb = positions_[static_cast<std::size_t>(b)];
    const double da = planeValue(pa, plane), db = planeValue(pb, plane);
    const double t = da / (da - db);
    const int index = static_cast<int>(positions_.size());
    positions_.push_back(pa + (pb - pa) * t);
    const std::size_t base = attributes_.size();
    attributes_.resize(base + k_);
    for (std::size_t i = 0; i < k_; ++i) {
        const double va = attributes_[static_cast<std::size_t>(a) * k_ + i];
        const double vb = attributes_[static_cast<std::size_t>(b) * k_ + i];
        attributes_[base + i] = va + (vb - va) * t;
    }
    return index;
}

void ClipPolygon::clip(std::uint32_t planes) {
    for (int plane = 0; plane < 6 && !polygon_.empty(); ++plane) {
        if (!(planes & (1u << plane))) continue;
        next_.clear();
        const std::size_t n = polygon_.size();
        for (std::size_t i = 0; i < n; ++i) {
            const int current = polygon_[i];
            const int following = polygon_[(i + 1) % n];
            const bool currentIn =
                planeValue(positions_[static_cast<std::size_t>(current)], plane) >= 0.0;
            const bool followingIn =
                planeValue(positions_[static_cast<std::size_t>(following)], plane) >= 0.0;
            if (currentIn) next_.push_back(current);
            if (currentIn != followingIn) next_.push_back(intersect(current, following, plane));
        }
        polygon_.swap(next_);
    }
}

}  // namespace snell
