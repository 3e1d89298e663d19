#pragma once
// The model image: everything an engine has learned, as a versioned, checksummed byte image,
// so that a robot keeps what it learned across power cycles (issue 5).
//
//   Engine --SaveModelImage--> bytes --(flash, file, wire)--> bytes --LoadModelImage--> Engine
//
// What is in it: the engine config (field by field) and its ConfigHash, the PRNG state, and
// the model. GNG: the input counter, the node count, and for every slot (alive or not) the
// alive flag, last reward, weight, accumulated error, action pose, step length and search
// state, then the triangular edge-age matrix. kNN: the entry count and, per stored entry,
// its last reward, descriptor, action pose, step length and search state.
//
// What is not in it: the frame window (it holds the last seconds of input, not something
// learned; Load leaves it as it is), the descriptor scratch, and a pending decision (Load
// drops it: a decision taken before the load is never rewarded into the loaded model).
//
// Byte layout, format version 7 (version 6 is the same without the vocabulary section). Every field is little endian, written byte by byte, so the
// host and a Cortex-M produce identical images; floats are their IEEE-754 bit patterns.
//
//   offset  size  field
//   0       4     magic "BKMI" (42 4B 4D 49)
//   4       2     format version (kModelImageVersion)
//   6       1     model kind: 1 = GNG (GngModel), 2 = kNN (KnnModel)
//   7       1     descriptor dimension (kDescriptorDim = 20)
//   8       4     model capacity (GNG slots / kNN entries)
//   12      4     image size in bytes, CRC included
//   16      4     ConfigHash of the config below
//   20      117   EngineConfig, field by field (kModelImageConfigBytes; model_image.cc)
//   137     16    PRNG state (u64), PRNG increment (u64)
//   153     ...   model section
//     GNG:  u32 inputs, u16 count, u32 clock, then per slot: u8 alive, u8 reward,
//           20 x f32 weight, f32 error, 3 x f32 pose (x, y, theta), f32 step, u8 search,
//           u32 stamp, u16 tried, 4 x i16 region (x_lo, x_hi, y_lo, y_hi); then
//           EdgeSlots(capacity) age bytes in EdgeIndex order (0xFF = no edge)
//     kNN:  u16 count, u32 clock, then per entry i < count: u8 reward, 20 x f32 descriptor,
//           3 x f32 pose, f32 step, u8 search, u32 stamp, u16 tried, 4 x i16 region
//   ...     vocabulary (version 7, issue 26): u8 count, then per gesture: key (24 bytes), title
//           (40 bytes), both NUL-terminated and NUL-padded, 3 x f32 goal (x, y, theta)
//   end-9   1     rejection (issue 10): 1 = a threshold is set, 0 = none (rejection off)
//   end-8   4     f32 rejection threshold, scaled descriptor units (all bits 0 when none)
//   end-4   4     CRC-32 (IEEE 802.3) of every byte before it
//
// Version 1 (before the learner options beyond the paper) still loads: its config is
// 84 bytes (no rule, spread, search, step factors, bounds or world), it has no clock and its
// slots have no step, search and stamp; it loads into an engine whose new learner fields are the defaults (the paper's
// rule), with every step = step_len, the search state derived from the last reward and
// every stamp and the clock 0.
// Version 2 (before issue 10) still loads: its config is 107 bytes (no descriptor frame: it
// loads into an engine with the sensor frame, the paper's), its slots have no tried record
// (spread kTaught came later: nothing was tried), it has no rejection section, and the
// engine it loads into has no threshold (rejection off, as the model was saved without one;
// a host that still has the pretraining data derives the default again, docs/model-image.md).
// Version 1 images load the same way.
// Version 3 (before the medium rules of algorithm.md §4) still loads: its config is 108 bytes (no
// medium rule: it loads into an engine with the default, kLinkedMean); the rest is as now.
// Versions 1 and 2 have no medium rule either.
// Version 4 (before the region search) still loads: its config is 109 bytes (no region_settle
// and region_widen: it loads into an engine with their defaults, which no older learner
// uses), its slots have no region (every entry's region is the whole world). Older versions
// load the same way.
// Version 6 (before the vocabulary, issue 26) still loads, as the paper's three gestures
// with Table I's goals; older versions load the same way.
// SaveModelImage with a vocabulary writes version 7; without one it writes version 6 (the
// paper's three), so an engine saved without a vocabulary gives the same bytes as before.
//
// Rewards are stored as the int8 value of beckon::Reward (FF = -1, 00, 01, 02 = unset).
//
// Loading validates everything before it writes anything (two passes over the buffer: validate,
// then apply), so on any error the engine is byte for byte what it was. Cost of either call:
// O(image size); stack: a few hundred bytes; no heap.

