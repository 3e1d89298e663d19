#include "datasets/dataset.h"

#include "beckon/engine.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "beckon/window.h"

namespace beckon::host {
namespace fs = std::filesystem;

std::optional<Gesture> ParseGesture(const std::string& key, const Vocabulary& v) {
  Gesture g{};
  if (key.size() >= kGestureKeyBytes || !v.Find(key.c_str(), &g)) return std::nullopt;
  return g;
}

namespace {

// Lower case, runs of spaces / underscores / hyphens folded into one underscore.
std::string NormaliseLabel(const std::string& s) {
  std::string out;
  bool pending_sep = false;
  for (char c : s) {
    if (c == ' ' || c == '_' || c == '-' || c == '\t') {
      pending_sep = !out.empty();
      continue;
    }
    if (pending_sep) out.push_back('_');
    pending_sep = false;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

}  // namespace

GestureMap GestureMap::Defaults() {
  GestureMap m;
  m.Set("G11", Gesture::kComeCloser);
  m.Set("Beat both", Gesture::kComeCloser);
  m.Set("G3", Gesture::kGoAway);
  m.Set("Push right", Gesture::kGoAway);
  m.Set("G6", Gesture::kStop);
  m.Set("Shoot", Gesture::kStop);
  m.Set("Ges04_comehere", Gesture::kComeCloser);
  m.Set("Ges01_wavehand", Gesture::kGoAway);
  m.Set("Ges05_demopoint", Gesture::kStop);
  for (std::size_t g = 0; g < kPaperGestures; ++g) m.Set(GestureKey(static_cast<Gesture>(g)), static_cast<Gesture>(g));
  return m;
}

namespace {

// The reason a vocabulary entry was refused, in words.
const char* VocabularyReason(Status s) {
  switch (s) {
    case Status::kDuplicateGesture: return "a gesture of this key is there already (duplicate key)";
    case Status::kVocabularyFull: return "more gestures than the capacity";
    case Status::kGoalOutsideWorld: return "the goal is outside the world";
    case Status::kBadGestureName: return "a key or title must be 1 - 23 / 1 - 39 bytes, a key without spaces";
    default: return StatusName(s);
  }
}

}  // namespace

GestureMap GestureMap::FromVocabularyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the vocabulary");
  std::stringstream text;
  text << in.rdbuf();
  return FromVocabularyJson(text.str(), path);
}

GestureMap GestureMap::FromVocabularyJson(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(name + ": not valid JSON: " + e.what());
  }
  auto fail = [&name](const std::string& where, const std::string& why) {
    throw std::runtime_error(name + ": " + where + ": " + why);
  };
  const char* shape =
      "expected {\"gestures\": [{\"key\": \"come_closer\", \"title\": \"come closer\", \"labels\": [\"G11\"], "
      "\"goal\": {\"x\": 3.95, \"y\": 3.95, \"theta_deg\": 45}}, ...]}";
  if (!j.is_object()) fail("the top level", shape);
  for (const auto& [field, value] : j.items()) {
    (void)value;
    if (field != "gestures") fail(field, "unknown field (a vocabulary has \"gestures\" only)");
  }
  if (!j.contains("gestures") || !j["gestures"].is_array()) fail("gestures", std::string("missing or not an array: ") + shape);
  const nlohmann::json& list = j["gestures"];
  if (list.empty()) fail("gestures", "no gestures");
  if (list.size() > kMaxGestures) {
    fail("gestures", std::to_string(list.size()) + " gestures, more than the capacity of " + std::to_string(kMaxGestures));
  }
  GestureMap m;
  m.vocabulary_ = Vocabulary{};
  std::map<std::string, std::string> label_of;  // normalised label -> where it was given
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "gestures[" + std::to_string(i) + "]";
    const nlohmann::json& e = list[i];
    if (!e.is_object()) fail(at, "not an object");
    for (const auto& [field, value] : e.items()) {
      (void)value;
      if (field != "key" && field != "title" && field != "labels" && field != "goal") {
        fail(at + "." + field, "unknown field (a gesture has key, title, labels and goal)");
      }
    }
    for (const char* field : {"key", "title"}) {
      if (!e.contains(field) || !e[field].is_string()) fail(at + "." + field, "missing or not a string");
    }
    if (!e.contains("labels") || !e["labels"].is_array()) fail(at + ".labels", "missing or not an array of strings");
    if (!e.contains("goal") || !e["goal"].is_object()) fail(at + ".goal", "missing or not an object {\"x\", \"y\", \"theta_deg\"}");
    const nlohmann::json& goal = e["goal"];
    for (const auto& [field, value] : goal.items()) {
      (void)value;
      if (field != "x" && field != "y" && field != "theta_deg") fail(at + ".goal." + field, "unknown field (a goal has x, y and theta_deg)");
    }
    double xyz[3] = {};
    const char* fields[3] = {"x", "y", "theta_deg"};
    for (int k = 0; k < 3; ++k) {
      if (!goal.contains(fields[k]) || !goal[fields[k]].is_number()) fail(at + ".goal." + fields[k], "missing or not a number");
      xyz[k] = goal[fields[k]].get<double>();
    }
    // Degrees in the file; a heading of 180 or -180 is the same one: wrap into [-180, 180].
    double deg = std::fmod(xyz[2], 360.0);
    if (deg > 180.0) deg -= 360.0;
    if (deg < -180.0) deg += 360.0;
    const Goal g{static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                 static_cast<float>(deg * 3.14159265358979323846 / 180.0)};
    const std::string key = e["key"].get<std::string>();
    const std::string title = e["title"].get<std::string>();
    if (key.find('\0') != std::string::npos || title.find('\0') != std::string::npos) fail(at, "a NUL in the key or title");
    const Status added = m.vocabulary_.Add(key.c_str(), title.c_str(), g);
    if (added != Status::kOk) {
      const std::string where = added == Status::kGoalOutsideWorld ? at + ".goal"
                                : added == Status::kVocabularyFull ? std::string("gestures")
                                                                   : at + ".key";
      std::string why = VocabularyReason(added);
      if (added == Status::kGoalOutsideWorld) {
        why += " (|x|, |y| <= " + std::to_string(kTurtlesimHalfExtent).substr(0, 6) + ", turtlesim's world from the spawn pose)";
      }
      if (added == Status::kDuplicateGesture) why += ": \"" + key + "\"";
      fail(where, why);
    }
    const auto gesture = static_cast<Gesture>(i);
    const nlohmann::json& labels = e["labels"];
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const std::string lat = at + ".labels[" + std::to_string(k) + "]";
      if (!labels[k].is_string() || labels[k].get<std::string>().empty()) fail(lat, "not a non-empty string");
      const std::string label = labels[k].get<std::string>();
      const std::string norm = NormaliseLabel(label);
      if (const auto it = label_of.find(norm); it != label_of.end()) {
        fail(lat, "the label \"" + label + "\" is in two gestures (" + it->second + " too)");
      }
      label_of[norm] = lat;
      m.Set(label, gesture);
    }
    const std::string knorm = NormaliseLabel(key);
    if (const auto it = label_of.find(knorm); it != label_of.end() && it->second.rfind(at, 0) != 0) {
      fail(at + ".key", "the key \"" + key + "\" is a label of another gesture (" + it->second + ")");
    }
    label_of.emplace(knorm, at + ".key");
    m.Set(key, gesture);
  }
  return m;
}

