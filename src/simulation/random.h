#pragma once
// Counter-based random numbers: each value is a hash of (seed, stream, index), so a simulation
// gives the same numbers in any order, on any number of threads, with any standard library
// (std:: distributions are implementation-defined).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace pcan::simulation {

[[nodiscard]] constexpr std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

[[nodiscard]] constexpr std::uint64_t hashKey(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitMix64(splitMix64(splitMix64(seed) ^ stream) ^ index);
}

// Uniform in (0, 1): never 0, so that log() below is finite.
[[nodiscard]] inline double uniform01(std::uint64_t key) {
  return (static_cast<double>(key >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// Standard normal by Box-Muller from two hashes of the key.
[[nodiscard]] inline double standardNormal(std::uint64_t key) {
  const double u1 = uniform01(splitMix64(key ^ 0x5851F42D4C957F2Dull));
  const double u2 = uniform01(splitMix64(key ^ 0x14057B7EF767814Full));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Sequential draws for building a scene from a seed.
class SeededStream {
 public:
  SeededStream(std::uint64_t seed, std::uint64_t stream) : m_seed(seed), m_stream(stream) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(hashKey(m_seed, m_stream, m_next++)); }

 private:
  std::uint64_t m_seed, m_stream, m_next = 0;
};

}  // namespace pcan::simulation
