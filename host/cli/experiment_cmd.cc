// beckon demo and beckon experiment: the paper's protocol (docs/algorithm.md §6) with plots.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "formats/model_file.h"
#include "commands.h"
#include "options.h"

namespace beckon::cli {
namespace {

std::vector<host::LearnerSpec> SelectLearners(const std::vector<std::string>& names) {
  std::vector<host::LearnerSpec> out;
  for (const host::LearnerSpec& s : host::AllLearners()) {
    for (const std::string& n : names) {
      if (n == host::LearnerName(s.kind)) out.push_back(s);
    }
  }
  return out;
}

/// Creates the output folder now and checks it takes files, so that a bad --out fails before
/// the computation rather than after it.
void CheckOutputFolder(const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    throw std::runtime_error("--out " + out + ": cannot create the folder" + (ec ? ": " + ec.message() : ""));
  }
  if (::access(out.c_str(), W_OK | X_OK) != 0) {
    throw std::runtime_error("--out " + out + ": cannot write in the folder: " + std::strerror(errno));
  }
}

void RunAndReport(const host::Dataset& data, host::ExperimentOptions opt, const std::string& out_dir) {
  std::string per_gesture;  // "come closer 250, go away 250, stop 250"
  for (std::size_t g = 0; g < data.vocabulary.size(); ++g) {
    const auto gesture = static_cast<Gesture>(g);
    per_gesture += std::string(g > 0 ? ", " : "") + data.vocabulary.Title(gesture) + " " + std::to_string(data.CountOf(gesture));
  }
  std::printf("dataset %s: %zu samples (%s)\n", data.name.c_str(), data.samples.size(), per_gesture.c_str());
  std::fflush(stdout);
  for (const std::string& w : host::ExperimentWarnings(data, opt)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const std::string estimate = host::WorkEstimate(data, opt);
  if (!estimate.empty()) std::fprintf(stderr, "note: %s\n", estimate.c_str());
  auto bar = std::make_shared<host::ProgressBar>("learning", "runs");
  opt.progress = [bar](std::size_t done, std::size_t total) { bar->Update(done, total); };
  bar->Update(0, static_cast<std::size_t>(opt.runs) * (opt.learners.empty() ? host::AllLearners().size() : opt.learners.size()));
  const host::ExperimentResult r = host::RunExperiment(data, opt);
  bar->Finish();
  std::printf("\n%s", host::FormatTable(r).c_str());
  std::vector<std::string> stale;
  const std::vector<std::string> files = host::WriteExperiment(r, out_dir, &stale);
  if (!stale.empty()) {
    std::printf("\nremoved %zu file(s) of an earlier run in %s/ that this run does not write (e.g. %s)\n", stale.size(),
                out_dir.c_str(), std::filesystem::path(stale.front()).filename().string().c_str());
  }
  std::printf("\n%zu runs x %zu learners in %.1f s; wrote %zu files to %s/ (summary.json, curves.csv, "
              "learning_curves.png, trajectories_*.png, ...)\n",
              static_cast<std::size_t>(opt.runs), r.results.size(), r.wall_s, files.size(), out_dir.c_str());
}

}  // namespace

void AddDemo(CLI::App& app) {
  struct Args {
    int runs = 100;  // the paper's Table II; about 25 s on two idle cores
    int epochs = 250;
    std::uint64_t seed = 1;
    std::string out = "beckon-out";
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The main job: build the paper's ideal dataset from the three Kinect v2 takes bundled with\n"
      "beckon (come closer, go away, stop; MIT, host/data/kinect2-laban), learn the three gesture ->\n"
      "goal mappings with the automatic teacher (GNG small / medium / large, kNN k = 1 / 3 / 5), print a\n"
      "Table II-style table and write plots and turtle trajectories.\n\n"
      "Example:  beckon demo                 # 100 runs per learner (about 25 s), writes ./beckon-out/\n"
      "          beckon demo --runs 10 --out /tmp/demo");
  cmd->add_option("--runs", args->runs, "independent runs per learner")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--epochs", args->epochs, "action-learning epochs per run")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed; the same seed reproduces every figure")->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores; at most 256)")
      ->check(CLI::Range(0, 256))->capture_default_str();
  cmd->callback([args] {
    CheckOutputFolder(args->out);
    host::DatasetOptions dopt;
    const host::Dataset data = LoadDataset("ideal", dopt, args->seed);
    ReportSkipped(data, false);
    host::ExperimentOptions opt;
    opt.runs = args->runs;
    opt.epochs = args->epochs;
    opt.seed = args->seed;
    opt.threads = args->threads;
    RunAndReport(data, opt, args->out);
  });
}