GestureMap GestureMap::FromJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the gesture map");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("gestures") || !j["gestures"].is_object()) {
    throw std::runtime_error(path + ": expected {\"gestures\": {\"<label>\": \"come_closer|go_away|stop\"}}");
  }
  GestureMap m = Defaults();
  for (const auto& [label, value] : j["gestures"].items()) {
    const std::optional<Gesture> g = value.is_string() ? ParseGesture(value.get<std::string>()) : std::nullopt;
    if (!g) throw std::runtime_error(path + ": gesture for \"" + label + "\" must be come_closer, go_away or stop");
    m.Set(label, *g);
  }
  return m;
}

void GestureMap::Set(const std::string& label, Gesture g) { map_[NormaliseLabel(label)] = g; }

std::optional<Gesture> GestureMap::Lookup(const std::string& label) const {
  const auto it = map_.find(NormaliseLabel(label));
  if (it == map_.end()) return std::nullopt;
  return it->second;
}

std::optional<Gesture> GestureMap::Classify(const RecordedWindow& window) const {
  if (window.tag) return ClassifyTag(*window.tag);
  return Lookup(fs::path(window.file).stem().string());
}

std::optional<Gesture> GestureMap::ClassifyTag(const Tag& tag) const {
  if (tag.msrc_gesture_id) {
    if (auto g = Lookup("G" + std::to_string(*tag.msrc_gesture_id))) return g;
  }
  return Lookup(tag.gesture);
}

