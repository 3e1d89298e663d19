// The teaching session (issue 6): the engine, the turtle, the calls that perform, reward, take
// back, save and load, and the automatic teacher. The state it shows is built in
// teach_state.cc, the windows the buttons perform are loaded in teach_data.cc.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include "experiments/experiment.h"
#include "people/simulated_teacher.h"
#include "formats/model_file.h"
#include "teach/teach.h"
#include "beckon/model_image.h"
#include "teach/teach_internal.h"
#include "teach/teach_live.h"

namespace beckon::host {

namespace fs = std::filesystem;

using namespace teach_detail;

namespace {

constexpr double kMinAutoRate = 0.2;
constexpr double kMaxAutoRate = 20.0;

int RewardValue(beckon::Reward r) {
  switch (r) {
    case beckon::Reward::kBad: return -1;
    case beckon::Reward::kDone: return 0;
    case beckon::Reward::kGood: return 1;
    case beckon::Reward::kUnset: break;
  }
  return 2;
}

/// The model file through the one model-file store (size cap, regular files only).
std::vector<std::uint8_t> ReadModelFile(const std::string& path) {
  std::optional<std::vector<std::uint8_t>> bytes = ReadFileBytes(path);
  if (!bytes) throw std::runtime_error(path + ": does not exist");
  return std::move(*bytes);
}

/// A file name safe to show: its last path component, with anything but letters, digits,
/// '.', '-' and '_' replaced.
std::string SafeFileName(const std::string& name) {
  std::string base = name.substr(name.find_last_of("/\\") == std::string::npos ? 0 : name.find_last_of("/\\") + 1);
  std::string out;
  for (char c : base) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '_';
    out.push_back(ok ? c : '_');
  }
  if (out.size() > 100) out.resize(100);
  if (out.empty() || out == "." || out == ".." || out.front() == '.') out = "upload" + out;
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Session
// ---------------------------------------------------------------------------------------------

TeachSession::TeachSession(TeachData data, const TeachConfig& config)
    : data_(std::move(data)),
      config_(config),
      pick_rng_(config.seed, 0x7EAC4),
      auto_rate_hz_(config.auto_rate_hz),
      auto_tolerance_(static_cast<double>(DoneTolerance(config.engine.learner))) {
  config_.engine.descriptor = data_.dataset.descriptor;
  if (config_.engine.Validate() != Status::kOk) throw std::invalid_argument("invalid engine configuration");
  if (!(config_.auto_rate_hz >= kMinAutoRate && config_.auto_rate_hz <= kMaxAutoRate)) {
    throw std::invalid_argument("the automatic teacher's rate must lie in [0.2, 20] per second");
  }
  // Each gesture's probe: the medoid (raw descriptor space) of its recorded windows. The page
  // shows what the engine would do with it now ("the next performance of that gesture").
  for (std::size_t g = 0; g < vocabulary().size(); ++g) {
    if (const GestureWindow* medoid = MedoidWindow(data_.windows, static_cast<Gesture>(g))) {
      probe_raw_[g] = medoid->raw;
      has_probe_[g] = true;
    }
  }

  // A link is neither loaded nor saved through (docs/model-image.md): refused now, by the store's
  // own message, rather than at the first save.
  std::error_code link_error;
  if (!config_.model_path.empty() && fs::is_symlink(config_.model_path, link_error)) CheckWritable(config_.model_path);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!config_.model_path.empty() && fs::exists(config_.model_path)) {
    std::vector<std::uint8_t> bytes;
    try {
      bytes = ReadModelFile(config_.model_path);
      (void)LoadImageLocked(bytes, config_.model_path);
    } catch (const std::exception& e) {
      throw std::runtime_error(config_.model_path + ": cannot load the model: " + e.what());
    }
    start_note_ = "loaded the model from " + config_.model_path + " (" + std::to_string(bytes.size()) + " bytes, " +
                  std::to_string(engine_->model().size()) + " nodes, its own settings: radius " +
                  RadiusName(engine_->config().learner.radius) + ")";
  } else {
    InitEngineLocked();
    start_note_ = config_.pretrain_epochs > 0
                      ? "pretrained the GNG: " + std::to_string(config_.pretrain_epochs) + " epochs, " +
                            std::to_string(engine_->model().size()) + " nodes"
                      : "started with an empty GNG";
  }
  model_note_ = start_note_;
}

TeachSession::~TeachSession() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    auto_on_ = false;
  }
  auto_cv_.notify_all();
  if (auto_thread_.joinable()) auto_thread_.join();
}

