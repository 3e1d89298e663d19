// gng_lanes.h kernel, 16 lanes: compiled with -mavx512f (core/CMakeLists.txt).
#define BECKON_LANES_WIDTH 16
#include "gng_lanes_body.h"

namespace beckon::gng::lanes {
void Nearest16(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out) {
  NearestBody(x, w, alive, stride, dist, out);
}
}  // namespace beckon::gng::lanes
