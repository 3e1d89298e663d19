#pragma once
// The human teacher (issue 6): one teaching session -- an engine, the recorded gesture windows
// it is shown, the turtle it drives, and what the teacher has said so far -- and the local web
// server and terminal view that put a person in the loop.
//
//   button / key / upload ─▶ recorded window ─▶ PushFrame x 150, Decide ─▶ turtle path
//                                                        ▲                      │
//                        Reward(good / bad / done) ──────┘◀──── the person ◀────┘
//
// A session is thread-safe: every public call takes its mutex, so the HTTP worker threads, the
// automatic teacher's thread and a terminal loop can share one. The route table, request and
// response bodies and every error are documented in docs/teach.md; TeachError carries the HTTP
// status and the stable error code that document lists.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "beckon/engine.h"
#include "datasets/dataset.h"
#include "live/live.h"
#include "formats/streams.h"
#include "robot/turtlesim.h"
#include "beckon/teacher.h"

namespace beckon::host {

/// A refused request: the HTTP status (4xx), a stable code ("no-pending-decision", ...) and a
/// sentence for the person.
class TeachError : public std::runtime_error {
 public:
  TeachError(int http_status, std::string code, const std::string& message)
      : std::runtime_error(message), http_status_(http_status), code_(std::move(code)) {}
  int http_status() const { return http_status_; }
  const std::string& code() const { return code_; }

 private:
  int http_status_;
  std::string code_;
};

/// One recorded window of a known gesture: what a live sensor would deliver for one performance.
struct GestureWindow {
  Gesture gesture = Gesture::kComeCloser;
  std::string origin;             ///< RecordedWindow::Describe() of where it was cut
  std::vector<Point3> frames;     ///< kWindowFrames resampled frames, metres
  std::vector<BodyFrame> body;    ///< the same frames' body joints (DescriptorKind::kStatistics)
  std::string person;             ///< who performed it (PersonOf its recording)
  Descriptor raw = Descriptor::Zero();  ///< its unscaled descriptor
};

/// The data a session teaches with: the dataset (pretraining, scaling ranges) and the recorded
/// windows the gesture buttons perform.
struct TeachData {
  Dataset dataset;
  std::vector<GestureWindow> windows;
  DatasetOptions options;  ///< also reads uploads (joint, format, gesture labels)
  std::string recordings;  ///< the folder or file the windows were cut from
  std::string person;      ///< AsPerson: whose windows the buttons perform ("" = everyone's)
};

/// `ideal` (the ideal dataset of the bundled Laban takes), `ideal:DIR` (the ideal dataset of a
/// recorded folder) or a recorded folder / file. The windows: for an ideal dataset each
/// gesture's exemplar (the medoid window the ideal samples are noisy copies of); for recorded
/// data every accepted window of a known gesture. Throws std::runtime_error when nothing usable
/// is found.
TeachData LoadTeachData(const std::string& spec, const DatasetOptions& options, std::uint64_t seed);

/// Everyone's samples but the person's, the feature scaling refitted on them: what a person
/// who comes to a robot pretrained on other people meets (`teach --person`, `--people one`).
/// Throws std::runtime_error when nobody else has a sample.
Dataset PretrainingWithout(const TeachData& data, const std::string& person);

/// The page as one person of the data (`teach --person`): the buttons perform that person's
/// windows only and the GNG is pretrained on all of everyone else's (PretrainingWithout), as
/// `teach --simulate --people one` measures. Throws std::runtime_error naming the people there
/// are when the person has no window.
TeachData AsPerson(TeachData data, const std::string& person);

struct TeachConfig {
  EngineConfig engine;  ///< learner and GNG settings; the descriptor ranges come from the data
  std::uint64_t seed = 1;
  int pretrain_epochs = 50;         ///< GNG pretraining epochs (docs/algorithm.md §2, §6); 0 = start empty
  double pretrain_fraction = 0.4;   ///< docs/algorithm.md §6: 40 % of the samples, stratified
  std::string model_path;           ///< --model FILE ("" = none)
  std::string preset = "paper";     ///< the learner preset's name, shown on the page
  double auto_rate_hz = 4.0;        ///< automatic teacher: episodes per second
  std::size_t history_limit = 200;  ///< rewarded episodes kept (the state shows the last 30)
  /// Called (under the session's lock) with every decision the turtle performs: --robot-out.
  std::function<void(const Decision&)> on_perform;
};

/// Live input of a session (teach --stream): the spotter's settings and rejection.
struct TeachLiveConfig {
  SpotterConfig spotter;
  RejectOptions reject;
  std::string source;  ///< shown on the page ("stdin", "tcp://127.0.0.1:PORT")
  Joint hand = Joint::kHandRight;
};

/// The answer of a call that changed the session: what it did, and the whole state right after
/// it as JSON text. The state is serialised once per revision and shared with GET /api/state
/// (building it is most of a request's cost: a PCA and ~30 KB of JSON).
struct TeachAnswer {
  nlohmann::json body;                       ///< {"reward": ...}, {"undone": ...}, ...
  std::shared_ptr<const std::string> performance;  ///< a call that performed: the performance as JSON text
  std::shared_ptr<const std::string> state;  ///< the state (docs/teach.md) as JSON text
  /// The body with "performance" (if any) and "state" among its members: the HTTP answer.
  std::string Text() const;
  /// The same, parsed (tests, the terminal interface).
  nlohmann::json Json() const;
};

/// One teaching session. Construction initialises the engine and either loads config.model_path
/// (when that file exists; any defect throws std::runtime_error naming the file, and nothing is
/// half-loaded) or pretrains the GNG (config.pretrain_epochs over config.pretrain_fraction of
/// the samples; no action learning). Every other call returns its answer (docs/teach.md) or
/// throws TeachError; a call that throws has changed nothing.
class TeachSession {
 public:
  TeachSession(TeachData data, const TeachConfig& config);
  ~TeachSession();
  TeachSession(const TeachSession&) = delete;
  TeachSession& operator=(const TeachSession&) = delete;

