#include "beckon/port/host/emulated_flash.h"

#include <algorithm>
#include <cstring>

namespace beckon::port::host {

EmulatedFlash::EmulatedFlash(std::uint32_t page_size, std::uint32_t page_count, std::uint32_t program_size)
    : bytes_(static_cast<std::size_t>(page_size) * page_count, 0xFFU) {
  device_.context = this;
  device_.page_size = page_size;
  device_.page_count = page_count;
  device_.program_size = program_size;
  device_.read = &EmulatedFlash::Read;
  device_.program = &EmulatedFlash::Program;
  device_.erase = &EmulatedFlash::Erase;
}

void EmulatedFlash::CutPowerAfter(std::uint64_t n) {
  cut_armed_ = true;
  cut_left_ = n;
}

void EmulatedFlash::RestorePower() {
  cut_armed_ = false;
  power_lost_ = false;
}

void EmulatedFlash::FlipBit(std::uint32_t addr, unsigned bit) {
  bytes_.at(addr) = static_cast<std::uint8_t>(bytes_.at(addr) ^ (1U << (bit & 7U)));
}

void EmulatedFlash::EraseAll() { std::fill(bytes_.begin(), bytes_.end(), std::uint8_t{0xFF}); }

bool EmulatedFlash::Admit(bool* torn) {
  *torn = false;
  if (power_lost_) return false;
  if (cut_armed_) {
    if (cut_left_ == 0) {
      *torn = true;
      power_lost_ = true;
      cut_armed_ = false;
    } else {
      --cut_left_;
    }
  }
  return true;
}

int EmulatedFlash::Read(const StorageDevice& d, std::uint32_t addr, std::uint8_t* out, std::uint32_t size) {
  auto& self = *static_cast<EmulatedFlash*>(d.context);
  ++self.reads_;
  if (static_cast<std::uint64_t>(addr) + size > self.bytes_.size()) {
    ++self.misuses_;
    return -2;
  }
  if (self.power_lost_) return -1;
  std::memcpy(out, self.bytes_.data() + addr, size);
  return 0;
}

int EmulatedFlash::Program(const StorageDevice& d, std::uint32_t addr, const std::uint8_t* data, std::uint32_t size) {
  auto& self = *static_cast<EmulatedFlash*>(d.context);
  ++self.programs_;
  const std::uint32_t page = d.page_size;
  if (static_cast<std::uint64_t>(addr) + size > self.bytes_.size() || addr % d.program_size != 0 ||
      size % d.program_size != 0 || size == 0 || addr / page != (addr + size - 1U) / page) {
    ++self.misuses_;
    return -2;
  }
  bool torn = false;
  if (!self.Admit(&torn)) return -1;
  const std::uint32_t n = torn ? size / 2U : size;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::uint8_t& cell = self.bytes_[addr + k];
    if ((data[k] & ~cell & 0xFFU) != 0U) ++self.overwrites_;
    cell = static_cast<std::uint8_t>(cell & data[k]);
  }
  return torn ? -1 : 0;
}

int EmulatedFlash::Erase(const StorageDevice& d, std::uint32_t page) {
  auto& self = *static_cast<EmulatedFlash*>(d.context);
  ++self.erases_;
  if (page >= d.page_count) {
    ++self.misuses_;
    return -2;
  }
  bool torn = false;
  if (!self.Admit(&torn)) return -1;
  const std::size_t begin = static_cast<std::size_t>(page) * d.page_size;
  const std::size_t n = torn ? d.page_size / 2U : d.page_size;
  std::fill_n(self.bytes_.begin() + static_cast<std::ptrdiff_t>(begin), n, std::uint8_t{0xFF});
  return torn ? -1 : 0;
}

}  // namespace beckon::port::host

namespace beckon::port {

// The host's model-image region: an emulated flash that lives as long as the process.
StorageDevice* DefaultStorage() {
  static host::EmulatedFlash flash(kDefaultStoragePageBytes, kDefaultStoragePages, 4);
  return &flash.device();
}

}  // namespace beckon::port
