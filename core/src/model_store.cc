#include "beckon/model_store.h"

#include "beckon/port/port.h"

namespace beckon {
namespace {

constexpr std::size_t kHeaderCrcAt = kSlotHeaderBytes - 4U;
constexpr std::uint32_t kMaxProgramSize = 32;
constexpr std::uint32_t kChunkBytes = 64;  // read chunk for payload CRCs and read-back

void Put32(std::uint8_t* p, std::uint32_t v) {
  for (unsigned k = 0; k < 4U; ++k) p[k] = static_cast<std::uint8_t>(v >> (8U * k));
}

std::uint32_t Get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (unsigned k = 0; k < 4U; ++k) v |= static_cast<std::uint32_t>(p[k]) << (8U * k);
  return v;
}

// Every storage failure is one Status; the port's log says which step it was.
Status Failed(const char* what) {
  port::Log(what);
  return Status::kStorageError;
}

Status Read(const port::StorageDevice& d, std::uint32_t addr, std::uint8_t* out, std::uint32_t size) {
  return d.read(d, addr, out, size) == 0 ? Status::kOk : Failed("store: read failed");
}

constexpr const char* kProgramFailed = "store: program failed";
constexpr const char* kReadBackDiffers = "store: read-back differs";

// Programs data[0, size) at addr (program-aligned), splitting at page ends and padding the
// last unit with 0xFF (which programs nothing).
Status Program(const port::StorageDevice& d, std::uint32_t addr, const std::uint8_t* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const std::uint32_t page_end = (addr / d.page_size + 1U) * d.page_size;
    std::size_t n = size - done;
    if (n > page_end - addr) n = page_end - addr;
    n -= n % d.program_size;
    if (n > 0U) {
      if (d.program(d, addr, data + done, static_cast<std::uint32_t>(n)) != 0) return Failed(kProgramFailed);
    } else {  // fewer than program_size bytes left
      std::uint8_t unit[kMaxProgramSize];
      n = size - done;
      for (std::uint32_t k = 0; k < d.program_size; ++k) unit[k] = k < n ? data[done + k] : 0xFFU;
      if (d.program(d, addr, unit, d.program_size) != 0) return Failed(kProgramFailed);
    }
    done += n;
    addr += static_cast<std::uint32_t>(n);
  }
  return Status::kOk;
}

}  // namespace

Status ModelStore::Init(const port::StorageDevice* device) {
  if (device == nullptr || device->read == nullptr || device->program == nullptr || device->erase == nullptr) {
    return Status::kInvalidConfig;
  }
  const std::uint32_t p = device->program_size;
  const bool unit_ok = p == 1U || p == 2U || p == 4U || p == 8U || p == 16U || p == 32U;
  if (!unit_ok || device->page_count < 2U || device->page_size < 64U || device->page_size % p != 0U) {
    return Status::kInvalidConfig;
  }
  if (static_cast<std::uint64_t>(device->page_size) * device->page_count > 0xFFFFFFFFULL) return Status::kInvalidConfig;
  device_ = device;
  return Status::kOk;
}

std::size_t ModelStore::slot_capacity() const {
  if (device_ == nullptr) return 0;
  return static_cast<std::size_t>(device_->page_count / 2U) * device_->page_size - kSlotHeaderBytes;
}

std::uint32_t ModelStore::slot_base(std::size_t slot) const {
  return static_cast<std::uint32_t>(slot) * (device_->page_count / 2U) * device_->page_size;
}

bool ModelStore::Newer(const SlotInfo& a, const SlotInfo& b) {
  if (!a.valid) return false;
  if (!b.valid) return true;
  return static_cast<std::int32_t>(a.sequence - b.sequence) > 0;
}

Status ModelStore::Inspect(std::size_t slot, SlotInfo* info) const {
  *info = SlotInfo{};
  if (device_ == nullptr || slot > 1U) return Status::kInvalidConfig;
  const port::StorageDevice& d = *device_;
  const std::uint32_t base = slot_base(slot);
  std::uint8_t header[kSlotHeaderBytes];
  BECKON_TRY(Read(d, base, header, sizeof header));
  if (Get32(header) != kSlotMagic || Get32(header + kHeaderCrcAt) != Crc32(header, kHeaderCrcAt)) return Status::kOk;
  const std::uint32_t length = Get32(header + 8);
  if (length == 0U || length > slot_capacity()) return Status::kOk;
  std::uint32_t crc = 0;
  std::uint8_t chunk[kChunkBytes];
  for (std::uint32_t done = 0; done < length;) {
    const std::uint32_t n = length - done < kChunkBytes ? length - done : kChunkBytes;
    BECKON_TRY(Read(d, base + static_cast<std::uint32_t>(kSlotHeaderBytes) + done, chunk, n));
    crc = Crc32Update(crc, chunk, n);
    done += n;
  }
  if (crc != Get32(header + 12)) return Status::kOk;
  info->valid = true;
  info->sequence = Get32(header + 4);
  info->length = length;
  info->crc = crc;
  return Status::kOk;
}