  /// Performs a recorded window of gesture g (the sensor's place): 150 frames through PushFrame,
  /// then Decide; drives the turtle; the decision waits for a reward. {performance, state}.
  TeachAnswer Perform(Gesture g);
  /// The gestures the session teaches (the data's vocabulary: the paper's three by default).
  const Vocabulary& vocabulary() const { return data_.dataset.vocabulary; }
  /// Performs a recorded stream (the bytes of a file in any format ReadRecording reads): cuts its
  /// windows and decides on window `window` (0: the first accepted). `name` is the file's name
  /// (its stem can name the gesture, as the bundled takes do). {performance, windows, state}.
  TeachAnswer PerformRecording(const std::string& bytes, const std::string& name, std::size_t window);
  /// Rewards the pending decision: -1 bad, 0 done, +1 good. {reward, state}.
  TeachAnswer Reward(int r);
  /// Takes back the last reward (a "done" too): the engine is byte for byte what it was
  /// before it, the decision pending again. Up to kUndoDepth rewards. {undone, state}.
  TeachAnswer Undo();
  static constexpr std::size_t kUndoDepth = 50;
  /// Turns the automatic (goal) teacher on or off; rate_hz in [0.2, 20] when given. It says
  /// "done" within the learner's tolerance (DoneTolerance, state world.tolerance: one value for
  /// the page, this teacher and goal_teacher); a tolerance given must be that one (400
  /// bad-tolerance otherwise). {auto, state}.
  TeachAnswer SetAuto(bool on, std::optional<double> rate_hz, std::optional<double> tolerance = std::nullopt);
  /// Writes the model image to config.model_path (atomically). {saved, bytes, state}.
  TeachAnswer Save();
  /// Replaces the model with the image in config.model_path. {loaded, bytes, state}.
  TeachAnswer Load();
  /// Replaces the model with an image given as bytes. {loaded, bytes, state}.
  TeachAnswer LoadImage(const std::vector<std::uint8_t>& image, const std::string& from);
  /// The current model image.
  std::vector<std::uint8_t> Image() const;
  /// A fresh engine (same config and seed, pretrained again), empty history, auto off.
  TeachAnswer Reset();
  /// Everything the page shows (docs/teach.md, "The state"), as JSON text: built once per
  /// revision, so polling costs a copy.
  std::shared_ptr<const std::string> StateText() const;
  /// The same, parsed.
  nlohmann::json State() const;
  /// The engine's bytes (tests: an undo must restore them exactly).
  std::vector<unsigned char> EngineBytes() const;
  /// Increases on every change (decisions, rewards, auto, load, reset).
  std::uint64_t revision() const { return revision_.load(); }