void TeachSession::InitEngineLocked() {
  auto engine = std::make_unique<GngEngine>();
  if (engine->Init(config_.engine, config_.seed) != Status::kOk) throw std::invalid_argument("invalid engine configuration");
  PretrainForTeaching(*engine, data_.dataset, config_.pretrain_epochs, config_.pretrain_fraction, config_.seed);
  engine_ = std::move(engine);
}

TeachAnswer TeachSession::Perform(Gesture g) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto_on_) throw TeachError(409, "auto-on", "the automatic teacher is performing: turn it off first");
  Text performance = PerformLocked(g, "teacher");
  return AnswerLocked(nlohmann::json::object(), std::move(performance));
}

TeachSession::Text TeachSession::PerformLocked(Gesture g, const std::string& by) {
  std::vector<const GestureWindow*> of;
  for (const GestureWindow& w : data_.windows) {
    if (w.gesture == g) of.push_back(&w);
  }
  if (of.empty()) {
    throw TeachError(422, "no-recording", std::string("the dataset has no recorded window of ") + vocabulary().Title(g));
  }
  const GestureWindow& w = *of[of.size() == 1 ? 0 : pick_rng_.Below(static_cast<std::uint32_t>(of.size()))];
  return DecideWindowLocked(w.frames, w.body, g, w.origin, by);
}

TeachSession::Text TeachSession::DecideWindowLocked(const std::vector<Point3>& frames, const std::vector<BodyFrame>& body,
                                                    std::optional<Gesture> g, const std::string& origin,
                                                    const std::string& by) {
  if (frames.size() != kWindowFrames) throw TeachError(422, "bad-window", "a window needs 150 frames");
  const bool statistics = engine_->config().descriptor.kind == DescriptorKind::kStatistics;
  if (statistics && body.size() != kWindowFrames) {
    throw TeachError(422, "bad-window", "the statistics descriptor needs both hands, both shoulders, the shoulder and hip centres in every frame");
  }
  for (std::size_t i = 0; statistics && i < body.size(); ++i) {  // no copy of the window
    if (CheckBodyFrame(body[i], engine_->config().max_abs_coordinate_m) != Status::kOk) {
      throw TeachError(422, "bad-window", "the window holds a non-finite, out-of-range or untracked body joint");
    }
  }
  // The sensor's place: validate every frame first, so a refused window changes nothing.
  for (const Point3& p : frames) {
    for (float c : p) {
      if (!std::isfinite(c) || std::fabs(c) > engine_->config().max_abs_coordinate_m) {
        throw TeachError(422, "bad-window", "the window holds a non-finite or out-of-range position");
      }
    }
    if (p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F) {
      throw TeachError(422, "bad-window", "the window holds an untracked (all-zero) frame");
    }
  }
  if (PushWindow(*engine_, frames, body) != Status::kOk) {
    throw TeachError(500, "internal", "the engine refused a validated frame");
  }
  Decision d;
  const Status st = engine_->Decide(&d);
  if (st != Status::kOk) throw TeachError(422, "no-decision", std::string("the engine cannot decide: ") + StatusName(st));
  return EpisodeLocked(d, frames, g, origin, by);
}

