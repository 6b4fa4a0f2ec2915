#pragma once
// Deterministic, counter-based random numbers.
//
// Every random number is a pure function of (seed, pixel, sample index, dimension),
// so an image does not depend on thread count or tile order, and sample ranges
// rendered separately merge into exactly the image rendered at once (DESIGN.md).
#include <cstdint>

namespace snell {

// A 64-bit finaliser with full avalanche (SplitMix64 / Stafford variant 13).
constexpr std::uint64_t mix64(std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
}

// The stream of one (pixel, sample): next() walks the dimensions 0, 1, 2, ...
class SampleStream {
  public:
    SampleStream(std::uint64_t seed, std::uint64_t pixelIndex, std::uint64_t sampleIndex)
        : key_(mix64(mix64(mix64(seed + 0x9e3779b97f4a7c15ULL) ^ pixelIndex) ^ sampleIndex)) {}

    // A uniform double in [0, 1) with 53 random bits.
    double next() { return static_cast<double>(nextBits() >> 11) * 0x1.0p-53; }
    std::uint64_t nextBits() { return mix64(key_ ^ mix64(++dimension_)); }
    std::uint64_t dimension() const { return dimension_; }

  private:
    std::uint64_t key_;
    std::uint64_t dimension_ = 0;
};

}  // namespace snell
