#include "beckon/model_image.h"

#include <array>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "beckon/config_fields.h"
#include "beckon/math.h"
#include "beckon/port/port.h"

namespace beckon {
namespace {

// --- CRC-32 --------------------------------------------------------------------------------

constexpr std::uint32_t kCrcPolynomial = 0xEDB88320U;  // IEEE 802.3, reflected

constexpr std::array<std::uint32_t, 16> MakeNibbleTable() {
  std::array<std::uint32_t, 16> table{};
  for (std::uint32_t i = 0; i < 16U; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 4; ++k) c = (c >> 1U) ^ ((c & 1U) != 0U ? kCrcPolynomial : 0U);
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 16> kNibbleTable = MakeNibbleTable();

// --- little-endian byte codec --------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::uint8_t* out) : out_(out) {}
  void U8(std::uint8_t v) { out_[pos_++] = v; }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v));
    U8(static_cast<std::uint8_t>(v >> 8U));
  }
  void U32(std::uint32_t v) {
    for (unsigned s = 0; s < 32U; s += 8U) U8(static_cast<std::uint8_t>(v >> s));
  }
  void U64(std::uint64_t v) {
    for (unsigned s = 0; s < 64U; s += 8U) U8(static_cast<std::uint8_t>(v >> s));
  }
  void F32(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    U32(u);
  }
  std::size_t pos() const { return pos_; }
  std::uint8_t* at(std::size_t offset) const { return out_ + offset; }

 private:
  std::uint8_t* out_;
  std::size_t pos_ = 0;
};

