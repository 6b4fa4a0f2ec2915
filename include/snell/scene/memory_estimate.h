#pragma once
// An up-front estimate of the memory a render needs (docs/reliability.md, "Memory
// estimate"), compared with what the machine has before the big allocations, so that a
// render it cannot hold (16384^2 with statistics channels on a small machine) is refused
// with both numbers instead of being killed by the kernel's OOM killer hours later.
//
// The figures are snell's own buffers, per pixel, texel, vertex and triangle, from the
// types that hold them (image/image.h, image/film.h, integrators/progressive.cpp,
// raster/rasterizer.cpp, textures/texture.h); Embree's BVH is an estimate (about 128 bytes a
// triangle at RTC_BUILD_QUALITY_HIGH, build scratch included). Library overheads
// (OpenImageIO's encoder buffers, TBB stacks) are not counted: the estimate is a lower bound
// within ~10%.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "snell/raster/raster_mesh.h"
#include "snell/scene/plan.h"

namespace snell {

struct MemoryItem {
    std::string what;  // "film: 268435456 pixels x 120 B (Welford statistics, .exr channels)"
    std::uint64_t bytes = 0;
    bool held = false;  // already allocated when the estimate is made (loaded textures, meshes)
};

struct MemoryEstimate {
    std::vector<MemoryItem> items;
    std::uint64_t total() const;       // everything the render holds at its peak
    std::uint64_t toAllocate() const;  // what is not allocated yet (total minus held items)
};

// What a render writes and keeps, beyond the scene (the CLI's choices).
struct RenderShape {
    Renderer renderer = Renderer::Whitted;
    std::uint64_t pixels = 0;  // pixels rendered and written: a --crop's; 0: the whole image
    bool exrOutput = false;    // Monte Carlo: an .exr holds the statistics channels (writeFilm)
    bool reference = false;    // Monte Carlo: --reference image in memory
    TessellationOptions tessellation;  // raster: spheres' tessellation
    int shadowMapSize = 2048;          // raster: texels a side of a spot/distant map
    bool shadows = true;               // raster
};

MemoryEstimate estimateMemory(const Scene& scene, const RenderShape& shape);

// Memory this process may still allocate, in bytes: MemAvailable of /proc/meminfo, lowered
// to the cgroup's (v2) memory.max minus memory.current when a container sets one; sysconf's
// available pages where /proc is missing. Empty when nothing says.
std::optional<std::uint64_t> availableMemory();

// A UserError stating the estimate (with its largest items) and the budget when
// `estimate.toAllocate()` exceeds `budget`. For the message: `budgetName` says what the
// budget is ("available", "the --memory-limit") and `overrideOption` how to skip the check.
void checkMemory(const MemoryEstimate& estimate, std::uint64_t budget,
                 const std::string& budgetName, const std::string& overrideOption);

// "1.23 GB" (decimal units, as free(1) -H and the kernel's meminfo in kB are read).
std::string formatBytes(std::uint64_t bytes);

// The estimate as `snell info` prints it: one line per item and the total.
void printMemoryEstimate(std::ostream& os, const MemoryEstimate& estimate);

}  // namespace snell
