#pragma once
// Piecewise-constant 2D distributions over an image, and the latitude-longitude
// (equirectangular) environment map's distribution of directions built on one: importance
// sampling of an environment light (pbrt-v4's PiecewiseConstant2D and ImageInfiniteLight do
// the same; Pharr, Jakob & Humphreys, PBR 4th ed., sections A.5.5 and 12.5.2).
//
// Conventions are those of textures/texture.h: uv with v pointing up, cell (column i,
// row r) of a W x H grid, row 0 at the top, covers u in [i/W, (i+1)/W) and v in
// (1 - (r+1)/H, 1 - r/H]. So a sampled uv has u in [0, 1) and v in (0, 1], and the cell it
// falls in is the texel of the same (column, row) under point filtering.
//
// Lat-long mapping (docs/scene-format.md, "environment"), for a unit direction d:
//   u = 0.5 + atan2(d.x, -d.z) / (2 pi)       (the image centre, u = 0.5, looks along -z)
//   theta = acos(d.y), row fraction from the top = theta / pi, so v = 1 - theta / pi
// (the top row is +y). dOmega = sin(theta) dtheta dphi = 2 pi^2 sin(theta) du dv, hence
//   pdf_omega = pdf_uv / (2 pi^2 sin(theta)).
#include <string>
#include <vector>

#include "snell/core/math.h"

namespace snell {

struct TexelImage;  // textures/texture.h

struct Distribution2DSample {
    Vec2 uv{0.0};      // u in [0, 1), v in (0, 1]
    double pdf = 0.0;  // per unit uv area
    int column = 0;    // the cell it fell in
    int row = 0;
};

class Distribution2D {
  public:
    // `weights`: width x height values, row-major from the top row, the density up to a
    // constant factor. Negative and NaN weights count as 0; if every weight is 0 the
    // distribution is uniform (so sampling never fails).
    Distribution2D(std::vector<double> weights, int width, int height);

    // Row by the marginal distribution of the rows (from u.y), then column by that row's
    // conditional distribution (from u.x); each continuous within its cell.
    Distribution2DSample sample(const Vec2& u) const;
    // Per unit uv area: W H weight / (sum of weights) in the cell of uv; 0 outside [0, 1]^2.
    double pdf(const Vec2& uv) const;
    double cellProbability(int column, int row) const;

    int width() const { return width_; }
    int height() const { return height_; }

  private:
    int width_, height_;
    std::vector<double> weights_;         // clamped to >= 0
    std::vector<double> conditionalCdf_;  // per row: width + 1 values from 0 to 1
    std::vector<double> rowWeights_;      // sum of each row
    std::vector<double> marginalCdf_;     // height + 1 values from 0 to 1
    std::vector<int> conditionalGuide_;   // per row: width search starts (sampleCdf)
    std::vector<int> marginalGuide_;      // height search starts
    double total_ = 0.0;
};

Vec2 latLongUvFromDirection(const Vec3& direction);  // direction need not be unit
Vec3 directionFromLatLongUv(const Vec2& uv);         // unit

struct LatLongSample {
    Vec3 direction{0.0};  // unit, world space of the map
    Vec2 uv{0.0};
    double pdf = 0.0;  // per unit solid angle; 0 at the poles, where sin(theta) = 0
};

// Directions distributed like a lat-long map's luminance: each texel weighted by its
// luminance times sin(theta) of its row centre, the solid angle its row covers per unit of
// uv area, so bright texels near the poles are not oversampled.
class LatLongDistribution {
  public:
    // `luminance`: width x height values, row 0 at the top (+y).
    LatLongDistribution(const std::vector<double>& luminance, int width, int height);
    // The luminance (Rec. 709) of the map's texels.
    explicit LatLongDistribution(const TexelImage& image);

    LatLongSample sample(const Vec2& u) const;
    double pdf(const Vec3& direction) const;  // per unit solid angle
    const Distribution2D& uvDistribution() const { return uv_; }

  private:
    Distribution2D uv_;
};

std::string toString(const Distribution2D& distribution);

}  // namespace snell
