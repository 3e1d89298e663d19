// gng_lanes.h kernel, 8 lanes: compiled with -mavx2 (core/CMakeLists.txt).
#define BECKON_LANES_WIDTH 8
#include "gng_lanes_body.h"

namespace beckon::gng::lanes {
void Nearest8(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out) {
  NearestBody(x, w, alive, stride, dist, out);
}
}  // namespace beckon::gng::lanes
