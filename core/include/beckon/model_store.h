#pragma once
// Power-safe storage of model images: two slots on a page-erasable device
// (beckon/port/storage.h), so a save cut off at any point never loses the last good model.
//
//   device: [ slot 0: pages 0 .. n/2-1 ][ slot 1: pages n/2 .. n-1 ]
//   slot:   [ header, 32 bytes ][ payload: the model image ][ stale bytes ]
//
// Slot header, little endian: u32 magic "BKSL", u32 sequence number, u32 payload length,
// u32 CRC-32 of the payload, 12 reserved bytes (0xFF, left erased), u32 CRC-32 of the first
// 28 header bytes.
//
// Save writes to the slot that does not hold the newest valid image: it erases the pages it
// needs, programs the payload, programs the header last (so a slot with a valid header was
// written completely), then reads the slot back. Load takes the valid slot with the highest
// sequence number (serial-number arithmetic: it survives wrap-around). A slot is valid when
// its magic, header CRC, length and payload CRC all check. A torn erase or write can only hit
// the slot being written, which never holds the newest image; so after any power cut, Load
// finds the image of the last completed Save, or the one being saved if the cut came after its
// header was complete.
//
// No heap; stack: under 200 bytes per call. Cost: Save O(image) device writes plus reads of
// both slots; Load O(both slots) reads.

#include <cstddef>
#include <cstdint>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/port/storage.h"
#include "beckon/status.h"

namespace beckon {

inline constexpr std::uint32_t kSlotMagic = 0x4C534B42U;  // "BKSL" as bytes
inline constexpr std::size_t kSlotHeaderBytes = 32;

/// Payload bytes a slot of the default region holds.
inline constexpr std::size_t kDefaultSlotCapacity =
    static_cast<std::size_t>(port::kDefaultStoragePages / 2U) * port::kDefaultStoragePageBytes - kSlotHeaderBytes;

/// Whether a slot of the default region holds a Model's image. Only the GNG engine's is
/// required here: a GNG-only firmware must not reserve flash for kNN images. A firmware that
/// stores kNN models asserts its own: static_assert(FitsDefaultSlot<KnnModel<kKnnCapacity>>()).
template <class Model>
constexpr bool FitsDefaultSlot() {
  return kDefaultSlotCapacity >= ModelImageCapacity<Model>();
}
static_assert(FitsDefaultSlot<GngModel<kMaxNodes>>(),
              "the default storage region must hold two slots of the GNG engine's image: raise BECKON_STORAGE_PAGES");

/// What a slot holds.
struct SlotInfo {
  bool valid = false;
  std::uint32_t sequence = 0;
  std::uint32_t length = 0;  ///< payload bytes
  std::uint32_t crc = 0;     ///< CRC-32 of the payload
};

class ModelStore {
 public:
  /// Binds the store to a device (not owned; it must outlive the store). kInvalidConfig if a
  /// callback is missing, page_count < 2, program_size is not 1, 2, 4, 8, 16 or 32, or
  /// page_size is not a multiple of it. Reads nothing.
  Status Init(const port::StorageDevice* device);

  /// Payload bytes one slot holds (0 before Init).
  std::size_t slot_capacity() const;

  /// Stores image[0, size) in the older slot. kCapacityExhausted if it does not fit (nothing
  /// is written), kInvalidConfig before Init or for an empty image, kStorageError if the
  /// device fails or the read-back differs (the newest valid image is then still the
  /// previous one).
  Status Save(const std::uint8_t* image, std::size_t size);

  /// Copies the newest valid image into buffer. kNoStoredModel if no slot is valid,
  /// kBufferTooSmall if it does not fit capacity, kStorageError on a device failure.
  Status Load(std::uint8_t* buffer, std::size_t capacity, std::size_t* size);

  /// Header and payload check of slot 0 or 1. kStorageError on a device failure.
  Status Inspect(std::size_t slot, SlotInfo* info) const;

  /// Saves an engine: SaveModelImage into buffer (caller-owned scratch of at least
  /// ModelImageCapacity<Model>() bytes, e.g. a static), then Save.
  template <class Model>
  Status SaveEngine(const Engine<Model>& engine, std::uint8_t* buffer, std::size_t capacity) {
    std::size_t size = 0;
    BECKON_TRY(SaveModelImage(engine, buffer, capacity, &size));
    return Save(buffer, size);
  }

  /// Loads the newest slot whose image LoadModelImage accepts, newest first: a valid slot
  /// the engine refuses (a config mismatch after a firmware update, say) falls back to the
  /// other. kNoStoredModel if no slot is valid; otherwise the newest slot's refusal.
  /// On any error the engine is unchanged.
  template <class Model>
  Status LoadEngine(Engine<Model>& engine, std::uint8_t* buffer, std::size_t capacity) {
    return LoadEngineWith(engine, static_cast<Vocabulary*>(nullptr), buffer, capacity);
  }

  /// SaveEngine with the vocabulary the engine was taught (a version 7 image).
  template <class Model, std::size_t kCap>
  Status SaveEngine(const Engine<Model>& engine, const BasicVocabulary<kCap>& vocabulary, std::uint8_t* buffer,
                    std::size_t capacity) {
    std::size_t size = 0;
    BECKON_TRY(SaveModelImage(engine, vocabulary, buffer, capacity, &size));
    return Save(buffer, size);
  }

  /// LoadEngine that also gives the image's vocabulary (the paper's three from an image
  /// without one; kVocabularyFull beyond kCap). On any error neither changes.
  template <class Model, std::size_t kCap>
  Status LoadEngine(Engine<Model>& engine, BasicVocabulary<kCap>* vocabulary, std::uint8_t* buffer, std::size_t capacity) {
    return LoadEngineWith(engine, vocabulary, buffer, capacity);
  }

  /// True if a is valid and newer than b (or b is invalid).
  static bool Newer(const SlotInfo& a, const SlotInfo& b);

 private:
  template <class Model, class V>
  Status LoadEngineWith(Engine<Model>& engine, V* vocabulary, std::uint8_t* buffer, std::size_t capacity) {
    std::size_t order[2] = {0, 1};
    SlotInfo info[2];
    BECKON_TRY(Inspect(0, &info[0]));
    BECKON_TRY(Inspect(1, &info[1]));
    if (Newer(info[1], info[0])) {
      order[0] = 1;
      order[1] = 0;
    }
    Status first = Status::kNoStoredModel;
    for (std::size_t slot : order) {
      if (!info[slot].valid) continue;
      std::size_t size = 0;
      Status s = ReadSlot(slot, info[slot], buffer, capacity, &size);
      if (s == Status::kOk) s = vocabulary == nullptr ? LoadModelImage(engine, buffer, size)
                                                      : LoadModelImage(engine, buffer, size, vocabulary);
      if (s == Status::kOk) return s;
      if (first == Status::kNoStoredModel) first = s;
    }
    return first;
  }

  std::uint32_t slot_base(std::size_t slot) const;
  Status ReadSlot(std::size_t slot, const SlotInfo& info, std::uint8_t* buffer, std::size_t capacity,
                  std::size_t* size) const;

  const port::StorageDevice* device_ = nullptr;
};

}  // namespace beckon
