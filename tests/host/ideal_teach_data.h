#pragma once
// The data most host tests teach on, as `beckon teach --data ideal --seed 1` loads it (the
// bundled Laban takes): loaded once for the whole test binary.
#include "datasets/dataset.h"
#include "teach/teach.h"

namespace beckon::test {

inline const host::TeachData& IdealTeachData() {
  static const host::TeachData data = host::LoadTeachData("ideal", host::DatasetOptions{}, 1);
  return data;
}

}  // namespace beckon::test
