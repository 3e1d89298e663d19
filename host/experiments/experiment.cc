#include "experiments/experiment.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "experiments/plot.h"
#include "robot/turtlesim.h"
#include "beckon/model_image.h"
#include "beckon/options.h"

namespace beckon::host {
namespace fs = std::filesystem;

const char* LearnerName(LearnerKind k) { return k == LearnerKind::kGng ? "gng" : "knn"; }

const char* RadiusName(Radius r) { return options::Spell(options::kRadius, r); }

std::string LearnerSpec::Label() const {
  if (kind == LearnerKind::kGng) return std::string("GNG ") + RadiusName(radius);
  return std::string("kNN k=") + KnnK();
}

const char* LearnerSpec::KnnK() const {
  static const char* const kK[] = {"1", "3", "5"};
  return kK[static_cast<std::size_t>(radius)];
}

std::string LearnerSpec::Slug() const {
  return kind == LearnerKind::kGng ? std::string("gng_") + RadiusName(radius) : std::string("knn_k") + KnnK();
}

std::vector<LearnerSpec> AllLearners() {
  std::vector<LearnerSpec> all;
  for (LearnerKind k : {LearnerKind::kGng, LearnerKind::kKnn}) {
    for (Radius r : {Radius::kSmall, Radius::kMedium, Radius::kLarge}) all.push_back({k, r});
  }
  return all;
}

namespace {

double NowSeconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// SplitMix64 finaliser: independent seeds per (run, learner) from one --seed.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

template <class T>
struct TypeTag {  // a type passed to a generic lambda
  using type = T;
};

struct RunOutput {
  std::vector<std::array<double, kMaxGestures>> curve;  // E_g(t)
  double cumulative = 0.0;
  std::vector<Snapshot> snapshots;
  std::size_t nodes = 0;
};

// What every learner of one kind shares within a run: the split, the pretrained engine and
// the data order's generator as pretraining left it. The engine seed depends on (seed, run,
// kind) and pretraining never reads the radius (Engine::SetRadius), so the learners of a
// kind pretrain once and each starts from a copy: the same state as pretraining its own.
template <class EngineT>
struct Pretrained {
  Split split;
  Rng data_rng;
  std::unique_ptr<EngineT> engine = std::make_unique<EngineT>();
};

template <class EngineT>
Pretrained<EngineT> PretrainOne(const Dataset& data, const ExperimentOptions& opt, LearnerKind kind, int run) {
  // The split and the sample orders depend on (seed, run) only, so every learner of a run
  // sees the same data in the same order; the learner's own randomness is separate.
  Pretrained<EngineT> p;
  p.data_rng = Rng(Mix(opt.seed ^ Mix(static_cast<std::uint64_t>(run))), 0xDA7A);
  p.split = StratifiedSplit(data, opt.pretrain_fraction, p.data_rng);
  EngineConfig config = opt.engine;
  config.descriptor = data.descriptor;
  const std::uint64_t engine_seed =
      Mix(opt.seed + 0x1000ULL * static_cast<std::uint64_t>(run) + static_cast<std::uint64_t>(kind));
  if (p.engine->Init(config, engine_seed) != Status::kOk) throw std::invalid_argument("invalid engine configuration");

  const bool memory_b = kind == LearnerKind::kKnn && opt.knn_memory == KnnMemory::kLearning;
  std::vector<std::size_t> order = memory_b ? p.split.learn : p.split.pretrain;
  const int pretrain_epochs = kind == LearnerKind::kGng ? opt.pretrain_epochs : 1;
  for (int e = 0; e < pretrain_epochs; ++e) {
    if (kind == LearnerKind::kGng) Shuffle(order, p.data_rng);
    for (std::size_t i : order) {
      if (p.engine->Pretrain(data.samples[i].scaled) != Status::kOk) throw std::runtime_error("pretraining failed");
    }
  }
  return p;
}

template <class EngineT>
RunOutput LearnOne(const Dataset& data, const ExperimentOptions& opt, const LearnerSpec& spec, int run,
                   const Pretrained<EngineT>& pretrained, const std::array<Descriptor, kMaxGestures>& exemplars,
                   bool want_snapshots) {
  const Split& split = pretrained.split;
  Rng data_rng = pretrained.data_rng;
  auto engine = std::make_unique<EngineT>(*pretrained.engine);
  if (engine->SetRadius(spec.radius) != Status::kOk) throw std::invalid_argument("invalid radius");
  const LearnerConfig& learner = engine->config().learner;

  RunOutput out;
  out.curve.resize(static_cast<std::size_t>(opt.epochs));
  std::array<std::size_t, kMaxGestures> count{};
  for (std::size_t i : split.learn) ++count[static_cast<std::size_t>(data.samples[i].type)];
  std::vector<std::size_t> order = split.learn;
  const float tolerance = opt.tolerance > 0.0 ? static_cast<float>(opt.tolerance) : DoneTolerance(learner);
  // kNN: the memory is fixed from here on, so each sample's k nearest never change within the
  // run. They are computed once per sample instead of 250 times (identical decisions; the
  // engine checks the list).
  constexpr bool kKnn = std::is_same_v<EngineT, KnnEngine>;
  std::vector<std::array<NodeIndex, kMaxK>> neighbours(kKnn ? data.samples.size() : 0);
  std::vector<std::uint8_t> neighbour_count(neighbours.size(), 0);
  for (int epoch = 1; epoch <= opt.epochs; ++epoch) {
    Shuffle(order, data_rng);
    std::array<double, kMaxGestures> sum{};
    for (std::size_t i : order) {
      const Sample& s = data.samples[i];
      const Goal& goal = data.vocabulary.GoalOf(s.type);
      Decision d;
      Status decided = Status::kOk;
      if constexpr (kKnn) {
        if (neighbour_count[i] == 0) {
          neighbour_count[i] = static_cast<std::uint8_t>(
              engine->model().Neighbours(s.scaled, learner, neighbours[i].data()));
        }
        decided = engine->DecideOnNeighbourhood(s.scaled, neighbours[i].data(), neighbour_count[i], &d);
      } else {
        decided = engine->DecideOn(s.scaled, &d);
      }
      if (decided != Status::kOk) throw std::runtime_error("decide failed");
      const Reward r = GoalReward(d, goal, tolerance);
      if (engine->Reward(r) != Status::kOk) throw std::runtime_error("reward failed");
      sum[static_cast<std::size_t>(s.type)] += static_cast<double>(GoalError(d.action, goal));
    }
    auto& row = out.curve[static_cast<std::size_t>(epoch - 1)];
    for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
      row[g] = count[g] > 0 ? sum[g] / static_cast<double>(count[g]) : 0.0;
      out.cumulative += row[g];
    }
    if (want_snapshots &&
        std::find(opt.snapshot_epochs.begin(), opt.snapshot_epochs.end(), epoch) != opt.snapshot_epochs.end()) {
      Snapshot snap;
      snap.epoch = epoch;
      for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
        const NodeIndex n = engine->model().Reference(exemplars[g]);
        if (n != kNoNode) snap.action[g] = engine->model().actions().pose(n);
      }
      out.snapshots.push_back(snap);
    }
  }
  out.nodes = engine->model().size();
  if (run == 0 && opt.run0_model) {
    std::vector<std::uint8_t> image(ModelImageCapacity<std::decay_t<decltype(engine->model())>>());
    std::size_t size = 0;
    if (SaveModelImage(*engine, image.data(), image.size(), &size) != Status::kOk) {
      throw std::runtime_error("saving the model image failed");
    }
    image.resize(size);
    opt.run0_model(spec, image);
  }
  return out;
}

}  // namespace

