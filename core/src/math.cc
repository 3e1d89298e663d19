#include "beckon/math.h"

#include <cmath>

namespace beckon {

float WrapAngle(float radians) { return WrapToPi(radians, kPi, kTwoPi); }

void SinCos(float radians, float* sine, float* cosine) {
  // Reduce to r in [-pi/4, pi/4] around the nearest multiple k of pi/2 (Cody-Waite split of
  // pi/2 into three parts keeps r accurate for |x| up to about 1e4).
  constexpr float kTwoOverPi = 0.636619772367581343F;
  constexpr float kPio2Hi = 1.5707963705062866F;
  constexpr float kPio2Mid = -4.37113900018624283e-8F;
  const float kf = Floor(radians * kTwoOverPi + 0.5F);
  const float r = (radians - kf * kPio2Hi) - kf * kPio2Mid;
  const float r2 = r * r;
  // Minimax polynomials for |r| <= pi/4 (single precision).
  const float s = r + r * r2 * (-1.6666654611e-1F + r2 * (8.3321608736e-3F + r2 * -1.9515295891e-4F));
  const float c = 1.0F - 0.5F * r2 +
                  r2 * r2 * (4.166664568298827e-2F + r2 * (-1.388731625493765e-3F + r2 * 2.443315711809948e-5F));
  const long k = static_cast<long>(kf);
  switch (static_cast<int>(((k % 4) + 4) % 4)) {
    case 0:
      *sine = s;
      *cosine = c;
      break;
    case 1:
      *sine = c;
      *cosine = -s;
      break;
    case 2:
      *sine = -s;
      *cosine = -c;
      break;
    default:
      *sine = -c;
      *cosine = s;
      break;
  }
}

float Hypot(float x, float y) { return std::sqrt(x * x + y * y); }

}  // namespace beckon
