#pragma once
// How one render is cut into parts that `snell merge` puts back together exactly:
// disjoint sample ranges of every pixel (Monte Carlo: `--sample-range A:B`; the merge is the
// pairwise Welford update, within one float32 ulp of the single run) or disjoint pixel
// windows of the image (any renderer: `--crop X0:X1,Y0:Y1`; a window holds the same pixels
// as the full render). Each split covers the image and the sample range exactly once
// (docs/scale-out.md).
#include <cstdint>
#include <string>
#include <vector>

#include "snell/integrators/progressive.h"

namespace snell {

enum class SplitKind {
    Samples,  // every part renders the whole image, a range of the samples (Monte Carlo only)
    Tiles,    // every part renders a window of the image, all of the samples
};
const char* toString(SplitKind kind);  // "samples", "tiles"
// UserError unless `text` is "samples" or "tiles".
SplitKind parseSplitKind(const std::string& text);

// The half-open pixel window [x0, x1) x [y0, y1) of the full image (pixel (0, 0) is the
// top-left), written "X0:X1,Y0:Y1" as `snell render --crop` reads it.
struct PixelWindow {
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    std::int64_t pixelCount() const {
        return static_cast<std::int64_t>(x1 - x0) * static_cast<std::int64_t>(y1 - y0);
    }
};
std::string toCropArgument(const PixelWindow& window);

// The columns and rows of a tile split of `parts` tiles: the factor pair of `parts` whose
// tiles are closest to square on a `width` x `height` image (a prime count gives strips).
struct TileGrid {
    int columns = 1, rows = 1;
};
TileGrid tileGridFor(int parts, int width, int height);

// One part of a split render: what it renders and the arguments that say so to
// `snell render` (the ones every part shares are not among them).
struct FarmPart {
    int index = 0;  // 0-based, the Slurm array task id
    SampleRange samples;
    PixelWindow window;
};

struct FarmSplit {
    SplitKind kind = SplitKind::Samples;
    int width = 0, height = 0;  // the full image, pixels
    std::uint64_t spp = 0;      // samples per pixel of the full render
    std::vector<FarmPart> parts;
};

// Cuts samples [0, spp) into `parts` ranges or the `width` x `height` image into `parts`
// windows, boundaries at floor(i * total / parts) so sizes differ by at most one. UserError
// when a part would be empty (more parts than samples, columns or rows).
FarmSplit splitRender(SplitKind kind, int parts, int width, int height, std::uint64_t spp);

// `--sample-range A:B` for a sample split, `--crop X0:X1,Y0:Y1` for a tile split.
std::vector<std::string> partRenderArguments(const FarmSplit& split, const FarmPart& part);

// "samples 0:16" or "pixels 0:320,0:240", for status lines and logs.
std::string describePart(const FarmSplit& split, const FarmPart& part);

}  // namespace snell