ExperimentResult RunExperiment(const Dataset& data, const ExperimentOptions& options) {
  if (options.runs < 1 || options.epochs < 1 || options.pretrain_epochs < 0) {
    throw std::invalid_argument("runs and epochs must be at least 1, pretraining epochs at least 0");
  }
  if (!(options.pretrain_fraction > 0.0 && options.pretrain_fraction < 1.0)) {
    throw std::invalid_argument("the pretraining fraction must lie strictly between 0 and 1");
  }
  for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
    if (data.CountOf(static_cast<Gesture>(g)) < 2) {
      throw std::invalid_argument(data.name + ": needs at least two samples of " + data.vocabulary.Title(static_cast<Gesture>(g)));
    }
  }
  ExperimentResult result;
  result.dataset = data.name;
  result.samples = data.samples.size();
  result.vocabulary = data.vocabulary;
  for (std::size_t g = 0; g < data.vocabulary.size(); ++g) result.per_type[g] = data.CountOf(static_cast<Gesture>(g));
  result.options = options;
  result.options.progress = nullptr;
  result.options.run0_model = nullptr;
  const std::vector<LearnerSpec> learners = options.learners.empty() ? AllLearners() : options.learners;

  std::array<Descriptor, kMaxGestures> exemplars;
  for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
    exemplars[g] = ScaleDescriptor(Medoid(data, static_cast<Gesture>(g)), data.descriptor);
  }

  // A work unit is one run of one learner kind: it pretrains once and learns with each of
  // the kind's learners. GNG first: its units are the long ones, the short kNN ones fill in.
  std::vector<std::vector<std::size_t>> kinds;  // indices into learners, one list per kind
  for (LearnerKind k : {LearnerKind::kGng, LearnerKind::kKnn}) {
    std::vector<std::size_t> of_kind;
    for (std::size_t l = 0; l < learners.size(); ++l) {
      if (learners[l].kind == k) of_kind.push_back(l);
    }
    if (!of_kind.empty()) kinds.push_back(std::move(of_kind));
  }
  const std::size_t runs = static_cast<std::size_t>(options.runs);
  const std::size_t total = learners.size() * runs;  // progress counts learner runs
  const std::size_t units = kinds.size() * runs;
  std::vector<RunOutput> outputs(total);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const double start = NowSeconds();
  auto run_unit = [&](const std::vector<std::size_t>& of_kind, int run, auto tag) {
    using EngineT = typename decltype(tag)::type;
    const Pretrained<EngineT> pretrained = PretrainOne<EngineT>(data, options, learners[of_kind[0]].kind, run);
    for (std::size_t l : of_kind) {
      outputs[l * runs + static_cast<std::size_t>(run)] =
          LearnOne(data, options, learners[l], run, pretrained, exemplars, run == 0);
      const std::size_t finished = ++done;
      if (options.progress) options.progress(finished, total);
    }
  };
  auto worker = [&] {
    for (std::size_t item = next++; item < units; item = next++) {
      const std::vector<std::size_t>& of_kind = kinds[item / runs];
      const int run = static_cast<int>(item % runs);
      try {
        if (learners[of_kind[0]].kind == LearnerKind::kGng) {
          run_unit(of_kind, run, TypeTag<GngEngine>{});
        } else {
          run_unit(of_kind, run, TypeTag<KnnEngine>{});
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : std::thread::hardware_concurrency();
  threads = std::max(1U, std::min<unsigned>(threads, static_cast<unsigned>(units)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  result.wall_s = NowSeconds() - start;

  for (std::size_t l = 0; l < learners.size(); ++l) {
    LearnerResult lr;
    lr.spec = learners[l];
    lr.k = lr.spec.kind == LearnerKind::kKnn ? options.engine.learner.knn_k[static_cast<std::size_t>(lr.spec.radius)] : 0;
    const auto epochs = static_cast<std::size_t>(options.epochs);
    lr.curve_mean.assign(epochs, {});
    lr.curve_std.assign(epochs, {});
    for (std::size_t r = 0; r < runs; ++r) {
      const RunOutput& o = outputs[l * runs + r];
      lr.cumulative.push_back(o.cumulative);
      for (std::size_t e = 0; e < epochs; ++e) {
        for (std::size_t g = 0; g < data.vocabulary.size(); ++g) lr.curve_mean[e][g] += o.curve[e][g] / static_cast<double>(runs);
      }
    }
    for (std::size_t r = 0; r < runs; ++r) {
      const RunOutput& o = outputs[l * runs + r];
      for (std::size_t e = 0; e < epochs; ++e) {
        for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
          const double d = o.curve[e][g] - lr.curve_mean[e][g];
          lr.curve_std[e][g] += d * d / static_cast<double>(runs);
        }
      }
    }
    for (auto& row : lr.curve_std) {
      for (double& v : row) v = std::sqrt(v);
    }
    double sum = 0.0;
    for (double c : lr.cumulative) sum += c;
    lr.ce_mean = sum / static_cast<double>(runs);
    double var = 0.0;
    for (double c : lr.cumulative) var += (c - lr.ce_mean) * (c - lr.ce_mean);
    lr.ce_std = runs > 1 ? std::sqrt(var / static_cast<double>(runs - 1)) : 0.0;
    lr.final_epoch = lr.curve_mean.back();
    lr.snapshots = outputs[l * runs].snapshots;
    lr.final_nodes = outputs[l * runs].nodes;
    result.results.push_back(std::move(lr));
  }
  return result;
}

namespace {

nlohmann::json SummaryJson(const ExperimentResult& r) {
  nlohmann::json j;
  j["dataset"] = r.dataset;
  j["samples"] = r.samples;
  for (std::size_t g = 0; g < r.vocabulary.size(); ++g) j["samples_per_type"][r.vocabulary.Key(static_cast<Gesture>(g))] = r.per_type[g];
  j["runs"] = r.options.runs;
  j["epochs"] = r.options.epochs;
  j["pretrain_epochs"] = r.options.pretrain_epochs;
  j["seed"] = r.options.seed;
  j["wall_s"] = r.wall_s;
  const LearnerConfig& lc = r.options.engine.learner;
  j["learner_config"] = {{"step_len", lc.step_len},
                         {"delta_max_deg", lc.delta_max_rad * 180.0F / 3.14159265F},
                         {"strict_q", lc.strict_q},
                         {"retrain_on_miss", lc.retrain_on_miss},
                         {"init_heading", options::Spell(options::kInitHeading, lc.init_heading)},
                         {"rule", options::Spell(options::kRule, lc.rule)},
                         {"spread", options::Spell(options::kSpread, lc.spread)},
                         {"medium", options::Spell(options::kMedium, lc.medium)},
                         {"knn_memory", r.options.knn_memory == KnnMemory::kLearning ? "learning" : "pretraining"},
                         {"search", options::Spell(options::kSearch, lc.search)},
                         {"step_growth", lc.step_growth},
                         {"step_shrink", lc.step_shrink},
                         {"world_half_extent", lc.world_half_extent},
                         {"region_settle", lc.region_settle},
                         {"region_widen", lc.region_widen},
                         {"tolerance", r.options.tolerance > 0.0 ? r.options.tolerance : static_cast<double>(DoneTolerance(lc))}};
  nlohmann::json results = nlohmann::json::array();
  for (const LearnerResult& lr : r.results) {
    nlohmann::json e;
    e["learner"] = LearnerName(lr.spec.kind);
    e["radius"] = RadiusName(lr.spec.radius);
    if (lr.spec.kind == LearnerKind::kKnn) e["k"] = lr.k;
    e["cumulative_error"] = {{"mean", lr.ce_mean}, {"std", lr.ce_std}};
    for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
      e["final_epoch_error"][r.vocabulary.Key(static_cast<Gesture>(g))] = lr.final_epoch[g];
    }
    e["final_size"] = lr.final_nodes;
    results.push_back(e);
  }
  j["results"] = results;
  return j;
}

Rgb TypeColor(std::size_t g) { return SeriesColor(g); }

}  // namespace

std::string DatasetDisplayName(const std::string& dataset) {
  const std::size_t colon = dataset.find(':');
  const std::string prefix = colon == std::string::npos ? "" : dataset.substr(0, colon + 1);
  std::string path = dataset.substr(prefix.size());
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const std::size_t slash = path.find_last_of('/');
  return prefix + (slash == std::string::npos ? path : path.substr(slash + 1));
}

std::vector<std::string> WriteExperiment(const ExperimentResult& r, const std::string& out_dir,
                                         std::vector<std::string>* removed) {
  fs::create_directories(out_dir);
  std::vector<std::string> written;
  {
    const std::string path = out_dir + "/summary.json";
    std::ofstream f(path);
    f << SummaryJson(r).dump(2) << "\n";
    if (!f) throw std::runtime_error(path + ": cannot write");
    written.push_back(path);
  }
  {
    const std::string path = out_dir + "/curves.csv";
    std::ofstream f(path);
    f << "learner,radius,k,epoch,gesture,mean_error,std_error\n";
    for (const LearnerResult& lr : r.results) {
      for (std::size_t e = 0; e < lr.curve_mean.size(); ++e) {
        for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
          f << LearnerName(lr.spec.kind) << ',' << RadiusName(lr.spec.radius) << ',' << lr.k << ',' << e + 1 << ','
            << r.vocabulary.Key(static_cast<Gesture>(g)) << ',' << lr.curve_mean[e][g] << ',' << lr.curve_std[e][g] << '\n';
        }
      }
    }
    if (!f) throw std::runtime_error(path + ": cannot write");
    written.push_back(path);
  }
  // Fig. 9: one panel per learner, one curve per gesture type with a +-1 std band, and the
  // error of a robot that never moves (every Table I goal is 5.59 units from the spawn).
  double still = 0.0;
  for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
    still += static_cast<double>(GoalError(beckon::Pose{}, r.vocabulary.GoalOf(static_cast<Gesture>(g)))) /
             static_cast<double>(r.vocabulary.size());
  }
  char still_label[48];
  std::snprintf(still_label, sizeof still_label, "no learning (%.2f)", still);
  std::vector<Panel> panels;
  for (const LearnerResult& lr : r.results) {
    Panel p;
    p.title = lr.spec.Label();
    if (!lr.curve_mean.empty()) {
      Series none;
      none.label = still_label;
      none.color = Rgb{128, 128, 128};
      none.dashed = true;
      none.line_width = 1.0;
      none.y.assign(lr.curve_mean.size(), still);
      p.series.push_back(std::move(none));
    }
    for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
      Series s;
      s.label = r.vocabulary.Title(static_cast<Gesture>(g));
      s.color = TypeColor(g);
      for (std::size_t e = 0; e < lr.curve_mean.size(); ++e) {
        s.y.push_back(lr.curve_mean[e][g]);
        s.band_low.push_back(std::max(0.0, lr.curve_mean[e][g] - lr.curve_std[e][g]));
        s.band_high.push_back(lr.curve_mean[e][g] + lr.curve_std[e][g]);
      }
      p.series.push_back(std::move(s));
    }
    panels.push_back(std::move(p));
  }
  PanelGridOptions grid;
  grid.title = "Average error per gesture type - " + DatasetDisplayName(r.dataset) + " (" + std::to_string(r.options.runs) +
               " runs, mean ± 1 std)";
  grid.y_label = "average error (turtlesim units)";
  grid.columns = 3;
  for (const std::string& f : PlotPanels(out_dir + "/learning_curves", panels, grid)) written.push_back(f);

  // Fig. 10: the learned action of each type's exemplar after the snapshot epochs (run 0),
  // driven by the turtlesim-compatible robot: rotate, drive, rotate, pen down.
  for (const LearnerResult& lr : r.results) {
    if (lr.snapshots.empty()) continue;
    std::vector<TrajectoryScene> scenes;
    for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
      TrajectoryScene scene;
      scene.title = std::string(r.vocabulary.Title(static_cast<Gesture>(g))) + " - " + lr.spec.Label() + " (run 0, " +
                    DatasetDisplayName(r.dataset) + ")";
      const Goal& goal = r.vocabulary.GoalOf(static_cast<Gesture>(g));
      scene.goals.push_back({kSpawnX + static_cast<double>(goal.x), kSpawnY + static_cast<double>(goal.y),
                             static_cast<double>(goal.theta), r.vocabulary.Title(static_cast<Gesture>(g))});
      for (std::size_t s = 0; s < lr.snapshots.size(); ++s) {
        TurtleSim sim;
        const beckon::Pose& a = lr.snapshots[s].action[g];
        const MoveResult move = MoveFromSpawn(sim, "turtle1", RelativePose{static_cast<double>(a.x), static_cast<double>(a.y), static_cast<double>(a.theta)});
        TrajectoryTrace trace;
        trace.label = "after " + std::to_string(lr.snapshots[s].epoch) + " epochs";
        // Distinct on the turtlesim blue, the last (the learned action) white like the pen.
        static constexpr Rgb kEarlier[] = {{255, 214, 102}, {255, 140, 120}, {140, 255, 170}};
        const std::size_t from_last = lr.snapshots.size() - 1 - s;
        trace.color = from_last == 0 ? Rgb{255, 255, 255} : kEarlier[(from_last - 1) % 3];
        trace.poses = move.path;
        trace.draw_turtle = s + 1 == lr.snapshots.size();
        scene.traces.push_back(std::move(trace));
      }
      // A panel with no path says why: every snapshot's action is the start pose.
      bool moved = false;
      for (const Snapshot& snap : lr.snapshots) {
        const beckon::Pose& a = snap.action[g];
        moved = moved || std::hypot(static_cast<double>(a.x), static_cast<double>(a.y)) > 1e-6;
      }
      if (!moved) scene.note = "no path: the learned action is still (0, 0), the start pose";
      scenes.push_back(std::move(scene));
    }
    for (const std::string& f : DrawTrajectoryPanels(out_dir + "/trajectories_" + lr.spec.Slug(), scenes)) {
      written.push_back(f);
    }
  }
  // What an earlier run wrote here and this one did not.
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    const bool ours = name == "summary.json" || name == "curves.csv" ||
                      ((name.rfind("learning_curves.", 0) == 0 || name.rfind("trajectories_", 0) == 0) &&
                       (ext == ".png" || ext == ".svg"));
    if (!ours || !e.is_regular_file()) continue;
    if (std::find(written.begin(), written.end(), out_dir + "/" + name) != written.end()) continue;
    std::error_code ec;
    fs::remove(e.path(), ec);
    if (!ec && removed != nullptr) removed->push_back(e.path().string());
  }
  return written;
}

