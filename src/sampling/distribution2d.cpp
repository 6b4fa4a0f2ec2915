#include "snell/sampling/distribution2d.h"

#include <algorithm>
#include <cmath>

#include "snell/core/error.h"
#include "snell/textures/texture.h"

namespace snell {

namespace {

// The index i with cdf[i] <= u < cdf[i + 1] among the intervals of positive length, and the
// position of u within it in [0, 1). cdf runs from 0 to 1 (cdf.back() == 1).
int sampleCdf(const double* cdf, const int* guide, int count, double u, double& offset) {
    // The first cdf value > u (intervals of zero length are skipped), found from the guide
    // table's start for u's bucket (Chen and Asau 1974): the same index a binary search
    // gives, in O(1) expected steps. The backward step covers u * count rounding up.
    const double bucket = u * count;
    int index = guide[bucket >= 0.0 && bucket < count ? static_cast<int>(bucket) : 0];
    while (index > 0 && cdf[index] > u) --index;
    while (index < count - 1 && !(cdf[index + 1] > u)) ++index;
    const double width = cdf[index + 1] - cdf[index];
    offset = width > 0.0 ? (u - cdf[index]) / width : 0.0;
    offset = std::clamp(offset, 0.0, std::nextafter(1.0, 0.0));
    return index;
}

// guide[k]: the interval in which u = k / count falls, the search's start for u in
// [k / count, (k + 1) / count).
void buildGuide(const double* cdf, int count, int* guide) {
    for (int k = 0; k < count; ++k) {
        const double u = static_cast<double>(k) / count;
        const double* above = std::upper_bound(cdf + 1, cdf + count + 1, u);
        guide[k] = std::clamp(static_cast<int>(above - cdf) - 1, 0, count - 1);
    }
}

// cdf[0] = 0, cdf[i] = (w_0 + ... + w_{i-1}) / sum; all equal steps when the sum is 0.
void buildCdf(const double* weights, int count, double* cdf) {
    cdf[0] = 0.0;
    for (int i = 0; i < count; ++i) cdf[i + 1] = cdf[i] + weights[i];
    const double sum = cdf[count];
    for (int i = 1; i <= count; ++i)
        cdf[i] = sum > 0.0 ? cdf[i] / sum : static_cast<double>(i) / count;
    cdf[count] = 1.0;
}

}  // namespace

Distribution2D::Distribution2D(std::vector<double> weights, int width, int height)
    : width_(width), height_(height), weights_(std::move(weights)) {
    SNELL_CHECK(width > 0 && height > 0);
    SNELL_CHECK(weights_.size() == static_cast<std::size_t>(width) * height);
    for (double& w : weights_) w = w > 0.0 ? w : 0.0;  // NaN too
    total_ = 0.0;
    for (double w : weights_) total_ += w;
    if (!(total_ > 0.0) || !std::isfinite(total_)) {
        std::fill(weights_.begin(), weights_.end(), 1.0);
        total_ = static_cast<double>(weights_.size());
    }
    conditionalCdf_.resize(static_cast<std::size_t>(width + 1) * height);
    rowWeights_.resize(height);
    marginalCdf_.resize(height + 1);
    for (int r = 0; r < height; ++r) {
        const double* row = &weights_[static_cast<std::size_t>(r) * width];
        buildCdf(row, width, &conditionalCdf_[static_cast<std::size_t>(r) * (width + 1)]);
        double sum = 0.0;
        for (int i = 0; i < width; ++i) sum += row[i];
        rowWeights_[r] = sum;
    }
    buildCdf(rowWeights_.data(), height, marginalCdf_.data());
    conditionalGuide_.resize(static_cast<std::size_t>(width) * height);
    for (int r = 0; r < height; ++r)
        buildGuide(&conditionalCdf_[static_cast<std::size_t>(r) * (width + 1)], width,
                   &conditionalGuide_[static_cast<std::size_t>(r) * width]);
    marginalGuide_.resize(height);
    buildGuide(marginalCdf_.data(), height, marginalGuide_.data());
}

Distribution2DSample Distribution2D::sample(const Vec2& u) const {
    Distribution2DSample s;
    double rowOffset, columnOffset;
    s.row = sampleCdf(marginalCdf_.data(), marginalGuide_.data(), height_, u.y, rowOffset);
    s.column = sampleCdf(&conditionalCdf_[static_cast<std::size_t>(s.row) * (width_ + 1)],
                         &conditionalGuide_[static_cast<std::size_t>(s.row) * width_], width_, u.x,
                         columnOffset);
    const double rowFraction = (s.row + rowOffset) / height_;  // from the top
    s.uv = Vec2((s.column + columnOffset) / width_, 1.0 - rowFraction);
    s.pdf = cellProbability(s.column, s.row) * width_ * height_;
    return s;
}

double Distribution2D::cellProbability(int column, int row) const {
    return weights_[static_cast<std::size_t>(row) * width_ + column] / total_;
}

double Distribution2D::pdf(const Vec2& uv) const {
    if (!(uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0)) return 0.0;
    const int column = std::clamp(static_cast<int>(std::floor(uv.x * width_)), 0, width_ - 1);
    const int row =
        std::clamp(static_cast<int>(std::floor((1.0 - uv.y) * height_)), 0, height_ - 1);
    return cellProbability(column, row) * width_ * height_;
}

Vec2 latLongUvFromDirection(const Vec3& direction) {
    const Vec3 d = glm::normalize(direction);
    double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi);
    if (u >= 1.0) u -= 1.0;  // atan2 = pi exactly: the seam, where u = 0 and u = 1 meet
    const double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    return {u, 1.0 - theta / kPi};
}

