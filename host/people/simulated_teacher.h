#pragma once
// Simulated people (issue 9; docs/teach.md, "Simulated people"): what a teacher says about one
// performance, and whole teaching sessions with such a teacher instead of the page.
//
//   perfect  the goal teacher of docs/algorithm.md §3 (GoalReward: the action against its base),
//            except that it says "done" when the robot *ends* within the tolerance: "taught" counts
//            where the robot ends, and turtlesim's turtle ends a little short of an action (0.15 %
//            at 5.5 units), so an action 0.095 from the goal can end 0.103 from it, and a teacher
//            who called that done would call it done for ever;
//   visible  judges only what a person sees: the pose the robot really reached (walls clamp
//            it) against the pose it reached the previous time the same gesture was performed
//            (the spawn before the first), done within 0.5 units (a person cannot see 0.1);
//   noisy    visible, then silent on 30 % of the performances, and of the rewards given a
//            bad outcome is called good with probability flip + lean (20 %), a good one bad
//            with probability flip (10 %): people lean positive. "done" is never flipped.
//
// A session (RunTeachingSession) starts from a fresh engine pretrained as `beckon teach`
// starts, then performs a random recorded window of a random gesture not yet taught, step by
// step, and counts the presses (good + bad + done; silence costs a step, no press) until every
// gesture is taught: three performances of it in a row end within the done tolerance.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "teach/teach.h"
#include "beckon/rng.h"
#include "beckon/teacher.h"

namespace beckon::host {

enum class TeacherKind { kPerfect, kVisible, kNoisy };

/// "perfect", "visible", "noisy"; nullopt for anything else.
std::optional<TeacherKind> ParseTeacherKind(const std::string& name);
const char* TeacherName(TeacherKind kind);

struct TeacherConfig {
  TeacherKind kind = TeacherKind::kPerfect;
  /// "done" within this distance of the goal, turtlesim units; unset: the learner's
  /// DoneTolerance (teacher.h), the value the page and its automatic teacher use (a session
  /// sets it from its engine config; a teacher made alone takes the paper learner's 0.1).
  std::optional<double> tolerance;
  double silence = 0.3;  ///< noisy: share of performances that get no reward
  double flip = 0.1;     ///< noisy: share of good / bad rewards given the wrong way round
  double lean = 0.1;     ///< noisy: extra share of bad outcomes called good
  /// visible, noisy: "closer" means closer by more than this (turtlesim units; 0.022 = one pixel
  /// of turtlesim's 500 px window): a person calls an end they cannot tell from the last one
  /// "not better". [0, 5].
  double margin = 0.022;
  double Tolerance() const { return tolerance ? *tolerance : static_cast<double>(DoneTolerance(LearnerConfig{})); }
  /// This teacher with the tolerance resolved for a learner: `tolerance`, else DoneTolerance(learner).
  TeacherConfig For(const LearnerConfig& learner) const {
    TeacherConfig c = *this;
    if (!c.tolerance) c.tolerance = static_cast<double>(DoneTolerance(learner));
    return c;
  }
  /// Throws std::invalid_argument for a tolerance outside (0, 5], a margin outside [0, 5] or a
  /// share outside [0, 1].
  void Validate() const;
};

/// Where the robot ended, relative to its start pose (turtlesim units).
struct Reached {
  double x = 0.0;
  double y = 0.0;
};

/// |reached - goal| in (x, y).
double GoalDistance(const Reached& r, const Goal& goal);

/// One simulated person. Judge() is called once per performance, in order.
class SimulatedTeacher {
 public:
  SimulatedTeacher(const TeacherConfig& config, std::uint64_t seed);
  /// The reward for decision d of gesture g (its goal: `goal`) whose robot ended at `reached`
  /// (bad, done or good), or nullopt when the teacher stays silent.
  std::optional<Reward> Judge(Gesture g, const Goal& goal, const Decision& d, const Reached& reached);
  const TeacherConfig& config() const { return config_; }

