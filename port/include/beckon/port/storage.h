#pragma once
// The storage interface for the model image: a region of page-erasable memory (NOR flash, an
// EEPROM emulation, a file standing in for one), littlefs-style: a struct of callbacks with an
// opaque context, owned by the caller, passed to whoever stores on it (beckon/model_store.h).
//
// Flash semantics, which every device must honour and every user must assume:
//   - erase(page) sets every byte of the page to 0xFF;
//   - program() can only clear bits: the new content is old & data (so a byte is written once
//     per erase; programming 0xFF leaves it as it was);
//   - an operation cut off by a power loss may leave its range partly done (a torn write or
//     erase); the device does not promise anything about that range afterwards.
//
// No heap, no exceptions. Callbacks return 0 on success and a negative error code otherwise
// (the store, beckon/model_store.h, reports any failure as Status::kStorageError).

#include <cstddef>
#include <cstdint>

// Geometry of each backend's default region (DefaultStorage below): two slots of the
// production GNG engine's image (16,821 B with 100 nodes: 5 pages a slot, 40 KiB in all);
// beckon/model_store.h checks that it fits. A firmware that stores KnnEngine images (57,511 B
// with 512 entries: 15 pages a slot) defines BECKON_STORAGE_PAGES=30 or more; a GNG-only one
// reserves nothing for them.
#ifndef BECKON_STORAGE_PAGE_BYTES
#define BECKON_STORAGE_PAGE_BYTES 4096
#endif
#ifndef BECKON_STORAGE_PAGES
#define BECKON_STORAGE_PAGES 10
#endif

namespace beckon::port {

inline constexpr std::uint32_t kDefaultStoragePageBytes = BECKON_STORAGE_PAGE_BYTES;
inline constexpr std::uint32_t kDefaultStoragePages = BECKON_STORAGE_PAGES;
static_assert(kDefaultStoragePageBytes >= 64 && kDefaultStoragePageBytes % 32 == 0, "pages hold whole program units");
static_assert(kDefaultStoragePages >= 2 && kDefaultStoragePages % 2 == 0, "two slots of whole pages");

struct StorageDevice {
  /// Opaque pointer for the callbacks (the device object).
  void* context = nullptr;
  /// Bytes per erase page, > 0 and a multiple of program_size.
  std::uint32_t page_size = 0;
  /// Number of pages in the region; addresses run from 0 to page_size * page_count - 1.
  std::uint32_t page_count = 0;
  /// Program granularity in bytes (1, 2, 4, 8, 16 or 32): program() addresses and lengths
  /// are multiples of it.
  std::uint32_t program_size = 1;

  /// Reads size bytes at address addr into out. addr + size <= the region size.
  int (*read)(const StorageDevice& device, std::uint32_t addr, std::uint8_t* out, std::uint32_t size) = nullptr;
  /// Programs size bytes at addr (old & data). addr and size are multiples of program_size,
  /// and [addr, addr + size) lies inside one page.
  int (*program)(const StorageDevice& device, std::uint32_t addr, const std::uint8_t* data, std::uint32_t size) = nullptr;
  /// Erases one page (every byte 0xFF). page < page_count.
  int (*erase)(const StorageDevice& device, std::uint32_t page) = nullptr;

  std::uint32_t size_bytes() const { return page_size * page_count; }
};

/// The backend's region for the model image: kDefaultStoragePages pages of
/// kDefaultStoragePageBytes, program_size 4. Each backend defines it: port/host an in-memory
/// emulated flash (port/host/emulated_flash.h), mps2_an386 a RAM region with flash semantics
/// (port/mps2_an386/flash_storage.cc). Same object on every call; its content survives as
/// long as the process (host) or the power (target). Not thread-safe.
StorageDevice* DefaultStorage();

}  // namespace beckon::port
