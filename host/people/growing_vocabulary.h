#pragma once
// A vocabulary that grows while a person teaches (issue 26; `teach --simulate ... --add-after N`):
// a session starts with the first N gestures, the GNG pretrained on their recordings only (the
// others have never been seen), and once those are taught the others are added one at a time.
// The session loop is RunTeachingSession's (simulated_teacher.cc); these are its pieces.

#include <cstddef>

#include "datasets/dataset.h"

namespace beckon::host {

/// The samples of d whose gesture is one of the first `count`, the scaling fitted again on them
/// alone (a gesture that was never recorded cannot shape the descriptor's ranges either).
/// Throws when none is left.
Dataset OnlyFirstGestures(const Dataset& d, std::size_t count, Scaling scaling);

/// Throws std::invalid_argument unless 0 <= add_after < gesture_count (0: off).
void CheckAddAfter(int add_after, std::size_t gesture_count);

}  // namespace beckon::host