TeachSession::Text TeachSession::EpisodeLocked(const Decision& d, const std::vector<Point3>& frames,
                                               std::optional<Gesture> g, const std::string& origin,
                                               const std::string& by) {
  auto ep = std::make_unique<Episode>();
  ep->gesture = g;
  ep->decision = d;
  ep->by = by;
  ep->seq = ++episodes_;
  ++counts_[g ? static_cast<std::size_t>(*g) : kUnlabelled][0];

  // The robot: back to the spawn pose, then rotate, drive, rotate to the action.
  sim_.Clear();
  const RelativePose action{d.action.x, d.action.y, d.action.theta};
  const MoveResult move = MoveFromSpawn(sim_, kDefaultTurtle, action);
  nlohmann::json phases = nlohmann::json::object();
  for (std::size_t i = 0; i < move.phases.size(); ++i) {
    const char* name = ToString(move.phases[i]);
    if (!phases.contains(name)) phases[name] = i;
  }
  const host::TurtlePose end = move.path.empty() ? host::TurtlePose{kSpawnX, kSpawnY, 0.0, 0.0, 0.0} : move.path.back();
  ep->reached = Reached{end.x - kSpawnX, end.y - kSpawnY};
  ep->hit_wall = move.hit_wall || move.goal_clamped;

  const auto& model = engine_->model();
  NodeIndex members[kMaxNodes];
  const std::size_t count = model.NeighbourhoodOf(d.node, engine_->config().learner, members);
  nlohmann::json nb = nlohmann::json::array();
  for (std::size_t i = 0; i < count; ++i) nb.push_back(members[i]);

  nlohmann::json perf = {
      {"seq", ep->seq},
      {"gesture", g ? nlohmann::json(vocabulary().Key(*g)) : nlohmann::json(nullptr)},
      {"title", g ? vocabulary().Title(*g) : "unlabelled recording"},
      {"origin", origin},
      {"by", by},
      {"decision",
       {{"action", PoseJson(d.action)},
        {"base", PoseJson(d.base)},
        {"node", d.node},
        {"source", d.source},
        {"branch", BranchName(d.branch)},
        {"q", R4(QValue(d.action))}}},
      {"neighbourhood", nb},
  };
  const nlohmann::json robot = {
      {"start", PoseJson(move.path.empty() ? end : move.path.front())},
      {"end", PoseJson(end)},
      {"goal", {{"x", R4(move.goal_x)}, {"y", R4(move.goal_y)}, {"theta", R4(move.goal_theta)}}},
      {"goal_clamped", move.goal_clamped},
      {"hit_wall", move.hit_wall},
      {"status", ToString(move.status)},
      {"dt_s", kTickDt_s},
      {"phases", phases},
  };
  if (g) {
    const Goal& goal = vocabulary().GoalOf(*g);
    perf["goal_teacher"] = {{"reward", RewardValue(GoalReward(d, goal, DoneTolerance(engine_->config().learner)))},
                            {"error", R4(GoalError(d.action, goal))}};
  }
  // The two long arrays are written as text, not built as a DOM (most of a performance's cost):
  // the turtle's path, and the hand's path in the sensor's x-y plane for the page's trace.
  std::string text = perf.dump();
  text.pop_back();
  text += ",\"robot\":";
  text += robot.dump();
  text.pop_back();
  text += ",\"path\":[";
  for (std::size_t i = 0; i < move.path.size(); ++i) {
    if (i > 0) text += ',';
    AppendRounded(text, {move.path[i].x, move.path[i].y, move.path[i].theta});
  }
  text += "]},\"hand\":[";
  for (std::size_t i = 0; i < frames.size(); i += 2) {
    if (i > 0) text += ',';
    AppendRounded(text, {static_cast<double>(frames[i][0]), static_cast<double>(frames[i][1])});
  }
  text += "]}";

  last_ = std::move(ep);
  last_text_ = std::make_shared<const std::string>(std::move(text));
  if (config_.on_perform) config_.on_perform(d);
  Touch();
  return last_text_;
}