std::size_t Dataset::CountOf(Gesture g) const {
  return static_cast<std::size_t>(
      std::count_if(samples.begin(), samples.end(), [g](const Sample& s) { return s.type == g; }));
}

namespace {

std::vector<const Descriptor*> RawsOf(const Dataset& d) {
  std::vector<const Descriptor*> raws;
  for (const Sample& s : d.samples) raws.push_back(&s.raw);
  return raws;
}

void ScaleSamples(Dataset& d) {
  for (Sample& s : d.samples) s.scaled = ScaleDescriptor(s.raw, d.descriptor);
}

}  // namespace

void FitScaling(const std::vector<const Descriptor*>& raws, Scaling mode, const std::string& name, DescriptorConfig* config) {
  if (config->kind == DescriptorKind::kStatistics) {
    if (raws.empty()) throw std::runtime_error(name + ": no descriptors to fit the scaling on");
    for (std::size_t k = 0; k < kDescriptorDim; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      double sum = 0.0;
      for (const Descriptor* r : raws) sum += static_cast<double>((*r)[i]);
      const double mean = sum / static_cast<double>(raws.size());
      double sq = 0.0;
      for (const Descriptor* r : raws) sq += (static_cast<double>((*r)[i]) - mean) * (static_cast<double>((*r)[i]) - mean);
      const auto sd = static_cast<float>(std::sqrt(sq / static_cast<double>(raws.size())));
      config->features.offset[k] = static_cast<float>(mean);
      config->features.scale[k] = sd > 1e-6F && std::isfinite(sd) ? sd : 1.0F;
    }
    return;
  }
  ScalingAccumulator acc;
  for (const Descriptor* r : raws) acc.Add(*r);
  if (acc.Ranges(mode, &config->ranges) != Status::kOk) {
    throw std::runtime_error(name + ": the descriptors span no range to scale by");
  }
}

std::string PersonOf(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const std::size_t at = stem.rfind("_p");
  if (at != std::string::npos && at + 2 < stem.size() &&
      std::all_of(stem.begin() + static_cast<std::ptrdiff_t>(at + 2), stem.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; })) {
    return stem.substr(at + 1);
  }
  return stem;
}

