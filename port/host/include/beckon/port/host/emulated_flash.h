#pragma once
// An in-memory NOR flash for tests and the host's DefaultStorage(): erase sets a page to
// 0xFF, program ANDs the data in (it can only clear bits), and faults can be injected:
//
//   - CutPowerAfter(n): the next n program / erase operations complete, the one after is torn
//     (programs the first half of its bytes, or erases the first half of its page) and every
//     operation after it fails (returns -1) until RestorePower(), as after a power cut;
//   - FlipBit(addr, bit): bit rot or a stray write;
//   - misuse counters: programs that tried to raise a 0 bit (a store bug: it programmed
//     without erasing), and accesses out of range or misaligned (rejected with -2).
//
// Host only (it uses std::vector); not thread-safe.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "beckon/port/storage.h"

namespace beckon::port::host {

class EmulatedFlash {
 public:
  /// A region of page_count pages of page_size bytes, all erased (0xFF).
  /// Preconditions: page_size a multiple of program_size, both > 0.
  EmulatedFlash(std::uint32_t page_size, std::uint32_t page_count, std::uint32_t program_size = 4);
  EmulatedFlash(const EmulatedFlash&) = delete;
  EmulatedFlash& operator=(const EmulatedFlash&) = delete;

  /// The device view (its context points at this object).
  StorageDevice& device() { return device_; }

  /// The raw content, for inspection and for corrupting it in tests.
  std::vector<std::uint8_t>& bytes() { return bytes_; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  /// Power is cut during the (n + 1)-th program or erase from now (see above).
  void CutPowerAfter(std::uint64_t n);
  /// Power is back: operations work again, no cut is armed.
  void RestorePower();
  bool power_lost() const { return power_lost_; }
  /// Inverts one bit (addr < size, bit < 8).
  void FlipBit(std::uint32_t addr, unsigned bit);
  /// Sets the whole region to 0xFF without counting operations.
  void EraseAll();

  std::uint64_t programs() const { return programs_; }
  std::uint64_t erases() const { return erases_; }
  /// Program and erase operations attempted (completed, torn or refused).
  std::uint64_t writes() const { return programs_ + erases_; }
  std::uint64_t reads() const { return reads_; }
  /// Bytes programmed with a 1 where the flash held a 0 (programming without erasing).
  std::uint64_t overwrites() const { return overwrites_; }
  /// Calls refused for a bad address, length or alignment.
  std::uint64_t misuses() const { return misuses_; }

 private:
  static int Read(const StorageDevice& d, std::uint32_t addr, std::uint8_t* out, std::uint32_t size);
  static int Program(const StorageDevice& d, std::uint32_t addr, const std::uint8_t* data, std::uint32_t size);
  static int Erase(const StorageDevice& d, std::uint32_t page);
  // True if the operation may run; *torn when it is the one the power cut interrupts.
  bool Admit(bool* torn);

  StorageDevice device_;
  std::vector<std::uint8_t> bytes_;
  bool cut_armed_ = false;
  std::uint64_t cut_left_ = 0;
  bool power_lost_ = false;
  std::uint64_t programs_ = 0;
  std::uint64_t erases_ = 0;
  std::uint64_t reads_ = 0;
  std::uint64_t overwrites_ = 0;
  std::uint64_t misuses_ = 0;
};

}  // namespace beckon::port::host
