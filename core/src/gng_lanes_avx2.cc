// gng_lanes.h kernel, 8 lanes: compiled with -mavx2 (core/CMakeLists.txt).
#define BECKON_LANES_WIDTH 8
#include "gng_lanes_body.h"

namespace beckon::gng::lanes {
void Nearest8(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out) {
  NearestBody(x, w, alive, stride, dist, out);
}
void Move8(float* w, const float* x, const std::uint32_t* row, std::size_t stride, std::size_t winner, float eps_b,
          float eps_n) {
  MoveBody(w, x, row, stride, winner, eps_b, eps_n);
}
void Scale8(float* p, std::size_t n, float keep) { ScaleBody(p, n, keep); }
}  // namespace beckon::gng::lanes
