// The model-image region of the mps2_an386 board (beckon/port/storage.h): the MPS2 images have
// no flash controller (their "flash" is SSRAM loaded by the debugger or QEMU), so a RAM
// region stands in for one with NOR semantics: erase fills a page with 0xFF, program can only
// clear bits. It sits in .bss (zero at reset: no slot is valid until the first save) and is
// removed by --gc-sections from images that never call DefaultStorage(). A board with real
// flash replaces these three callbacks with its flash controller's erase / program / read.
#include <cstddef>
#include <cstdint>

#include "beckon/port/storage.h"

namespace beckon::port {
namespace {

constexpr std::uint32_t kPageBytes = kDefaultStoragePageBytes;
constexpr std::uint32_t kPages = kDefaultStoragePages;
constexpr std::uint32_t kProgramBytes = 4;
constexpr std::uint32_t kRegionBytes = kPageBytes * kPages;

alignas(4) std::uint8_t region[kRegionBytes];

bool InRegion(std::uint32_t addr, std::uint32_t size) {
  return addr <= kRegionBytes && size <= kRegionBytes - addr;
}

int Read(const StorageDevice& /*device*/, std::uint32_t addr, std::uint8_t* out, std::uint32_t size) {
  if (!InRegion(addr, size)) return -2;
  for (std::uint32_t k = 0; k < size; ++k) out[k] = region[addr + k];
  return 0;
}

int Program(const StorageDevice& /*device*/, std::uint32_t addr, const std::uint8_t* data, std::uint32_t size) {
  if (size == 0U || !InRegion(addr, size) || addr % kProgramBytes != 0U || size % kProgramBytes != 0U ||
      addr / kPageBytes != (addr + size - 1U) / kPageBytes) {
    return -2;
  }
  for (std::uint32_t k = 0; k < size; ++k) region[addr + k] = static_cast<std::uint8_t>(region[addr + k] & data[k]);
  return 0;
}

int Erase(const StorageDevice& /*device*/, std::uint32_t page) {
  if (page >= kPages) return -2;
  std::uint8_t* p = region + static_cast<std::size_t>(page) * kPageBytes;
  for (std::uint32_t k = 0; k < kPageBytes; ++k) p[k] = 0xFFU;
  return 0;
}

// Constant-initialised: no constructor runs at startup.
StorageDevice device = {region, kPageBytes, kPages, kProgramBytes, &Read, &Program, &Erase};

}  // namespace

StorageDevice* DefaultStorage() { return &device; }

}  // namespace beckon::port
