#pragma once
// Spec §3 and §6: the goal-based automatic teacher and the Table I goals; the vocabulary of
// gestures (issue 26), the paper's three by default.

#include <cstddef>
#include <cstdint>

#include "beckon/actions.h"
#include "beckon/config.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

/// A gesture: an index into a Vocabulary (0 .. size() - 1). The enum has a fixed underlying
/// type, so every index is a valid value; the three names are the paper's gestures, the
/// indices of the default vocabulary (PaperVocabulary()).
enum class Gesture : std::uint8_t { kComeCloser = 0, kGoAway = 1, kStop = 2 };
/// The paper's vocabulary size: come closer, go away, stop.
inline constexpr std::size_t kPaperGestures = 3;

/// The paper's spelling of its three gestures: "come_closer", "go_away", "stop" (file names,
/// JSON, the CLI, the firmware's trace); "?" for any other index. Vocabulary::Key for the rest.
const char* GestureKey(Gesture g);
/// For people: "come closer", "go away", "stop"; "?" for any other index.
const char* GestureTitle(Gesture g);

/// A goal configuration relative to the start pose (turtlesim units, radians).
struct Goal {
  float x;
  float y;
  float theta;
};

/// Table I of the paper.
inline constexpr Goal kTableIGoals[kPaperGestures] = {
    {3.95F, 3.95F, 0.78539816F},    // come closer, 45 deg
    {3.95F, -3.95F, -0.78539816F},  // go away, 315 deg
    {-3.95F, -3.95F, -2.3561945F},  // stop, 225 deg
};

/// Bytes of a gesture's key and title, the terminating NUL included: fixed storage, so a
/// vocabulary never allocates and a model image stores each gesture in the same size.
inline constexpr std::size_t kGestureKeyBytes = 24;
inline constexpr std::size_t kGestureTitleBytes = 40;

/// One gesture of a vocabulary: its key (printable ASCII without spaces, the one spelling in
/// files and JSON), its title for people, and the goal the automatic and simulated teachers
/// judge it by.
struct GestureInfo {
  char key[kGestureKeyBytes];
  char title[kGestureTitleBytes];
  Goal goal;
};

/// A vocabulary's storage seen without its capacity, so non-template code (the model image)
/// can fill any BasicVocabulary.
struct VocabularyView {
  GestureInfo* entries;
  std::size_t capacity;
  std::uint8_t* count;
};

namespace vocabulary {
/// Checks one gesture against a vocabulary without changing it: kBadGestureName (key empty,
/// too long, or with a character outside '!'..'~'; title empty, too long or with a control
/// character), kGoalOutsideWorld (|x| or |y| above world_half_extent, theta outside [-pi, pi],
/// or not finite), kDuplicateGesture (the key is taken), kVocabularyFull (count == capacity),
/// in that order. world_half_extent > 0.
[[nodiscard]] Status Check(const GestureInfo* entries, std::size_t count, std::size_t capacity, const char* key,
                           const char* title, const Goal& goal, float world_half_extent);
/// Check, then appends. On error nothing changes.
[[nodiscard]] Status Add(const VocabularyView& v, const char* key, const char* title, const Goal& goal,
                         float world_half_extent);
/// The index of key among entries[0, count), or count if absent.
std::size_t Find(const GestureInfo* entries, std::size_t count, const char* key);
}  // namespace vocabulary

/// Up to kCapacity gestures, each a key, a title and a goal (issue 26). Fixed storage, bounded
/// loops; a failed Add changes nothing. The default-constructed vocabulary is empty; Paper()
/// is the paper's three with Table I's goals, the default everywhere.
template <std::size_t kCapacity>
class BasicVocabulary {
  static_assert(kCapacity >= kPaperGestures && kCapacity <= 255, "a vocabulary holds the paper's three, at most 255");

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  /// The paper's three: come_closer, go_away, stop with Table I's goals.
  static BasicVocabulary Paper() {
    BasicVocabulary v;
    for (std::size_t g = 0; g < kPaperGestures; ++g) {
      const auto gesture = static_cast<Gesture>(g);
      (void)v.Add(GestureKey(gesture), GestureTitle(gesture), kTableIGoals[g]);  // cannot fail: checked by tests
    }
    return v;
  }

  [[nodiscard]] Status Add(const char* key, const char* title, const Goal& goal,
                           float world_half_extent = kTurtlesimHalfExtent) {
    return vocabulary::Add(view(), key, title, goal, world_half_extent);
  }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0U; }
  /// Precondition for the accessors: index(g) < size().
  const char* Key(Gesture g) const { return at(g).key; }
  const char* Title(Gesture g) const { return at(g).title; }
  const Goal& GoalOf(Gesture g) const { return at(g).goal; }
  /// The gesture whose key is key; false if none.
  bool Find(const char* key, Gesture* out) const {
    const std::size_t i = vocabulary::Find(entries_, count_, key);
    if (i >= count_) return false;
    *out = static_cast<Gesture>(i);
    return true;
  }
  /// True when both hold the same gestures in the same order (keys, titles, goal bits).
  bool SameAs(const BasicVocabulary& o) const {
    if (o.count_ != count_) return false;
    for (std::size_t i = 0; i < count_; ++i) {
      if (!Same(entries_[i], o.entries_[i])) return false;
    }
    return true;
  }
  VocabularyView view() { return {entries_, kCapacity, &count_}; }
  const GestureInfo* entries() const { return entries_; }

 private:
  const GestureInfo& at(Gesture g) const {
    const auto i = static_cast<std::size_t>(g);
    return entries_[i < count_ ? i : 0U];
  }
  static bool Same(const GestureInfo& a, const GestureInfo& b) {
    for (std::size_t k = 0; k < kGestureKeyBytes; ++k) {
      if (a.key[k] != b.key[k]) return false;
    }
    for (std::size_t k = 0; k < kGestureTitleBytes; ++k) {
      if (a.title[k] != b.title[k]) return false;
    }
    return a.goal.x == b.goal.x && a.goal.y == b.goal.y && a.goal.theta == b.goal.theta;
  }

  GestureInfo entries_[kCapacity] = {};
  std::uint8_t count_ = 0;
};

/// The build's vocabulary: BECKON_MAX_GESTURES (config.h, 8 by default) gestures at most.
using Vocabulary = BasicVocabulary<kMaxGestures>;
inline Vocabulary PaperVocabulary() { return Vocabulary::Paper(); }

/// A learner's "done" tolerance, turtlesim units: its fresh step length. Spec §3's teacher says
/// done within one step of the goal (the paper's learner: 0.1); the few-rewards preset's first
/// step is 1 unit, about the turtle's own length on the teaching page (45 px per unit), so
/// "done" there is "the turtle covers the goal", what a person can judge by eye, and the region
/// search settles boxes (region_settle 0.2) well inside it. One value per learner: the
/// automatic teacher, the teaching page (state world.tolerance), goal_teacher, the simulated
/// teachers and `beckon experiment` all use it unless a --tolerance says otherwise.
constexpr float DoneTolerance(const LearnerConfig& learner) { return learner.step_len; }

/// Distance in (x, y) from a pose to a goal (algorithm.md §6 per-sample error).
float GoalError(const Pose& p, const Goal& goal);

/// The automatic reward (algorithm.md §3): 0 if the action is within tolerance of the goal, +1 if it
/// is closer to the goal than its base, else -1. A trained decision (no move) that misses
/// is therefore -1.
Reward GoalReward(const Decision& d, const Goal& goal, float tolerance);

}  // namespace beckon
