#pragma once
// After a test patched the config section of a model image: its config hash and CRC written
// again, so that the image is one a build with other settings would have saved.
#include <cstddef>
#include <cstdint>

#include "beckon/model_image.h"

namespace beckon::test {

inline void ResealPatchedConfig(std::uint8_t* image, std::size_t size) {
  const std::uint32_t hash = Crc32(image + kModelImageHeaderBytes, kModelImageConfigBytes);
  for (unsigned k = 0; k < 4; ++k) image[16 + k] = static_cast<std::uint8_t>(hash >> (8U * k));
  const std::uint32_t crc = Crc32(image, size - 4U);
  for (unsigned k = 0; k < 4; ++k) image[size - 4U + k] = static_cast<std::uint8_t>(crc >> (8U * k));
}

}  // namespace beckon::test
