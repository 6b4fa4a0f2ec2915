#pragma once
// Which dimension of a sample's stream (sampling/rng.h) each decision of a Monte Carlo path
// draws. Every decision owns a fixed dimension, whatever the path did before (a bounce that
// skips light sampling leaves its dimensions unused), so that the values one decision sees
// across the samples of a pixel are one low-discrepancy sequence. The Sobol sampler pairs
// dimensions (2j, 2j+1) into a 2D net: every 2D decision starts at an even dimension, and a 1D
// decision that precedes a 2D one is drawn just before it (sampleBsdf and the light choice
// read their numbers in that order).
//
//   0, 1    film position inside the pixel (progressive.cpp)
//   2, 3    reserved for a lens (the cameras are pinholes)
//   then a block of kPerBounce dimensions per bounce (depth d from 0: the camera ray's hit):
//   +0      Russian roulette
//   +1      BSDF lobe choice (reflect or refract, which lobe)
//   +2, +3  BSDF direction
//   +4, +5  environment map direction (next-event estimation)
//   +6      keys an independent sub-stream for passing partly transparent surfaces (a count
//           of coin flips that varies from path to path)
//   +7      area light choice
//   +8, +9  point on the area light
#include <cstdint>

namespace snell::dims {

inline constexpr std::uint64_t kPixel = 0;
inline constexpr std::uint64_t kLens = 2;
inline constexpr std::uint64_t kFirstBounce = 4;
inline constexpr std::uint64_t kPerBounce = 10;

inline constexpr std::uint64_t kRoulette = 0;
inline constexpr std::uint64_t kBsdfLobe = 1;
inline constexpr std::uint64_t kBsdfDirection = 2;
inline constexpr std::uint64_t kEnvironment = 4;
inline constexpr std::uint64_t kOpacity = 6;
inline constexpr std::uint64_t kLightChoice = 7;
inline constexpr std::uint64_t kLightPosition = 8;

// The dimension of decision `offset` (one of the above) at bounce `depth`.
constexpr std::uint64_t atBounce(int depth, std::uint64_t offset) {
    return kFirstBounce + kPerBounce * static_cast<std::uint64_t>(depth) + offset;
}

// 2D decisions on a pair; the 1D decision read first right before its 2D one.
static_assert(kPixel % 2 == 0 && kLens % 2 == 0 && kFirstBounce % 2 == 0 && kPerBounce % 2 == 0);
static_assert(kBsdfDirection % 2 == 0 && kBsdfLobe + 1 == kBsdfDirection);
static_assert(kLightPosition % 2 == 0 && kLightChoice + 1 == kLightPosition);
static_assert(kEnvironment % 2 == 0 && kLightPosition + 2 == kPerBounce);

}  // namespace snell::dims
