#pragma once
// A small seeded random generator whose sequence is the same on every platform and standard
// library (std's distributions are not), so a seed names one result everywhere.
#include <cstdint>

namespace cw::core {

/** SplitMix64 (Steele, Lea and Flood 2014): 64-bit state, passes BigCrush, one multiply-xorshift
 *  chain per draw. Plenty for seeding layouts; not for cryptography. */
class SeededRandom {
public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  /** Uniform in [0, 1), 53 bits. */
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

  /** Uniform in [0, n) for n > 0 (Lemire's multiply-shift; the bias is below 2^-32 for the
   *  counts used here). */
  std::uint64_t below(std::uint64_t n) { return std::uint64_t((unsigned __int128)(next()) * n >> 64); }

private:
  std::uint64_t state_;
};

}  // namespace cw::core