// Reads at a position the caller has checked to lie inside the image.
class Reader {
 public:
  Reader(const std::uint8_t* in, std::size_t pos) : in_(in), pos_(pos) {}
  std::uint8_t U8() { return in_[pos_++]; }
  std::uint16_t U16() {
    const auto lo = static_cast<std::uint16_t>(U8());
    return static_cast<std::uint16_t>(lo | static_cast<std::uint16_t>(U8() << 8U));
  }
  std::uint32_t U32() {
    std::uint32_t v = 0;
    for (unsigned s = 0; s < 32U; s += 8U) v |= static_cast<std::uint32_t>(U8()) << s;
    return v;
  }
  std::uint64_t U64() {
    std::uint64_t v = 0;
    for (unsigned s = 0; s < 64U; s += 8U) v |= static_cast<std::uint64_t>(U8()) << s;
    return v;
  }
  float F32() {
    const std::uint32_t u = U32();
    float f = 0.0F;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
  void Skip(std::size_t n) { pos_ += n; }
  std::size_t pos() const { return pos_; }

 private:
  const std::uint8_t* in_;
  std::size_t pos_;
};

std::uint32_t Load32(const std::uint8_t* p) { return Reader(p, 0).U32(); }

// --- the config, field by field ------------------------------------------------------------

// The learner fields version 1 did not have, as a version 1 image decodes them: the paper's
// rule, no spread, random search, fixed steps, no world bound.
LearnerConfig WithVersion1Defaults(LearnerConfig l) {
  const LearnerConfig defaults;
  l.rule = defaults.rule;
  l.spread = defaults.spread;
  l.search = defaults.search;
  l.step_growth = defaults.step_growth;
  l.step_shrink = defaults.step_shrink;
  l.step_min = l.step_len < defaults.step_min ? l.step_len : defaults.step_min;
  l.step_max = l.step_len > defaults.step_max ? l.step_len : defaults.step_max;
  l.world_half_extent = defaults.world_half_extent;
  return l;
}

// One config field on the wire, by its type: floats as F32, lambda as U32, counts as U8,
// bools and enums as one byte.
void Put(Writer& w, float v) { w.F32(v); }
void Put(Writer& w, std::uint32_t v) { w.U32(v); }
void Put(Writer& w, std::uint8_t v) { w.U8(v); }
void Put(Writer& w, bool v) { w.U8(v ? 1U : 0U); }
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
void Put(Writer& w, E v) {
  w.U8(static_cast<std::uint8_t>(v));
}
// ...and back; *ok turns false for a bool byte above 1 or an enum byte above `last`.
void Get(Reader& r, float* v, int /*last*/, bool* /*ok*/) { *v = r.F32(); }
void Get(Reader& r, std::uint32_t* v, int /*last*/, bool* /*ok*/) { *v = r.U32(); }
void Get(Reader& r, std::uint8_t* v, int /*last*/, bool* /*ok*/) { *v = r.U8(); }
void Get(Reader& r, bool* v, int /*last*/, bool* ok) {
  const std::uint8_t b = r.U8();
  *ok = *ok && b <= 1U;
  *v = b == 1U;
}
template <class E>
void Get(Reader& r, E* v, E last, bool* ok) {
  const std::uint8_t b = r.U8();
  *ok = *ok && b <= static_cast<std::uint8_t>(last);
  *v = static_cast<E>(b);
}

// The fields, in order (config_fields.h): the current layout (Save, ConfigHash, CheckConfig;
// an older image is compared as it decodes).
void EncodeConfig(const EngineConfig& c, Writer& w) {
#define BECKON_PUT(path, last) Put(w, c.path);
  BECKON_CONFIG_FIELDS_V1(BECKON_PUT)
  BECKON_CONFIG_FIELDS_V2(BECKON_PUT)
  BECKON_CONFIG_FIELDS_V3(BECKON_PUT)
  BECKON_CONFIG_FIELDS_V4(BECKON_PUT)
  BECKON_CONFIG_FIELDS_V5(BECKON_PUT)
#if BECKON_WITH_STATISTICS
  BECKON_CONFIG_FIELDS_V6(BECKON_PUT)
#else
  Put(w, c.descriptor.kind);  // and the feature scaling this engine does not have: zeros
  for (std::size_t k = 0; k < 2 * kDescriptorDim; ++k) w.F32(0.0F);
#endif
#undef BECKON_PUT
}

// Decodes what EncodeConfig wrote. kCorruptImage for a bool or enum byte out of range, or a
// config that fails Validate().
Status DecodeConfig(Reader& r, EngineConfig* out, const image::Layout& layout) {
  EngineConfig c;
  bool ok = true;
#define BECKON_GET(path, last) Get(r, &c.path, last, &ok);
  BECKON_CONFIG_FIELDS_V1(BECKON_GET)
  if (layout.has_step) {
    BECKON_CONFIG_FIELDS_V2(BECKON_GET)
  } else {
    c.learner = WithVersion1Defaults(c.learner);
  }
  if (layout.config_bytes >= image::kLayoutV3.config_bytes) {
    BECKON_CONFIG_FIELDS_V3(BECKON_GET)
  }
  if (layout.config_bytes >= image::kLayoutV4.config_bytes) {
    BECKON_CONFIG_FIELDS_V4(BECKON_GET)
  }
  if (layout.has_region) {
    BECKON_CONFIG_FIELDS_V5(BECKON_GET)
  }
  if (layout.has_statistics) {
#if BECKON_WITH_STATISTICS
    BECKON_CONFIG_FIELDS_V6(BECKON_GET)
#else
    Get(r, &c.descriptor.kind, DescriptorKind::kStatistics, &ok);
    for (std::size_t k = 0; k < 2 * kDescriptorDim; ++k) {
      const std::uint32_t bits = r.U32();  // read whatever ok is: the fields after must line up
      // No scaling here: zeros, unless the image needs the statistics descriptor (Validate
      // then says kUnsupportedFeature).
      ok = ok && (bits == 0U || c.descriptor.kind == DescriptorKind::kStatistics);
    }
#endif
  }
#undef BECKON_GET
  if (!ok) return Status::kCorruptImage;
  // Fields a unit does not use (the region search's heading and step factors, which images
  // before the learner seam kept) are dropped: the model is the same without them.
  c.learner = WithoutUnusedFields(c.learner);
  const Status valid = c.Validate();
  if (valid == Status::kUnsupportedFeature) return valid;  // a feature this build left out
  if (valid != Status::kOk) return Status::kCorruptImage;
  *out = c;
  return Status::kOk;
}

// --- header --------------------------------------------------------------------------------

constexpr std::size_t kOffsetVersion = 4;
constexpr std::size_t kOffsetKind = 6;
constexpr std::size_t kOffsetDim = 7;
constexpr std::size_t kOffsetCapacity = 8;
constexpr std::size_t kOffsetSize = 12;
constexpr std::size_t kOffsetHash = 16;
constexpr std::size_t kOffsetConfig = kModelImageHeaderBytes;
// The smallest image of any kind and version: an empty version 1 kNN memory.
constexpr std::size_t kMinImageBytes = image::kLayoutV1.knn_bytes(0);
static_assert(image::kLayoutV1.knn_bytes(0) < image::kLayout.knn_bytes(0), "version 1 images are smaller");
static_assert(image::GngImageBytes(2) > kMinImageBytes, "a GNG image is never the smallest");

struct Header {
  ModelKind kind;
  std::uint32_t capacity;
  std::uint32_t size;  // declared image size
  const image::Layout* layout;
  std::size_t vocabulary_at = 0;  // version 7: where the vocabulary section starts
  std::size_t gestures = 0;       // version 7: its gesture count
  std::size_t rng_at() const { return kOffsetConfig + layout->config_bytes; }
  std::size_t model_at() const { return layout->preamble(); }
};

// The checks every image passes before its content is looked at: magic, version, size, CRC,
// dimension and kind byte.
Status CheckHeader(const std::uint8_t* b, std::size_t size, Header* h) {
  if (b == nullptr || size < 4U) return Status::kTruncatedImage;
  if (Load32(b) != kModelImageMagic) return Status::kBadMagic;
  if (size < kModelImageHeaderBytes) return Status::kTruncatedImage;
  Reader r(b, kOffsetVersion);
  const std::uint16_t version = r.U16();
  if (version < kModelImageOldestVersion || version > kModelImageVersion) return Status::kBadVersion;
  const image::Layout& layout = version == 1U   ? image::kLayoutV1
                               : version == 2U ? image::kLayoutV2
                               : version == 3U ? image::kLayoutV3
                               : version == 4U ? image::kLayoutV4
                               : version == 5U ? image::kLayoutV5
                               : version == 6U ? image::kLayoutV6
                                               : image::kLayout;
  const std::uint32_t declared = Load32(b + kOffsetSize);
  if (declared < layout.knn_bytes(0)) return Status::kCorruptImage;
  if (size < declared) return Status::kTruncatedImage;
  if (size > declared) return Status::kCorruptImage;  // trailing bytes
  const std::size_t body = declared - kModelImageCrcBytes;
  if (Crc32(b, body) != Load32(b + body)) return Status::kBadChecksum;
  const std::uint8_t kind = b[kOffsetKind];
  if (kind != static_cast<std::uint8_t>(ModelKind::kGng) && kind != static_cast<std::uint8_t>(ModelKind::kKnn)) {
    return Status::kCorruptImage;
  }
  if (b[kOffsetDim] != kDescriptorDim) return Status::kCorruptImage;
  h->kind = static_cast<ModelKind>(kind);
  h->capacity = Load32(b + kOffsetCapacity);
  h->size = declared;
  h->layout = &layout;
  return Status::kOk;
}

// --- content checks ------------------------------------------------------------------------

bool ValidReward(std::uint8_t byte) {
  const auto r = static_cast<std::int8_t>(byte);
  return r >= -1 && r <= static_cast<std::int8_t>(Reward::kUnset);
}

std::uint32_t Bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Bounds no engine reaches (so a loaded model can never overflow to Inf later): an error
// grows by at most 20 * (2 * 1e6)^2 = 8e13 per input, a pose by at most 10 per decision.
constexpr float kMaxError = 1e30F;
constexpr float kMaxPoseCoordinate = 1e15F;

// A stored action pose: finite, |x|, |y| <= kMaxPoseCoordinate, theta in [-pi, pi]
// (WrapAngle's range, both ends allowed).
Status CheckPose(Reader& r) {
  const float x = r.F32();
  const float y = r.F32();
  const float theta = r.F32();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) return Status::kImageNonFinite;
  if (!(theta >= -kPi && theta <= kPi && std::fabs(x) <= kMaxPoseCoordinate && std::fabs(y) <= kMaxPoseCoordinate)) {
    return Status::kCorruptImage;
  }
  return Status::kOk;
}