std::vector<std::string> ExperimentWarnings(const Dataset& data, const ExperimentOptions& options) {
  std::size_t memory = 0;  // StratifiedSplit's pretraining share, per gesture
  for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
    const auto n = static_cast<double>(data.CountOf(static_cast<Gesture>(g)));
    memory += static_cast<std::size_t>(std::lround(options.pretrain_fraction * n));
  }
  if (options.knn_memory == KnnMemory::kLearning) memory = data.samples.size() - memory;
  memory = std::min(memory, kKnnCapacity);
  std::vector<std::string> out;
  const std::vector<LearnerSpec> learners = options.learners.empty() ? AllLearners() : options.learners;
  for (const LearnerSpec& spec : learners) {
    if (spec.kind != LearnerKind::kKnn) continue;
    const std::size_t k = options.engine.learner.knn_k[static_cast<std::size_t>(spec.radius)];
    if (memory >= k) continue;
    out.push_back(spec.Label() + ": the kNN memory holds only " + std::to_string(memory) + " samples (the " +
                  std::to_string(static_cast<int>(std::lround(options.pretrain_fraction * 100))) + " % pretraining share of " +
                  std::to_string(data.samples.size()) + "), fewer than k = " + std::to_string(k) +
                  ": it decides like k = " + std::to_string(memory) + ", and its results equal the smaller k's");
  }
  return out;
}