Vec3 directionFromLatLongUv(const Vec2& uv) {
    const double theta = kPi * (1.0 - uv.y);
    const double phi = 2.0 * kPi * (uv.x - 0.5);
    const double sinTheta = std::sin(theta);
    return {sinTheta * std::sin(phi), std::cos(theta), -sinTheta * std::cos(phi)};
}

namespace {

std::vector<double> latLongWeights(const std::vector<double>& luminance, int width, int height) {
    SNELL_CHECK(luminance.size() == static_cast<std::size_t>(width) * height);
    std::vector<double> weights(luminance.size());
    for (int r = 0; r < height; ++r) {
        const double sinTheta = std::sin(kPi * (r + 0.5) / height);
        for (int i = 0; i < width; ++i) {
            const std::size_t k = static_cast<std::size_t>(r) * width + i;
            weights[k] = luminance[k] * sinTheta;
        }
    }
    return weights;
}

std::vector<double> imageLuminance(const TexelImage& image) {
    std::vector<double> result(static_cast<std::size_t>(image.width) * image.height);
    for (int r = 0; r < image.height; ++r)
        for (int i = 0; i < image.width; ++i)
            result[static_cast<std::size_t>(r) * image.width + i] = luminance(image.color(i, r));
    return result;
}

}  // namespace

LatLongDistribution::LatLongDistribution(const std::vector<double>& luminance, int width,
                                         int height)
    : uv_(latLongWeights(luminance, width, height), width, height) {}

LatLongDistribution::LatLongDistribution(const TexelImage& image)
    : LatLongDistribution(imageLuminance(image), image.width, image.height) {}

LatLongSample LatLongDistribution::sample(const Vec2& u) const {
    const Distribution2DSample s = uv_.sample(u);
    LatLongSample result;
    result.uv = s.uv;
    result.direction = directionFromLatLongUv(s.uv);
    const double sinTheta = std::sin(kPi * (1.0 - s.uv.y));
    result.pdf = sinTheta > 0.0 ? s.pdf / (2.0 * kPi * kPi * sinTheta) : 0.0;
    return result;
}

double LatLongDistribution::pdf(const Vec3& direction) const {
    const Vec2 uv = latLongUvFromDirection(direction);
    const double sinTheta = std::sin(kPi * (1.0 - uv.y));
    return sinTheta > 0.0 ? uv_.pdf(uv) / (2.0 * kPi * kPi * sinTheta) : 0.0;
}

std::string toString(const Distribution2D& distribution) {
    return "Distribution2D " + std::to_string(distribution.width()) + "x" +
           std::to_string(distribution.height());
}

}  // namespace snell