std::vector<std::string> RecordingFiles(const std::string& path) {
  std::vector<std::string> files;
  // "a,b": one dataset from several folders, each folder's files in order (a path that exists
  // with its comma is taken as it is).
  if (path.find(',') != std::string::npos && !fs::exists(path)) {
    std::size_t from = 0;
    while (from <= path.size()) {
      const std::size_t comma = std::min(path.find(',', from), path.size());
      const std::string part = path.substr(from, comma - from);
      if (part.empty()) throw std::runtime_error(path + ": an empty folder name in the comma-separated list");
      for (std::string& f : RecordingFiles(part)) files.push_back(std::move(f));
      from = comma + 1;
    }
    return files;
  }
  if (fs::is_directory(path)) {
    for (const auto& entry : fs::directory_iterator(path)) {
      if (!entry.is_regular_file()) continue;
      const std::string ext = entry.path().extension().string();
      if (ext == ".csv" || ext == ".CSV") files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
  } else if (fs::is_regular_file(path)) {
    files.push_back(path);
  } else {
    throw std::runtime_error(path + ": no such file or folder");
  }
  return files;
}

JointChoice JointFor(const Recording& recording, const std::optional<JointChoice>& chosen) {
  if (chosen) return *chosen;
  return recording.format == StreamFormat::kMsrc12 ? JointChoice::Named(Joint::kHandRight) : JointChoice::ActiveHand();
}

std::optional<Recording> ReadOrSkip(const std::string& file, StreamFormat format, std::vector<std::string>* skipped,
                                    std::string* reason) {
  try {
    return ReadRecording(file, format);
  } catch (const ReadError& e) {
    skipped->push_back(std::string(e.what()) + " (file skipped)");
    if (reason != nullptr) *reason = e.what();
    return std::nullopt;
  }
}

Dataset LoadRecorded(const std::string& path, const DatasetOptions& options) {
  return LoadRecorded(path, RecordingFiles(path), options);
}

Dataset LoadRecorded(const std::string& path, const std::vector<std::string>& files, const DatasetOptions& options) {
  Dataset d;
  d.name = path;
  d.descriptor = options.descriptor;
  d.vocabulary = options.gestures.vocabulary();
  // Why nothing was usable, in the user's terms: the first unreadable file and rejected window,
  // and the labels the gesture map does not know.
  std::size_t unreadable = 0;
  std::size_t rejected = 0;
  std::string first_unreadable;
  std::string first_rejected;
  std::map<std::string, std::size_t> unknown;
  for (const std::string& file : files) {
    std::string reason;
    const std::optional<Recording> rec = ReadOrSkip(file, options.format, &d.skipped, &reason);
    if (!rec) {
      if (unreadable++ == 0) first_unreadable = reason;
      continue;
    }
    for (const Diagnostic& w : rec->warnings) d.skipped.push_back(w.ToString());
    for (const RecordedWindow& w : CutWindows(*rec, JointFor(*rec, options.joint), options.descriptor.frame, options.descriptor.kind)) {
      if (!w.accepted()) {
        d.skipped.push_back(w.Describe());
        if (rejected++ == 0) first_rejected = w.Describe();
        continue;
      }
      const std::optional<Gesture> g = options.gestures.Classify(w);
      if (!g) {
        d.skipped.push_back(w.Describe() + " (no gesture mapping for it; see --gestures, --vocabulary)");
        ++unknown[w.tag ? w.tag->gesture : fs::path(w.file).stem().string()];
        continue;
      }
      Sample s;
      if (!RawDescriptorOf(w, options.descriptor, &s.raw)) throw std::logic_error("descriptor of a window that is not full");
      s.type = *g;
      s.origin = w.tag ? w.tags_path + ":" + std::to_string(w.tag->line) : w.file;
      s.person = PersonOf(file);
      d.samples.push_back(std::move(s));
    }
  }
  if (d.samples.empty()) {
    std::string why;
    if (unreadable > 0) why += "; " + std::to_string(unreadable) + " file(s) unreadable, the first: " + first_unreadable;
    if (rejected > 0) why += "; " + std::to_string(rejected) + " window(s) rejected, the first: " + first_rejected;
    if (!unknown.empty()) {
      std::string names;
      for (const auto& [label, count] : unknown) {
        names += (names.empty() ? "" : ", ") + label + " (" + std::to_string(count) + ")";
      }
      why += "; labels the gesture map does not know: " + names +
             " - map them to come_closer / go_away / stop with --gestures FILE.json (docs/formats.md)";
    }
    if (why.empty()) why = "; no recordings (.csv) found";
    throw std::runtime_error(path + ": no usable gesture windows" + why);
  }
  FitScaling(RawsOf(d), options.scaling, d.name, &d.descriptor);
  ScaleSamples(d);
  return d;
}

bool RawDescriptorOf(const RecordedWindow& w, const DescriptorConfig& config, Descriptor* raw) {
  if (config.kind == DescriptorKind::kStatistics) {
    if (w.body.size() != kWindowFrames) return false;
    static thread_local BodyWindow window;
    static thread_local StatisticsScratch scratch;
    window.Clear();
    for (const BodyFrame& f : w.body) {
      if (CheckBodyFrame(f, EngineConfig{}.max_abs_coordinate_m) != Status::kOk) return false;
      window.Push(f);
    }
    return ExtractStatistics(window, kWindowFrames, scratch, raw) == Status::kOk;
  }
  if (w.frames.size() != kWindowFrames) return false;
  beckon::Window window;
  for (const Point3& p : w.frames) window.Push(Vec3(p[0], p[1], p[2]));
  static thread_local DescriptorScratch scratch;
  return ExtractInstants(window, config, scratch, raw) == Status::kOk;
}

void Rescale(Dataset& d, Scaling mode, const std::vector<std::size_t>& fit) {
  std::vector<const Descriptor*> raws;
  for (std::size_t i : fit) raws.push_back(&d.samples.at(i).raw);
  FitScaling(raws, mode, d.name, &d.descriptor);
  ScaleSamples(d);
}

Descriptor Medoid(const Dataset& d, Gesture g) {
  std::vector<const Sample*> of;
  for (const Sample& s : d.samples) {
    if (s.type == g) of.push_back(&s);
  }
  if (of.empty()) throw std::runtime_error(d.name + ": no samples of " + d.vocabulary.Title(g) + " for an exemplar");
  double best = std::numeric_limits<double>::infinity();
  const Sample* medoid = of.front();
  for (const Sample* a : of) {
    double sum = 0.0;
    for (const Sample* b : of) sum += static_cast<double>((a->raw - b->raw).norm());
    if (sum < best) {
      best = sum;
      medoid = a;
    }
  }
  return medoid->raw;
}

Dataset MakeIdeal(const Dataset& source, const DatasetOptions& options, std::uint64_t seed) {
  Dataset d;
  d.name = "ideal:" + source.name;
  d.descriptor = options.descriptor;
  d.vocabulary = source.vocabulary;
  Rng rng(seed, 0x1DEA1);
  for (std::size_t g = 0; g < d.vocabulary.size(); ++g) {
    const auto gesture = static_cast<Gesture>(g);
    const Descriptor exemplar = Medoid(source, gesture);
    for (std::size_t i = 0; i < options.ideal_per_type; ++i) {
      Sample s;
      s.raw = NoisyCopy(exemplar, options.ideal_noise, rng);
      s.type = gesture;
      s.origin = "ideal #" + std::to_string(i) + " of " + d.vocabulary.Title(gesture);
      d.samples.push_back(std::move(s));
    }
  }
  // docs/algorithm.md §1 / §9: the real data's scaling; copies beyond its ranges stay unclamped.
  std::vector<const Descriptor*> raws = RawsOf(source);
  if (options.ideal_scaling == IdealScaling::kSourceAndCopies) {
    for (const Descriptor* r : RawsOf(d)) raws.push_back(r);
  }
  FitScaling(raws, options.scaling, d.name, &d.descriptor);
  ScaleSamples(d);
  return d;
}

DataDir FindDataDir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = (self.parent_path() / BECKON_DATA_RELATIVE).lexically_normal();
    if (fs::is_directory(beside / "kinect2-laban", ec)) return {beside.string(), "beside the binary"};
  }
  if (const char* env = std::getenv("BECKON_DATA_DIR"); env != nullptr && *env != '\0') return {env, "BECKON_DATA_DIR"};
  return {BECKON_DATA_DIR, "the source tree"};
}

std::string BundledLabanDir() {
  const DataDir data = FindDataDir();
  const std::string dir = data.path + "/kinect2-laban";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir + ": no such folder (beckon's bundled takes; this folder comes from " + data.source +
                             ": an installed beckon keeps them in <prefix>/share/beckon beside its bin/, "
                             "BECKON_DATA_DIR names another folder that holds kinect2-laban/)");
  }
  return dir;
}

Split StratifiedSplit(const Dataset& d, double fraction, Rng& rng) {
  Split split;
  for (std::size_t g = 0; g < d.vocabulary.size(); ++g) {
    std::vector<std::size_t> of;
    for (std::size_t i = 0; i < d.samples.size(); ++i) {
      if (d.samples[i].type == static_cast<Gesture>(g)) of.push_back(i);
    }
    Shuffle(of, rng);
    const auto n_pre = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(of.size())));
    split.pretrain.insert(split.pretrain.end(), of.begin(), of.begin() + static_cast<std::ptrdiff_t>(n_pre));
    split.learn.insert(split.learn.end(), of.begin() + static_cast<std::ptrdiff_t>(n_pre), of.end());
  }
  return split;
}

}  // namespace beckon::host
