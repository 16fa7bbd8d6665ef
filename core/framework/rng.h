#pragma once
// Small, fast, seedable random generator. Every random choice in OrchardLab goes
// through it so that the same input, parameters and seed give the same output on
// every platform (std::uniform_*_distribution is implementation-defined).
#include <cstdint>

namespace orchard {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  // Derives an independent stream for a sub-task (e.g. one stage) from a seed.
  static Rng stream(std::uint64_t seed, std::uint64_t stream_id) {
    Rng r(seed ^ (0x9E3779B97F4A7C15ull * (stream_id + 1)));
    r.next();
    return r;
  }
  // splitmix64
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < 2^-32 for n < 2^32).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>((static_cast<std::uint64_t>(next() >> 32) * n) >> 32);
  }
  // Uniform double in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller; one value per call keeps the stream simple).
  double normal();

 private:
  std::uint64_t state_;
};

}  // namespace orchard
