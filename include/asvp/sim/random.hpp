#pragma once
/// @file random.hpp
/// The simulator's random numbers: std::mt19937_64 (whose output sequence the standard fixes)
/// with distributions written here, so a seeded run gives the same numbers on every standard
/// library (std::uniform_real_distribution and friends are not specified bit for bit).

#include <cstdint>
#include <random>

namespace asvp::sim {

/// Seeded generator with portable uniform draws.
class Rng {
public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// The raw 64-bit output.
  std::uint64_t next() { return engine_(); }

  /// Uniform in [0, 1): the top 53 bits of one output scaled by 2^-53.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi) (lo when hi == lo).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  /// Uniform integer in [0, n), without modulo bias (rejection of the incomplete top block).
  /// @pre n > 0.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n; // multiple of n
    std::uint64_t r = next();
    while (r >= limit) {
      r = next();
    }
    return r % n;
  }

private:
  std::mt19937_64 engine_;
};

}  // namespace asvp::sim