 private:
  TeacherConfig config_;
  Rng rng_;
  std::array<Reached, kMaxGestures> previous_{};  ///< the spawn before the first performance
};

/// Pretrains a fresh engine as `beckon teach` starts (docs/algorithm.md §6: `fraction` of the
/// samples, stratified, `epochs` epochs in a fresh order each; no action learning).
void PretrainForTeaching(GngEngine& engine, const Dataset& dataset, int epochs, double fraction, std::uint64_t seed);

/// The fewest pretraining windows of one gesture with which a GNG separates it from the others
/// (below it a few nodes serve two gestures, and teaching one overwrites the other).
inline constexpr std::size_t kMinPretrainPerGesture = 10;

/// A warning when pretraining on `fraction` of d (stratified, as PretrainForTeaching does)
/// leaves a gesture fewer than kMinPretrainPerGesture windows; "" otherwise.
std::string PretrainingWarning(const Dataset& d, double fraction);

/// Where an action takes the turtle in turtlesim: the real simulator's end pose relative to
/// the spawn (a wall stops the turtle short of an action outside the world).
Reached ReachedPose(const beckon::Pose& action);

/// Who a session's person is (`--people`).
enum class People {
  kAll,  ///< everyone's windows pooled, the GNG pretrained on a stratified share of them
  kOne,  ///< one person of the data: the GNG pretrained on the others' windows (and the scaling
         ///< fitted on them), the person's repetitions split once into those performed while
         ///< teaching and about a third held back
};
/// In what order a session's person performs (`--order`).
enum class Order {
  kInterleaved,  ///< a random gesture not yet taught, each time
  kBlocked,      ///< one gesture until it is taught, then the next (as the page invites)
};
/// "all" / "one", "interleaved" / "blocked"; nullopt for anything else.
std::optional<People> ParsePeople(const std::string& name);
std::optional<Order> ParseOrder(const std::string& name);
const char* PeopleName(People p);
const char* OrderName(Order o);

struct SessionConfig {
  EngineConfig engine;  ///< learner and GNG; the descriptor ranges come from the data
  TeacherConfig teacher;
  int pretrain_epochs = 50;
  double pretrain_fraction = 0.4;
  int max_presses = 2000;  ///< per gesture: a gesture not taught by then counts as not taught
  int taught_streak = 3;   ///< performances in a row within the tolerance
  bool trace = false;      ///< keep every performance in SessionResult::trace
  People people = People::kAll;
  Order order = Order::kInterleaved;
  /// kOne: every session is this person ("" = each person in turn, session i the i-th).
  std::string person;
  /// 0: every gesture from the start. N: the session starts with the first N gestures, the GNG
  /// pretrained on their recordings only; once those are done (taught or out of presses), the
  /// others are added one at a time, each once the one before is done (growing_vocabulary.h).
  int add_after = 0;
};

struct GestureOutcome {
  int presses = 0;          ///< good + bad + done until taught (max_presses if not taught)
  int performances = 0;     ///< performances of it, silent ones included
  bool taught = false;
  /// After the session: performances held back from it (People::kOne: the person's held-back
  /// repetitions; kAll: every window of the gesture not performed in the session) and how many
  /// of them end within the tolerance when performed once more, unrewarded.
  int held_back = 0;
  int after_right = 0;
  /// add_after: for the first N gestures, the same just before the first gesture was added.
  int held_before = 0;
  int before_right = 0;
};

/// One performance of a session, as it happened (SessionConfig::trace).
struct TracedPerformance {
  long step = 0;  ///< 0, 1, ... within the session
  Gesture gesture = Gesture::kComeCloser;
  std::size_t window = 0;         ///< the window performed (index into TeachData::windows)
  Decision decision;              ///< what the engine decided (node, branch, action, base)
  std::optional<Reward> reward;   ///< nullopt: the teacher stayed silent
  Reached reached;                ///< where the turtle ended
  double goal_distance = 0.0;     ///< |reached - goal|
  int presses = 0;                ///< the gesture's presses so far, this one included
  bool taught = false;            ///< the gesture is taught after this performance
};

struct SessionResult {
  std::array<GestureOutcome, kMaxGestures> gestures{};  ///< the vocabulary's first size() are used
  std::string person;  ///< People::kOne: whose session it was
  std::vector<TracedPerformance> trace;  ///< empty unless SessionConfig::trace
};

/// People::kOne's split of a person's windows (indices into data.windows), per gesture: about
/// a third of each gesture's repetitions held back (at least one of two or more), drawn with
/// the session's seed; the rest are performed while teaching.
struct PersonSplit {
  std::array<std::vector<std::size_t>, kMaxGestures> teach;
  std::array<std::vector<std::size_t>, kMaxGestures> held;
};
PersonSplit SplitPerson(const TeachData& data, const std::string& person, std::uint64_t seed);

/// Whether the data holds two people or more and each performs every gesture (People::kOne's
/// sessions need that; the ideal dataset's takes are one gesture each).
bool PeopleWhoPerformEverything(const TeachData& data);

/// The people of a dataset's windows, sorted (People::kOne's sessions take them in turn).
std::vector<std::string> PeopleOf(const TeachData& data);

/// One seeded session over data.windows (the recorded windows of each gesture); with
/// People::kOne, of `person` (one of PeopleOf(data)).
SessionResult RunTeachingSession(const TeachData& data, const SessionConfig& config, std::uint64_t seed,
                                 const std::string& person = "");

struct GestureSummary {
  double median = 0.0;  ///< presses; a session that did not teach counts at max_presses
  double p90 = 0.0;
  double taught = 0.0;  ///< fraction of sessions in which it was taught
  /// Over every session's held-back performances: the share that ends within the tolerance;
  /// nullopt when nothing was held back (the ideal dataset performs its one exemplar window).
  std::optional<double> after;
  /// add_after: for the first N gestures, `after` just before the first addition.
  std::optional<double> after_before_additions;
  std::vector<int> presses;  ///< per session, sorted
};

/// `runs` sessions with seeds seed, seed + 1, ... (People::kOne: session i is person
/// i mod the number of people) on `threads` threads (>= 1); progress(done)
/// is called after each finished session, from the calling thread. With `sessions`, every
/// session's result is kept there too, in seed order. One summary per gesture of the data's
/// vocabulary (data.dataset.vocabulary).
std::vector<GestureSummary> RunTeachingSessions(const TeachData& data, const SessionConfig& config,
                                                              int runs, std::uint64_t seed, int threads,
                                                              const std::function<void(int)>& progress = {},
                                                              std::vector<SessionResult>* sessions = nullptr);

/// The sessions' traces as CSV, one row per performance: session seed, step, gesture, the
/// decision (node, source, branch, follows, action, base), the reward ("silent" when none),
/// where the turtle ended, its distance to the goal, the gesture's presses so far and taught.
/// Gestures are spelled by `vocabulary`'s keys.
void WriteTeachingTrace(std::ostream& out, const std::vector<SessionResult>& sessions, std::uint64_t seed,
                        const Vocabulary& vocabulary = PaperVocabulary());

}  // namespace beckon::host