  /// Live input (teach_live.cc). EnableLive: the session spots gestures in frames pushed
  /// by PushLive (the rejection threshold from the dataset's nearest-node distances, as
  /// `spot` sets it); an accepted spot is decided and performed like a button press and waits
  /// for a reward; an unknown one is shown, nothing moves, nothing is learned. LiveStatus
  /// reports the stream's state and counts for the page. Throws std::invalid_argument on a
  /// bad spotter configuration.
  void EnableLive(const TeachLiveConfig& live);
  void PushLive(const TimedFrame& read, const std::vector<TimedFrame>& grid);
  void LiveConnected();
  void LiveStatus(const std::string& what, const LineStream& lines, const Resampler30& resampler);

  /// Saves to config.model_path if one is set; returns a line for the person (empty if no
  /// path). Throws std::runtime_error if the file cannot be written.
  std::string SaveOnExit();

  const std::string& model_path() const { return config_.model_path; }
  /// A one-line description of what happened at start ("pretrained ...", "loaded ...").
  const std::string& start_note() const { return start_note_; }

 private:
  struct Episode;
  struct Snapshot;
  // A performance is serialised once, when it happens; answers, the state and undo snapshots
  // share that text (its reward, once given, is added where it is served).
  using Text = std::shared_ptr<const std::string>;
  Text PerformLocked(Gesture g, const std::string& by);
  Text DecideWindowLocked(const std::vector<Point3>& frames, const std::vector<BodyFrame>& body, std::optional<Gesture> g, const std::string& origin,
                          const std::string& by);
  Text EpisodeLocked(const Decision& d, const std::vector<Point3>& frames, std::optional<Gesture> g,
                     const std::string& origin, const std::string& by);
  void AppendLastLocked(std::string& out) const;
  nlohmann::json LiveStateLocked() const;
  nlohmann::json RewardLocked(int r, const std::string& by);
  TeachAnswer AnswerLocked(nlohmann::json body, Text performance = nullptr) const {
    return TeachAnswer{std::move(body), std::move(performance), StateTextLocked()};
  }
  std::shared_ptr<const std::string> StateTextLocked() const;
  nlohmann::json StateLocked() const;  ///< all but the last performance, the history and the GNG picture
  const std::string& GngTextLocked() const;
  nlohmann::json LoadImageLocked(const std::vector<std::uint8_t>& image, const std::string& from);
  std::vector<std::uint8_t> ImageLocked() const;
  void InitEngineLocked();
  void AutoLoop();
  void Touch() { revision_.fetch_add(1); }

  TeachData data_;
  TeachConfig config_;
  std::string start_note_;
  std::array<Descriptor, kMaxGestures> probe_raw_{};  ///< each gesture's medoid window
  std::array<bool, kMaxGestures> has_probe_{};

  mutable std::mutex mutex_;
  std::unique_ptr<GngEngine> engine_;
  Rng pick_rng_;  ///< which recorded window a button performs
  TurtleSim sim_;
  std::unique_ptr<Episode> last_;
  Text last_text_;  ///< the last performance as served, without its reward (last_->reward)
  std::vector<std::string> history_;  ///< rewarded episodes as JSON text, oldest first
  std::vector<Snapshot> undo_;  ///< before each reward, newest last
  std::uint64_t episodes_ = 0;
  std::array<std::array<std::uint32_t, 4>, kMaxGestures + 1> counts_{};  ///< performed, good, bad, done
  mutable std::vector<double> pca_prev_;  ///< last PCA basis (keeps the picture from flipping)
  // The serialised state of revision state_revision_, and the GNG picture of the GNG and action
  // table whose bytes are gng_model_: a decision changes the state but not the picture.
  mutable std::shared_ptr<const std::string> state_text_;
  mutable std::uint64_t state_revision_ = 0;
  mutable std::string gng_text_;
  mutable std::vector<unsigned char> gng_model_;
  std::string model_note_;
  std::atomic<std::uint64_t> revision_{1};
  struct Live;
  std::unique_ptr<Live> live_;  ///< teach --stream; after engine_ (destroyed first)