#include <cstddef>
#include <cstdint>

#include "beckon/config.h"
#include "beckon/engine.h"
#include "beckon/gng.h"
#include "beckon/internal/model_access.h"
#include "beckon/models.h"
#include "beckon/status.h"
#include "beckon/teacher.h"

namespace beckon {

inline constexpr std::uint32_t kModelImageMagic = 0x494D4B42U;  // "BKMI" as bytes
inline constexpr std::uint16_t kModelImageVersion = 7;
/// The version SaveModelImage writes without a vocabulary (no vocabulary section).
inline constexpr std::uint16_t kModelImagePaperVocabularyVersion = 6;
inline constexpr std::uint16_t kModelImageOldestVersion = 1;  ///< the oldest version Load reads
inline constexpr std::size_t kModelImageHeaderBytes = 20;
inline constexpr std::size_t kModelImageConfigBytes = 278;
inline constexpr std::size_t kModelImageRngBytes = 16;
inline constexpr std::size_t kModelImageCrcBytes = 4;
/// Header, config and PRNG: the bytes before the model section.
inline constexpr std::size_t kModelImagePreambleBytes =
    kModelImageHeaderBytes + kModelImageConfigBytes + kModelImageRngBytes;

namespace image {
inline constexpr std::size_t kGngSlotBytes = 1 + 1 + kDescriptorDim * 4 + 4 + 12 + 11 + 8;
inline constexpr std::size_t kKnnEntryBytes = 1 + kDescriptorDim * 4 + 12 + 11 + 8;
inline constexpr std::size_t kGestureBytes = kGestureKeyBytes + kGestureTitleBytes + 12;

/// The sizes that differ between format versions (kModelImageOldestVersion..kModelImageVersion).
struct Layout {
  std::size_t config_bytes;
  std::size_t gng_slot_bytes;
  std::size_t knn_entry_bytes;
  bool has_step;  ///< a u32 clock after the counts; slots carry f32 step, u8 search, u32 stamp
  bool has_tried;  ///< slots carry a u16 tried record after the stamp
  std::size_t rejection_bytes;  ///< the rejection section before the CRC (0: none)
  bool has_region;  ///< slots carry 4 x i16 region after the tried record
  bool has_statistics = false;  ///< the config carries the descriptor kind and its feature scaling
  bool has_vocabulary = false;  ///< a vocabulary section after the model section
  constexpr std::size_t preamble() const { return kModelImageHeaderBytes + config_bytes + kModelImageRngBytes; }
  constexpr std::size_t clock_bytes() const { return has_step ? 4U : 0U; }
  constexpr std::size_t vocabulary_bytes(std::size_t gestures) const {
    return has_vocabulary ? 1U + gestures * kGestureBytes : 0U;
  }
  /// Where the model section ends (the vocabulary section begins, if any).
  constexpr std::size_t gng_model_end(std::size_t capacity) const {
    return preamble() + 4 + 2 + clock_bytes() + capacity * gng_slot_bytes + EdgeSlots(capacity);
  }
  constexpr std::size_t knn_model_end(std::size_t count) const {
    return preamble() + 2 + clock_bytes() + count * knn_entry_bytes;
  }
  constexpr std::size_t gng_bytes(std::size_t capacity, std::size_t gestures = 0) const {
    return gng_model_end(capacity) + vocabulary_bytes(gestures) + rejection_bytes + kModelImageCrcBytes;
  }
  constexpr std::size_t knn_bytes(std::size_t count, std::size_t gestures = 0) const {
    return knn_model_end(count) + vocabulary_bytes(gestures) + rejection_bytes + kModelImageCrcBytes;
  }
};
inline constexpr std::size_t kRejectionBytes = 1 + 4;
inline constexpr Layout kLayoutV1{84, 1 + 1 + kDescriptorDim * 4 + 4 + 12, 1 + kDescriptorDim * 4 + 12, false, false, 0, false};
inline constexpr Layout kLayoutV2{107, kGngSlotBytes - 10, kKnnEntryBytes - 10, true, false, 0, false};
inline constexpr Layout kLayoutV3{108, kGngSlotBytes - 8, kKnnEntryBytes - 8, true, true, kRejectionBytes, false};
inline constexpr Layout kLayoutV4{109, kGngSlotBytes - 8, kKnnEntryBytes - 8, true, true, kRejectionBytes, false};
inline constexpr Layout kLayoutV5{117, kGngSlotBytes, kKnnEntryBytes, true, true, kRejectionBytes, true};
inline constexpr Layout kLayoutV6{kModelImageConfigBytes, kGngSlotBytes, kKnnEntryBytes, true, true, kRejectionBytes, true, true};
inline constexpr Layout kLayout{kModelImageConfigBytes, kGngSlotBytes, kKnnEntryBytes, true, true, kRejectionBytes, true, true, true};
static_assert(kLayout.preamble() == kModelImagePreambleBytes, "one preamble");

/// Exact size of a GNG image of a capacity saved without a vocabulary (version 6).
constexpr std::size_t GngImageBytes(std::size_t capacity) { return kLayoutV6.gng_bytes(capacity); }
/// Exact size of a GNG image of a capacity saved with a vocabulary of that many gestures.
constexpr std::size_t GngImageBytes(std::size_t capacity, std::size_t gestures) {
  return kLayout.gng_bytes(capacity, gestures);
}
/// Exact size of a kNN image holding count entries, saved without a vocabulary (version 6).
constexpr std::size_t KnnImageBytes(std::size_t count) { return kLayoutV6.knn_bytes(count); }
constexpr std::size_t KnnImageBytes(std::size_t count, std::size_t gestures) {
  return kLayout.knn_bytes(count, gestures);
}

template <class Model>
struct Traits;
template <std::size_t kCap>
struct Traits<GngModel<kCap>> {
  static constexpr std::size_t kMaxBytes = GngImageBytes(kCap, kMaxGestures);
};
template <std::size_t kCap>
struct Traits<KnnModel<kCap>> {
  static_assert(kCap <= 65535, "kNN images store the entry count as u16");
  static constexpr std::size_t kMaxBytes = KnnImageBytes(kCap, kMaxGestures);
};
}  // namespace image

/// Worst-case image size in bytes for Engine<Model>, a vocabulary of kMaxGestures included
/// (a GNG image saved without a vocabulary is GngImageBytes(capacity); a kNN image is smaller
/// until its memory is full). Use it to size a static buffer.
template <class Model>
constexpr std::size_t ModelImageCapacity() {
  return image::Traits<Model>::kMaxBytes;
}

/// Writes the engine's learned state to buffer[0, *size). kBufferTooSmall if capacity is
/// less than the image (nothing is written, *size unchanged). The engine is not changed.
/// Precondition: the engine was Init()ed. O(image size).
template <class Model>
Status SaveModelImage(const Engine<Model>& e, std::uint8_t* buffer, std::size_t capacity, std::size_t* size) {
  return image::Save(image::Access::View(e), nullptr, 0, buffer, capacity, size);
}

/// SaveModelImage with the vocabulary the engine was taught (version 7): a robot that learned
/// seven gestures keeps their keys, titles and goals with the model.
template <class Model, std::size_t kCap>
Status SaveModelImage(const Engine<Model>& e, const BasicVocabulary<kCap>& vocabulary, std::uint8_t* buffer,
                      std::size_t capacity, std::size_t* size) {
  return image::Save(image::Access::View(e), vocabulary.entries(), vocabulary.size(), buffer, capacity, size);
}

/// Replaces the engine's learned state with the image in buffer[0, size). Init the engine
/// with the config the image was saved with first: the image's config must equal the
/// engine's (kConfigMismatch otherwise). Validates the whole image first; on any error the
/// engine is unchanged, on success the pending decision is dropped and the window kept.
/// Errors, in the order checked: kTruncatedImage (shorter than 4 bytes, than the header, or
/// than its size field), kBadMagic, kBadVersion, kCorruptImage (size field too small, or
/// trailing bytes), kBadChecksum, kCorruptImage (kind or dimension byte), kWrongModelKind,
/// kCapacityMismatch, kImageBadCount (kNN count beyond capacity), kCorruptImage (size field
/// wrong for the kind), kUnsupportedFeature (the image's config needs a feature this build
/// left out: features.h), kConfigMismatch (the engine's config is not the image's as it
/// decodes: an older version's missing fields take their defaults, fields no unit of the
/// config uses are dropped), kCorruptImage (PRNG increment even), then the model
/// section: kImageNonFinite (NaN / Inf anywhere), kImageBadReward, kCorruptImage (an alive
/// flag not 0 / 1, a dead GNG slot with a non-zero weight or error, a weight or kNN entry
/// beyond max_abs_descriptor, an error outside [0, 1e30], a pose |x| or |y| above 1e15 or
/// theta outside [-pi, pi]: bounds no engine reaches, so a loaded model never overflows
/// later), kImageBadCount
/// (node count != alive slots), kImageBadEdge (an age above max_age but not 0xFF, or an
/// edge with a dead end; the triangular matrix makes edges symmetric by construction), then
/// a region (version 5) with lo > hi or a bound at -32768 gives kCorruptImage; then
/// the rejection section: kImageNonFinite (a NaN / Inf threshold), kCorruptImage (a flag not
/// 0 / 1, a negative threshold or one above kMaxRejectionThreshold, a non-zero threshold
/// without the flag). O(image size).
template <class Model>
Status LoadModelImage(Engine<Model>& e, const std::uint8_t* buffer, std::size_t size) {
  return image::Load(image::Access::View(e), buffer, size, nullptr);
}

/// LoadModelImage that also gives the image's vocabulary (an image before version 7: the
/// paper's three with Table I's goals). A vocabulary section (version 7) is validated as the
/// model is: kCorruptImage for a key or title not NUL-terminated and NUL-padded, empty or with
/// a character a key or title may not have, a duplicate key, or a goal outside turtlesim's
/// world (kImageNonFinite for a NaN / Inf goal); then kVocabularyFull when it has more
/// gestures than kCap (the firmware's BECKON_MAX_GESTURES). On any error neither the engine
/// nor *vocabulary changes.
template <class Model, std::size_t kCap>
Status LoadModelImage(Engine<Model>& e, const std::uint8_t* buffer, std::size_t size,
                      BasicVocabulary<kCap>* vocabulary) {
  if (vocabulary == nullptr) return image::Load(image::Access::View(e), buffer, size, nullptr);
  BasicVocabulary<kCap> got;
  const VocabularyView view = got.view();
  BECKON_TRY(image::Load(image::Access::View(e), buffer, size, &view));
  *vocabulary = got;
  return Status::kOk;
}

/// The config stored in a model image, validated (header, size, CRC, config fields), so a
/// tool can Init an engine to load it into. Does not validate the model section.
/// kUnsupportedFeature when it needs a feature this build left out (features.h).
Status ReadModelImageConfig(const std::uint8_t* buffer, std::size_t size, EngineConfig* config,
                            ModelKind* kind = nullptr, std::uint32_t* capacity = nullptr);

/// The vocabulary stored in a model image (header, size, CRC and the vocabulary section
/// checked; the model section is not): the paper's three for an image before version 7;
/// kVocabularyFull when it holds more than kCap gestures. A host reads it before it loads the
/// model, to know what the robot was taught.
Status ReadModelImageVocabulary(const std::uint8_t* buffer, std::size_t size, const VocabularyView& out);
template <std::size_t kCap>
Status ReadModelImageVocabulary(const std::uint8_t* buffer, std::size_t size, BasicVocabulary<kCap>* vocabulary) {
  BasicVocabulary<kCap> got;
  BECKON_TRY(ReadModelImageVocabulary(buffer, size, got.view()));
  *vocabulary = got;
  return Status::kOk;
}

/// CRC-32 of IEEE 802.3 / zlib / PNG (reflected polynomial 0xEDB88320, initial and final
/// XOR 0xFFFFFFFF): Crc32("123456789") == 0xCBF43926. Nibble table (64 bytes). O(n).
std::uint32_t Crc32(const std::uint8_t* data, std::size_t n);
/// Continues a CRC: Crc32Update(Crc32Update(0, a), b) == Crc32(a ++ b); Crc32Update(0, ..)
/// starts one. For streaming over storage.
std::uint32_t Crc32Update(std::uint32_t crc, const std::uint8_t* data, std::size_t n);

/// A hash over every EngineConfig field that shapes learning (all of them but the padding),
/// taken field by field over their little-endian encoding, so it is the same on every
/// platform and independent of struct layout. Equal configs give equal hashes.
std::uint32_t ConfigHash(const EngineConfig& c);

}  // namespace beckon
