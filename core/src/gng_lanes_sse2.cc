// gng_lanes.h kernel, 4 lanes: SSE2, which every x86-64 has (the baseline flags).
#define BECKON_LANES_WIDTH 4
#include "gng_lanes_body.h"

namespace beckon::gng::lanes {
void Nearest4(const float* x, const float* w, const std::uint8_t* alive, std::size_t stride, float* dist, Result* out) {
  NearestBody(x, w, alive, stride, dist, out);
}
}  // namespace beckon::gng::lanes