Status ModelStore::Save(const std::uint8_t* image, std::size_t size) {
  if (device_ == nullptr || image == nullptr || size == 0U) return Status::kInvalidConfig;
  if (size > slot_capacity()) return Status::kCapacityExhausted;
  const port::StorageDevice& d = *device_;
  SlotInfo info[2];
  BECKON_TRY(Inspect(0, &info[0]));
  BECKON_TRY(Inspect(1, &info[1]));
  const std::size_t newest = Newer(info[1], info[0]) ? 1U : 0U;
  const std::size_t target = info[newest].valid ? 1U - newest : 0U;
  const std::uint32_t sequence = info[newest].valid ? info[newest].sequence + 1U : 1U;
  const std::uint32_t base = slot_base(target);
  const auto length = static_cast<std::uint32_t>(size);

  // 1. Erase what the new image needs. 2. The payload. 3. The header, last.
  const std::uint32_t pages = (static_cast<std::uint32_t>(kSlotHeaderBytes) + length + d.page_size - 1U) / d.page_size;
  for (std::uint32_t p = 0; p < pages; ++p) {
    if (d.erase(d, base / d.page_size + p) != 0) return Failed("store: erase failed");
  }
  BECKON_TRY(Program(d, base + static_cast<std::uint32_t>(kSlotHeaderBytes), image, size));
  std::uint8_t header[kSlotHeaderBytes];
  for (std::uint8_t& b : header) b = 0xFFU;
  Put32(header, kSlotMagic);
  Put32(header + 4, sequence);
  Put32(header + 8, length);
  Put32(header + 12, Crc32(image, size));
  Put32(header + kHeaderCrcAt, Crc32(header, kHeaderCrcAt));
  BECKON_TRY(Program(d, base, header, sizeof header));

  // 4. Read back: the slot must now be the newest valid one and hold exactly the image.
  SlotInfo written;
  BECKON_TRY(Inspect(target, &written));
  if (!written.valid || written.sequence != sequence || written.length != length) return Failed(kReadBackDiffers);
  std::uint8_t chunk[kChunkBytes];
  for (std::uint32_t done = 0; done < length;) {
    const std::uint32_t n = length - done < kChunkBytes ? length - done : kChunkBytes;
    BECKON_TRY(Read(d, base + static_cast<std::uint32_t>(kSlotHeaderBytes) + done, chunk, n));
    for (std::uint32_t k = 0; k < n; ++k) {
      if (chunk[k] != image[done + k]) return Failed(kReadBackDiffers);
    }
    done += n;
  }
  return Status::kOk;
}

Status ModelStore::ReadSlot(std::size_t slot, const SlotInfo& info, std::uint8_t* buffer, std::size_t capacity,
                            std::size_t* size) const {
  if (buffer == nullptr || info.length > capacity) return Status::kBufferTooSmall;
  BECKON_TRY(Read(*device_, slot_base(slot) + static_cast<std::uint32_t>(kSlotHeaderBytes), buffer, info.length));
  // Inspect checked the slot; check the copy too (a device read may be flaky).
  if (Crc32(buffer, info.length) != info.crc) return Failed("store: copy fails its CRC");
  *size = info.length;
  return Status::kOk;
}

Status ModelStore::Load(std::uint8_t* buffer, std::size_t capacity, std::size_t* size) {
  SlotInfo info[2];
  BECKON_TRY(Inspect(0, &info[0]));
  BECKON_TRY(Inspect(1, &info[1]));
  const std::size_t newest = Newer(info[1], info[0]) ? 1U : 0U;
  if (!info[newest].valid) return Status::kNoStoredModel;
  return ReadSlot(newest, info[newest], buffer, capacity, size);
}

}  // namespace beckon
