#pragma once
// The Owen-scrambled 2D Sobol sequence, padded to any number of dimensions, after Burley 2020,
// "Practical Hash-based Owen Scrambling" (JCGT 9(4)): dimensions are taken in pairs; each pair
// is the base-2 (0,2)-sequence made of the first two Sobol dimensions, with the sample index
// shuffled by a hashed nested-uniform (Owen) scramble keyed by the pair, and each coordinate
// Owen-scrambled by a hash keyed by its dimension. Pairs are mutually independent ("padding"),
// so a path may be as long as it likes, and the first 2^k samples of every pair are a
// (0,k,2)-net in base 2 (scrambling and the shuffle preserve nets, Burley sec. 3-4). Any
// sample index can be drawn on its own, so the sequence does not depend on the sample count.
//
// The hash is Vegdahl's improvement of the Laine-Karras permutation ("Building a better LK
// hash", psychopath.io, 2021): every step maps bit k from bits 0..k only, which on the
// reversed bits is a nested-uniform scramble (bit k flipped by a hash of the bits above it).
#include <cstdint>

namespace snell::sobol {

constexpr std::uint32_t reverseBits(std::uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

// The scramble on reversed bits (bit 0 the first digit): each step maps bit k from bits
// 0..k only, so bit k is flipped by a hash of the digits before it.
constexpr std::uint32_t owenScrambleReversed(std::uint32_t x, std::uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

// A random base-2 Owen scramble of the 32-bit fraction x (bit 31 the first digit), one of
// 2^32 chosen by `seed` (seeds should be hashed: Vegdahl notes low-entropy seeds do worse).
constexpr std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed) {
    return reverseBits(owenScrambleReversed(reverseBits(x), seed));
}

// Sobol dimension 0: the van der Corput radical inverse of the index, base 2.
constexpr std::uint32_t dimension0(std::uint32_t index) {
    return reverseBits(index);
}

// Sobol dimension 1, from the primitive polynomial x + 1: the generator matrix is Pascal's
// triangle mod 2, direction numbers v_1 = 1/2, v_{k+1} = v_k xor v_k / 2 (Joe & Kuo's m_k =
// 1, 3, 5, 15, ...). The matrix is applied a byte at a time from a 4 x 256 table: a loop over
// the index's bits costs a mispredicted branch per set bit.
namespace detail {
// The matrix's columns (reversed: the matrix of reverseBits(dimension1)), byte by byte.
struct Dimension1Table {
    std::uint32_t byByte[4][256] = {};
    constexpr explicit Dimension1Table(bool reversed) {
        std::uint32_t v[32] = {};
        v[0] = 0x80000000u;
        for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        for (int b = 0; b < 4; ++b)
            for (std::uint32_t value = 0; value < 256; ++value)
                for (int bit = 0; bit < 8; ++bit)
                    if (value & (1u << bit))
                        byByte[b][value] ^= reversed ? reverseBits(v[8 * b + bit]) : v[8 * b + bit];
    }
    constexpr std::uint32_t operator()(std::uint32_t index) const {
        return byByte[0][index & 0xffu] ^ byByte[1][(index >> 8) & 0xffu] ^
               byByte[2][(index >> 16) & 0xffu] ^ byByte[3][index >> 24];
    }
};
inline constexpr Dimension1Table kDimension1(false), kDimension1Reversed(true);
}  // namespace detail

constexpr std::uint32_t dimension1(std::uint32_t index) {
    return detail::kDimension1(index);
}
// reverseBits(dimension1(index)), for scrambling on reversed bits.
constexpr std::uint32_t dimension1Reversed(std::uint32_t index) {
    return detail::kDimension1Reversed(index);
}

// A 32-bit fraction to a double in [0, 1): exact, and at most 1 - 2^-32.
constexpr double toUnit(std::uint32_t x) {
    return static_cast<double>(x) * 0x1.0p-32;
}

}  // namespace snell::sobol
