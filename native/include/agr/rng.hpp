// A small, fast, seedable random number generator (xoshiro256**, seeded by splitmix64).
//
// Every planner, environment and policy owns one; two objects built from the same
// seed produce the same stream, so seeded runs are reproducible across platforms.
#pragma once

#include <cmath>
#include <cstdint>

namespace agr {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t x = seed;
    for (auto& word : s_) word = splitmix64(x);
  }

  // A 64-bit seed derived from this stream, for seeding a child generator.
  uint64_t fork() { return next() ^ 0x9E3779B97F4A7C15ull; }

  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform double in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // True with probability p (p <= 0 never, p >= 1 always).
  bool bernoulli(double p) { return uniform() < p; }

  // bernoulli(p) for a p fixed in advance, on integers: chance(threshold(p)) draws the
  // same number and gives the same answer as bernoulli(p) (uniform() < p holds exactly
  // when the top 53 bits are below ceil(p·2^53)), without the conversion to double.
  static uint64_t threshold(double p) {
    if (!(p > 0.0)) return 0;  // NaN too: bernoulli(NaN) is never true
    if (p >= 1.0) return 1ull << 53;
    return static_cast<uint64_t>(std::ceil(p * 0x1.0p53));
  }
  bool chance(uint64_t threshold) { return (next() >> 11) < threshold; }

  // Uniform integer in [0, n), unbiased (Lemire's method); n > 0.
  uint32_t below(uint32_t n) {
    uint64_t m = static_cast<uint64_t>(static_cast<uint32_t>(next() >> 32)) * n;
    auto low = static_cast<uint32_t>(m);
    if (low < n) {
      const uint32_t threshold = (0u - n) % n;
      while (low < threshold) {
        m = static_cast<uint64_t>(static_cast<uint32_t>(next() >> 32)) * n;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t s_[4]{};
};

}  // namespace agr