void AddExperiment(CLI::App& app) {
  struct Args {
    std::string data = "ideal";
    int runs = 100;
    int epochs = 250;
    int pretrain_epochs = 50;
    std::uint64_t seed = 1;
    std::vector<std::string> learners{"gng", "knn"};
    std::string out = "beckon-out/experiment";
    int threads = 0;
    double tolerance = 0.0;
    std::string knn_memory = "pretraining";
    bool verbose = false;
    std::string model;
    bool force = false;
    EngineOptions engine;
    DataOptions data_options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "The paper's protocol (docs/algorithm.md §6) on a dataset: per run a stratified 40/60 split,\n"
      "GNG pretraining epochs, then action-learning epochs with the goal teacher, for GNG with the\n"
      "small, medium and large neighbourhoods and kNN with k = 1, 3, 5. Writes summary.json,\n"
      "curves.csv (per epoch, per gesture type), learning_curves.png/.svg (Fig. 9) and\n"
      "trajectories_<learner>.png/.svg (Fig. 10).\n\n"
      "Examples:\n"
      "  beckon experiment --data ideal --runs 100 --seed 1\n"
      "  beckon experiment --data ../shared/data/msrc12 --runs 100 --out results/msrc12\n"
      "  beckon experiment --data ideal:../shared/data/msrc12 --learners gng --delta-max-deg 30");
  cmd->add_option("--data", args->data, "ideal | ideal:DIR | DIR (a folder of recordings) | FILE | DIR,DIR,... (one dataset from several folders)")->capture_default_str();
  cmd->add_option("--runs", args->runs, "independent runs per learner")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--epochs", args->epochs, "action-learning epochs per run")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--pretrain-epochs", args->pretrain_epochs, "GNG pretraining epochs (INTERPRETED default 50)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed; the same seed reproduces every figure")->capture_default_str();
  cmd->add_option("--learners", args->learners, "learners to compare: gng, knn")
      ->delimiter(',')->check(CLI::IsMember({"gng", "knn"}))->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores; at most 256)")
      ->check(CLI::Range(0, 256))->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "goal teacher: done within this distance (default: the step length, the paper's 0.1)")
      ->check(CLI::Range(0.001, 5.0));
  cmd->add_option("--knn-memory", args->knn_memory, "what the kNN baseline remembers (docs/algorithm.md §5): the pretraining samples (A) "
                  "or the learning samples themselves (B: each is its own nearest)")
      ->check(CLI::IsMember({"pretraining", "learning"}))->capture_default_str();
  cmd->add_flag("--verbose", args->verbose, "list every skipped window");
  cmd->add_option("--model", args->model,
                  "also save the learned model of run 0 of GNG large (kNN k=5 when only knn runs) to this model image "
                  "file, for beckon replay --model and beckon teach (every run starts from scratch: nothing is loaded)");
  cmd->add_flag("--force", args->force,
                "let --model replace an existing file that is not a beckon model image (refused otherwise)");
  AddEngineOptions(*cmd, args->engine);
  AddDataOptions(*cmd, args->data_options);
  cmd->callback([args] {
    // --model must not destroy someone's other data: a notes file given by mistake stays.
    const auto check_foreign = [args] {
      if (args->model.empty() || args->force) return;
      const std::string why = host::ForeignFileReason(args->model);
      if (!why.empty()) {
        throw std::runtime_error("--model " + why + "; beckon does not overwrite it: choose another file, or add --force");
      }
    };
    // Fail before the work: the output folder and the model file.
    CheckOutputFolder(args->out);
    if (!args->model.empty()) host::CheckWritable(args->model);
    check_foreign();
    const host::DatasetOptions dopt = MakeDatasetOptions(args->data_options);
    const host::Dataset data = LoadDataset(args->data, dopt, args->seed);
    ReportSkipped(data, args->verbose);
    host::ExperimentOptions opt;
    opt.runs = args->runs;
    opt.epochs = args->epochs;
    opt.pretrain_epochs = args->pretrain_epochs;
    opt.seed = args->seed;
    opt.threads = args->threads;
    opt.learners = SelectLearners(args->learners);
    opt.engine = MakeEngineConfig(args->engine);
    opt.tolerance = args->tolerance;
    opt.knn_memory = args->knn_memory == "learning" ? host::KnnMemory::kLearning : host::KnnMemory::kPretraining;
    // --model: run 0 of GNG large (or kNN k=5), handed over by a worker thread.
    struct Saved {
      std::mutex mutex;
      std::vector<std::uint8_t> image;
    };
    auto saved = std::make_shared<Saved>();
    host::LearnerSpec keep;
    keep.kind = std::find(args->learners.begin(), args->learners.end(), "gng") != args->learners.end()
                    ? host::LearnerKind::kGng
                    : host::LearnerKind::kKnn;
    keep.radius = Radius::kLarge;
    if (!args->model.empty()) {
      opt.run0_model = [saved, keep](const host::LearnerSpec& spec, const std::vector<std::uint8_t>& image) {
        if (spec.kind != keep.kind || spec.radius != keep.radius) return;
        const std::lock_guard<std::mutex> lock(saved->mutex);
        saved->image = image;
      };
    }
    RunAndReport(data, opt, args->out);
    if (!args->model.empty()) {
      if (saved->image.empty()) throw std::runtime_error("no model of " + keep.Label() + " to save");
      check_foreign();  // again: the file may have appeared during the run
      host::WriteFileAtomically(args->model, saved->image.data(), saved->image.size());
      std::printf("wrote the model of %s, run 0 (%zu bytes) to %s\n", keep.Label().c_str(), saved->image.size(),
                  args->model.c_str());
    }
  });
}

}  // namespace beckon::cli
