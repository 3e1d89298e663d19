// What the teaching page's buttons perform: the recorded windows of a dataset's gestures.
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "teach/teach_internal.h"

namespace beckon::host {

namespace teach_detail {

std::vector<RecordedWindow> WindowsOf(const Recording& rec, const DatasetOptions& options) {
  const JointChoice joint = JointFor(rec, options.joint);
  std::vector<RecordedWindow> windows = CutWindows(rec, joint, options.descriptor.frame, options.descriptor.kind);
  if (windows.empty()) windows.push_back(TakeWindow(rec, joint, options.descriptor.frame, options.descriptor.kind));
  return windows;
}

const GestureWindow* MedoidWindow(const std::vector<GestureWindow>& windows, Gesture g) {
  const GestureWindow* best = nullptr;
  double best_sum = std::numeric_limits<double>::infinity();
  for (const GestureWindow& a : windows) {
    if (a.gesture != g) continue;
    double sum = 0.0;
    for (const GestureWindow& b : windows) {
      if (b.gesture == g) sum += static_cast<double>((a.raw - b.raw).norm());
    }
    if (sum < best_sum) {
      best_sum = sum;
      best = &a;
    }
  }
  return best;
}

}  // namespace teach_detail

using namespace teach_detail;

// ---------------------------------------------------------------------------------------------
// Data
// ---------------------------------------------------------------------------------------------

TeachData LoadTeachData(const std::string& spec, const DatasetOptions& options, std::uint64_t seed) {
  TeachData t;
  t.options = options;
  if (spec == "ideal" || spec.rfind("ideal:", 0) == 0) {
    t.recordings = spec == "ideal" ? BundledLabanDir() : spec.substr(6);
    const Dataset source = LoadRecorded(t.recordings, options);
    t.dataset = MakeIdeal(source, options, seed);
    t.dataset.name = spec;
    t.dataset.skipped = source.skipped;
  } else {
    t.recordings = spec;
    t.dataset = LoadRecorded(spec, options);
  }
  for (const std::string& file : RecordingFiles(t.recordings)) {
    Recording rec;
    try {
      rec = ReadRecording(file, options.format);
    } catch (const ReadError&) {
      continue;  // LoadRecorded has listed it in dataset.skipped
    }
    for (const RecordedWindow& w : CutWindows(rec, JointFor(rec, options.joint), options.descriptor.frame, options.descriptor.kind)) {
      if (!w.accepted()) continue;
      const std::optional<Gesture> g = options.gestures.Classify(w);
      if (!g) continue;
      GestureWindow gw;
      gw.gesture = *g;
      gw.origin = w.Describe();
      if (!RawDescriptorOf(w, options.descriptor, &gw.raw)) continue;
      gw.frames = w.frames;
      gw.body = w.body;
      gw.person = PersonOf(file);
      t.windows.push_back(std::move(gw));
    }
  }
  if (t.windows.empty()) throw std::runtime_error(t.recordings + ": no recorded window of a known gesture to perform");
  if (spec == "ideal" || spec.rfind("ideal:", 0) == 0) {
    // The ideal dataset is one exemplar per gesture (the medoid of its windows, docs/algorithm.md
    // §9) with noise: its buttons perform that exemplar's window, the performance the GNG was
    // shown.
    std::vector<GestureWindow> exemplars;
    for (std::size_t g = 0; g < t.dataset.vocabulary.size(); ++g) {
      if (const GestureWindow* best = MedoidWindow(t.windows, static_cast<Gesture>(g))) exemplars.push_back(*best);
    }
    t.windows = std::move(exemplars);
  }
  return t;
}

Dataset PretrainingWithout(const TeachData& data, const std::string& person) {
  Dataset others;
  others.name = data.dataset.name + " without " + person;
  others.descriptor = data.dataset.descriptor;
  others.vocabulary = data.dataset.vocabulary;
  for (const Sample& smp : data.dataset.samples) {
    if (smp.person != person) others.samples.push_back(smp);
  }
  if (others.samples.empty()) throw std::runtime_error(data.dataset.name + ": no other people to pretrain on than " + person);
  std::vector<std::size_t> all(others.samples.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  Rescale(others, data.options.scaling, all);
  return others;
}

TeachData AsPerson(TeachData data, const std::string& person) {
  std::vector<GestureWindow> own;
  std::set<std::string> people;
  for (GestureWindow& w : data.windows) {
    people.insert(w.person);
    if (w.person == person) own.push_back(std::move(w));
  }
  if (own.empty()) {
    std::string names;
    for (const std::string& p : people) names += (names.empty() ? "" : ", ") + (p.empty() ? std::string("(none)") : p);
    throw std::runtime_error(data.recordings + ": no window of person " + person + " (the people there: " + names + ")");
  }
  Dataset others = PretrainingWithout(data, person);
  others.name = data.dataset.name + ", as " + person + " (pretrained on the others)";
  data.dataset = std::move(others);
  data.windows = std::move(own);
  data.person = person;
  return data;
}

}  // namespace beckon::host
