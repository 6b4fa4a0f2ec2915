#pragma once
// The parts of a render split across processes or machines, and the rule `snell merge`
// holds them to (docs/progressive.md, "Crops and sample ranges"). A part is a crop of the image
// (`snell render --crop X0:X1,Y0:Y1`, image/crop.h), of a Monte Carlo sample range
// (`--sample-range A:B`), or both. The parts must give every pixel of the image the same
// samples, each exactly once: for each pixel, the ranges of the parts that hold it, sorted,
// must join end to end into one range, the same for all pixels. A Whitted or raster part has
// no samples to split: it stands for one range, so its crops must tile the image exactly.
//
// Any such set merges into the single render: the pixels of crops are the full render's
// (bitwise), and each pixel's sample ranges merge as films of disjoint ranges do (image/film.h).
#include <string>
#include <vector>

#include "snell/image/crop.h"
#include "snell/integrators/progressive.h"

namespace snell {

// EXR metadata of a render that stopped before its last pixel (an interrupted Whitted
// render: "37 of 64 tiles"); such a part is refused by snell merge.
inline constexpr const char* kMetaIncomplete = "snell:incomplete";

struct RenderPart {
    std::string name;     // its file, for messages
    PixelRect rect;       // its pixels in the full image
    SampleRange samples;  // Monte Carlo: its range; Whitted and raster: any one range, the same
};

// Checks that `parts` cover a width x height image as described above and returns the samples
// every pixel holds. A UserError otherwise names the parts at fault and the pixels (X0:X1,Y0:Y1)
// and, when `sampled` (Monte Carlo), the samples missing or held twice: the first problem found
// in row-major order of the pixels, its rectangle grown to the largest one with the same
// problem.
SampleRange checkPartCoverage(const std::vector<RenderPart>& parts, int width, int height,
                              bool sampled);

}  // namespace snell
