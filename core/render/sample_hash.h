#pragma once
// Counter-based random numbers: a float in [0, 1) from a hash of the numbers that name a sample
// (level, cell, dimension, seed), so a sample's value never depends on which thread or tile
// takes it, or in what order.

#include <cstdint>

namespace pips {

/// The SplitMix64 finalizer (Steele, Lea and Flood, "Fast Splittable Pseudorandom Number
/// Generators", OOPSLA 2014): a bijection of 64-bit words that mixes every input bit into
/// every output bit.
constexpr std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// Hash of four counters, chained so that each one changes every output bit.
constexpr std::uint64_t hash4(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
    std::uint64_t h = mix64(a + 0x9e3779b97f4a7c15ull);
    h = mix64(h ^ (b + 0x9e3779b97f4a7c15ull));
    h = mix64(h ^ (c + 0x9e3779b97f4a7c15ull));
    return mix64(h ^ (d + 0x9e3779b97f4a7c15ull));
}

/// A float uniform in [0, 1): the top 24 bits of the hash, so every value is exact.
constexpr float hash_uniform(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
    return float(hash4(a, b, c, d) >> 40) * 0x1p-24f;
}

} // namespace pips
