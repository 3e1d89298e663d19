#include "beckon/statistics.h"

#include <cmath>

#include "beckon/descriptor.h"

namespace beckon {
namespace {

// Metres to 0.1 mm, rounded to nearest, clamped to the int16 range.
std::int16_t ToUnits(float metres) {
  const float u = metres * kBodyUnitsPerMetre;
  if (u >= 32767.0F) return 32767;
  if (u <= -32767.0F) return -32767;
  return static_cast<std::int16_t>(std::lround(u));
}

bool Untracked(const Vec3& p) { return p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F; }

// Mean, population standard deviation and mean |step| of c[0..n), n >= 2.
void Moments(const float* c, std::size_t n, float* mean, float* sd, float* step) {
  float sum = 0.0F;
  for (std::size_t t = 0; t < n; ++t) sum += c[t];
  const float m = sum / static_cast<float>(n);
  float sq = 0.0F;
  float steps = 0.0F;
  for (std::size_t t = 0; t < n; ++t) {
    const float d = c[t] - m;
    sq += d * d;
    if (t > 0) steps += std::fabs(c[t] - c[t - 1]);
  }
  *mean = m;
  *sd = std::sqrt(sq / static_cast<float>(n));
  *step = steps / static_cast<float>(n - 1);
}

void SmoothTwice(float* c, std::size_t n) {
  GaussianSmoothInPlace(c, n, 1);
  GaussianSmoothInPlace(c, n, 1);
}

}  // namespace

Status CheckBodyFrame(const BodyFrame& f, float max_abs_m) {
  const Vec3* joints[] = {&f.hand_left, &f.hand_right, &f.shoulder_left, &f.shoulder_right, &f.shoulder_centre, &f.hip_centre};
  for (const Vec3* j : joints) {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite((*j)[a])) return Status::kNonFiniteInput;
    }
  }
  for (const Vec3* j : joints) {
    for (int a = 0; a < 3; ++a) {
      if (std::fabs((*j)[a]) > max_abs_m) return Status::kInputOutOfRange;
    }
  }
  for (const Vec3* j : joints) {
    if (Untracked(*j)) return Status::kUntrackedFrame;
  }
  if (!((f.shoulder_centre - f.hip_centre).norm() >= kMinTorsoM)) return Status::kInputOutOfRange;
  return Status::kOk;
}

void BodyWindow::Push(const BodyFrame& f) {
  BodySample& s = samples_[head_];
  for (int a = 0; a < 3; ++a) {
    s.hand[a] = ToUnits(f.hand_right[a] - f.shoulder_centre[a]);
    s.hand[3 + a] = ToUnits(f.hand_left[a] - f.shoulder_centre[a]);
  }
  s.torso = ToUnits((f.shoulder_centre - f.hip_centre).norm());
  s.shoulder_x = ToUnits(f.shoulder_right[0] - f.shoulder_left[0]);
  s.shoulder_z = ToUnits(f.shoulder_right[2] - f.shoulder_left[2]);
  head_ = static_cast<std::uint16_t>((head_ + 1U) % kWindowFrames);
  if (count_ < kWindowFrames) ++count_;
}

Status ExtractStatistics(const BodyWindow& window, std::size_t frames, StatisticsScratch& scratch, Descriptor* raw) {
  if (frames < kMinStatisticsFrames || frames > window.size()) return Status::kWindowNotFull;
  const std::size_t first = window.size() - frames;
  // Step 1: the body's size and facing over these frames.
  float torso = 0.0F;
  float ux = 0.0F;
  float uz = 0.0F;
  for (std::size_t t = 0; t < frames; ++t) {
    const BodySample& s = window.at(first + t);
    torso += static_cast<float>(s.torso);
    ux += static_cast<float>(s.shoulder_x);
    uz += static_cast<float>(s.shoulder_z);
  }
  const float n = static_cast<float>(frames);
  torso = torso / n;  // units; a pushed torso is at least kMinTorsoM, so this is > 0
  const float u = std::sqrt(ux * ux + uz * uz);
  const float cos_t = u > 0.0F ? ux / u : 1.0F;
  const float sin_t = u > 0.0F ? uz / u : 0.0F;
  const float inv_torso = 1.0F / torso;

  // Step 2-3: one channel at a time, through the scratch.
  Descriptor out;
  float* c = scratch.channel;
  for (std::size_t hand = 0; hand < 2; ++hand) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (std::size_t t = 0; t < frames; ++t) {
        const std::int16_t* h = window.at(first + t).hand + 3 * hand;
        const float qx = static_cast<float>(h[0]) * inv_torso;
        const float qy = static_cast<float>(h[1]) * inv_torso;
        const float qz = static_cast<float>(h[2]) * inv_torso;
        c[t] = axis == 0 ? cos_t * qx + sin_t * qz : axis == 1 ? qy : cos_t * qz - sin_t * qx;
      }
      SmoothTwice(c, frames);
      float mean = 0.0F;
      float sd = 0.0F;
      float step = 0.0F;
      Moments(c, frames, &mean, &sd, &step);
      const auto k = static_cast<Eigen::Index>(3 * hand + axis);
      out[k] = mean;
      out[6 + k] = sd;
      out[12 + k] = step * kFrameRateHz;
    }
  }
  for (std::size_t t = 0; t < frames; ++t) {
    const std::int16_t* h = window.at(first + t).hand;
    float sq = 0.0F;
    for (std::size_t a = 0; a < 3; ++a) {
      const float d = static_cast<float>(h[a]) - static_cast<float>(h[3 + a]);
      sq += d * d;
    }
    c[t] = std::sqrt(sq) * inv_torso;
  }
  SmoothTwice(c, frames);
  float step = 0.0F;
  Moments(c, frames, &out[18], &out[19], &step);
  *raw = out;
  return Status::kOk;
}

}  // namespace beckon