// A stored descriptor: finite (kImageNonFinite); within +-bound when `bounded`, else every
// bit zero (kCorruptImage). Always reads all kDescriptorDim values.
Status CheckDescriptor(Reader& r, bool bounded, float bound) {
  bool finite = true;
  bool in_range = true;
  for (std::size_t k = 0; k < kDescriptorDim; ++k) {
    const float v = r.F32();
    finite = finite && std::isfinite(v);
    in_range = in_range && (bounded ? std::fabs(v) <= bound : Bits(v) == 0U);
  }
  if (!finite) return Status::kImageNonFinite;
  return in_range ? Status::kOk : Status::kCorruptImage;
}

// A stored step length: finite (kImageNonFinite) and in (0, 10] (kCorruptImage). The search
// byte that follows it takes any value (7-bit count, adoption flag); the stamp must not be
// beyond the clock (kCorruptImage); the tried record (version 3) is any set of the 16 cells.
// The region (version 5): lo <= hi on both axes, no bound below -kRegionUnits.
Status CheckStep(Reader& r, std::uint32_t clock, const image::Layout& layout) {
  const float step = r.F32();
  (void)r.U8();
  const std::uint32_t stamp = r.U32();
  if (layout.has_tried) (void)r.U16();
  bool region_ok = true;
  if (layout.has_region) {
    const auto x_lo = static_cast<std::int16_t>(r.U16());
    const auto x_hi = static_cast<std::int16_t>(r.U16());
    const auto y_lo = static_cast<std::int16_t>(r.U16());
    const auto y_hi = static_cast<std::int16_t>(r.U16());
    region_ok = x_lo >= -kRegionUnits && y_lo >= -kRegionUnits && x_lo <= x_hi && y_lo <= y_hi;
  }
  if (!std::isfinite(step)) return Status::kImageNonFinite;
  return step > 0.0F && step <= 10.0F && stamp <= clock && region_ok ? Status::kOk : Status::kCorruptImage;
}

