// The cost of the samplers (sampling/rng.h): one sample's stream built and 24 values drawn
// from it (the pixel, the reserved lens pair and two bounces of integrators/
// sample_dimensions.h), as renderPixelSample and the path tracer do, per pixel and index.
//
//   build/release/snell_bench --benchmark_filter=Sampler
#include <benchmark/benchmark.h>

#include <cstdint>

#include "snell/sampling/rng.h"

namespace snell {
namespace {

void BM_SamplerStream(benchmark::State& state) {
    const auto type = static_cast<SamplerType>(state.range(0));
    std::uint64_t index = 0;
    double sum = 0.0;
    for (auto _ : state) {
        SampleStream stream(7, index & 4095, index >> 12, type);
        ++index;
        for (int d = 0; d < 24; ++d) sum += stream.next();
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * 24);  // values
    state.SetLabel(toString(type));
}
BENCHMARK(BM_SamplerStream)
    ->Arg(static_cast<int>(SamplerType::Independent))
    ->Arg(static_cast<int>(SamplerType::Sobol));

}  // namespace
}  // namespace snell
