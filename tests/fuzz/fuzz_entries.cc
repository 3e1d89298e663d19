// Fuzz entry points: see fuzz_entries.h.
#include "fuzz_entries.h"

#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "beckon/engine.h"
#include "formats/streams.h"
#include "beckon/math.h"
#include "beckon/model_image.h"
#include "beckon/teacher.h"

namespace beckon::fuzz {
namespace {

[[noreturn]] void Violated(const char* file, int line, const std::string& what) {
  throw InvariantViolation(std::string(file) + ":" + std::to_string(line) + ": invariant violated: " + what);
}

#define FUZZ_CHECK(cond)                                   \
  do {                                                     \
    if (!(cond)) Violated(__FILE__, __LINE__, #cond);      \
  } while (0)
#define FUZZ_CHECK_MSG(cond, msg)                                           \
  do {                                                                      \
    if (!(cond)) Violated(__FILE__, __LINE__, std::string(#cond) + ": " + (msg)); \
  } while (0)

// --- the readers ---------------------------------------------------------------------------

void CheckRecording(const host::Recording& rec) {
  FUZZ_CHECK(rec.IsConsistent());
  FUZZ_CHECK(rec.frame_count() > 0);
  FUZZ_CHECK(rec.joint_count() > 0);
  for (std::size_t f = 1; f < rec.frame_count(); ++f) FUZZ_CHECK(rec.timestamps_us[f] > rec.timestamps_us[f - 1]);
  for (const host::Point3& p : rec.positions) {
    for (float v : p) FUZZ_CHECK(std::isfinite(v));
  }
  for (std::size_t j = 0; j < rec.joint_count(); ++j) {
    for (std::size_t k = j + 1; k < rec.joint_count(); ++k) FUZZ_CHECK(rec.joints[j] != rec.joints[k]);
  }
  for (const host::Tag& t : rec.tags) {
    FUZZ_CHECK(t.timestamp_us >= rec.timestamps_us.front());
    FUZZ_CHECK(t.timestamp_us <= rec.timestamps_us.back());
  }
}

void CheckWindows(const host::Recording& rec) {
  const host::JointChoice choices[] = {host::JointChoice::ActiveHand(), host::JointChoice::Named(host::Joint::kHandRight)};
  for (const host::JointChoice& choice : choices) {
    const std::vector<host::RecordedWindow> windows = host::CutWindows(rec, choice);
    // One window per tag (MSRC-12, tagged beckon CSV), else one for the take.
    const bool tagged = rec.format == host::StreamFormat::kMsrc12 || !rec.tags.empty();
    FUZZ_CHECK(windows.size() == (tagged ? rec.tags.size() : 1U));
    for (const host::RecordedWindow& w : windows) {
      (void)w.Describe();
      if (!w.accepted()) {
        FUZZ_CHECK(w.frames.empty());
        continue;
      }
      FUZZ_CHECK(w.frames.size() == kWindowFrames);
      for (const host::Point3& p : w.frames) {
        for (float v : p) FUZZ_CHECK(std::isfinite(v));
      }
    }
  }
}

// Parses text named `name` with a forced format; nullopt if the reader refuses it (a handled
// input).
std::optional<host::Recording> TryParse(const std::string& name, std::string_view text, host::StreamFormat format,
                                        const std::optional<host::TagstreamText>& tags = std::nullopt) {
  try {
    host::Recording rec = host::ParseRecording(name, text, format, tags);
    FUZZ_CHECK(format == host::StreamFormat::kAuto || rec.format == format);
    CheckRecording(rec);
    return rec;
  } catch (const host::ReadError& e) {
    FUZZ_CHECK(e.file() == name || (tags && e.file() == tags->name));
    FUZZ_CHECK(!e.reason().empty());
    return std::nullopt;
  }
}

void ReadAndCut(const std::string& name, std::string_view text, host::StreamFormat format,
                const std::optional<host::TagstreamText>& tags = std::nullopt) {
  for (host::StreamFormat f : {format, host::StreamFormat::kAuto}) {
    const std::optional<host::Recording> rec = TryParse(name, text, f, tags);
    if (rec) CheckWindows(*rec);
  }
}

std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string_view() : std::string_view(reinterpret_cast<const char*>(data), size);
}

// --- engines -------------------------------------------------------------------------------

EngineConfig FuzzConfig() {
  EngineConfig c;
  for (int a = 0; a < 3; ++a) {
    c.descriptor.ranges.coord_min[a] = -1.0F;
    c.descriptor.ranges.coord_max[a] = 2.0F;
  }
  c.gng.lambda = 3;
  c.gng.max_age = 6;
  return c;
}

template <class Model>
struct Lab {
  Engine<Model> engine;
  Engine<Model> pristine;
  Engine<Model> other;
  std::uint8_t image[ModelImageCapacity<Model>()];
  std::uint8_t again[ModelImageCapacity<Model>()];
  unsigned char before[sizeof(Engine<Model>)];
  unsigned char window_before[sizeof(Window)];
  bool ready = false;
};

template <class Model>
Lab<Model>& GetLab() {
  static auto* lab = new Lab<Model>();  // never freed: lives for the process
  return *lab;
}

Descriptor ClusterSample(std::size_t cluster, std::uint8_t noise) {
  Descriptor d;
  for (Eigen::Index k = 0; k < d.size(); ++k) {
    const float base = 0.15F + 0.3F * static_cast<float>(cluster % 3) + 0.02F * static_cast<float>(k % 5);
    d[k] = base + 0.001F * static_cast<float>((noise * (k + 7)) % 41);
  }
  return d;
}

// The engine's own image must save and load into a fresh engine (every model invariant the
// loader checks: counts, finite values, bounds, edges) and save back identically.
template <class Model>
void CheckEngine(Lab<Model>& lab, const Engine<Model>& e) {
  std::size_t n = 0;
  FUZZ_CHECK(SaveModelImage(e, lab.image, sizeof lab.image, &n) == Status::kOk);
  FUZZ_CHECK(lab.other.Init(e.config(), 0) == Status::kOk);
  const Status s = LoadModelImage(lab.other, lab.image, n);
  FUZZ_CHECK_MSG(s == Status::kOk, std::string("the engine's own image is refused: ") + StatusName(s));
  std::size_t m = 0;
  FUZZ_CHECK(SaveModelImage(lab.other, lab.again, sizeof lab.again, &m) == Status::kOk);
  FUZZ_CHECK(m == n && std::memcmp(lab.image, lab.again, n) == 0);
  FUZZ_CHECK(e.model().size() <= Model::capacity());
}

void CheckDecision(const Decision& d) {
  FUZZ_CHECK(std::isfinite(d.action.x) && std::isfinite(d.action.y) && std::isfinite(d.action.theta));
  FUZZ_CHECK(d.action.theta >= -kPi && d.action.theta <= kPi);
  FUZZ_CHECK(std::isfinite(d.base.x) && std::isfinite(d.base.y));
  FUZZ_CHECK(d.node != kNoNode);
}

template <class Model>
void Prepare(Lab<Model>& lab) {
  if (lab.ready) return;
  FUZZ_CHECK(lab.pristine.Init(FuzzConfig(), 5) == Status::kOk);
  for (int i = 0; i < 30; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    (void)lab.pristine.Pretrain(ClusterSample(g, static_cast<std::uint8_t>(i)));
    Decision d;
    if (lab.pristine.DecideOn(ClusterSample(g, static_cast<std::uint8_t>(i * 3)), &d) == Status::kOk) {
      (void)lab.pristine.Reward(GoalReward(d, kTableIGoals[g], 0.1F));
    }
  }
  lab.ready = true;
}

template <class Model>
void LoadImage(const std::uint8_t* data, std::size_t size, bool repair) {
  Lab<Model>& lab = GetLab<Model>();
  Prepare(lab);
  lab.engine = lab.pristine;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (repair && bytes.size() >= 20) {
    const auto n = static_cast<std::uint32_t>(bytes.size());
    for (int k = 0; k < 4; ++k) bytes[12 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(n >> (8 * k));
    const std::uint32_t crc = Crc32(bytes.data(), bytes.size() - 4);
    for (int k = 0; k < 4; ++k) bytes[bytes.size() - 4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(crc >> (8 * k));
  }
  std::memcpy(lab.before, &lab.engine, sizeof lab.engine);
  const Status s = LoadModelImage(lab.engine, bytes.data(), bytes.size());
  if (s != Status::kOk) {
    FUZZ_CHECK_MSG(std::memcmp(lab.before, &lab.engine, sizeof lab.engine) == 0,
                   std::string("a refused image changed the engine: ") + StatusName(s));
    return;
  }
  // Accepted: a current-version image is exactly what the engine saves back (an older one is
  // saved in the current version, and that loads again), and the engine keeps working.
  std::size_t n = 0;
  FUZZ_CHECK(SaveModelImage(lab.engine, lab.again, sizeof lab.again, &n) == Status::kOk);
  const bool current = bytes.size() >= 6 && bytes[4] == static_cast<std::uint8_t>(kModelImagePaperVocabularyVersion & 0xFFU) &&
                       bytes[5] == static_cast<std::uint8_t>(kModelImagePaperVocabularyVersion >> 8U);
  if (current) {
    FUZZ_CHECK(n == bytes.size() && std::memcmp(lab.again, bytes.data(), n) == 0);
  } else {
    std::memcpy(lab.before, &lab.engine, sizeof lab.engine);
    FUZZ_CHECK(LoadModelImage(lab.engine, lab.again, n) == Status::kOk);
    FUZZ_CHECK(std::memcmp(lab.before, &lab.engine, sizeof lab.engine) == 0);
  }
  FUZZ_CHECK(!lab.engine.has_pending());
  for (int i = 0; i < 12; ++i) {
    const auto g = static_cast<std::size_t>(i % 3);
    Decision d;
    const Status decided = lab.engine.DecideOn(ClusterSample(g, static_cast<std::uint8_t>(i)), &d);
    FUZZ_CHECK(decided == Status::kOk || decided == Status::kEmptyModel);
    if (decided == Status::kOk) {
      CheckDecision(d);
      FUZZ_CHECK(lab.engine.Reward(GoalReward(d, kTableIGoals[g], 0.1F)) == Status::kOk);
    }
    const Status pre = lab.engine.Pretrain(ClusterSample(g, static_cast<std::uint8_t>(i * 5)));
    FUZZ_CHECK(pre == Status::kOk || pre == Status::kCapacityExhausted);
    CheckEngine(lab, lab.engine);
  }
}

// Bytes as a stream of values; past the end everything reads 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool done() const { return pos_ >= size_; }
  std::uint8_t U8() { return pos_ < size_ ? data_[pos_++] : 0U; }
  // Mostly [0, 1), sometimes a value no sensor should send.
  float F() {
    const std::uint8_t tag = U8();
    switch (tag) {
      case 0xF0: return std::numeric_limits<float>::quiet_NaN();
      case 0xF1: return -std::numeric_limits<float>::quiet_NaN();
      case 0xF2: return std::numeric_limits<float>::infinity();
      case 0xF3: return -std::numeric_limits<float>::infinity();
      case 0xF4: return std::numeric_limits<float>::max();
      case 0xF5: return -std::numeric_limits<float>::max();
      case 0xF6: return std::numeric_limits<float>::denorm_min();
      case 0xF7: return -0.0F;
      case 0xF8: return 1e30F;
      case 0xF9: return 20.0F;
      case 0xFA: return 1000.0F;
      case 0xFB: {
        std::uint32_t u = 0;
        for (int k = 0; k < 4; ++k) u |= static_cast<std::uint32_t>(U8()) << (8 * k);
        float f = 0.0F;
        std::memcpy(&f, &u, sizeof f);
        return f;
      }
      case 0xFC: return 1e-39F;
      case 0xFD: return -1.0F;
      case 0xFE:
      case 0xFF: return 0.0F;
      default: return static_cast<float>(tag) / 240.0F + static_cast<float>(U8()) / 61440.0F;
    }
  }
  Descriptor D() {
    Descriptor d;
    for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = F();
    return d;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// A config with one field set from the bytes (possibly out of its range).
EngineConfig Tweak(EngineConfig c, Bytes& in) {
  const std::uint8_t field = static_cast<std::uint8_t>(in.U8() % 20U);
  const float f = in.F();
  const std::uint8_t b = in.U8();
  switch (field) {
    case 0: c.gng.eps_b = f; break;
    case 1: c.gng.eps_n = f; break;
    case 2: c.gng.lambda = b; break;
    case 3: c.gng.alpha = f; break;
    case 4: c.gng.beta = f; break;
    case 5: c.gng.max_age = b; break;
    case 6: c.gng.decay = static_cast<ErrorDecay>(b % 3U); break;
    case 7: c.gng.removal = static_cast<IsolatedRemoval>(b % 3U); break;
    case 8: c.learner.step_len = f * 12.0F; break;
    case 9: c.learner.delta_max_rad = f * 4.0F; break;
    case 10: c.learner.radius = static_cast<Radius>(b % 4U); break;
    case 11: c.learner.init_heading = static_cast<InitHeading>(b % 3U); break;
    case 12: c.learner.knn_k[b % 3U] = static_cast<std::uint8_t>(b / 3U % 20U); break;
    case 13: c.learner.strict_q = (b & 1U) != 0U; c.learner.retrain_on_miss = (b & 2U) != 0U; break;
    case 14: c.descriptor.ranges.coord_min[b % 3U] = f * 4.0F - 2.0F; break;
    case 15: c.descriptor.ranges.coord_max[b % 3U] = f * 4.0F - 1.0F; break;
    case 16: c.descriptor.evolution = static_cast<Evolution>(b % 3U); c.descriptor.evolution_steps = static_cast<std::uint8_t>(b % 70U); break;
    case 17: c.descriptor.pm_lambda = f * 0.3F; break;
    case 18: c.max_abs_coordinate_m = f * 30.0F; break;
    default: c.max_abs_descriptor = f * 2000.0F; break;
  }
  return c;
}

Vec3 GestureFrame(std::size_t g, int t, std::uint8_t noise) {
  const float u = static_cast<float>(t) / 149.0F;
  const float jitter = 0.001F * static_cast<float>((noise * (t + 3)) % 17);
  switch (g % 3U) {
    case 0: return Vec3(0.2F * std::cos(6.0F * u) + jitter, 0.2F * std::sin(6.0F * u), 2.0F);
    case 1: return Vec3(0.1F, 0.3F * u + jitter, 2.0F - 0.4F * u * (1.0F - u));
    default: return Vec3(0.3F * u, 0.1F * std::fabs(std::sin(15.0F * u)) + jitter, 1.8F);
  }
}

bool SameState(const unsigned char* before, const void* engine, std::size_t size) {
  return std::memcmp(before, engine, size) == 0;
}

template <class Model>
void RunCalls(Bytes& in) {
  Lab<Model>& lab = GetLab<Model>();
  Engine<Model>& e = lab.engine;
  FUZZ_CHECK(e.Init(FuzzConfig(), in.U8()) == Status::kOk);
  // The image before a call, to tell what a refused Decide may touch (the scratch only).
  static std::uint8_t image_before[ModelImageCapacity<Model>()];
  std::size_t before_n = 0;
  bool pending_before = false;
  auto snapshot = [&] {
    std::memcpy(lab.before, &e, sizeof e);
    std::memcpy(lab.window_before, &e.window(), sizeof(Window));
    pending_before = e.has_pending();
    FUZZ_CHECK(SaveModelImage(e, image_before, sizeof image_before, &before_n) == Status::kOk);
  };
  for (int calls = 0; calls < 4000 && !in.done(); ++calls) {
    snapshot();
    const std::uint8_t op = static_cast<std::uint8_t>(in.U8() % 10U);
    Status s = Status::kOk;
    bool scratch_may_change = false;
    Decision d;
    switch (op) {
      case 0: {
        const float x = in.F();
        const float y = in.F();
        const float z = in.F();
        s = e.PushFrame(Vec3(x, y, z));
        FUZZ_CHECK(s == Status::kOk || s == Status::kNonFiniteInput || s == Status::kInputOutOfRange ||
                   s == Status::kUntrackedFrame);
        break;
      }
      case 1:
        s = e.Decide(&d);
        scratch_may_change = true;
        FUZZ_CHECK(s == Status::kOk || s == Status::kWindowNotFull || s == Status::kNonFiniteInput ||
                   s == Status::kInputOutOfRange || s == Status::kEmptyModel);
        break;
      case 2:
        s = e.DecideOn(ClusterSample(in.U8(), in.U8()), &d);
        break;
      case 3:
        s = e.DecideOn(in.D(), &d);
        break;
      case 4: {
        const std::uint8_t r = in.U8();
        const int reward = r < 192 ? static_cast<int>(r % 3U) - 1 : static_cast<int>(static_cast<std::int8_t>(r)) * 1000;
        const bool pending = e.has_pending();
        Reward given = Reward::kUnset;
        s = RewardFromInt(reward, &given);
        if (reward < -1 || reward > 1) {
          FUZZ_CHECK(s == Status::kRewardOutOfRange && given == Reward::kUnset);
          // The number's low byte cast straight to the enum, as a careless caller would.
          given = static_cast<Reward>(static_cast<std::int8_t>(reward));
        }
        s = e.Reward(given);
        if (!pending) FUZZ_CHECK(s == Status::kNoPendingDecision);
        else if (!IsGivenReward(given)) FUZZ_CHECK(s == Status::kRewardOutOfRange);
        else FUZZ_CHECK(s == Status::kOk);
        break;
      }
      case 5:
        s = e.Pretrain(ClusterSample(in.U8(), in.U8()));
        break;
      case 6:
        s = e.Pretrain(in.D());
        break;
      case 7: {
        const std::uint8_t g = in.U8();
        const std::uint8_t noise = in.U8();
        for (int t = 0; t < 150; ++t) {
          const Status pushed = e.PushFrame(GestureFrame(g, t, noise));
          FUZZ_CHECK(pushed == Status::kOk || pushed == Status::kInputOutOfRange);
        }
        snapshot();
        s = e.Decide(&d);
        scratch_may_change = true;
        break;
      }
      case 8: {
        const EngineConfig c = Tweak(e.config(), in);
        s = e.Init(c, in.U8());
        FUZZ_CHECK((s == Status::kOk) == (c.Validate() == Status::kOk));
        break;
      }
      default: {
        // Save, load into another engine and back into this one: nothing changes.
        std::size_t n = 0;
        FUZZ_CHECK(SaveModelImage(e, lab.image, sizeof lab.image, &n) == Status::kOk);
        FUZZ_CHECK(lab.other.Init(e.config(), in.U8()) == Status::kOk);
        FUZZ_CHECK(LoadModelImage(lab.other, lab.image, n) == Status::kOk);
        const Status back = LoadModelImage(e, lab.image, n);
        FUZZ_CHECK(back == Status::kOk);
        s = Status::kOk;
        break;
      }
    }
    if ((op == 1 || op == 2 || op == 3 || op == 7) && s == Status::kOk) CheckDecision(d);
    if (s != Status::kOk) {
      if (scratch_may_change) {
        std::size_t n = 0;
        FUZZ_CHECK(SaveModelImage(e, lab.image, sizeof lab.image, &n) == Status::kOk);
        FUZZ_CHECK_MSG(n == before_n && std::memcmp(lab.image, image_before, n) == 0,
                       std::string("a refused Decide changed the model: ") + StatusName(s));
        FUZZ_CHECK(std::memcmp(lab.window_before, &e.window(), sizeof(Window)) == 0);
        FUZZ_CHECK(pending_before == e.has_pending());
      } else {
        FUZZ_CHECK_MSG(SameState(lab.before, &e, sizeof e), std::string("a refused call changed the engine: ") +
                                                                  StatusName(s) + " (op " + std::to_string(op) + ")");
      }
    }
    CheckEngine(lab, e);
  }
}

template <class Model>
std::vector<std::uint8_t> SeedImage(std::uint8_t mode) {
  Lab<Model>& lab = GetLab<Model>();
  Prepare(lab);
  std::size_t n = 0;
  FUZZ_CHECK(SaveModelImage(lab.pristine, lab.image, sizeof lab.image, &n) == Status::kOk);
  std::vector<std::uint8_t> seed{mode};
  seed.insert(seed.end(), lab.image, lab.image + n);
  return seed;
}

}  // namespace

std::vector<std::vector<std::uint8_t>> ModelImageSeeds() {
  return {SeedImage<GngModel<4>>(0), SeedImage<GngModel<100>>(1), SeedImage<KnnModel<4>>(2),
          SeedImage<KnnModel<64>>(3), SeedImage<GngModel<4>>(4), SeedImage<KnnModel<64>>(7)};
}

std::vector<std::vector<std::uint8_t>> EngineCallSeeds() {
  std::vector<std::vector<std::uint8_t>> seeds;
  for (const std::uint8_t kind : {std::uint8_t{0}, std::uint8_t{1}}) {
    // seed; gestures with decisions and rewards; pretraining; a save-load; bad frames.
    std::vector<std::uint8_t> s = {kind, 7};
    for (std::uint8_t i = 0; i < 12; ++i) {
      s.insert(s.end(), {5, static_cast<std::uint8_t>(i % 3), i});                          // Pretrain
      s.insert(s.end(), {7, static_cast<std::uint8_t>(i % 3), static_cast<std::uint8_t>(i * 7)});  // window + Decide
      s.insert(s.end(), {4, static_cast<std::uint8_t>(i % 3)});                             // Reward
      s.insert(s.end(), {2, static_cast<std::uint8_t>(i % 3), i, 4, 2});                    // DecideOn, Reward +1
    }
    s.insert(s.end(), {9, 3, 0, 0xF0, 0, 0, 0, 0xF2, 0, 0xFE, 0xFE, 0xFE, 8, 2, 0x50, 0, 5, 4, 0xFF});
    seeds.push_back(s);
  }
  return seeds;
}

int Msrc12(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = AsText(data, size);
  constexpr std::string_view kSeparator = "\n--tagstream--\n";
  const std::size_t split = text.find(kSeparator);
  std::optional<host::TagstreamText> tags;
  if (split != std::string_view::npos) tags = host::TagstreamText{"in.tagstream", text.substr(split + kSeparator.size())};
  ReadAndCut("in.csv", text.substr(0, split), host::StreamFormat::kMsrc12, tags);
  return 0;
}

int Kinect2(const std::uint8_t* data, std::size_t size) {
  ReadAndCut("k2.csv", AsText(data, size), host::StreamFormat::kKinect2);
  return 0;
}

int BeckonCsv(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = AsText(data, size);
  ReadAndCut("b.csv", text, host::StreamFormat::kBeckonCsv);
  const std::optional<host::Recording> rec = TryParse("b.csv", text, host::StreamFormat::kBeckonCsv);
  if (!rec) return 0;
  // What the reader accepts, the writer writes, and reading that gives the same recording.
  std::string out;
  try {
    out = host::BeckonCsvText(*rec, "b2.csv");
  } catch (const std::exception& e) {
    Violated(__FILE__, __LINE__, std::string("BeckonCsvText refused what ParseRecording read: ") + e.what());
  }
  const std::optional<host::Recording> again = TryParse("b2.csv", out, host::StreamFormat::kBeckonCsv);
  FUZZ_CHECK(again.has_value());
  FUZZ_CHECK(again->joints == rec->joints);
  FUZZ_CHECK(again->timestamps_us == rec->timestamps_us);
  FUZZ_CHECK(again->positions == rec->positions);
  FUZZ_CHECK(again->tracked == rec->tracked);
  FUZZ_CHECK(again->tags.size() == rec->tags.size());
  for (std::size_t i = 0; i < rec->tags.size(); ++i) {
    FUZZ_CHECK(again->tags[i].timestamp_us == rec->tags[i].timestamp_us);
    FUZZ_CHECK(again->tags[i].gesture == rec->tags[i].gesture);
    FUZZ_CHECK(again->tags[i].msrc_gesture_id == rec->tags[i].msrc_gesture_id);
  }
  return 0;
}

int ModelImage(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const bool repair = (mode & 4U) != 0U;
  switch (mode & 3U) {
    case 0: LoadImage<GngModel<4>>(data + 1, size - 1, repair); break;
    case 1: LoadImage<GngModel<100>>(data + 1, size - 1, repair); break;
    case 2: LoadImage<KnnModel<4>>(data + 1, size - 1, repair); break;
    default: LoadImage<KnnModel<64>>(data + 1, size - 1, repair); break;
  }
  return 0;
}

int EngineCalls(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Bytes in(data + 1, size - 1);
  if ((data[0] & 1U) == 0U) {
    RunCalls<GngModel<8>>(in);
  } else {
    RunCalls<KnnModel<8>>(in);
  }
  return 0;
}

}  // namespace beckon::fuzz