Status ValidateGng(const image::ConstModelView& v, const std::uint8_t* b, const Header& h) {
  const GngConfig& g = v.config->gng;
  const float bound = v.config->max_abs_descriptor;
  const std::size_t slot_bytes = h.layout->gng_slot_bytes;
  Reader r(b, h.model_at());
  (void)r.U32();  // inputs: any value
  const std::uint16_t count = r.U16();
  const std::uint32_t clock = h.layout->has_step ? r.U32() : 0U;
  const std::size_t slots = r.pos();
  std::size_t alive = 0;
  Status content = Status::kOk;  // the first content error; non-finite values win
  auto note = [&content](Status s) {
    if (content == Status::kOk || s == Status::kImageNonFinite) content = s;
  };
  for (std::size_t i = 0; i < v.capacity; ++i) {
    const std::uint8_t flag = r.U8();
    if (flag > 1U) note(Status::kCorruptImage);
    alive += flag == 1U ? 1U : 0U;
    if (!ValidReward(r.U8())) note(Status::kImageBadReward);
    const Status w = CheckDescriptor(r, flag == 1U, bound);
    if (w != Status::kOk) note(w);
    const float error = r.F32();
    if (!std::isfinite(error)) {
      note(Status::kImageNonFinite);
    } else if (flag == 1U ? !(error >= 0.0F && error <= kMaxError) : Bits(error) != 0U) {
      note(Status::kCorruptImage);
    }
    const Status p = CheckPose(r);
    if (p != Status::kOk) note(p);
    if (h.layout->has_step) {
      const Status st = CheckStep(r, clock, *h.layout);
      if (st != Status::kOk) note(st);
    }
    if (content == Status::kImageNonFinite) return content;
  }
  if (content != Status::kOk) return content;
  if (count != alive || count > v.capacity) return Status::kImageBadCount;
  // Edges: ages within max_age, both ends alive. The matrix is triangular, so an edge is
  // symmetric by construction. Row hi holds (hi, 0) .. (hi, hi - 1) in EdgeIndex order.
  for (std::size_t hi = 1; hi < v.capacity; ++hi) {
    const bool hi_alive = b[slots + hi * slot_bytes] == 1U;
    for (std::size_t lo = 0; lo < hi; ++lo) {
      const std::uint8_t age = r.U8();
      if (age == kNoEdge) continue;
      if (age > g.max_age || !hi_alive || b[slots + lo * slot_bytes] != 1U) return Status::kImageBadEdge;
    }
  }
  return Status::kOk;
}

Status ValidateKnn(const image::ConstModelView& v, const std::uint8_t* b, const Header& h, std::size_t count) {
  const float bound = v.config->max_abs_descriptor;
  Reader r(b, h.model_at() + 2U);
  const std::uint32_t clock = h.layout->has_step ? r.U32() : 0U;
  for (std::size_t i = 0; i < count; ++i) {
    if (!ValidReward(r.U8())) return Status::kImageBadReward;
    BECKON_TRY(CheckDescriptor(r, true, bound));
    BECKON_TRY(CheckPose(r));
    if (h.layout->has_step) BECKON_TRY(CheckStep(r, clock, *h.layout));
  }
  return Status::kOk;
}

// The engine's config must be the image's, as the image decodes it: an older image's missing
// fields take their defaults, and fields no unit of the config uses are dropped
// (WithoutUnusedFields). kUnsupportedFeature when the image needs a feature this build lacks.
Status CheckConfig(const EngineConfig& engine, const std::uint8_t* b, const Header& h) {
  const std::size_t n = h.layout->config_bytes;
  if (Load32(b + kOffsetHash) != Crc32(b + kOffsetConfig, n)) return Status::kConfigMismatch;
  Reader r(b, kOffsetConfig);
  EngineConfig stored;
  const Status decoded = DecodeConfig(r, &stored, *h.layout);
  if (decoded == Status::kUnsupportedFeature) return decoded;
  if (decoded != Status::kOk) return Status::kConfigMismatch;  // no engine holds it
  std::uint8_t mine[kModelImageConfigBytes];
  std::uint8_t theirs[kModelImageConfigBytes];
  Writer a(mine);
  Writer c(theirs);
  EncodeConfig(engine, a);
  EncodeConfig(stored, c);
  return std::memcmp(mine, theirs, sizeof mine) == 0 ? Status::kOk : Status::kConfigMismatch;
}

// --- the rejection section (version 3) --------------------------------------------------

std::size_t RejectionAt(const Header& h) { return h.size - kModelImageCrcBytes - h.layout->rejection_bytes; }

// A flag 0 / 1 and a threshold: with the flag finite and in [0, kMaxRejectionThreshold],
// without it all bits 0 (one encoding per state, so a loaded image saves back identically).
Status ValidateRejection(const std::uint8_t* b, const Header& h) {
  if (h.layout->rejection_bytes == 0U) return Status::kOk;
  Reader r(b, RejectionAt(h));
  const std::uint8_t set = r.U8();
  const float threshold = r.F32();
  if (set > 1U) return Status::kCorruptImage;
  if (set == 0U) return Bits(threshold) == 0U ? Status::kOk : Status::kCorruptImage;
  if (!std::isfinite(threshold)) return Status::kImageNonFinite;
  return threshold >= 0.0F && threshold <= kMaxRejectionThreshold ? Status::kOk : Status::kCorruptImage;
}

