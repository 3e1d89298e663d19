// Step adaptation (beyond the paper; step_growth, step_shrink, step_min, step_max): the step
// grows after a +1 and shrinks after a -1 (Rprop-style), within [step_min, step_max]. Its
// per-entry state: the length of the entry's last step (ActionTable's step). With both factors
// 1 the next step is step_len exactly, the paper's.
#include "beckon/actions.h"
#include "units.h"

#if BECKON_WITH_STEPS
namespace beckon {
namespace actions {
namespace units {

// Under the alternating search a step shrinks only on the first rejection of a run (an
// overshoot: the heading was good, the step too long) and after each full sweep of headings
// (every heading was worse: the goal is within about half a step), so a heading search keeps
// its step.
float NextStep(const ActionView& v, NodeIndex s, const LearnerConfig& config) {
  float step = v.step[s];
  if (v.reward[s] == Reward::kGood) step *= config.step_growth;
  if (v.reward[s] == Reward::kBad) {
#if BECKON_WITH_ALTERNATE
    const bool sweep_start = config.search == HeadingSearch::kRandom || SweepPosition(v, s, config) == 0U;
#else
    const bool sweep_start = true;  // the paper's random search: every rejection shrinks
#endif
    if (sweep_start) step *= config.step_shrink;
  }
  return Clamp(step, config.step_min, config.step_max);
}

}  // namespace units
}  // namespace actions
}  // namespace beckon
#endif  // BECKON_WITH_STEPS