TeachAnswer TeachSession::PerformRecording(const std::string& bytes, const std::string& name, std::size_t window) {
  if (bytes.empty()) throw TeachError(400, "empty-body", "the upload is empty: send the bytes of a recorded stream file");
  // Read outside the lock: parsing a large recording must not stall the other requests.
  const std::string shown_name = SafeFileName(name.empty() ? "upload.csv" : name);
  Recording rec;
  try {
    rec = ParseRecording(shown_name, bytes, data_.options.format);
  } catch (const ReadError& e) {
    // Named like every other reader error: FILE:LINE: reason (the upload's name, made safe).
    const std::string where = shown_name + (e.line() > 0 ? ":" + std::to_string(e.line()) : std::string());
    throw TeachError(422, "unreadable-recording", "cannot read the recording " + where + ": " + e.reason());
  } catch (const std::exception& e) {
    throw TeachError(422, "unreadable-recording", "cannot read the recording " + shown_name + ": " + e.what());
  }
  std::vector<RecordedWindow> windows;
  try {
    windows = WindowsOf(rec, data_.options);
  } catch (const std::exception& e) {
    throw TeachError(422, "no-usable-window", shown_name + ": cannot cut windows: " + e.what());
  }
  nlohmann::json listed = nlohmann::json::array();
  std::vector<const RecordedWindow*> accepted;
  for (const RecordedWindow& w : windows) {
    const std::string d = w.Describe();
    const std::optional<Gesture> g = data_.options.gestures.Classify(w);
    if (listed.size() < 50) {
      listed.push_back({{"accepted", w.accepted()},
                        {"gesture", g ? nlohmann::json(vocabulary().Key(*g)) : nlohmann::json(nullptr)},
                        {"centre_s", R4(w.centre_s)},
                        {"describe", d}});
    }
    if (w.accepted()) accepted.push_back(&w);
  }
  if (accepted.empty()) {
    const std::string why = listed.empty() ? std::string("no windows") : listed.front()["describe"].get<std::string>();
    throw TeachError(422, "no-usable-window", shown_name + ": the recording has no usable 150-frame window: " + why);
  }
  if (window >= accepted.size()) {
    throw TeachError(400, "bad-window-index", "window " + std::to_string(window) + " does not exist: " + shown_name + " has " +
                                                  std::to_string(accepted.size()) + " usable window(s)");
  }
  const RecordedWindow& w = *accepted[window];
  const std::string origin = w.Describe();

  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto_on_) throw TeachError(409, "auto-on", "the automatic teacher is performing: turn it off first");
  Text performance = DecideWindowLocked(w.frames, w.body, data_.options.gestures.Classify(w), origin, "upload");
  return AnswerLocked({{"windows", listed}, {"usable_windows", accepted.size()}}, std::move(performance));
}

TeachAnswer TeachSession::Reward(int r) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto_on_) throw TeachError(409, "auto-on", "the automatic teacher is rewarding: turn it off first");
  nlohmann::json given = RewardLocked(r, "teacher");
  return AnswerLocked({{"reward", given}});
}

