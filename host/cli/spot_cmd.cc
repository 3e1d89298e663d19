// beckon spot: find gestures in continuous recordings or a live stream, reject unknown ones.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "datasets/dataset.h"
#include "formats/model_file.h"
#include "live/live.h"
#include "formats/live_io.h"
#include "beckon/model_image.h"
#include "beckon/spotter.h"
#include "commands.h"
#include "config_text.h"
#include "live_options.h"
#include "options.h"

namespace beckon::cli {

namespace {

// "P1_1_3_p06.csv" -> "p06"; "" when the name carries no subject.
std::string SubjectOf(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  const std::size_t at = stem.rfind("_p");
  return at == std::string::npos ? std::string() : stem.substr(at + 1);
}

// Times print in seconds after the stream's first frame (`origin_s`), as replay's do.
struct Printer {
  bool json = false;
  double origin_s = 0.0;
  void Header() const {
    if (!json) std::printf("%-24s %9s %9s %5s %8s  %-8s %-12s %s\n", "file", "start_s", "decide_s", "node", "distance", "decision", "tag", "reward");
  }
  // `tag`: the recording's label of the repetition the spot's window holds (what the person
  // did, known to the evaluation only); the decision is node, action and accepted.
  void Spot(const std::string& file, const host::SpotEvent& e, const std::string& tag, const std::string& reward) const {
    if (json) {
      nlohmann::json j = {{"file", file}, {"start_s", e.start_s - origin_s}, {"centre_s", e.centre_s - origin_s},
                          {"decision_s", e.decision_s - origin_s},
                          {"distance", e.distance}, {"accepted", e.accepted}};
      j["node"] = e.accepted ? nlohmann::json(e.node) : nlohmann::json(nullptr);
      if (e.accepted) j["action"] = {{"x", e.decision.action.x}, {"y", e.decision.action.y}, {"theta", e.decision.action.theta}};
      if (!tag.empty()) j["tag"] = tag;
      if (!reward.empty()) j["reward"] = std::stoi(reward);
      if (e.status != Status::kOk) j["status"] = StatusName(e.status);
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%-24s %9.3f %9.3f %5s %8.3f  %-8s %-12s %s\n", file.c_str(), e.start_s - origin_s, e.decision_s - origin_s,
                  e.accepted ? std::to_string(e.node).c_str() : "-", e.distance, e.accepted ? "accepted" : "unknown",
                  tag.empty() ? "-" : tag.c_str(), reward.empty() ? "-" : reward.c_str());
    }
    std::fflush(stdout);
  }
};

// Pretrains on the tagged windows of --train (of the chosen subjects) and sets the engine's
// rejection threshold from them.
void PretrainSpotModel(const std::string& train, const std::vector<std::string>& subjects, const std::string& windows,
                       int epochs, std::uint64_t seed, EngineConfig config, const host::DatasetOptions& dopt,
                       const SpotterConfig& spotter, const host::RejectOptions& reject, host::Joint hand, GngEngine& engine) {
  if (train.empty()) throw std::invalid_argument("--train is needed: there is no model to spot with yet");
  std::vector<std::string> train_files;
  for (const std::string& f : host::RecordingFiles(train)) {
    if (subjects.empty() || std::find(subjects.begin(), subjects.end(), SubjectOf(f)) != subjects.end()) train_files.push_back(f);
  }
  if (train_files.empty()) throw std::runtime_error(train + ": no training recordings of the given subjects");
  std::fprintf(stderr, "pretraining on %zu recordings of %s ...\n", train_files.size(), train.c_str());
  const host::Dataset data = windows == "tags" ? host::LoadRecorded(train, train_files, dopt)
                                               : host::SpottedDataset(train, train_files, dopt, spotter, hand);
  ReportSkipped(data, false);  // the files (and windows) left out, with the reason (issue 24)
  config.descriptor = data.descriptor;
  if (engine.Init(config, seed) != Status::kOk) throw std::runtime_error("invalid engine configuration");
  const float threshold = host::PretrainForSpotting(engine, data, epochs, seed, reject);
  std::fprintf(stderr, "%zu windows, %zu nodes, rejection threshold %.4f\n", data.samples.size(), engine.model().size(),
               static_cast<double>(threshold));
}

// A model keeps its own settings (as in replay and teach): options given that contradict it
// are an error. Its rejection threshold comes with it; an image older than format 3 has none.
void LoadSpotModel(const CLI::App& cmd, const std::string& path, const std::vector<std::uint8_t>& image,
                   EngineConfig asked, std::uint64_t seed, GngEngine& engine) {
  EngineConfig stored;
  Status s = ReadModelImageConfig(image.data(), image.size(), &stored);
  if (s != Status::kOk) throw host::ModelFileError(path, s);
  asked.descriptor.ranges = stored.descriptor.ranges;  // learned from the training windows, not an option
  const std::vector<OptionDifference> taken = RequireExplicitOptionsMatch(cmd, stored, asked, path);
  if (!taken.empty()) std::fprintf(stderr, "note: %s keeps its own settings: %s\n", path.c_str(), JoinDifferences(taken).c_str());
  if (engine.Init(stored, seed) != Status::kOk) throw std::runtime_error("invalid engine configuration");
  s = LoadModelImage(engine, image.data(), image.size());
  if (s != Status::kOk) throw host::ModelFileError(path, s);
  if (engine.has_rejection_threshold()) {
    std::fprintf(stderr, "loaded model %s (%zu nodes, rejection threshold %.4f)\n", path.c_str(), engine.model().size(),
                 static_cast<double>(engine.rejection_threshold()));
  } else {
    std::fprintf(stderr,
                 "loaded model %s (%zu nodes) without a rejection threshold (saved before model format 3): nothing "
                 "is rejected; pretrain anew with --train to set one\n",
                 path.c_str(), engine.model().size());
  }
}

// With an existing --model nothing is pretrained: the options that only pretraining uses are
// said to be left unused (before, --reject-scale was silently ignored), with the threshold the
// model keeps.
void NotePretrainingOptions(const CLI::App& cmd, const std::string& path, const GngEngine& engine) {
  std::string unused;
  for (const char* name : {"--train", "--train-subjects", "--train-windows", "--pretrain-epochs", "--reject-quantile", "--reject-scale"}) {
    if (cmd.count(name) == 0) continue;
    const CLI::Option* o = cmd.get_option(name);
    std::string value;
    for (const std::string& r : o->reduced_results()) value += (value.empty() ? "" : ",") + r;
    unused += (unused.empty() ? "" : ", ") + std::string(name) + " " + value;
  }
  if (unused.empty()) return;
  char kept[96];
  if (engine.has_rejection_threshold()) {
    std::snprintf(kept, sizeof kept, "its rejection threshold %.4f", static_cast<double>(engine.rejection_threshold()));
  } else {
    std::snprintf(kept, sizeof kept, "no rejection threshold");
  }
  std::fprintf(stderr,
               "note: %s exists, so nothing is pretrained and these options are not used: %s (the model keeps %s; "
               "to pretrain with them, give another --model or remove this one)\n",
               path.c_str(), unused.c_str(), kept);
}

}  // namespace

