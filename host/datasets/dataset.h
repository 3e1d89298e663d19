#pragma once
// Datasets of descriptors (docs/algorithm.md §9): recorded folders cut into windows, the ideal
// dataset synthesised from one exemplar per gesture type, the gesture -> goal mapping, and the
// per-run stratified split.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "beckon/descriptor.h"
#include "formats/streams.h"
#include "beckon/rng.h"
#include "beckon/teacher.h"
#include "beckon/types.h"

namespace beckon::host {

/// The gesture of vocabulary v whose key is key.
std::optional<Gesture> ParseGesture(const std::string& key, const Vocabulary& v = PaperVocabulary());

/// Which recorded label means which gesture (and so which goal), and the vocabulary those
/// gestures index (the paper's three unless --vocabulary). Keys are matched
/// case-insensitively with runs of spaces and underscores folded: an MSRC-12 id ("G3"), a
/// label ("Push right"), a take's file stem ("Ges04_comehere") or a gesture key itself.
class GestureMap {
 public:
  /// The defaults of docs/algorithm.md §9: G11 "Beat both" -> come closer, G3 "Push right" -> go
  /// away, G6 "Shoot" -> stop; Ges04_comehere -> come closer, Ges01_wavehand -> go away,
  /// Ges05_demopoint -> stop; and the gesture keys themselves.
  static GestureMap Defaults();
  /// Defaults overridden by a JSON file {"gestures": {"<label>": "<gesture key>", ...}}.
  /// Throws std::runtime_error naming the file and the bad entry.
  static GestureMap FromJsonFile(const std::string& path);
  /// A vocabulary file (issue 26): {"gestures": [{"key": .., "title": .., "labels": [..],
  /// "goal": {"x": .., "y": .., "theta_deg": ..}}, ..]}. It replaces the defaults: the map
  /// knows the file's labels and keys only. Throws std::runtime_error naming the file, the
  /// JSON path (gestures[3].labels[0]) and the reason: a duplicate key, a label in two
  /// gestures, more than kMaxGestures gestures, a goal outside turtlesim's world, an unknown
  /// or missing field, a value of the wrong type.
  static GestureMap FromVocabularyFile(const std::string& path);
  /// The same from JSON text; `name` names it in errors.
  static GestureMap FromVocabularyJson(const std::string& text, const std::string& name);
  const Vocabulary& vocabulary() const { return vocabulary_; }
  std::size_t size() const { return vocabulary_.size(); }
  /// The vocabulary's spellings of g: its key ("come_closer") and title ("come closer").
  const char* Key(Gesture g) const { return vocabulary_.Key(g); }
  const char* Title(Gesture g) const { return vocabulary_.Title(g); }
  const Goal& GoalOf(Gesture g) const { return vocabulary_.GoalOf(g); }
  void Set(const std::string& label, Gesture g);
  std::optional<Gesture> Lookup(const std::string& label) const;
  /// The gesture of a window: its tag (id first, then label), else the file stem.
  std::optional<Gesture> Classify(const RecordedWindow& window) const;
  /// The gesture of a tag: its MSRC-12 id first, then its label. nullopt: out of vocabulary.
  std::optional<Gesture> ClassifyTag(const Tag& tag) const;

