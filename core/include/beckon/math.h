#pragma once
// Portable float math for the learner. The C libraries of the host (glibc) and of the
// target (newlib) round sinf / cosf differently in the last bit; these polynomials give the
// same bits on every IEEE-754 platform built with -ffp-contract=off, so host and target
// make identical decisions.

#include <cmath>
#include <cstdint>

namespace beckon {

inline constexpr float kPi = 3.14159265358979323846F;
inline constexpr float kTwoPi = 6.28318530717958647692F;

/// std::floor of a float, bit for bit (NaN, infinities and -0 included), without the C
/// library's floorf: a float of magnitude 2^23 or more is integral already, a smaller one
/// truncates exactly through int32.
inline float Floor(float x) {
  if (!(std::fabs(x) < 8388608.0F) || x == 0.0F) return x;
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  return t > x ? t - 1.0F : t;
}
inline double Floor(double x) { return std::floor(x); }

/// Wraps an angle to (-pi, pi]: the one angle range of beckon (learner headings, the model
/// image, the host's simulated turtle), in T's precision with pi and two_pi given in it.
/// Rounding that lands on -pi or beyond pi is folded back into the range.
template <class T>
T WrapToPi(T radians, T pi, T two_pi) {
  T w = radians - two_pi * Floor((radians + pi) / two_pi);  // [-pi, pi)
  if (w <= -pi) w += two_pi;                                       // (-pi, pi]
  if (w > pi) w = pi;
  return w;
}

/// WrapToPi in float (the learner's precision).
float WrapAngle(float radians);

/// sin and cos of an angle in radians, |x| <= 1e4 (larger inputs lose precision, never
/// become non-finite). Max error about 2 ulp over (-pi, pi].
void SinCos(float radians, float* sine, float* cosine);

/// sqrt(x*x + y*y) without intermediate overflow concerns for the ranges used here.
float Hypot(float x, float y);

}  // namespace beckon
