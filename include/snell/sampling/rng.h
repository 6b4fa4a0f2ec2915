#pragma once
// Deterministic, counter-based sample streams.
//
// Every sample value is a pure function of (seed, pixel, sample index, dimension), so an
// image does not depend on thread count or tile order, and sample ranges rendered separately
// merge into exactly the image rendered at once (docs/design.md). Two samplers produce them:
//   Independent  each value a hash of its key: white noise, 53 random bits.
//   Sobol        Owen-scrambled 2D Sobol points padded pair by pair (sampling/sobol.h):
//                dimensions 2j and 2j+1 of the first 2^k samples of a pixel are a
//                (0,k,2)-net in base 2, so stratification is best at powers of two; pixels
//                and pairs are decorrelated by hashed scrambles.
// Both give any sample index on its own: the values never depend on the sample count.
#include <cstdint>

#include "snell/sampling/sampler_type.h"
#include "snell/sampling/sobol.h"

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

// The stream of one (pixel, sample): next() walks the dimensions 0, 1, 2, ...; seek() jumps
// to a given one, so a decision can own a fixed dimension (integrators/sample_dimensions.h).
class SampleStream {
  public:
    SampleStream(std::uint64_t seed, std::uint64_t pixelIndex, std::uint64_t sampleIndex,
                 SamplerType type = SamplerType::Independent)
        : key_(mix64(mix64(mix64(seed + 0x9e3779b97f4a7c15ULL) ^ pixelIndex) ^ sampleIndex)),
          type_(type) {
        if (type_ != SamplerType::Sobol) return;
        // The scrambles belong to the pixel (not the sample); a sample index past 2^32 starts
        // another, independently scrambled sequence.
        scrambleKey_ =
            mix64(mix64(mix64(seed + 0x632be59bd9b4e019ULL) ^ pixelIndex) ^ (sampleIndex >> 32));
        reversedIndex_ = sobol::reverseBits(static_cast<std::uint32_t>(sampleIndex));
    }

    // The value of the current dimension in [0, 1), then the next dimension.
    double next() {
        if (type_ == SamplerType::Sobol) return sobol::toUnit(sobolBits(dimension_++));
        return static_cast<double>(nextBits() >> 11) * 0x1.0p-53;
    }
    // 64 independent random bits of the current dimension (either sampler), then the next.
    std::uint64_t nextBits() { return mix64(key_ ^ mix64(++dimension_)); }
    // The dimension the next value comes from.
    std::uint64_t dimension() const { return dimension_; }
    void seek(std::uint64_t dimension) { dimension_ = dimension; }
    // An independent stream keyed by this sample and `dimension`, for a decision drawing a
    // varying count of numbers (it must not walk into the dimensions of the next decision).
    SampleStream independentStream(std::uint64_t dimension) const {
        return SampleStream(mix64(key_ ^ mix64(~dimension)));
    }
    SamplerType type() const { return type_; }

  private:
    explicit SampleStream(std::uint64_t key) : key_(key), type_(SamplerType::Independent) {}

    // Burley 2020, listing 4 (sampling/sobol.h): the pair's shuffled index, then the
    // coordinate's own scramble, owenScramble(x) = R(s(R(x))) with R = reverseBits. Worked on
    // reversed bits, two reversals of the five cancel: R(dimension0(i)) = i, and
    // R(dimension1(i)) comes from its own table.
    std::uint32_t sobolBits(std::uint64_t dimension) {
        const std::uint64_t pair = dimension >> 1;
        if (pair != shuffledPair_) {  // the two dimensions of a pair share their shuffle
            shuffledPair_ = pair;
            shuffled_ = sobol::reverseBits(
                sobol::owenScrambleReversed(reversedIndex_, scrambleSeed(2 * pair + 1)));
        }
        const std::uint32_t reversed =
            (dimension & 1) != 0 ? sobol::dimension1Reversed(shuffled_) : shuffled_;
        return sobol::reverseBits(
            sobol::owenScrambleReversed(reversed, scrambleSeed(2 * dimension + 2)));
    }
    // The seed of scramble k (odd k for pairs, even for dimensions: never the same): the high
    // half of a multiplicative hash of the pixel's random key and a Weyl step, full mix64
    // costing as much as the scramble itself.
    std::uint32_t scrambleSeed(std::uint64_t k) const {
        return static_cast<std::uint32_t>(
            ((scrambleKey_ ^ (k * 0x9e3779b97f4a7c15ULL)) * 0xd6e8feb86659fd93ULL) >> 32);
    }

    std::uint64_t key_;
    std::uint64_t dimension_ = 0;
    SamplerType type_;
    std::uint64_t scrambleKey_ = 0;
    std::uint32_t reversedIndex_ = 0;
    std::uint32_t shuffled_ = 0;
    std::uint64_t shuffledPair_ = ~std::uint64_t{0};
};

}  // namespace snell
