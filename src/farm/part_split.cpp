#include "snell/farm/part_split.h"

#include <cmath>
#include <limits>

#include "snell/core/error.h"

namespace snell {

const char* toString(SplitKind kind) {
    return kind == SplitKind::Samples ? "samples" : "tiles";
}

SplitKind parseSplitKind(const std::string& text) {
    if (text == "samples") return SplitKind::Samples;
    if (text == "tiles") return SplitKind::Tiles;
    throw UserError("unknown split \"" + text + "\" (known: samples, tiles)");
}

std::string toCropArgument(const PixelWindow& window) {
    return std::to_string(window.x0) + ":" + std::to_string(window.x1) + "," +
           std::to_string(window.y0) + ":" + std::to_string(window.y1);
}

TileGrid tileGridFor(int parts, int width, int height) {
    TileGrid best{parts, 1};
    double bestSkew = std::numeric_limits<double>::infinity();
    for (int columns = 1; columns <= parts; ++columns) {
        if (parts % columns != 0) continue;
        const int rows = parts / columns;
        // |log(tile aspect)|: 0 for square tiles, the same for 2:1 and 1:2.
        const double skew = std::abs(std::log((static_cast<double>(width) / columns) /
                                              (static_cast<double>(height) / rows)));
        if (skew < bestSkew) {
            bestSkew = skew;
            best = {columns, rows};
        }
    }
    return best;
}

namespace {

// Boundary i of `count` near-equal pieces of [0, total): floor(i * total / count), so the
// pieces tile [0, total) exactly and their sizes differ by at most one.
// i * total stays below 2^63: total is at most limits::kMaxSpp or an image side, count at
// most the --parts limit.
std::uint64_t boundary(std::uint64_t i, std::uint64_t total, std::uint64_t count) {
    SNELL_CHECK(total == 0 || i <= (std::uint64_t{1} << 63) / total);
    return i * total / count;
}

int pixelBoundary(int i, int total, int count) {
    return static_cast<int>(boundary(static_cast<std::uint64_t>(i),
                                     static_cast<std::uint64_t>(total),
                                     static_cast<std::uint64_t>(count)));
}

}  // namespace

FarmSplit splitRender(SplitKind kind, int parts, int width, int height, std::uint64_t spp) {
    if (parts < 1) throw UserError("--parts must be at least 1");
    SNELL_CHECK(width > 0 && height > 0 && spp > 0);
    FarmSplit split;
    split.kind = kind;
    split.width = width;
    split.height = height;
    split.spp = spp;
    const PixelWindow whole{0, width, 0, height};
    if (kind == SplitKind::Samples) {
        if (static_cast<std::uint64_t>(parts) > spp)
            throw UserError(std::to_string(parts) + " parts of " + std::to_string(spp) +
                            " samples per pixel: each part needs at least one sample (fewer "
                            "--parts, more --spp, or --split tiles)");
        for (int i = 0; i < parts; ++i) {
            const auto u = static_cast<std::uint64_t>(i);
            const auto n = static_cast<std::uint64_t>(parts);
            split.parts.push_back({i, {boundary(u, spp, n), boundary(u + 1, spp, n)}, whole});
        }
        return split;
    }
    const TileGrid grid = tileGridFor(parts, width, height);
    if (grid.columns > width || grid.rows > height)
        throw UserError(std::to_string(parts) + " tiles of a " + std::to_string(width) + "x" +
                        std::to_string(height) + " image: the best grid, " +
                        std::to_string(grid.columns) + "x" + std::to_string(grid.rows) +
                        ", has tiles without pixels (choose a part count with factors near the "
                        "image's aspect ratio)");
    // Row-major from the top-left, the order of the image's rows.
    for (int row = 0; row < grid.rows; ++row)
        for (int column = 0; column < grid.columns; ++column) {
            const PixelWindow window{pixelBoundary(column, width, grid.columns),
                                     pixelBoundary(column + 1, width, grid.columns),
                                     pixelBoundary(row, height, grid.rows),
                                     pixelBoundary(row + 1, height, grid.rows)};
            split.parts.push_back({row * grid.columns + column, SampleRange{0, spp}, window});
        }
    return split;
}

std::vector<std::string> partRenderArguments(const FarmSplit& split, const FarmPart& part) {
    if (split.kind == SplitKind::Samples) return {"--sample-range", toString(part.samples)};
    return {"--crop", toCropArgument(part.window)};
}

std::string describePart(const FarmSplit& split, const FarmPart& part) {
    if (split.kind == SplitKind::Samples) return "samples " + toString(part.samples);
    return "pixels " + toCropArgument(part.window);
}

}  // namespace snell