 private:
  std::map<std::string, Gesture> map_;
  Vocabulary vocabulary_ = PaperVocabulary();
};

struct Sample {
  Descriptor raw = Descriptor::Zero();     ///< unscaled DIs (metres, frames)
  Descriptor scaled = Descriptor::Zero();  ///< [0, 1] with the dataset's ranges
  Gesture type = Gesture::kComeCloser;
  std::string origin;  ///< where it came from (file:line, "ideal #n")
  std::string person;  ///< who performed it (PersonOf its recording; "" for the ideal dataset)
};

/// Who performed a recording: an MSRC-12 file's subject ("P1_1_3_p06.csv" -> "p06"), else the
/// file's stem (one take, one person).
std::string PersonOf(const std::string& path);

struct Dataset {
  std::string name;
  std::vector<Sample> samples;
  DescriptorConfig descriptor;     ///< its ranges scale the samples
  std::vector<std::string> skipped;  ///< every rejected window or file, with the reason
  Vocabulary vocabulary = PaperVocabulary();  ///< what a sample's type indexes
  std::size_t CountOf(Gesture g) const;
};

/// The ranges that scale an ideal dataset (MakeIdeal).
enum class IdealScaling : std::uint8_t {
  kSource,           ///< default, docs/algorithm.md §1 / §9: the real (source) dataset's ranges
  kSourceAndCopies,  ///< option: ranges over the source and the noisy copies together
};

struct DatasetOptions {
  /// The joint followed. Unset: HAND_RIGHT for MSRC-12 (docs/algorithm.md §9), active hand
  /// otherwise.
  std::optional<JointChoice> joint;
  StreamFormat format = StreamFormat::kAuto;
  Scaling scaling = Scaling::kPooled;
  DescriptorConfig descriptor;  ///< evolution settings; its ranges are computed here
  GestureMap gestures = GestureMap::Defaults();
  std::size_t ideal_per_type = 250;  ///< docs/algorithm.md §1: 250 copies per type
  float ideal_noise = 0.05F;         ///< docs/algorithm.md §1: u ~ U[-0.05, +0.05]
  IdealScaling ideal_scaling = IdealScaling::kSource;
};

/// The recordings of a dataset path: a file, or every .csv in a folder (sorted). Throws
/// std::runtime_error if the path does not exist.
std::vector<std::string> RecordingFiles(const std::string& path);

/// The joint to follow in `recording`: `chosen` if set, else the default of docs/algorithm.md §9
/// for its format (HAND_RIGHT for MSRC-12, the active hand for everything else).
JointChoice JointFor(const Recording& recording, const std::optional<JointChoice>& chosen);

/// ReadRecording for a dataset of many files: one that cannot be read is listed in *skipped
/// ("<reason> (file skipped)") and gives nothing, so it never stops the others; *reason, if
/// given, gets the reason alone.
std::optional<Recording> ReadOrSkip(const std::string& file, StreamFormat format, std::vector<std::string>* skipped,
                                    std::string* reason = nullptr);

/// Reads every recording under `path` (a folder, one file, or a comma-separated list of
/// them: one dataset from several folders), cuts windows, computes the
/// raw descriptors, the scaling ranges over all of them, and the scaled descriptors.
/// Windows without a known gesture, rejected windows and unreadable files are listed in
/// `skipped`. Throws std::runtime_error if nothing usable remains.
Dataset LoadRecorded(const std::string& path, const DatasetOptions& options);
/// The same over a chosen list of files (a split by subject); `path` names the dataset.
Dataset LoadRecorded(const std::string& path, const std::vector<std::string>& files, const DatasetOptions& options);

/// The raw descriptor of an accepted window in config's kind (its frames, or for
/// DescriptorKind::kStatistics its body frames); false if the window lacks what it needs.
bool RawDescriptorOf(const RecordedWindow& window, const DescriptorConfig& config, Descriptor* raw);

/// Pushes a window into an engine's window for the engine's descriptor kind: the followed
/// joint's frames (PushFrame), or for DescriptorKind::kStatistics the body frames (PushBody).
/// kOk, or the first refusal (kWindowNotFull when the window lacks the frames the kind needs).
template <class EngineT>
Status PushWindow(EngineT& engine, const std::vector<Point3>& frames, const std::vector<BodyFrame>& body) {
  if (engine.config().descriptor.kind == DescriptorKind::kStatistics) {
    if (body.size() != kWindowFrames) return Status::kWindowNotFull;
    for (const BodyFrame& f : body) BECKON_TRY(engine.PushBody(f));
    return Status::kOk;
  }
  if (frames.size() != kWindowFrames) return Status::kWindowNotFull;
  for (const Point3& p : frames) BECKON_TRY(engine.PushFrame(Vec3(p[0], p[1], p[2])));
  return Status::kOk;
}

/// Fits config's scaling on raw descriptors: the instants' ranges (`mode`), or each statistics
/// feature's mean and population standard deviation (a feature that never varies keeps scale 1).
/// Throws, naming `name`, when there is nothing to fit or no range.
void FitScaling(const std::vector<const Descriptor*>& raws, Scaling mode, const std::string& name, DescriptorConfig* config);

/// Fits d's scaling (the instants' ranges in `mode`, or the statistics' feature scaling) on the
/// samples `fit` (indices into d.samples) and scales every sample with it: a pretraining set
/// fits the scaling a person's performances are then described in. Throws if `fit` is empty
/// or spans no range.
void Rescale(Dataset& d, Scaling mode, const std::vector<std::size_t>& fit);

/// Medoid (in raw descriptor space) of the samples of type g; throws if there are none.
Descriptor Medoid(const Dataset& d, Gesture g);

/// The ideal dataset (docs/algorithm.md §1, §9; the paper's §IV-A): per type, ideal_per_type copies
/// of the exemplar with each raw field multiplied by (1 + u), u ~ U[-noise, +noise], then scaled
/// with the source dataset's ranges (options.ideal_scaling: or ranges over the source and the
/// copies; values beyond the ranges are not clamped). Exemplar = the medoid of each type.
Dataset MakeIdeal(const Dataset& source, const DatasetOptions& options, std::uint64_t seed);

/// Where beckon's data (the bundled takes, kinect2-laban/) is, and why that folder.
struct DataDir {
  std::string path;
  /// "beside the binary" (<bin>/../share/beckon, an installed beckon), "BECKON_DATA_DIR" (the
  /// environment variable), or "the source tree" (the path compiled into a build).
  std::string source;
};
/// The first of: <folder of the running binary>/../share/beckon if it holds kinect2-laban/
/// (the install layout, wherever the prefix was copied); $BECKON_DATA_DIR if set (used as
/// given, so a wrong value is named by the error); the source tree's host/data.
DataDir FindDataDir();

/// The project's bundled Laban takes: FindDataDir().path + "/kinect2-laban". Throws
/// std::runtime_error naming the folder and how it was chosen if it is missing.
std::string BundledLabanDir();

/// Indices of a per-run stratified split: `fraction` of every type (rounded) for
/// pretraining, the rest for action learning, drawn with rng.
struct Split {
  std::vector<std::size_t> pretrain;
  std::vector<std::size_t> learn;
};
Split StratifiedSplit(const Dataset& d, double fraction, Rng& rng);

/// beckon::Shuffle (rng.h) over a vector.
inline void Shuffle(std::vector<std::size_t>& v, Rng& rng) { beckon::Shuffle(v.data(), v.size(), rng); }

}  // namespace beckon::host