// Older images have no threshold: the engine gets none (rejection off), as it was saved.
float ReadRejection(const std::uint8_t* b, const Header& h) {
  if (h.layout->rejection_bytes == 0U) return -1.0F;
  Reader r(b, RejectionAt(h));
  const bool set = r.U8() == 1U;
  const float threshold = r.F32();
  return set ? threshold : -1.0F;
}

void WriteRejection(Writer& w, float threshold) {
  const bool set = threshold >= 0.0F;
  w.U8(set ? 1U : 0U);
  w.F32(set ? threshold : 0.0F);
}

// --- the vocabulary section (version 7) ------------------------------------------------

// Where the model section of h's kind and capacity (kNN: knn_count entries) ends and, from
// version 7, the vocabulary's count there; checks the declared size against both.
Status LocateVocabulary(const std::uint8_t* b, Header* header, std::size_t knn_count) {
  Header& h = *header;
  const image::Layout& l = *h.layout;
  const bool gng = h.kind == ModelKind::kGng;
  const std::size_t end = gng ? l.gng_model_end(h.capacity) : l.knn_model_end(knn_count);
  const std::size_t none = gng ? l.gng_bytes(h.capacity) : l.knn_bytes(knn_count);  // 0 gestures
  h.vocabulary_at = end;
  h.gestures = 0;
  if (!l.has_vocabulary) return h.size == none ? Status::kOk : Status::kCorruptImage;
  if (h.size < none) return Status::kCorruptImage;
  h.gestures = b[end];
  return h.size == (gng ? l.gng_bytes(h.capacity, h.gestures) : l.knn_bytes(knn_count, h.gestures))
             ? Status::kOk
             : Status::kCorruptImage;
}

// A key or title field: NUL-terminated inside its bytes and NUL after it (one encoding per
// vocabulary, so a loaded image saves back identically).
bool CanonicalText(const std::uint8_t* p, std::size_t bytes) {
  std::size_t n = 0;
  while (n < bytes && p[n] != 0U) ++n;
  if (n == bytes) return false;
  for (std::size_t k = n; k < bytes; ++k) {
    if (p[k] != 0U) return false;
  }
  return true;
}

void ReadGesture(const std::uint8_t* b, std::size_t at, GestureInfo* g) {
  std::memcpy(g->key, b + at, kGestureKeyBytes);
  std::memcpy(g->title, b + at + kGestureKeyBytes, kGestureTitleBytes);
  Reader r(b, at + kGestureKeyBytes + kGestureTitleBytes);
  g->goal.x = r.F32();
  g->goal.y = r.F32();
  g->goal.theta = r.F32();
}

// Every gesture as Vocabulary::Add accepts it (against turtlesim's world), keys distinct.
Status ValidateVocabulary(const std::uint8_t* b, const Header& h) {
  const std::size_t first = h.vocabulary_at + 1U;
  for (std::size_t i = 0; i < h.gestures; ++i) {
    const std::size_t at = first + i * image::kGestureBytes;
    if (!CanonicalText(b + at, kGestureKeyBytes) || !CanonicalText(b + at + kGestureKeyBytes, kGestureTitleBytes)) {
      return Status::kCorruptImage;
    }
    GestureInfo g;
    ReadGesture(b, at, &g);
    if (!std::isfinite(g.goal.x) || !std::isfinite(g.goal.y) || !std::isfinite(g.goal.theta)) {
      return Status::kImageNonFinite;
    }
    if (vocabulary::Check(nullptr, 0, 1, g.key, g.title, g.goal, kTurtlesimHalfExtent) != Status::kOk) {
      return Status::kCorruptImage;
    }
    for (std::size_t j = 0; j < i; ++j) {  // padding is canonical: equal keys are equal bytes
      if (std::memcmp(b + first + j * image::kGestureBytes, b + at, kGestureKeyBytes) == 0) return Status::kCorruptImage;
    }
  }
  return Status::kOk;
}

// After ValidateVocabulary: the image's gestures, or the paper's three before version 7.
void ApplyVocabulary(const std::uint8_t* b, const Header& h, const VocabularyView& out) {
  *out.count = 0;
  if (!h.layout->has_vocabulary) {
    for (std::size_t g = 0; g < kPaperGestures; ++g) {
      const auto gesture = static_cast<Gesture>(g);
      const Status s = vocabulary::Add(out, GestureKey(gesture), GestureTitle(gesture), kTableIGoals[g], kTurtlesimHalfExtent);
      BECKON_DCHECK(s == Status::kOk);  // every vocabulary holds three
      (void)s;
    }
    return;
  }
  for (std::size_t i = 0; i < h.gestures; ++i) ReadGesture(b, h.vocabulary_at + 1U + i * image::kGestureBytes, &out.entries[i]);
  *out.count = static_cast<std::uint8_t>(h.gestures);
}

