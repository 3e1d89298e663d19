#pragma once
// The paper's protocol (docs/algorithm.md §6): for every learner (GNG with the small, medium and
// large neighbourhoods; kNN with k = 1, 3, 5), N independent runs of
//   stratified 40 / 60 split -> pretraining (GNG: epochs of the 300; kNN: memory fill)
//   -> E action-learning epochs with the goal teacher,
// recording the per-epoch, per-type mean error (Fig. 9) and the cumulative error (Table II).
// Runs are spread over threads; results do not depend on the thread count.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiments/progress.h"  // ProgressBar, used with ExperimentOptions::progress
#include "beckon/engine.h"
#include "datasets/dataset.h"

namespace beckon::host {

enum class LearnerKind : std::uint8_t { kGng, kKnn };
const char* LearnerName(LearnerKind k);  // "gng", "knn"
const char* RadiusName(Radius r);        // options::kRadius: "small", "medium", "large"

struct LearnerSpec {
  LearnerKind kind = LearnerKind::kGng;
  Radius radius = Radius::kLarge;
  std::string Label() const;  // "GNG large", "kNN k=5"
  std::string Slug() const;   // "gng_large", "knn_k5" (file names: kNN by its k)
  const char* KnnK() const;   // kNN: "1", "3", "5" for small, medium, large
};

/// What the kNN baseline remembers (docs/algorithm.md §5).
enum class KnnMemory : std::uint8_t {
  kPretraining,  ///< default, memory A: the pretraining samples
  kLearning,     ///< option, memory B: the learning samples themselves (each its own nearest)
};

struct ExperimentOptions {
  int runs = 100;
  int pretrain_epochs = 50;  ///< GNG pretraining epochs (INTERPRETED default: docs/algorithm.md §2)
  int epochs = 250;          ///< action-learning epochs
  std::uint64_t seed = 1;
  std::vector<LearnerSpec> learners;  ///< empty: all six
  double pretrain_fraction = 0.4;     ///< 300 of 750 in the paper
  EngineConfig engine;                ///< GNG and learner settings (ranges come from the data)
  KnnMemory knn_memory = KnnMemory::kPretraining;
  /// The goal teacher's done tolerance, turtlesim units; 0: the step length (docs/algorithm.md §3,
  /// the paper's 0.1). Set it when the steps adapt (--preset few-rewards starts at 1 unit).
  double tolerance = 0.0;
  int threads = 0;                    ///< 0: every hardware thread
  std::vector<int> snapshot_epochs{5, 25, 100};  ///< Fig. 10 trails (run 0)
  /// Called from worker threads as runs finish: (finished, total).
  std::function<void(std::size_t, std::size_t)> progress;
  /// If set, called from a worker thread with the model image (model_image.h) of each
  /// learner's run 0 after its last epoch (for `beckon experiment --model`).
  std::function<void(const LearnerSpec&, const std::vector<std::uint8_t>&)> run0_model;
};

/// Every learner the protocol compares, in Table II order.
std::vector<LearnerSpec> AllLearners();

/// The learned action of each gesture type's exemplar after a given epoch of run 0.
struct Snapshot {
  int epoch = 0;
  std::array<beckon::Pose, kMaxGestures> action{};
};

struct LearnerResult {
  LearnerSpec spec;
  int k = 0;  ///< kNN k, 0 for GNG
  std::vector<double> cumulative;  ///< CE per run
  double ce_mean = 0.0;
  double ce_std = 0.0;
  /// Per epoch, per type: mean over runs of E_g(t), and its standard deviation.
  std::vector<std::array<double, kMaxGestures>> curve_mean;
  std::vector<std::array<double, kMaxGestures>> curve_std;
  std::array<double, kMaxGestures> final_epoch{};  ///< curve_mean of the last epoch
  std::vector<Snapshot> snapshots;                  ///< run 0
  std::size_t final_nodes = 0;                      ///< run 0: GNG nodes / kNN entries
};

struct ExperimentResult {
  std::string dataset;
  std::size_t samples = 0;
  std::array<std::size_t, kMaxGestures> per_type{};
  Vocabulary vocabulary = PaperVocabulary();  ///< the data's: what the per-gesture arrays index
  ExperimentOptions options;
  std::vector<LearnerResult> results;
  double wall_s = 0.0;
};

/// Runs the protocol. Throws std::invalid_argument for unusable options or data.
ExperimentResult RunExperiment(const Dataset& data, const ExperimentOptions& options);

/// The files of an experiment folder: summary.json, curves.csv, learning_curves.{png,svg},
/// trajectories_<learner>.{png,svg}. Returns the paths written.
/// Files of an earlier run that this one does not write again (a kNN-only rerun after a full
/// one: trajectories_gng_*.png) are removed, so the folder shows one run; only file names
/// WriteExperiment writes are touched, and `removed` (if given) lists them.
std::vector<std::string> WriteExperiment(const ExperimentResult& r, const std::string& out_dir,
                                         std::vector<std::string>* removed = nullptr);

/// A dataset as a figure's title names it: "msrc12" for /work/shared/data/msrc12,
/// "ideal:msrc12" for ideal:/.../msrc12; the machine's path stays out of published figures.
std::string DatasetDisplayName(const std::string& dataset);

/// What the user should know before a run: a kNN memory (the pretraining split, at most the
/// engine's capacity) that holds fewer samples than a learner's k makes that learner decide
/// like a smaller k (k = 3 and k = 5 then give the same results). One sentence each.
std::vector<std::string> ExperimentWarnings(const Dataset& data, const ExperimentOptions& options);

/// "" for a run of ordinary size; for a long one, a sentence with its size and a rough duration
/// from the demo's documented pace (100 runs x 6 learners x 250 epochs of 450 decisions in
/// about 25 s on two idle cores; docs/results.md), so `--runs 100000 --epochs 100000` says
/// what it asks before it starts. The progress line's ETA is the measured one.
std::string WorkEstimate(const Dataset& data, const ExperimentOptions& options);

/// A Table II-style text table (learner, radius, CE mean +- std, final-epoch errors), with
/// the paper's values beside where they exist.
std::string FormatTable(const ExperimentResult& r);

}  // namespace beckon::host
