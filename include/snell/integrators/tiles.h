#pragma once
// The one tile loop of the ray-traced renderers (Whitted and progressive Monte Carlo):
// the image in 16x16-pixel tiles, numbered row by row, rendered in parallel by TBB. A
// pixel's value depends only on the scene, its coordinates and the seed, and per-tile
// results are combined in tile order afterwards, so nothing depends on the thread count
// or on which tile finishes first.
//
// A crop (image/crop.h) is drawn with the full image's tiles, each cut to the crop, so that its
// pixels are computed as in the full render.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "snell/image/crop.h"

namespace snell {

struct Tile {
    int index = 0;
    int x0 = 0, y0 = 0;  // first pixel
    int x1 = 0, y1 = 0;  // one past the last pixel
};

class TileGrid {
  public:
    static constexpr int kSize = 16;

    TileGrid(int width, int height) : TileGrid(PixelRect::whole(width, height)) {}
    // The tiles of the full image that meet `window` (a crop of it), cut to the window and
    // numbered row by row from 0. Pixel coordinates stay those of the full image.
    explicit TileGrid(const PixelRect& window)
        : window_(window),
          firstX_(window.x0 / kSize),
          firstY_(window.y0 / kSize),
          tilesX_(window.empty() ? 0 : (window.x1 + kSize - 1) / kSize - firstX_),
          tilesY_(window.empty() ? 0 : (window.y1 + kSize - 1) / kSize - firstY_) {}

    int count() const { return tilesX_ * tilesY_; }
    Tile tile(int index) const {
        Tile t;
        t.index = index;
        t.x0 = (firstX_ + index % tilesX_) * kSize;
        t.y0 = (firstY_ + index / tilesX_) * kSize;
        t.x1 = std::min(t.x0 + kSize, window_.x1);
        t.y1 = std::min(t.y0 + kSize, window_.y1);
        t.x0 = std::max(t.x0, window_.x0);
        t.y0 = std::max(t.y0, window_.y0);
        return t;
    }

    // Calls render(tile) for every tile, in parallel inside `arena`.
    template <typename Render>
    void forEach(tbb::task_arena& arena, Render&& render) const {
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, count(), 1),
                              [&](const tbb::blocked_range<int>& range) {
                                  for (int i = range.begin(); i != range.end(); ++i)
                                      render(tile(i));
                              });
        });
    }

  private:
    PixelRect window_;
    int firstX_, firstY_;  // the full grid's tile column and row of tile 0
    int tilesX_, tilesY_;
};

}  // namespace snell
