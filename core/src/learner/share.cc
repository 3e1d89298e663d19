// Shared refusals (beyond the paper; Spread::kShared). Under kTaught every untrained node of a
// gesture tries each other gesture's taught action once: one "bad" per node and per other
// gesture, the same answer again and again. kShared passes a refused adoption on to the
// untrained among the nodes nearest to the input (the ones whose walk it follows; under a
// descriptor that separates gestures, mostly the same gesture's nodes) that lie nearer to the
// input than to the refused node (GngModel::OnInputSide): none of them offers that cell again.
// A node that was done is left alone (its cells reset when it is done anyway).
// No per-entry state of its own: it writes taught's (ActionTable's tried).
#include "beckon/actions.h"
#include "units.h"

#if BECKON_WITH_SHARE
namespace beckon {
namespace actions {

void ShareRefusal(const ActionView& v, const Decision& d, Reward r, const NodeIndex* near, std::size_t count,
                  const LearnerConfig& config) {
  if (config.spread != Spread::kShared || d.branch != Branch::kAdopt || r != Reward::kBad) return;
  const auto cell = static_cast<std::uint16_t>(1U << TaughtCell(d.action, config));
  for (std::size_t k = 0; k < count; ++k) {
    const NodeIndex j = near[k];
    if (j < v.capacity && v.reward[j] != Reward::kDone) v.tried[j] = static_cast<std::uint16_t>(v.tried[j] | cell);
  }
}

}  // namespace actions
}  // namespace beckon
#endif  // BECKON_WITH_SHARE