  // Automatic teacher.
  std::condition_variable auto_cv_;
  bool auto_on_ = false;
  bool auto_finished_ = false;
  bool quit_ = false;
  double auto_rate_hz_ = 4.0;
  double auto_tolerance_ = 0.1;  ///< DoneTolerance(config.engine.learner), fixed
  std::size_t auto_next_ = 0;
  std::uint64_t auto_episodes_ = 0;
  std::thread auto_thread_;
};

/// What one connection may cost (docs/teach.md, "Limits"): a slow or hostile client holds
/// one worker for at most `head` (or `request` while it sends a body) and is then answered
/// 408 and closed; an idle keep-alive connection is closed after `idle`.
struct TeachServerLimits {
  std::chrono::milliseconds idle{2000};      ///< keep-alive: wait for the next request
  std::chrono::milliseconds head{10000};     ///< request line and headers, from their first byte
  std::chrono::milliseconds request{30000};  ///< the whole request, body included
  std::chrono::milliseconds write{10000};    ///< sending one response
  std::size_t max_head_bytes = 64U << 10U;   ///< request line + headers (431 beyond)
  std::size_t max_header_lines = 100;        ///< header fields (431 beyond)
  std::size_t workers = 64;                  ///< connections served at once
  std::size_t requests_per_connection = 10000;
};

/// The local HTTP server of one session (cpp-httplib). Every asset is compiled in.
class TeachServer {
 public:
  /// Payload limits: any request body (413 beyond), and the JSON routes' bodies.
  static constexpr std::size_t kMaxBodyBytes = 8U << 20U;
  static constexpr std::size_t kMaxJsonBytes = 64U << 10U;

  using Limits = TeachServerLimits;

  explicit TeachServer(TeachSession& session, const Limits& limits = Limits());
  ~TeachServer();
  TeachServer(const TeachServer&) = delete;
  TeachServer& operator=(const TeachServer&) = delete;

  /// Binds host:port; port 0 picks a free port. Returns the port bound; throws
  /// std::runtime_error if it cannot bind.
  int Bind(const std::string& host, int port);
  /// Another Host name the DNS-rebinding guard answers (with the served port), besides
  /// 127.0.0.1, localhost, [::1] and the bound address. Call before Start().
  void AllowHost(const std::string& name);
  /// The numeric address the socket is bound to ("127.0.0.1", "::1"), once Bind() succeeded.
  std::string address() const;
  /// "" when bound to a loopback address (decided from the bound socket, however the address
  /// was spelt); otherwise one sentence on what is exposed.
  std::string ExposureWarning() const;
  /// Serves on a background thread until Stop(). Precondition: Bind() succeeded.
  void Start();
  /// Stops serving and joins the thread (idempotent).
  void Stop();
  bool running() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The world the page draws: its size, pixels, spawn, colours and the goals (state "world"
/// without the session's tolerance).
nlohmann::json WorldJson(const Vocabulary& vocabulary = PaperVocabulary());
/// What never changes while a server runs (GET /api/constants): {"world": WorldJson(),
/// "gestures": [{"key", "title"}, ...] in key order 1, 2, 3, ... (the vocabulary's), "person":
/// {"margin", "streak"}}.
nlohmann::json TeachConstants(const Vocabulary& vocabulary = PaperVocabulary());

/// The terminal view of a session's state (the --tty loop): the world as text, the pose and the
/// status. `width` columns; the world map is left out below 100 columns.
std::string RenderTty(const nlohmann::json& state, int width, const std::string& message);

/// "unset", "good", "bad", "done".
const char* RewardName(Reward r);

}  // namespace beckon::host
