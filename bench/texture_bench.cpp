// Texture lookups per second for each filter (textures/texture.h) on a 1024 x 1024 texture,
// at three scales of the pixel footprint: magnification (an eighth of a texel across), 1:1
// (one texel) and strong minification (64 texels). Footprints are squares rotated by 30
// degrees and stretched 2:1, at 4096 pseudo-random places, so lookups do not hit one cache
// line; the texture repeats.
//
//   build/release/snell_bench --benchmark_filter=Texture
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "snell/sampling/rng.h"
#include "snell/textures/texture.h"

namespace snell {
namespace {

constexpr int kSize = 1024;

const ImageTexture& benchTexture() {
    static const ImageTexture texture = [] {
        TexelImage image;
        image.width = image.height = kSize;
        image.rgba.resize(4 * static_cast<std::size_t>(kSize) * kSize);
        for (std::size_t k = 0; k < image.rgba.size(); ++k) {
            const std::uint64_t bits = mix64(k);
            image.rgba[k] = static_cast<float>(bits >> 40) * 0x1.0p-24f;
        }
        return ImageTexture(std::move(image), TextureWrap::Repeat, true);
    }();
    return texture;
}

struct Lookup {
    Vec2 uv;
    UvFootprint footprint;
};

// `texels`: the footprint's longer side, in texels. `coherent`: the footprints of 4096
// neighbouring pixels of a scanline (each centre one footprint further along u), as a
// renderer asks for them; otherwise at random places, the worst case for the caches.
std::vector<Lookup> lookups(double texels, bool coherent) {
    std::vector<Lookup> result;
    const double angle = radians(30.0);
    const Vec2 a = 0.5 * texels / kSize * Vec2(std::cos(angle), std::sin(angle));
    const Vec2 b = 0.25 * texels / kSize * Vec2(-std::sin(angle), std::cos(angle));
    SampleStream stream(1, 0, 0);
    for (int k = 0; k < 4096; ++k) {
        Lookup l;
        l.uv =
            coherent ? Vec2(0.123 + k * texels / kSize, 0.456) : Vec2(stream.next(), stream.next());
        l.footprint.corners = {l.uv - a - b, l.uv + a - b, l.uv + a + b, l.uv - a + b};
        l.footprint.valid = true;
        result.push_back(l);
    }
    return result;
}

void BM_TextureLookup(benchmark::State& state) {
    const auto filter = static_cast<TextureFilter>(state.range(0));
    const double texels = static_cast<double>(state.range(1)) / 8.0;
    const bool coherent = state.range(2) != 0;
    const ImageTexture& texture = benchTexture();
    const std::vector<Lookup> points = lookups(texels, coherent);
    std::size_t k = 0;
    for (auto _ : state) {
        const Lookup& l = points[k++ & 4095];
        benchmark::DoNotOptimize(texture.lookup(l.uv, l.footprint, filter));
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    char label[96];
    std::snprintf(label, sizeof label, "%s, footprint %g texels, %s", toString(filter), texels,
                  coherent ? "scanline" : "random");
    state.SetLabel(label);
}

// Arguments: filter, footprint size in eighths of a texel (1: magnification, 8: 1:1,
// 512: 64 texels), scanline order (1) or random places (0).
BENCHMARK(BM_TextureLookup)
    ->ArgsProduct(
        {{static_cast<int>(TextureFilter::Point), static_cast<int>(TextureFilter::Bilinear),
          static_cast<int>(TextureFilter::Footprint), static_cast<int>(TextureFilter::Trilinear),
          static_cast<int>(TextureFilter::Ewa)},
         {1, 8, 512},
         {0, 1}});

}  // namespace
}  // namespace snell