Status Validate(const image::ConstModelView& v, const std::uint8_t* b, std::size_t size, Header* header,
                std::size_t* knn_count, const VocabularyView* vocabulary) {
  Header& h = *header;
  BECKON_TRY(CheckHeader(b, size, &h));
  if (h.kind != v.kind) return Status::kWrongModelKind;
  if (h.capacity != v.capacity) return Status::kCapacityMismatch;
  std::size_t count = 0;
  if (v.kind == ModelKind::kKnn) {
    count = Reader(b, h.model_at()).U16();  // inside: h.size >= the layout's smallest image
    if (count > v.capacity) return Status::kImageBadCount;
  }
  BECKON_TRY(LocateVocabulary(b, &h, count));
  BECKON_TRY(CheckConfig(*v.config, b, h));
  Reader rng(b, h.rng_at());
  (void)rng.U64();
  if ((rng.U64() & 1U) == 0U) return Status::kCorruptImage;  // a PCG increment is odd
  *knn_count = count;
  BECKON_TRY(v.kind == ModelKind::kGng ? ValidateGng(v, b, h) : ValidateKnn(v, b, h, count));
  BECKON_TRY(ValidateVocabulary(b, h));
  BECKON_TRY(ValidateRejection(b, h));
  // Last, so that a well-formed image with too many gestures for this build has its own status.
  if (vocabulary != nullptr && h.gestures > vocabulary->capacity) return Status::kVocabularyFull;
  return Status::kOk;
}

// --- apply (after Validate) ----------------------------------------------------------------

void ReadDescriptor(Reader& r, Descriptor& d) {
  for (std::size_t k = 0; k < kDescriptorDim; ++k) d[static_cast<Eigen::Index>(k)] = r.F32();
}

void ReadPose(Reader& r, Pose& p) {
  p.x = r.F32();
  p.y = r.F32();
  p.theta = r.F32();
}

// Step, search, stamp, tried record and region of entry i: stored (versions 2 to 5), or what an
// older version implies: every step was step_len, a node whose last reward was -1 has been
// rejected once, no stamps, nothing tried, the whole world as the region.
// A unit this build left out has no state to read into: its fields are skipped (whatever an
// image holds there, no unit of a config this build accepts reads it).
void ReadStep(Reader& r, const image::ModelView& v, const Header& h, std::size_t i) {
  const ActionView& a = v.actions;
  float step = v.config->learner.step_len;
  std::uint8_t search = a.reward[i] == Reward::kBad ? 1U : 0U;
  std::uint32_t stamp = 0U;
  if (h.layout->has_step) {
    step = r.F32();
    search = r.U8();
    stamp = r.U32();
  }
  const std::uint16_t tried = h.layout->has_tried ? r.U16() : 0U;
  Region g = kWholeWorld;
  if (h.layout->has_region) {
    g.x_lo = static_cast<std::int16_t>(r.U16());
    g.x_hi = static_cast<std::int16_t>(r.U16());
    g.y_lo = static_cast<std::int16_t>(r.U16());
    g.y_hi = static_cast<std::int16_t>(r.U16());
  }
#if BECKON_WITH_STEPS
  a.step[i] = step;
#endif
#if BECKON_WITH_ALTERNATE
  a.rejections[i] = static_cast<std::uint8_t>(search & kRejectionMask);
#endif
#if BECKON_WITH_ADOPT
  a.adoption_refused[i] = (search & kAdoptionRefused) != 0U ? 1U : 0U;
#endif
#if BECKON_WITH_WALK
  a.stamp[i] = stamp;
#endif
#if BECKON_WITH_TAUGHT
  a.tried[i] = tried;
#endif
#if BECKON_WITH_REGION
  a.region[i] = g;
#endif
  (void)step;
  (void)search;
  (void)stamp;
  (void)tried;
  (void)g;
}

std::uint32_t ReadClock(Reader& r, const Header& h) { return h.layout->has_step ? r.U32() : 0U; }

// [walk] The table's clock (a build without the walk keeps none: the image holds 0).
void SetClock(const ActionView& a, std::uint32_t clock) {
#if BECKON_WITH_WALK
  *a.clock = clock;
#else
  (void)a;
  (void)clock;
#endif
}
std::uint32_t GetClock(const ConstActionView& a) {
#if BECKON_WITH_WALK
  return *a.clock;
#else
  (void)a;
  return 0U;
#endif
}