nlohmann::json TeachSession::RewardLocked(int r, const std::string& by) {
  beckon::Reward reward = beckon::Reward::kUnset;
  if (!Ok(RewardFromInt(r, &reward))) throw TeachError(400, "bad-reward", "a reward is -1 (bad), 0 (done) or 1 (good)");
  if (!engine_->has_pending() || !last_ || last_->rewarded) {
    throw TeachError(409, "no-pending-decision", "there is nothing to reward: perform a gesture first");
  }
  Snapshot snap;
  snap.engine.resize(sizeof(GngEngine));
  std::memcpy(snap.engine.data(), static_cast<const void*>(engine_.get()), sizeof(GngEngine));
  snap.last = *last_;
  snap.last_text = last_text_;
  snap.counts = counts_;
  const Status st = engine_->Reward(reward);
  if (st != Status::kOk) throw TeachError(409, "no-pending-decision", std::string("the engine refused the reward: ") + StatusName(st));
  last_->rewarded = true;
  last_->reward = r;
  const std::size_t row = last_->gesture ? static_cast<std::size_t>(*last_->gesture) : kUnlabelled;
  ++counts_[row][r == 1 ? 1U : r == -1 ? 2U : 3U];
  const NodeIndex n = last_->decision.node;
  // The model's note says what the model is now (an earlier "took back the last reward" or
  // "saved" is no longer true of it).
  const std::string what = last_->gesture ? std::string("“") + vocabulary().Title(*last_->gesture) + "”" : "the recording";
  model_note_ = r == 0 ? "taught " + what + ": node " + std::to_string(n) + " keeps this action"
                       : std::string("learning ") + what + ": " + (r == 1 ? "good" : "bad") + " for node " + std::to_string(n);
  const auto& actions = engine_->model().actions();
  const bool alive = engine_->model().alive(n);
  nlohmann::json entry = {
      {"seq", last_->seq},
      {"gesture", last_->gesture ? nlohmann::json(vocabulary().Key(*last_->gesture)) : nlohmann::json(nullptr)},
      {"node", n},
      {"reward", r},
      {"by", by},
      {"branch", BranchName(last_->decision.branch)},
      {"action", PoseJson(last_->decision.action)},
      {"q", R4(QValue(last_->decision.action))},
      {"trained", alive && actions.trained(n)},
  };
  history_.push_back(entry.dump());
  if (history_.size() > config_.history_limit) {
    snap.dropped = std::move(history_.front());
    history_.erase(history_.begin());
  }
  undo_.push_back(std::move(snap));
  if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
  Touch();
  return entry;
}

std::vector<unsigned char> TeachSession::EngineBytes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<unsigned char> bytes(sizeof(GngEngine));
  std::memcpy(bytes.data(), static_cast<const void*>(engine_.get()), sizeof(GngEngine));
  return bytes;
}

TeachAnswer TeachSession::Undo() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto_on_) throw TeachError(409, "auto-on", "the automatic teacher is rewarding: turn it off first");
  if (undo_.empty()) throw TeachError(409, "nothing-to-undo", "there is no reward to take back");
  Snapshot snap = std::move(undo_.back());
  undo_.pop_back();
  const nlohmann::json undone = history_.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(history_.back());
  std::memcpy(static_cast<void*>(engine_.get()), snap.engine.data(), sizeof(GngEngine));
  last_ = std::make_unique<Episode>(snap.last);
  last_text_ = std::move(snap.last_text);
  if (!history_.empty()) history_.pop_back();  // the entry of the reward taken back
  if (snap.dropped) history_.insert(history_.begin(), std::move(*snap.dropped));
  counts_ = snap.counts;
  // The turtle shows the decision that is pending again.
  sim_.Clear();
  (void)MoveFromSpawn(sim_, kDefaultTurtle, RelativePose{last_->decision.action.x, last_->decision.action.y, last_->decision.action.theta});
  model_note_ = "took back the last reward";
  Touch();
  return AnswerLocked({{"undone", undone}});
}

TeachAnswer TeachSession::SetAuto(bool on, std::optional<double> rate_hz, std::optional<double> tolerance) {
  if (rate_hz && !(*rate_hz >= kMinAutoRate && *rate_hz <= kMaxAutoRate)) {
    throw TeachError(400, "bad-rate", "rate_hz must lie in [0.2, 20] episodes per second");
  }
  if (tolerance && std::fabs(*tolerance - auto_tolerance_) > 1e-6) {
    throw TeachError(400, "bad-tolerance", "the automatic teacher says done within the learner's tolerance, " +
                                               nlohmann::json(R4(auto_tolerance_)).dump() + " (state world.tolerance); it is not set here");
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (rate_hz) auto_rate_hz_ = *rate_hz;
    if (on && !auto_on_) auto_finished_ = false;
    auto_on_ = on;
    if (on && !auto_thread_.joinable()) auto_thread_ = std::thread([this] { AutoLoop(); });
    Touch();
  }
  auto_cv_.notify_all();
  const std::lock_guard<std::mutex> lock(mutex_);
  return AnswerLocked({{"auto", {{"on", auto_on_}, {"rate_hz", auto_rate_hz_}, {"tolerance", R4(auto_tolerance_)}}}});
}

