// beckon replay: stream recordings through one engine, one decision per window.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "datasets/dataset.h"
#include "formats/streams.h"
#include "beckon/model_image.h"
#include "formats/model_file.h"
#include "commands.h"
#include "live_options.h"
#include "config_text.h"
#include "options.h"

namespace beckon::cli {

namespace {

/// Why a recording gives no window at all: only an MSRC-12 recording (cut at its tags) can.
std::string NoWindowReason(const host::Recording& rec) {
  if (rec.tags_path.empty()) {
    return rec.path + ": no window: an MSRC-12 recording is cut at its tags, and it has no tagstream beside it "
                      "(the .tagstream of the same name)";
  }
  return rec.path + ": no window: its tagstream " + rec.tags_path + " holds no tag";
}

}  // namespace

void AddReplay(CLI::App& app) {
  struct Args {
    std::vector<std::string> files;
    std::uint64_t seed = 1;
    int hop = 30;
    std::string radius = options::Spell(options::kRadius, LearnerConfig{}.radius);
    std::string model;
    std::string robot_out;
    bool no_save = false;
    EngineOptions engine;
    DataOptions data_options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Stream recorded files through one GNG engine, frame by frame at 30 Hz, and print one line per\n"
      "window: time, reference node, action (x, y, theta) and, when the recording is labelled (MSRC-12\n"
      "tags, a beckon-CSV gesture column, a take named in the gesture map such as Ges04_comehere), the\n"
      "gesture and the goal teacher's reward, which the engine\n"
      "learns from. Unlabelled recordings are decided every --hop frames. Scaling ranges come from the\n"
      "windows of the given files, or from the model with --model.\n\n"
      "Example:  beckon replay ../shared/data/msrc12/P1_1_3_p06.csv ../shared/data/msrc12/P1_1_6_p06.csv\n"
      "          beckon replay --model robot.bkmi take.csv  # continue learning from robot.bkmi, save it back");
  cmd->add_option("files", args->files, "recordings (MSRC-12 .csv, Kinect v2 CSV, beckon CSV)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seed", args->seed, "engine seed")->capture_default_str();
  cmd->add_option("--hop", args->hop, "frames between decisions on unlabelled recordings")->check(CLI::Range(1, 1000))->capture_default_str();
  AddChoice(*cmd, options::kRadiusOption, args->radius)->capture_default_str();
  cmd->add_option("--model", args->model,
                  "model image file: if it exists, load it before replaying (its scaling ranges replace the ones of "
                  "the files; the engine options must match the ones it was learned with), and save the model to it "
                  "afterwards (atomic replace). A model keeps its own settings: options left out take the model's "
                  "values, an option given that contradicts them is an error");
  cmd->add_flag("--no-save", args->no_save, "with --model: evaluate the model, do not save it back");
  AddRobotOutOption(*cmd, args->robot_out);
  AddEngineOptions(*cmd, args->engine);
  AddDataOptions(*cmd, args->data_options);
  cmd->callback([args, cmd] {
    // Fail before the work: a model that cannot be saved is known now.
    if (!args->model.empty() && !args->no_save) host::CheckWritable(args->model);
    const host::DatasetOptions dopt = MakeDatasetOptions(args->data_options);
    RobotOut robot(RobotOutEndpoint(args->robot_out, false, "the decision lines"));
    // Scaling ranges over every accepted window of the files. A file that cannot be read is
    // reported and skipped, as experiment does (docs/formats.md, "Several files").
    std::vector<host::Recording> recordings;
    std::vector<Descriptor> raws;  // of every accepted window, to fit the scaling on
    std::string no_window;  // per file, why it gave no accepted window
    for (const std::string& f : args->files) {
      try {
        recordings.push_back(host::ReadRecording(f, dopt.format));
      } catch (const host::ReadError& e) {
        std::fprintf(stderr, "skipped: %s (file skipped)\n", e.what());
        continue;
      }
      const host::Recording& rec = recordings.back();
      for (const host::Diagnostic& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.ToString().c_str());
      const std::vector<host::RecordedWindow> windows =
          host::CutWindows(rec, host::JointFor(rec, dopt.joint), dopt.descriptor.frame, dopt.descriptor.kind);
      bool any = false;
      for (const host::RecordedWindow& w : windows) any = any || w.accepted();
      if (!any) no_window += "; " + (windows.empty() ? NoWindowReason(rec) : windows.front().Describe());
      for (const host::RecordedWindow& w : windows) {
        if (!w.accepted()) continue;
        Descriptor raw;
        if (host::RawDescriptorOf(w, dopt.descriptor, &raw)) raws.push_back(raw);
      }
    }
    EngineConfig config = MakeEngineConfig(args->engine);
    config.descriptor = dopt.descriptor;
    config.learner.radius = ParseChoice(options::kRadius, args->radius);
    // A model to continue from: its scaling ranges are part of what it learned.
    if (recordings.empty()) throw std::runtime_error("none of the " + std::to_string(args->files.size()) + " file(s) could be read");
    std::optional<std::vector<std::uint8_t>> model;
    if (!args->model.empty()) model = host::ReadFileBytes(args->model, host::kMaxModelFileBytes);
    if (model) {
      // The model's own settings, as beckon teach uses them (docs/model-image.md).
      EngineConfig stored;
      const Status s = ReadModelImageConfig(model->data(), model->size(), &stored);
      if (s != Status::kOk) throw host::ModelFileError(args->model, s);
      config.descriptor.ranges = stored.descriptor.ranges;
      config.descriptor.features = stored.descriptor.features;
      const std::vector<OptionDifference> taken = RequireExplicitOptionsMatch(*cmd, stored, config, args->model);
      if (!taken.empty()) {
        std::fprintf(stderr, "note: %s keeps its own settings: %s\n", args->model.c_str(), JoinDifferences(taken).c_str());
      }
      config = stored;
    } else {
      if (raws.empty()) throw std::runtime_error("no accepted window in the given files to compute scaling ranges from" + no_window);
      std::vector<const Descriptor*> fit;
      for (const Descriptor& r : raws) fit.push_back(&r);
      host::FitScaling(fit, dopt.scaling, "the given files", &config.descriptor);
    }
    auto engine = std::make_unique<GngEngine>();
    if (engine->Init(config, args->seed) != Status::kOk) throw std::runtime_error("invalid engine configuration");
    if (model) {
      const Status s = LoadModelImage(*engine, model->data(), model->size());
      if (s != Status::kOk) throw host::ModelFileError(args->model, s);
      std::fprintf(stderr, "loaded model %s (%zu nodes)\n", args->model.c_str(), engine->model().size());
    }

    std::printf("%-28s %9s %5s %8s %8s %8s  %-12s %s\n", "file", "time_s", "node", "x", "y", "theta", "gesture", "reward");
    auto print = [&robot](const std::string& file, double time_s, const Decision& d, const char* gesture, const char* reward) {
      robot.Perform(d, time_s);
      std::printf("%-28s %9.3f %5u %8.3f %8.3f %8.3f  %-12s %s\n", file.c_str(), time_s, d.node,
                  static_cast<double>(d.action.x), static_cast<double>(d.action.y), static_cast<double>(d.action.theta),
                  gesture, reward);
    };
    std::size_t decisions = 0;
    std::string undecided;  // per file without a decision, why
    for (const host::Recording& rec : recordings) {
      const std::size_t before = decisions;
      const host::JointChoice joint = host::JointFor(rec, dopt.joint);
      const std::string name = rec.path.substr(rec.path.find_last_of('/') + 1);
      // In the model's frame when it has one (its own settings win, as for every option).
      const DescriptorFrame frame = config.descriptor.frame;
      std::vector<host::RecordedWindow> windows = host::CutWindows(rec, joint, frame, config.descriptor.kind);
      // Labelled: tags, or a take whose file name the gesture map knows (Ges04_comehere).
      const bool labelled = !rec.tags.empty() || (!windows.empty() && dopt.gestures.Classify(windows.front()));
      if (!labelled && !windows.empty() && windows.front().accepted()) {
        // Unlabelled: slide over the take, a decision every hop frames once the window is full.
        host::Track track = host::Resample(rec, windows.front().joint);
        if (frame == DescriptorFrame::kBody) track = host::BodyRelativeTrack(rec, track);
        const bool statistics = config.descriptor.kind == DescriptorKind::kStatistics;
        const std::vector<host::Track> body = statistics ? host::BodyTracks(rec) : std::vector<host::Track>{};
        for (std::size_t k = 0; k < track.size(); ++k) {
          if (statistics) {
            BodyFrame f;
            if (!host::BodyFrameAt(body, k, &f) || engine->PushBody(f) != Status::kOk) continue;
            if (!engine->body_window().full() || (k + 1) % static_cast<std::size_t>(args->hop) != 0) continue;
          } else {
            if (!track.valid[k]) continue;
            const auto& p = track.positions[k];
            if (engine->PushFrame(Vec3(p[0], p[1], p[2])) != Status::kOk) continue;
            if (!engine->window().full() || (k + 1) % static_cast<std::size_t>(args->hop) != 0) continue;
          }
          Decision d;
          if (engine->Decide(&d) != Status::kOk) continue;
          print(name, static_cast<double>(track.TimeOfFrame(k) - track.t0_us) / 1e6, d, "-", "-");
          ++decisions;
        }
        if (decisions == before) undecided += "; " + rec.path + ": no decision: the take is shorter than a window";
        continue;
      }
      if (windows.empty()) {
        // Said, not silently skipped (before: only the header was printed, exit 0).
        std::fprintf(stderr, "skipped: %s\n", NoWindowReason(rec).c_str());
        undecided += "; " + NoWindowReason(rec);
        continue;
      }
      for (const host::RecordedWindow& w : windows) {
        if (!w.accepted()) {
          std::fprintf(stderr, "skipped: %s\n", w.Describe().c_str());
          continue;
        }
        (void)host::PushWindow(*engine, w.frames, w.body);
        Decision d;
        if (engine->Decide(&d) != Status::kOk) continue;
        const std::optional<Gesture> g = dopt.gestures.Classify(w);
        std::string reward = "-";
        if (g) {
          const Reward r = GoalReward(d, dopt.gestures.GoalOf(*g), config.learner.step_len);
          if (engine->Reward(r) != Status::kOk) throw std::runtime_error("reward refused");
          reward = r == Reward::kGood ? "+1" : r == Reward::kBad ? "-1" : "0";
        }
        print(name, w.centre_s, d, g ? dopt.gestures.Key(*g) : "-", reward.c_str());
        ++decisions;
      }
      if (decisions == before && !windows.empty()) {
        undecided += "; " + (windows.front().accepted() ? rec.path + ": no decision" : windows.front().Describe());
      }
    }
    if (decisions == 0) throw std::runtime_error("no decision in the given file(s)" + undecided);
    if (!args->model.empty() && !args->no_save) {
      host::FileModelStore(args->model).Save(*engine);
      std::fprintf(stderr, "saved model %s (%zu nodes)\n", args->model.c_str(), engine->model().size());
    }
  });
}

}  // namespace beckon::cli
