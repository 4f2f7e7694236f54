#pragma once
// Seeded random numbers with a portable, bit-exact definition.
//
// The standard library's distributions are implementation-defined, so every conversion from raw
// 64-bit draws to numbers is written here; the engine is PCG64 (pcg-cpp), whose output sequence is
// fixed by its definition. Nothing in the suite uses global randomness.

#include <cstdint>

#include <pcg_random.hpp>

namespace cipg {

/// SplitMix64 finaliser: a bijective mix of 64 bits, used to spread seeds.
constexpr uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of sub-stream (stream, index) of a parent seed; distinct inputs give unrelated seeds.
constexpr uint64_t derive_seed(uint64_t parent, uint64_t stream, uint64_t index = 0) {
  return mix64(mix64(mix64(parent) ^ (stream * 0xD1B54A32D192ED03ULL)) ^ (index + 0x632BE59BD9B4E019ULL));
}

/// A seeded generator of uniform numbers; copyable value type.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  /// Restarts the stream from `seed`.
  void reseed(uint64_t seed) { engine_.seed(mix64(seed), mix64(seed ^ 0xA0761D6478BD642FULL)); }

  /// Next raw 64-bit draw.
  uint64_t next_u64() { return engine_(); }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), unbiased; n > 0.
  int uniform_int(int n) { return static_cast<int>(engine_(static_cast<uint64_t>(n))); }

  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  pcg64 engine_;
};

}  // namespace cipg
