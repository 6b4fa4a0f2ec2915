#pragma once
// The one tile loop of the ray-traced renderers (Whitted and progressive Monte Carlo):
// the image in 16x16-pixel tiles, numbered row by row, rendered in parallel by TBB. A
// pixel's value depends only on the scene, its coordinates and the seed, and per-tile
// results are combined in tile order afterwards, so nothing depends on the thread count
// or on which tile finishes first.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace snell {

struct Tile {
    int index = 0;
    int x0 = 0, y0 = 0;  // first pixel
    int x1 = 0, y1 = 0;  // one past the last pixel
};

class TileGrid {
  public:
    static constexpr int kSize = 16;

    TileGrid(int width, int height)
        : width_(width),
          height_(height),
          tilesX_((width + kSize - 1) / kSize),
          tilesY_((height + kSize - 1) / kSize) {}

    int count() const { return tilesX_ * tilesY_; }
    Tile tile(int index) const {
        Tile t;
        t.index = index;
        t.x0 = (index % tilesX_) * kSize;
        t.y0 = (index / tilesX_) * kSize;
        t.x1 = std::min(t.x0 + kSize, width_);
        t.y1 = std::min(t.y0 + kSize, height_);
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
    int width_, height_, tilesX_, tilesY_;
};

}  // namespace snell