void TeachSession::AutoLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!quit_) {
    auto_cv_.wait(lock, [this] { return quit_ || auto_on_; });
    if (quit_) break;
    // One episode: the next gesture (round robin) whose reference node is not yet trained,
    // performed and rewarded by the goal teacher (Table I goals, tolerance = step length).
    std::optional<Gesture> next;
    const std::size_t gestures = vocabulary().size();
    for (std::size_t k = 0; k < gestures && !next; ++k) {
      const std::size_t g = (auto_next_ + k) % gestures;
      if (!has_probe_[g]) continue;
      const Descriptor xi = ScaleDescriptor(probe_raw_[g], engine_->config().descriptor);
      const NodeIndex n = engine_->model().Reference(xi);
      if (n != kNoNode && engine_->model().actions().trained(n)) continue;
      next = static_cast<Gesture>(g);
      auto_next_ = g + 1;
    }
    if (!next) {
      auto_on_ = false;
      auto_finished_ = true;
      Touch();
      continue;
    }
    try {
      (void)PerformLocked(*next, "auto");
      const Goal& goal = vocabulary().GoalOf(*next);
      const beckon::Reward r = GoalReward(last_->decision, goal, static_cast<float>(auto_tolerance_));
      (void)RewardLocked(RewardValue(r), "auto");
      ++auto_episodes_;
    } catch (const std::exception&) {
      auto_on_ = false;
      Touch();
      continue;
    }
    const auto period = std::chrono::duration<double>(1.0 / auto_rate_hz_);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    auto_cv_.wait_until(lock, until, [this] { return quit_ || !auto_on_; });
  }
}

std::vector<std::uint8_t> TeachSession::ImageLocked() const {
  std::vector<std::uint8_t> image(ModelImageCapacity<GngModel<kMaxNodes>>());
  std::size_t size = 0;
  // The paper's three need no vocabulary section (version 6, as before vocabularies); any other
  // vocabulary is kept with the model (version 7), so a load knows what was taught.
  const Status st = vocabulary().SameAs(PaperVocabulary())
                        ? SaveModelImage(*engine_, image.data(), image.size(), &size)
                        : SaveModelImage(*engine_, vocabulary(), image.data(), image.size(), &size);
  if (st != Status::kOk) throw TeachError(500, "internal", std::string("cannot write the model image: ") + StatusName(st));
  image.resize(size);
  return image;
}

std::vector<std::uint8_t> TeachSession::Image() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return ImageLocked();
}

TeachAnswer TeachSession::Save() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (config_.model_path.empty()) {
    throw TeachError(409, "no-model-file", "no model file: start beckon teach with --model FILE to save");
  }
  const std::vector<std::uint8_t> image = ImageLocked();
  try {
    WriteFileAtomically(config_.model_path, image.data(), image.size());  // fsync, rename, no .tmp left
  } catch (const std::exception& e) {
    throw TeachError(500, "write-failed", std::string("the model was not saved: ") + e.what());
  }
  model_note_ = "saved the model to " + config_.model_path;
  Touch();
  return AnswerLocked({{"saved", config_.model_path}, {"bytes", image.size()}});
}

TeachAnswer TeachSession::Load() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (config_.model_path.empty()) {
    throw TeachError(409, "no-model-file", "no model file: start beckon teach with --model FILE, or send an image");
  }
  if (!fs::exists(config_.model_path)) {
    throw TeachError(409, "no-saved-model", config_.model_path + " does not exist yet: save first");
  }
  std::vector<std::uint8_t> bytes;
  try {
    bytes = ReadModelFile(config_.model_path);
  } catch (const std::exception& e) {
    throw TeachError(500, "read-failed", e.what());
  }
  return AnswerLocked(LoadImageLocked(bytes, config_.model_path));
}

