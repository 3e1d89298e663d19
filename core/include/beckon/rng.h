#pragma once
// A small seeded PRNG (PCG32, O'Neill 2014) that the caller owns. Same seed, same sequence,
// on every platform: integer arithmetic only, floats built from the top 24 bits.

#include <cstddef>
#include <cstdint>

namespace beckon {

class Rng {
 public:
  Rng() = default;
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0x5851F42D4C957F2DULL) { Seed(seed, stream); }

  void Seed(std::uint64_t seed, std::uint64_t stream = 0x5851F42D4C957F2DULL) {
    state_ = 0U;
    inc_ = (stream << 1U) | 1U;
    (void)NextU32();
    state_ += seed;
    (void)NextU32();
  }

  std::uint32_t NextU32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18U) ^ old) >> 27U);
    const auto rot = static_cast<std::uint32_t>(old >> 59U);
    return (xorshifted >> rot) | (xorshifted << ((32U - rot) & 31U));
  }

  /// Uniform in [0, 1), 24-bit resolution.
  float Uniform01() { return static_cast<float>(NextU32() >> 8U) * (1.0F / 16777216.0F); }

  /// Uniform in [lo, hi).
  float Uniform(float lo, float hi) { return lo + (hi - lo) * Uniform01(); }

  /// Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method, bounded retries
  /// are not needed: the rejection loop ends with probability 1 and in practice at once; it
  /// is capped at 64 draws, after which the biased value is returned).
  std::uint32_t Below(std::uint32_t n) {
    std::uint64_t m = static_cast<std::uint64_t>(NextU32()) * n;
    auto low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = (0U - n) % n;
      for (int i = 0; i < 64 && low < threshold; ++i) {
        m = static_cast<std::uint64_t>(NextU32()) * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32U);
  }

  std::uint64_t state() const { return state_; }
  std::uint64_t increment() const { return inc_; }
  /// Restores a state read with state() / increment() (model image).
  void Restore(std::uint64_t state, std::uint64_t increment) { state_ = state; inc_ = increment | 1U; }

 private:
  std::uint64_t state_ = 0x853C49E6748FEA9BULL;
  std::uint64_t inc_ = 0xDA3E39CB94B95BDBULL;
};

/// Fisher-Yates over items[0..n), n < 2^32: the one shuffle of the harness, the tests and
/// the firmware (same rng state, same order on every platform).
template <class T>
void Shuffle(T* items, std::size_t n, Rng& rng) {
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = rng.Below(static_cast<std::uint32_t>(i));
    const T t = items[i - 1];
    items[i - 1] = items[j];
    items[j] = t;
  }
}

}  // namespace beckon