std::string WorkEstimate(const Dataset& data, const ExperimentOptions& options) {
  constexpr double kDemoDecisions = 100.0 * 6 * 250 * 450;  // the demo, at the pace below
  constexpr double kDemoSeconds = 25.0;
  const double learners = static_cast<double>(options.learners.empty() ? AllLearners().size() : options.learners.size());
  const double decisions = static_cast<double>(options.runs) * learners * static_cast<double>(options.epochs) *
                           (1.0 - options.pretrain_fraction) * static_cast<double>(data.samples.size());
  const double seconds = decisions / kDemoDecisions * kDemoSeconds;
  if (seconds < 600) return "";
  char text[200];
  std::snprintf(text, sizeof text, "%d runs x %.0f learners x %d epochs is %.2g decisions: roughly %s on two idle cores "
                "(the demo's pace; the progress line's ETA, after the first run, is measured)",
                options.runs, learners, options.epochs, decisions, ProgressBar::Duration(seconds).c_str());
  return text;
}

std::string FormatTable(const ExperimentResult& r) {
  // Table II of the paper (average cumulative error, 100 runs), GNG only.
  const bool ideal = r.dataset.rfind("ideal", 0) == 0;
  auto paper = [&](const LearnerResult& lr) -> std::string {
    if (lr.spec.kind != LearnerKind::kGng) return "-";
    static const double kReal[] = {825.25, 977.49, 2124.34};
    static const double kIdeal[] = {743.67, 615.66, 584.14};
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", (ideal ? kIdeal : kReal)[static_cast<std::size_t>(lr.spec.radius)]);
    return buf;
  };
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "Average cumulative error, %d runs x %d epochs, seed %llu - %s (%zu samples)\n",
                r.options.runs, r.options.epochs, static_cast<unsigned long long>(r.options.seed), r.dataset.c_str(),
                r.samples);
  out << line;
  // The paper's three keep their short heading; another vocabulary is listed in its order.
  const bool paper_three = r.vocabulary.SameAs(PaperVocabulary());
  std::snprintf(line, sizeof line, "%-12s %-7s %20s %14s   %-26s\n", "learner", "radius", "cumulative error",
                ideal ? "paper (ideal)" : "paper (real)",
                paper_three ? "final epoch: closer/away/stop" : "final epoch, per gesture in vocabulary order");
  out << line;
  for (const LearnerResult& lr : r.results) {
    char ce[48];
    std::snprintf(ce, sizeof ce, "%.1f +- %.1f", lr.ce_mean, lr.ce_std);
    std::string finals;
    for (std::size_t g = 0; g < r.vocabulary.size(); ++g) {
      char v[24];
      std::snprintf(v, sizeof v, "%s%.3f", g > 0 ? " / " : "", lr.final_epoch[g]);
      finals += v;
    }
    std::snprintf(line, sizeof line, "%-12s %-7s %20s %14s   %s\n", lr.spec.Label().c_str(),
                  lr.spec.kind == LearnerKind::kGng ? RadiusName(lr.spec.radius) : "-", ce, paper(lr).c_str(), finals.c_str());
    out << line;
  }
  return out.str();
}

}  // namespace beckon::host