TeachAnswer TeachSession::LoadImage(const std::vector<std::uint8_t>& image, const std::string& from) {
  const std::lock_guard<std::mutex> lock(mutex_);
  return AnswerLocked(LoadImageLocked(image, from));
}

nlohmann::json TeachSession::LoadImageLocked(const std::vector<std::uint8_t>& image, const std::string& from) {
  if (auto_on_) throw TeachError(409, "auto-on", "the automatic teacher is running: turn it off first");
  // The image carries the config it was learned with (the descriptor ranges included): a fresh
  // engine is built with that config and loaded, and only a complete load replaces the model.
  EngineConfig config;
  ModelKind kind = ModelKind::kGng;
  std::uint32_t capacity = 0;
  Status st = ReadModelImageConfig(image.data(), image.size(), &config, &kind, &capacity);
  if (st != Status::kOk) throw TeachError(422, "bad-image", std::string("not a usable model image: ") + StatusName(st));
  if (kind != ModelKind::kGng) throw TeachError(422, "bad-image", "the image holds a kNN model; beckon teach teaches a GNG");
  if (capacity != kMaxNodes) {
    throw TeachError(422, "bad-image", "the image holds " + std::to_string(capacity) + " GNG slots; this build has " +
                                           std::to_string(kMaxNodes));
  }
  auto engine = std::make_unique<GngEngine>();
  st = engine->Init(config, config_.seed);
  if (st != Status::kOk) throw TeachError(422, "bad-image", std::string("the image's config is unusable: ") + StatusName(st));
  Vocabulary taught;
  st = LoadModelImage(*engine, image.data(), image.size(), &taught);
  if (st != Status::kOk) throw TeachError(422, "bad-image", std::string("not a usable model image: ") + StatusName(st));
  if (!taught.SameAs(vocabulary())) {
    std::string keys;
    for (std::size_t g = 0; g < taught.size(); ++g) keys += std::string(g > 0 ? ", " : "") + taught.Key(static_cast<Gesture>(g));
    throw TeachError(422, "other-vocabulary",
                     "the image was taught other gestures (" + keys + ") than this session teaches: start beckon teach "
                     "with the --vocabulary it was taught with");
  }
  engine_ = std::move(engine);
  undo_.clear();  // an undo would bring back the model the load replaced
  if (last_) last_->rewarded = true;  // the old decision is never rewarded into the loaded model
  model_note_ = "loaded the model from " + from;
  Touch();
  return {{"loaded", from}, {"bytes", image.size()}};
}

TeachAnswer TeachSession::Reset() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto_on_ = false;
    auto_finished_ = false;
  }
  auto_cv_.notify_all();
  const std::lock_guard<std::mutex> lock(mutex_);
  InitEngineLocked();
  pick_rng_.Seed(config_.seed, 0x7EAC4);
  sim_ = TurtleSim();
  undo_.clear();
  last_.reset();
  last_text_ = nullptr;
  history_.clear();
  counts_ = {};
  episodes_ = 0;
  auto_episodes_ = 0;
  auto_next_ = 0;
  pca_prev_.clear();
  gng_model_.clear();  // the picture starts over with the PCA's first sign choice
  model_note_ = "reset: " + std::string(config_.pretrain_epochs > 0 ? "pretrained again" : "empty GNG");
  Touch();
  return AnswerLocked({{"reset", true}});
}

std::string TeachSession::SaveOnExit() {
  if (config_.model_path.empty()) return "";
  try {
    const TeachAnswer r = Save();
    return "saved the model to " + config_.model_path + " (" + std::to_string(r.body["bytes"].get<std::size_t>()) + " bytes)";
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("could not save the model: ") + e.what());
  }
}

}  // namespace beckon::host