void AddSpot(CLI::App& app) {
  struct Args {
    std::string train;
    std::string model;
    bool no_save = false;
    std::vector<std::string> train_subjects;
    std::vector<std::string> files;
    std::string stream;
    bool json = false;
    bool per_file = false;
    bool learn = true;
    std::uint64_t seed = 1;
    int pretrain_epochs = 50;
    std::string radius = options::Spell(options::kRadius, LearnerConfig{}.radius);
    std::string train_windows = "spotted";
    LiveOptions live;
    EngineOptions engine;
    DataOptions data_options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "spot",
      "Find gestures in continuous recordings (each FILE is one stream) or in a live stream of beckon-CSV\n"
      "lines, and reject movements that are none of the taught gestures. The GNG is pretrained on the\n"
      "movements the spotter finds around the tags of the recordings in --train; the rejection threshold is a\n"
      "quantile of their nearest-node distances. The spotter (--spotter follow) follows either hand against\n"
      "the person's own rest pose and range, adapted as the stream goes, and decides when the movement ends:\n"
      "the segment is described (--descriptor statistics: both hands in a body frame). --spotter extension\n"
      "--descriptor instants is issue 10's spotter with the paper's descriptor (a 150-frame window centred on\n"
      "the peak, decided when it is complete). One line (--json: one object) per spotted movement: file,\n"
      "start and decision time, the decision (node, action, accepted or unknown), the nearest distance, and\n"
      "the recording's tag of that repetition. Accepted spots of a tagged stream are rewarded by the goal\n"
      "teacher (learned); unknown ones never move the robot and are never learned. With tags, a last line\n"
      "{\"summary\": {...}}: precision, recall, F1 (detection), accepted_f1 (what moves the robot: a vocabulary\n"
      "tag counts only when its spot is accepted), latency median and p90 (docs/algorithm.md §3: a tag is\n"
      "detected when a spot's decision comes within 3 s after it and its segment contains it).\n\n"
      "--model FILE keeps the pretrained model and its rejection threshold: pretrained on --train and saved\n"
      "when FILE does not exist yet, loaded (no --train needed) when it does, saved back at the end.\n\n"
      "Example:  beckon spot --train ../shared/data/msrc12 --train-subjects p01,p02,p03,p04,p05 \\\n"
      "                      ../shared/data/msrc12/*_p0[6-9].csv ../shared/data/msrc12/*_p10.csv\n"
      "          beckon spot --train ../shared/data/msrc12 --model spot.bkmi take.csv   # then: spot --model spot.bkmi\n"
      "          beckon play take.csv --to - | beckon spot --train ../shared/data/msrc12 --stream -");
  cmd->add_option("--train", args->train, "folder (or file) of tagged recordings to pretrain on (unless --model exists)");
  cmd->add_option("--model", args->model,
                  "model image file: if it exists, spot with it (its settings, nodes and rejection threshold); "
                  "otherwise pretrain on --train and keep the model in it. Saved back at the end (atomic replace), "
                  "with what the rewards taught");
  cmd->add_flag("--no-save", args->no_save, "with --model: do not save the model back");
  cmd->add_option("--train-subjects", args->train_subjects,
                  "only the training files of these subjects (MSRC-12 names end in _pNN), e.g. p01,p02")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("files", args->files, "recordings to spot in, each one continuous stream")->check(CLI::ExistingFile);
  cmd->add_option("--stream", args->stream, "spot in a live stream instead: '-' (stdin) or tcp://127.0.0.1:PORT (listens)");
  cmd->add_flag("--json", args->json, "one JSON object per line");
  cmd->add_flag("!--no-learn", args->learn, "do not reward accepted spots of tagged streams");
  cmd->add_option("--seed", args->seed, "engine seed")->capture_default_str();
  cmd->add_option("--pretrain-epochs", args->pretrain_epochs, "GNG pretraining epochs over the training windows")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  AddChoice(*cmd, options::kRadiusOption, args->radius)->capture_default_str();
  cmd->add_option("--train-windows", args->train_windows,
                  "pretrain on the windows the spotter cuts around each training tag's movement (spotted), or on "
                  "tag-centred windows as the datasets are (tags); rejection needs the windows aligned alike")
      ->check(CLI::IsMember({"spotted", "tags"}))->capture_default_str();
  AddLiveOptions(*cmd, args->live);
  AddEngineOptions(*cmd, args->engine);
  AddDataOptions(*cmd, args->data_options, options::Spell(options::kDescriptor, DescriptorKind::kStatistics));  // issue 21: spot defaults to the best descriptor
  cmd->add_flag("--per-file", args->per_file, "with tags: the summary's figures for each file too (\"files\")");
  cmd->callback([args, cmd] {
    if (args->files.empty() == args->stream.empty()) throw std::invalid_argument("give recordings to spot in, or --stream, not both");
    host::DatasetOptions dopt = MakeDatasetOptions(args->data_options);
    const host::Joint hand = LiveHand(dopt);
    dopt.joint = host::JointChoice::Named(hand);
    const std::optional<host::Endpoint> robot_out = RobotOutEndpoint(args->live, "the spot lines");
    const SpotterConfig spotter = MakeSpotterConfig(args->live);
    std::optional<std::vector<std::uint8_t>> image;
    if (!args->model.empty()) {
      if (!args->no_save) host::CheckWritable(args->model);  // now, not after the work
      image = host::ReadFileBytes(args->model, host::kMaxModelFileBytes);
    }
    EngineConfig asked = MakeEngineConfig(args->engine);
    asked.descriptor = dopt.descriptor;  // --evolution, --evolution-steps; the ranges come from the data
    asked.learner.radius = ParseChoice(options::kRadius, args->radius);
    auto engine = std::make_unique<GngEngine>();
    if (image) {
      LoadSpotModel(*cmd, args->model, *image, asked, args->seed, *engine);
      NotePretrainingOptions(*cmd, args->model, *engine);
    } else {
      PretrainSpotModel(args->train, args->train_subjects, args->train_windows, args->pretrain_epochs, args->seed, asked,
                        dopt, spotter, MakeRejectOptions(args->live), hand, *engine);
    }
    if (args->live.no_reject) std::fprintf(stderr, "rejection off (--no-reject)\n");
    const EngineConfig config = engine->config();

    host::LiveSpotting live(*engine, spotter, !args->live.no_reject);
    RobotOut robot(robot_out);
    Printer out{args->json};
    out.Header();
    std::vector<host::EvalTag> tags;
    std::vector<host::EvalSpot> spots;
    std::vector<host::TimedFrame> grid;

    // The gesture a spot's window belongs to (TagForSpot): the goal teacher rewards by it.
    std::vector<host::EvalTag> window_tags;  // of the current stream
    auto handle = [&](const std::string& name, const host::SpotEvent& e) {
      spots.push_back({name, static_cast<std::int64_t>(e.decision_s * 1e6 + 0.5),
                       static_cast<std::int64_t>(e.window_first_s * 1e6 + 0.5), static_cast<std::int64_t>(e.decision_s * 1e6 + 0.5),
                       e.accepted});
      std::string gesture;
      std::string reward;
      const std::optional<std::size_t> tag = host::TagForSpot(window_tags, name, spots.back().window_first_us,
                                                              static_cast<std::int64_t>(e.centre_s * 1e6 + 0.5),
                                                              spots.back().decision_us);
      const host::EvalTag* nearest = tag ? &window_tags[*tag] : nullptr;
      if (nearest) gesture = nearest->label;
      if (e.accepted) {
        const std::optional<Gesture> g = nearest ? dopt.gestures.Lookup(nearest->label) : std::nullopt;
        if (g && args->learn) {
          const Reward r = GoalReward(e.decision, dopt.gestures.GoalOf(*g), config.learner.step_len);
          if (engine->Reward(r) != Status::kOk) throw std::runtime_error("reward refused");
          reward = r == Reward::kGood ? "1" : r == Reward::kBad ? "-1" : "0";
        }
        robot.Perform(e.decision, e.decision_s - out.origin_s);
      }
      out.Spot(name, e, gesture, reward);
    };
    auto tag_of = [&](const std::string& name, const host::Tag& t) {
      host::EvalTag et{name, t.timestamp_us, t.msrc_gesture_id ? "G" + std::to_string(*t.msrc_gesture_id) : t.gesture, false};
      et.in_vocabulary = dopt.gestures.ClassifyTag(t).has_value();
      return et;
    };

    nlohmann::json stream_report;  // --stream: its counts, in the summary too
    std::size_t skipped_files = 0;
    if (args->stream.empty()) {
      std::size_t unusable_files = 0;
      for (std::size_t fi = 0; fi < args->files.size(); ++fi) {
        const std::string& path = args->files[fi];
        const std::string name = std::filesystem::path(path).filename().string();
        std::fprintf(stderr, "[%zu/%zu] %s\n", fi + 1, args->files.size(), name.c_str());
        // A file no reader reads is skipped and said, as replay, experiment and teach do
        // (docs/formats.md, "Several files"); so is one without the joints the spotter follows.
        std::optional<host::Recording> read;
        std::vector<host::TimedFrame> frames;
        try {
          read = host::ReadRecording(path, dopt.format);
          frames = host::LiveFrames(*read, hand);
        } catch (const std::exception& e) {
          const std::string why = dynamic_cast<const host::ReadError*>(&e) != nullptr ? e.what() : path + ": " + e.what();
          std::fprintf(stderr, "skipped: %s (file skipped)\n", why.c_str());
          ++skipped_files;
          continue;
        }
        const host::Recording& rec = *read;
        for (const host::Diagnostic& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.ToString().c_str());
        window_tags.clear();
        for (const host::Tag& t : rec.tags) window_tags.push_back(tag_of(name, t));
        tags.insert(tags.end(), window_tags.begin(), window_tags.end());
        live.Reset(spotter);
        out.origin_s = rec.frame_count() > 0 ? static_cast<double>(rec.timestamps_us.front()) / 1e6 : 0.0;
        host::Resampler30 resampler;
        for (const host::TimedFrame& f : frames) {
          if (!resampler.Push(f, &grid)) continue;
          for (const host::TimedFrame& g : grid) {
            if (auto e = live.Push(g)) handle(name, *e);
          }
        }
        if (resampler.unusable() == frames.size()) {
          // Nothing to spot in: said, not a silent success (issue 24).
          std::fprintf(stderr, "warning: %s: none of its %zu frames is usable (%s, HIP_CENTER or SHOULDER_CENTER "
                               "untracked or implausible in every frame): nothing spotted\n",
                       path.c_str(), frames.size(), std::string(host::JointName(hand)).c_str());
          ++unusable_files;
        }
      }
      if (skipped_files == args->files.size()) {
        throw std::runtime_error("all " + std::to_string(args->files.size()) +
                                 " recording(s) were skipped (the reasons above): nothing was spotted");
      }
      if (unusable_files + skipped_files == args->files.size()) {
        throw std::runtime_error("none of the " + std::to_string(args->files.size()) + " recording(s) has a usable frame" +
                                 (skipped_files > 0 ? " (" + std::to_string(skipped_files) + " could not be read)" : "") +
                                 ": nothing was spotted");
      }
      if (skipped_files > 0) {
        std::fprintf(stderr, "%zu of %zu file(s) skipped (the reasons above); spotted in the other %zu\n", skipped_files,
                     args->files.size(), args->files.size() - skipped_files);
      }
    } else {
      const host::Endpoint from = host::ParseEndpoint(args->stream, false, args->live.allow_remote);
      const std::unique_ptr<host::LineSource> listening = MakeLineSource(from, args->live);
      host::LineSource& source = *listening;
      if (from.kind == host::Endpoint::Kind::kTcp) std::fprintf(stderr, "listening on tcp://127.0.0.1:%d\n", source.port());
      const std::string name = from.kind == host::Endpoint::Kind::kTcp ? "tcp" : "stdin";
      host::LineStream lines(name, hand);
      host::Resampler30 resampler;
      host::StreamHooks hooks;
      hooks.frame = [&](const host::TimedFrame& f, const std::vector<host::TimedFrame>& grid30) {
        if (lines.frames() == 1) out.origin_s = static_cast<double>(f.t_us) / 1e6;
        if (f.tag) {
          window_tags.push_back(tag_of(name, *f.tag));
          tags.push_back(window_tags.back());
        }
        for (const host::TimedFrame& g : grid30) {
          if (auto e = live.Push(g)) handle(name, *e);
        }
      };
      hooks.connected = [&] { live.Reset(spotter); };
      host::RunStream(source, from.kind == host::Endpoint::Kind::kTcp, args->live.stall_ms, args->live.connections, lines,
                      resampler, hooks);
      stream_report = {{"lines", lines.lines()}, {"frames", lines.frames()}, {"malformed", lines.malformed()},
                       {"off_clock_frames", lines.off_clock()}, {"clock_jumps", lines.clock_jumps()},
                       {"segments", lines.segments()}, {"gaps", resampler.gaps()},
                       {"unusable_frames", resampler.unusable()}, {"refused_frames", live.refused()}};
      std::fprintf(stderr, "%s\n", nlohmann::json{{"stream", stream_report}}.dump().c_str());
    }
    if (!tags.empty()) {
      auto figures = [](const host::SpotScore& s) {
        return nlohmann::json{{"tags", s.tags}, {"in_vocabulary_tags", s.in_vocabulary},
                              {"out_of_vocabulary_tags", s.out_of_vocabulary}, {"spotted", s.spotted},
                              {"matched", s.matched}, {"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1},
                              {"recall_in_vocabulary", s.recall_in_vocabulary},
                              {"latency_median_s", s.latency_median_s}, {"latency_p90_s", s.latency_p90_s},
                              {"accepted", s.accepted}, {"accepted_precision", s.accepted_precision},
                              {"accepted_recall", s.accepted_recall}, {"accepted_f1", s.accepted_f1},
                              {"accepted_in_vocabulary", s.accepted_in_vocabulary},
                              {"rejected_out_of_vocabulary", s.rejected_out_of_vocabulary}};
      };
      nlohmann::json summary = figures(host::Evaluate(tags, spots));
      if (args->per_file) {
        std::vector<std::string> names;
        for (const host::EvalTag& t : tags) {
          if (std::find(names.begin(), names.end(), t.file) == names.end()) names.push_back(t.file);
        }
        nlohmann::json files = nlohmann::json::array();
        for (const std::string& n : names) {
          nlohmann::json f = figures(host::EvaluateFile(tags, spots, n));
          f["file"] = n;
          files.push_back(f);
        }
        summary["files"] = files;
      }
      if (!stream_report.is_null()) summary["stream"] = stream_report;  // every error counted
      if (args->stream.empty()) summary["skipped_files"] = skipped_files;
      std::printf("%s\n", nlohmann::json{{"summary", summary}}.dump().c_str());
    }
    if (!args->model.empty() && !args->no_save) {
      host::FileModelStore(args->model).Save(*engine);
      std::fprintf(stderr, "saved model %s (%zu nodes)\n", args->model.c_str(), engine->model().size());
    }
  });
}

}  // namespace beckon::cli
