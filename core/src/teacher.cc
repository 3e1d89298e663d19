#include "beckon/teacher.h"

#include <cmath>

#include "beckon/math.h"

namespace beckon {

const char* GestureKey(Gesture g) {
  switch (g) {
    case Gesture::kComeCloser: return "come_closer";
    case Gesture::kGoAway: return "go_away";
    case Gesture::kStop: return "stop";
  }
  return "?";
}

const char* GestureTitle(Gesture g) {
  switch (g) {
    case Gesture::kComeCloser: return "come closer";
    case Gesture::kGoAway: return "go away";
    case Gesture::kStop: return "stop";
  }
  return "?";
}

namespace vocabulary {
namespace {

// Bytes before the NUL, or limit when none comes within limit bytes.
std::size_t BoundedLength(const char* s, std::size_t limit) {
  std::size_t n = 0;
  while (n < limit && s[n] != '\0') ++n;
  return n;
}

bool SameKey(const char* a, const char* b) {
  for (std::size_t k = 0; k < kGestureKeyBytes; ++k) {
    if (a[k] != b[k]) return false;
    if (a[k] == '\0') return true;
  }
  return true;
}

void CopyText(char* out, std::size_t bytes, const char* in) {
  std::size_t k = 0;
  for (; k + 1U < bytes && in[k] != '\0'; ++k) out[k] = in[k];
  for (; k < bytes; ++k) out[k] = '\0';  // padding too: equal vocabularies are equal bytes
}

}  // namespace

Status Check(const GestureInfo* entries, std::size_t count, std::size_t capacity, const char* key, const char* title,
             const Goal& goal, float world_half_extent) {
  if (key == nullptr || title == nullptr) return Status::kBadGestureName;
  const std::size_t key_len = BoundedLength(key, kGestureKeyBytes);
  if (key_len == 0U || key_len >= kGestureKeyBytes) return Status::kBadGestureName;
  for (std::size_t k = 0; k < key_len; ++k) {
    const auto c = static_cast<unsigned char>(key[k]);
    if (c < 0x21U || c > 0x7EU) return Status::kBadGestureName;  // printable, no space: one token
  }
  const std::size_t title_len = BoundedLength(title, kGestureTitleBytes);
  if (title_len == 0U || title_len >= kGestureTitleBytes) return Status::kBadGestureName;
  for (std::size_t k = 0; k < title_len; ++k) {
    const auto c = static_cast<unsigned char>(title[k]);
    if (c < 0x20U || c == 0x7FU) return Status::kBadGestureName;  // UTF-8 bytes (>= 0x80) are allowed
  }
  const bool finite = std::isfinite(goal.x) && std::isfinite(goal.y) && std::isfinite(goal.theta);
  if (!finite || !(world_half_extent > 0.0F) || std::fabs(goal.x) > world_half_extent ||
      std::fabs(goal.y) > world_half_extent || std::fabs(goal.theta) > kPi) {
    return Status::kGoalOutsideWorld;
  }
  if (Find(entries, count, key) < count) return Status::kDuplicateGesture;
  if (count >= capacity) return Status::kVocabularyFull;
  return Status::kOk;
}

Status Add(const VocabularyView& v, const char* key, const char* title, const Goal& goal, float world_half_extent) {
  BECKON_TRY(Check(v.entries, *v.count, v.capacity, key, title, goal, world_half_extent));
  GestureInfo& e = v.entries[*v.count];
  CopyText(e.key, kGestureKeyBytes, key);
  CopyText(e.title, kGestureTitleBytes, title);
  e.goal = goal;
  ++*v.count;
  return Status::kOk;
}

std::size_t Find(const GestureInfo* entries, std::size_t count, const char* key) {
  if (key == nullptr) return count;
  for (std::size_t i = 0; i < count; ++i) {
    if (SameKey(entries[i].key, key)) return i;
  }
  return count;
}

}  // namespace vocabulary

float GoalError(const Pose& p, const Goal& goal) { return Hypot(p.x - goal.x, p.y - goal.y); }

Reward GoalReward(const Decision& d, const Goal& goal, float tolerance) {
  const float e_new = GoalError(d.action, goal);
  if (e_new <= tolerance) return Reward::kDone;
  return e_new < GoalError(d.base, goal) ? Reward::kGood : Reward::kBad;
}

}  // namespace beckon
