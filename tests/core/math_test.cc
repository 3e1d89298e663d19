// beckon/math.h's Floor: std::floor bit for bit, without the C library's floorf (flash).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "beckon/math.h"
#include "beckon/rng.h"

namespace beckon {
namespace {

std::uint32_t Bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

TEST_CASE("math: Floor is std::floor for every kind of float") {
  const float inf = std::numeric_limits<float>::infinity();
  for (float x : {0.0F, -0.0F, 0.5F, -0.5F, 1.0F, -1.0F, 1.5F, -1.5F, 2.0F, -2.0F, 1e-30F, -1e-30F, 8388607.5F,
                  -8388607.5F, 8388608.0F, -8388608.0F, 16777217.0F, 3e38F, -3e38F, inf, -inf,
                  std::nextafter(1.0F, 0.0F), std::nextafter(-1.0F, 0.0F)}) {
    CAPTURE(x);
    CHECK(Bits(Floor(x)) == Bits(std::floor(x)));
  }
  CHECK(std::isnan(Floor(std::numeric_limits<float>::quiet_NaN())));
  Rng rng(17);
  for (int i = 0; i < 200000; ++i) {
    float x = 0.0F;
    const std::uint32_t u = rng.NextU32();
    std::memcpy(&x, &u, sizeof x);
    if (std::isnan(x)) continue;
    CHECK(Bits(Floor(x)) == Bits(std::floor(x)));
    const float y = rng.Uniform(-40.0F, 40.0F);  // the angles the learner wraps
    CHECK(Bits(Floor(y)) == Bits(std::floor(y)));
  }
}

}  // namespace
}  // namespace beckon