void Apply(const image::ModelView& v, const std::uint8_t* b, const Header& h, std::size_t knn_count) {
  const ActionView& a = v.actions;
  Reader rng(b, h.rng_at());
  const std::uint64_t state = rng.U64();
  v.rng->Restore(state, rng.U64());
  Reader r(b, h.model_at());
  if (v.kind == ModelKind::kGng) {
    const GngView& g = v.gng;
    *g.num_inputs = r.U32();
    *g.count = r.U16();
    SetClock(a, ReadClock(r, h));
    for (std::size_t i = 0; i < v.capacity; ++i) {
      g.alive[i] = r.U8();
      a.reward[i] = static_cast<Reward>(static_cast<std::int8_t>(r.U8()));
      Descriptor w;
      ReadDescriptor(r, w);
      gng::SetWeight(g, i, w);
      g.error[i] = r.F32();
      ReadPose(r, a.pose[i]);
      ReadStep(r, v, h, i);
    }
    for (std::size_t k = 0; k < EdgeSlots(v.capacity); ++k) g.age[k] = r.U8();
    gng::RebuildAdjacency(g);
    *v.nearest = Nearest{};
  } else {
    r.Skip(2U);
    SetClock(a, ReadClock(r, h));
    *v.knn_count = knn_count;
    for (std::size_t i = 0; i < v.capacity; ++i) {
      if (i < knn_count) {
        a.reward[i] = static_cast<Reward>(static_cast<std::int8_t>(r.U8()));
        ReadDescriptor(r, v.memory[i]);
        ReadPose(r, a.pose[i]);
        ReadStep(r, v, h, i);
      } else {  // not part of the model: the state Init leaves behind, theta0 = 0
        v.memory[i].setZero();
        LearnerConfig zero_heading = v.config->learner;
        zero_heading.init_heading = InitHeading::kZero;  // draws nothing
        Rng unused;
        actions::ResetEntry(a, i, zero_heading, unused);
      }
    }
  }
  *v.rejection = ReadRejection(b, h);
  *v.has_pending = false;
#if BECKON_WITH_SHOWN
  a.shown->set = false;  // transient: what the person saw before the image was saved
#endif
}

void WriteDescriptor(Writer& w, const Descriptor& d) {
  for (std::size_t k = 0; k < kDescriptorDim; ++k) w.F32(d[static_cast<Eigen::Index>(k)]);
}

void WritePose(Writer& w, const Pose& p) {
  w.F32(p.x);
  w.F32(p.y);
  w.F32(p.theta);
}

// Each unit's state, or what the entry's state is without the unit: every step step_len, no
// rejections counted, no adoption refused, no stamp, nothing tried, the whole world.
void WriteStep(Writer& w, const image::ConstModelView& v, std::size_t i) {
  const ConstActionView& a = v.actions;
  (void)a;
  (void)i;
#if BECKON_WITH_STEPS
  w.F32(a.step[i]);
#else
  w.F32(v.config->learner.step_len);
#endif
  unsigned search = 0U;
#if BECKON_WITH_ALTERNATE
  search |= a.rejections[i];
#endif
#if BECKON_WITH_ADOPT
  search |= a.adoption_refused[i] != 0U ? kAdoptionRefused : 0U;
#endif
  w.U8(static_cast<std::uint8_t>(search));
#if BECKON_WITH_WALK
  w.U32(a.stamp[i]);
#else
  w.U32(0U);
#endif
#if BECKON_WITH_TAUGHT
  w.U16(a.tried[i]);
#else
  w.U16(0U);
#endif
#if BECKON_WITH_REGION
  const Region& g = a.region[i];
#else
  const Region g = kWholeWorld;
#endif
  for (std::int16_t q : {g.x_lo, g.x_hi, g.y_lo, g.y_hi}) w.U16(static_cast<std::uint16_t>(q));
}

}  // namespace

std::uint32_t Crc32Update(std::uint32_t crc, const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    c = (c >> 4U) ^ kNibbleTable[c & 0xFU];
    c = (c >> 4U) ^ kNibbleTable[c & 0xFU];
  }
  return ~c;
}

std::uint32_t Crc32(const std::uint8_t* data, std::size_t n) { return Crc32Update(0U, data, n); }

std::uint32_t ConfigHash(const EngineConfig& c) {
  std::uint8_t bytes[kModelImageConfigBytes];
  Writer w(bytes);
  EncodeConfig(c, w);
  return Crc32(bytes, sizeof bytes);
}

Status ReadModelImageConfig(const std::uint8_t* buffer, std::size_t size, EngineConfig* config, ModelKind* kind,
                            std::uint32_t* capacity) {
  Header h{};
  BECKON_TRY(CheckHeader(buffer, size, &h));
  if (Crc32(buffer + kOffsetConfig, h.layout->config_bytes) != Load32(buffer + kOffsetHash)) {
    return Status::kCorruptImage;
  }
  Reader r(buffer, kOffsetConfig);
  EngineConfig c;
  BECKON_TRY(DecodeConfig(r, &c, *h.layout));
  if (config != nullptr) *config = c;
  if (kind != nullptr) *kind = h.kind;
  if (capacity != nullptr) *capacity = h.capacity;
  return Status::kOk;
}

Status ReadModelImageVocabulary(const std::uint8_t* buffer, std::size_t size, const VocabularyView& out) {
  Header h{};
  BECKON_TRY(CheckHeader(buffer, size, &h));
  std::size_t knn_count = 0;
  if (h.kind == ModelKind::kGng) {
    if (h.capacity < 2U || h.capacity > 1000U) return Status::kCorruptImage;  // config.h's GNG bounds
  } else {
    knn_count = Reader(buffer, h.model_at()).U16();
  }
  BECKON_TRY(LocateVocabulary(buffer, &h, knn_count));
  BECKON_TRY(ValidateVocabulary(buffer, h));
  if (h.gestures > out.capacity) return Status::kVocabularyFull;
  ApplyVocabulary(buffer, h, out);
  return Status::kOk;
}

namespace image {

Status Save(const ConstModelView& v, const GestureInfo* gestures, std::size_t gesture_count, std::uint8_t* buffer,
            std::size_t capacity, std::size_t* size) {
  const ConstActionView& a = v.actions;
  const std::size_t count = v.kind == ModelKind::kGng ? *v.gng.count : *v.knn_count;
  const bool with_vocabulary = gestures != nullptr;
  if (gesture_count > 255U) return Status::kVocabularyFull;  // a u8 count
  const Layout& layout = with_vocabulary ? kLayout : kLayoutV6;
  const std::size_t bytes = v.kind == ModelKind::kGng ? layout.gng_bytes(v.capacity, gesture_count)
                                                      : layout.knn_bytes(count, gesture_count);
  if (buffer == nullptr || capacity < bytes) return Status::kBufferTooSmall;
  Writer w(buffer);
  w.U32(kModelImageMagic);
  w.U16(with_vocabulary ? kModelImageVersion : kModelImagePaperVocabularyVersion);
  w.U8(static_cast<std::uint8_t>(v.kind));
  w.U8(static_cast<std::uint8_t>(kDescriptorDim));
  w.U32(static_cast<std::uint32_t>(v.capacity));
  w.U32(static_cast<std::uint32_t>(bytes));
  const std::size_t hash_at = w.pos();
  w.U32(0U);  // ConfigHash, filled in below from the encoded config
  EncodeConfig(*v.config, w);
  Writer(w.at(hash_at)).U32(Crc32(w.at(kOffsetConfig), kModelImageConfigBytes));
  w.U64(v.rng->state());
  w.U64(v.rng->increment());
  if (v.kind == ModelKind::kGng) {
    const ConstGngView& g = v.gng;
    w.U32(*g.num_inputs);
    w.U16(*g.count);
    w.U32(GetClock(a));
    for (std::size_t i = 0; i < v.capacity; ++i) {
      w.U8(g.alive[i]);
      w.U8(static_cast<std::uint8_t>(static_cast<std::int8_t>(a.reward[i])));
      WriteDescriptor(w, gng::Weight(g, i));
      w.F32(g.error[i]);
      WritePose(w, a.pose[i]);
      WriteStep(w, v, i);
    }
    for (std::size_t k = 0; k < EdgeSlots(v.capacity); ++k) w.U8(g.age[k]);
  } else {
    w.U16(static_cast<std::uint16_t>(count));
    w.U32(GetClock(a));
    for (std::size_t i = 0; i < count; ++i) {
      w.U8(static_cast<std::uint8_t>(static_cast<std::int8_t>(a.reward[i])));
      WriteDescriptor(w, v.memory[i]);
      WritePose(w, a.pose[i]);
      WriteStep(w, v, i);
    }
  }
  if (with_vocabulary) {
    w.U8(static_cast<std::uint8_t>(gesture_count));
    for (std::size_t i = 0; i < gesture_count; ++i) {
      const GestureInfo& g = gestures[i];  // from a BasicVocabulary: checked and NUL-padded
      for (std::size_t k = 0; k < kGestureKeyBytes; ++k) w.U8(static_cast<std::uint8_t>(g.key[k]));
      for (std::size_t k = 0; k < kGestureTitleBytes; ++k) w.U8(static_cast<std::uint8_t>(g.title[k]));
      w.F32(g.goal.x);
      w.F32(g.goal.y);
      w.F32(g.goal.theta);
    }
  }
  WriteRejection(w, *v.rejection);
  w.U32(Crc32(buffer, w.pos()));
  BECKON_DCHECK(w.pos() == bytes);
  if (size != nullptr) *size = bytes;
  return Status::kOk;
}

Status Load(const ModelView& v, const std::uint8_t* buffer, std::size_t size, const VocabularyView* vocabulary) {
  Header h{};
  std::size_t knn_count = 0;
  BECKON_TRY(Validate(v, buffer, size, &h, &knn_count, vocabulary));
  Apply(v, buffer, h, knn_count);
  if (vocabulary != nullptr) ApplyVocabulary(buffer, h, *vocabulary);
  return Status::kOk;
}

}  // namespace image
}  // namespace beckon
