#pragma once
// The two learners an engine can carry. Both expose the same small interface:
//
//   Status Init(const GngConfig&, const LearnerConfig&, Rng&);
//   Status Pretrain(const Descriptor& xi, const LearnerConfig&, Rng&);   // no action learning
//   Status Propose(const Descriptor& xi, const LearnerConfig&, Rng&, Decision* out);
//   void   Commit(const Descriptor& xi, const Decision&, Reward, const LearnerConfig&, Rng&);
//
// GngModel: the paper's GNG-Q. The GNG keeps adapting during action learning: after the
// reward, one full GNG step runs with the s1 and s2 of the decision (algorithm.md §2, INTERPRETED
// per-sample order). Nodes the GNG creates start with a fresh action; removed nodes lose
// theirs.
// KnnModel: the kNN baseline (algorithm.md §5, memory A): a fixed memory of pretraining vectors,
// the k nearest as the neighbourhood, no adaptation.

#include <cstddef>
#include <cstdint>

#include "beckon/actions.h"
#include "beckon/gng.h"
#include "beckon/rng.h"
#include "beckon/status.h"
#include "beckon/types.h"

namespace beckon {

/// The two model kinds (a model image names its kind).
enum class ModelKind : std::uint8_t { kGng = 1, kKnn = 2 };

namespace image {
struct Access;  // internal/model_access.h: saves and restores the private state below
}  // namespace image

namespace models {
/// Medium / large / small neighbourhood of s in a GNG (algorithm.md §4). Writes s first.
std::size_t GngNeighbourhood(const ConstGngView& g, NodeIndex s, Radius radius, MediumRule medium, NodeIndex* out);
/// The k nearest of xi among memory[0..count), nearest first (ties: lower index).
std::size_t KNearest(const Descriptor* memory, std::size_t count, const Descriptor& xi, std::size_t k,
                     NodeIndex* out);
}  // namespace models

template <std::size_t kCapacity = kMaxNodes>
class GngModel {
 public:
  static constexpr std::size_t capacity() { return kCapacity; }
  static constexpr ModelKind kKind = ModelKind::kGng;

  Status Init(const GngConfig& gng, const LearnerConfig& learner, Rng& rng) {
    BECKON_TRY(gng_.Init(gng));
    actions_.Reset(learner, rng);
    nearest_ = Nearest{};
    return Status::kOk;
  }

  Status Pretrain(const Descriptor& xi, const LearnerConfig& learner, Rng& rng) {
    if (SeedIfNeeded(xi, learner, rng)) return Status::kOk;
    const Nearest n = gng_.FindNearest(xi);
    if (n.s2 != kNoNode) Adapt(xi, n, learner, rng);
    return Status::kOk;
  }

  Status Propose(const Descriptor& xi, const LearnerConfig& learner, Rng& rng, Decision* out) {
    (void)SeedIfNeeded(xi, learner, rng);
    nearest_ = gng_.FindNearest(xi);
    Neighbourhood<kCapacity> nb;
    nb.count = models::GngNeighbourhood(gng_.view(), nearest_.s1, learner.radius, learner.medium, nb.member);
    *out = actions::Propose(actions_.view(), nearest_.s1, nb.member, nb.count, Hint(xi, nearest_.s1, learner), learner, rng);
    return Status::kOk;
  }

  /// What spread offers s (learner.spread; nothing when kNone): breadth first over the GNG
  /// edges (kNeighbours: one hop), the nearest trained node (in hops, then in weight space,
  /// then the lowest slot) and the untrained node with the newest stamp. O(capacity^2) at
  /// worst, only with spread on.
  /// kTaught: the adopt candidate is the alive trained node nearest to xi whose action's
  /// cell s has not tried (O(capacity)); the walk to follow as with kNeighbours.
  /// Without the walk compiled in (BECKON_WITH_WALK) there is no spread: nothing.
  actions::ClusterHint Hint(const Descriptor& xi, NodeIndex s, const LearnerConfig& learner) const {
#if BECKON_WITH_WALK
    if (s == kNoNode || learner.spread == Spread::kNone) return {};
#if BECKON_WITH_NEAREST
    if (learner.spread == Spread::kNearest) return Near(xi, s, learner);  // no walk over the edges
#endif
#if BECKON_WITH_SHARE
    if (learner.spread == Spread::kShared) {  // kNearest's walk, kTaught's adoption
      actions::ClusterHint hint = Near(xi, s, learner);
      hint.adopt = NearestTaught(xi, s, learner);
      return hint;
    }
#endif
    actions::ClusterHint hint = Cluster(s, learner.spread == Spread::kComponent ? kCapacity : 1U);
#if BECKON_WITH_TAUGHT
    if (AdoptsTaught(learner.spread)) hint.adopt = NearestTaught(xi, s, learner);
#endif
    return hint;
#else
    (void)xi;
    (void)s;
    (void)learner;
    return {};
#endif
  }

 private:
#if BECKON_WITH_WALK
  // Breadth first over the edges from s, max_hops deep: the nearest trained node of the
  // nearest level that has one (in weight space, then the lowest slot), and the untrained node
  // with the newest stamp.
  actions::ClusterHint Cluster(NodeIndex s, std::size_t max_hops) const {
    actions::ClusterHint hint;
    NodeIndex queue[kCapacity];
    bool seen[kCapacity] = {};
    std::size_t head = 0;
    std::size_t tail = 0;
    queue[tail++] = s;
    seen[s] = true;
    float adopt_d = 0.0F;
    for (std::size_t hop = 1; hop <= max_hops && head < tail; ++hop) {
      const std::size_t level_end = tail;
      const bool have_adopt = hint.adopt != kNoNode;  // only the nearest level offers one
      for (; head < level_end; ++head) {
        gng_.ForEachNeighbour(queue[head], [&](NodeIndex j) {
          if (seen[j]) return;
          seen[j] = true;
          queue[tail++] = j;
          if (actions_.trained(j)) {
            if (have_adopt) return;
            const float d = (gng_.weight(j) - gng_.weight(s)).squaredNorm();
            if (hint.adopt == kNoNode || d < adopt_d || (d == adopt_d && j < hint.adopt)) {
              hint.adopt = j;
              adopt_d = d;
            }
          } else if (actions_.stamp(j) != 0U &&
                     (hint.follow == kNoNode || actions_.stamp(j) > actions_.stamp(hint.follow))) {
            hint.follow = j;
          }
        });
      }
    }
    return hint;
  }

#endif  // BECKON_WITH_WALK

#if BECKON_WITH_NEAREST
  // The kFollowNearest alive nodes nearest to xi into near, nearest first (ties: the lower
  // slot); how many (fewer when fewer are alive).
  std::size_t NearestNodes(const Descriptor& xi, NodeIndex* near) const {
    float near_d[kFollowNearest];
    std::size_t n = 0;
    for (std::size_t j = 0; j < kCapacity; ++j) {
      if (!gng_.alive(j)) continue;
      const float d = (gng_.weight(j) - xi).squaredNorm();
      if (n == kFollowNearest && !(d < near_d[n - 1])) continue;
      std::size_t k = n < kFollowNearest ? n++ : n - 1;
      for (; k > 0 && d < near_d[k - 1]; --k) {
        near[k] = near[k - 1];
        near_d[k] = near_d[k - 1];
      }
      near[k] = static_cast<NodeIndex>(j);
      near_d[k] = d;
    }
    return n;
  }

  // Keeps of near[0..n) the nodes nearer to xi than to node `from` (in order; how many): a refusal
  // says the input is not `from`'s gesture, and a node on `from`'s side is likely of it.
  std::size_t OnInputSide(const Descriptor& xi, NodeIndex from, NodeIndex* near, std::size_t n) const {
    if (from >= kCapacity) return n;
    const Descriptor wf = gng_.weight(from);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Descriptor w = gng_.weight(near[k]);
      if ((w - xi).squaredNorm() < (w - wf).squaredNorm()) near[kept++] = near[k];
    }
    return kept;
  }

  // kNearest: of the kFollowNearest alive nodes nearest to xi (ties: the lower slot), the
  // nearest trained one whose action's cell s has not tried, and the untrained one with the
  // newest stamp (none if no such node was ever answered).
  actions::ClusterHint Near(const Descriptor& xi, NodeIndex s, const LearnerConfig& learner) const {
    NodeIndex near[kFollowNearest];
    const std::size_t n = NearestNodes(xi, near);
    actions::ClusterHint hint;
    for (std::size_t k = 0; k < n; ++k) {
      const NodeIndex j = near[k];
      if (actions_.trained(j)) {
        const bool tried = (actions_.tried(s) >> actions::TaughtCell(actions_.pose(j), learner) & 1U) != 0U;
        if (hint.adopt == kNoNode && j != s && !tried) hint.adopt = j;
        continue;
      }
      if (actions_.stamp(j) == 0U) continue;
      if (hint.follow == kNoNode || actions_.stamp(j) > actions_.stamp(hint.follow)) hint.follow = j;
    }
    return hint;
  }

#endif

#if BECKON_WITH_TAUGHT
  // kTaught: the alive trained node nearest to xi whose action's cell s has not tried.
  NodeIndex NearestTaught(const Descriptor& xi, NodeIndex s, const LearnerConfig& learner) const {
    NodeIndex best = kNoNode;
    float best_d = 0.0F;
    for (std::size_t j = 0; j < kCapacity; ++j) {
      if (j == s || !gng_.alive(j) || !actions_.trained(j)) continue;
      if ((actions_.tried(s) >> actions::TaughtCell(actions_.pose(j), learner) & 1U) != 0U) continue;
      const float d = (gng_.weight(j) - xi).squaredNorm();
      if (best == kNoNode || d < best_d) {
        best = static_cast<NodeIndex>(j);
        best_d = d;
      }
    }
    return best;
  }
#endif

 public:
  void Commit(const Descriptor& xi, const Decision& d, Reward r, const LearnerConfig& learner, Rng& rng) {
#if BECKON_WITH_SHARE
    if (learner.spread == Spread::kShared) {  // on the network the decision was made on
      NodeIndex near[kFollowNearest];
      const std::size_t n = OnInputSide(xi, d.source, near, NearestNodes(xi, near));
      actions::ShareRefusal(actions_.view(), d, r, near, n, learner);
    }
#endif
#if BECKON_WITH_GROWTH
    if (gng_.config().growth == GngGrowth::kGrow && Grow(xi, d, r, learner, rng)) {
      nearest_ = Nearest{};
      return;
    }
#endif
    actions::Commit(actions_.view(), d, r, learner);
    if (nearest_.s2 != kNoNode) Adapt(xi, nearest_, learner, rng);
    nearest_ = Nearest{};
  }

  /// The reference node of xi (read-only: what a decision would start from).
  NodeIndex Reference(const Descriptor& xi) const { return gng_.FindNearest(xi).s1; }

  const Gng<kCapacity>& gng() const { return gng_; }
  const ActionTable<kCapacity>& actions() const { return actions_; }
  std::size_t size() const { return gng_.size(); }
  bool alive(std::size_t i) const { return gng_.alive(i); }

  /// The neighbourhood the learner would use for reference node s (for reports and UIs).
  std::size_t NeighbourhoodOf(NodeIndex s, const LearnerConfig& learner, NodeIndex* out) const {
    return models::GngNeighbourhood(gng_.view(), s, learner.radius, learner.medium, out);
  }

 private:
  bool SeedIfNeeded(const Descriptor& xi, const LearnerConfig& learner, Rng& rng) {
    if (gng_.size() >= 2) return false;
    const NodeIndex seeded = gng_.Seed(xi);
    if (seeded != kNoNode) actions::ResetEntry(actions_.view(), seeded, learner, rng);
    return seeded != kNoNode;
  }

#if BECKON_WITH_GROWTH
  // GngGrowth::kGrow: whether xi, nearest to s1 at d1, lies farther from s1 than every edge of
  // s1 is long (a node without edges is never passed). O(degree * dim).
  bool Novel(NodeIndex s1, float d1_sq) const {
    bool any = false;
    float longest = 0.0F;
    const Descriptor w1 = gng_.weight(s1);
    gng_.ForEachNeighbour(s1, [&](NodeIndex j) {
      const float e = (gng_.weight(j) - w1).squaredNorm();
      longest = any && longest > e ? longest : e;
      any = true;
    });
    return any && d1_sq > longest;
  }

  // GngGrowth::kGrow at the reward of decision d: a novel xi gets node n at xi, linked to s1,
  // with s1's learner state, and n takes the reward instead of s1 (whose pose, trained or not,
  // belongs to the inputs near it). A full pool first frees the untrained node of least error
  // other than s1. False (nothing changed) when xi is not novel or nothing can make room. The
  // new node sits on xi: no GNG step this time.
  bool Grow(const Descriptor& xi, const Decision& d, Reward r, const LearnerConfig& learner, Rng& rng) {
    const NodeIndex s1 = nearest_.s1;
    if (s1 == kNoNode || s1 != d.node || !Novel(s1, nearest_.d1_sq)) return false;
    if (gng_.size() >= kCapacity) {
      std::size_t victim = kCapacity;
      for (std::size_t i = 0; i < kCapacity; ++i) {
        if (i == s1 || i == d.source || !gng_.alive(i) || actions_.trained(i)) continue;
        if (victim == kCapacity || gng_.error(i) < gng_.error(victim)) victim = i;
      }
      if (victim == kCapacity) return false;
      (void)gng_.RemoveNode(victim);
      actions::ResetEntry(actions_.view(), victim, learner, rng);
    }
    const NodeIndex n = gng_.InsertAt(xi, s1);
    if (n == kNoNode) return false;
    actions::CopyEntry(actions_.view(), s1, n);
    Decision moved = d;
    moved.node = n;
    if (moved.source == s1) moved.source = n;
    actions::Commit(actions_.view(), moved, r, learner);
    // A taught action the person refused is not the new node's: without retraining a miss,
    // it starts fresh (retrain_on_miss has already sent it back to learning).
    if (actions_.trained(n) && r == Reward::kBad && d.branch == Branch::kTrained && !learner.retrain_on_miss) {
      actions::ResetEntry(actions_.view(), n, learner, rng);
    }
    return true;
  }
#endif

  void Adapt(const Descriptor& xi, const Nearest& n, const LearnerConfig& learner, Rng& rng) {
    GngStepResult result;
#if BECKON_WITH_GROWTH
    if (gng_.config().growth != GngGrowth::kNone) {  // trained nodes stay where they were taught
      std::uint32_t frozen[AdjacencyWords(kCapacity)] = {};
      for (std::size_t i = 0; i < kCapacity; ++i) {
        if (gng_.alive(i) && actions_.trained(i)) frozen[i / 32U] |= 1U << (i % 32U);
      }
      result = gng_.Step(xi, n, frozen);
    } else
#endif
    {
      result = gng_.Step(xi, n);
    }
    if (result.removed != 0U) {
      for (std::size_t i = 0; i < kCapacity; ++i) {
        if (!gng_.alive(i)) actions::ResetEntry(actions_.view(), i, learner, rng);
      }
    }
    if (result.inserted != kNoNode) actions::ResetEntry(actions_.view(), result.inserted, learner, rng);
  }

  friend struct image::Access;  // the model image reads and restores every member

  Gng<kCapacity> gng_;
  ActionTable<kCapacity> actions_;
  Nearest nearest_;
};

template <std::size_t kCapacity = kKnnCapacity>
class KnnModel {
 public:
  static constexpr std::size_t capacity() { return kCapacity; }
  static constexpr ModelKind kKind = ModelKind::kKnn;

  Status Init(const GngConfig& /*unused*/, const LearnerConfig& learner, Rng& rng) {
    count_ = 0;
    for (std::size_t i = 0; i < kCapacity; ++i) memory_[i].setZero();
    actions_.Reset(learner, rng);  // the same draws in the same order as entry by entry
    return Status::kOk;
  }

  /// Stores xi in the memory. kCapacityExhausted when full (nothing changes).
  Status Pretrain(const Descriptor& xi, const LearnerConfig& learner, Rng& rng) {
    if (count_ >= kCapacity) return Status::kCapacityExhausted;
    memory_[count_] = xi;
    actions::ResetEntry(actions_.view(), count_, learner, rng);
    ++count_;
    return Status::kOk;
  }

  Status Propose(const Descriptor& xi, const LearnerConfig& learner, Rng& rng, Decision* out) {
    NodeIndex nb[kMaxK];
    return ProposeWith(nb, Neighbours(xi, learner, nb), learner, rng, out);
  }

  /// The neighbourhood of xi for the configured radius: the k nearest entries, nearest first,
  /// into out[kMaxK]; 0 when the memory is empty. Read-only. The memory changes only in
  /// Pretrain, so a caller that repeats inputs (the experiment protocol repeats every sample
  /// 250 times) may keep the result and decide with ProposeWith. O(size * dim).
  std::size_t Neighbours(const Descriptor& xi, const LearnerConfig& learner, NodeIndex* out) const {
    const std::size_t k = learner.knn_k[static_cast<std::size_t>(learner.radius)];
    return models::KNearest(memory_, count_, xi, k, out);
  }

  /// Propose with a neighbourhood from Neighbours (members[0] is the reference entry).
  /// kEmptyModel without members; kInputOutOfRange if count > kMaxK or a member is not stored.
  Status ProposeWith(const NodeIndex* members, std::size_t count, const LearnerConfig& learner, Rng& rng,
                     Decision* out) {
    if (count_ == 0 || count == 0) return Status::kEmptyModel;
    if (count > kMaxK) return Status::kInputOutOfRange;
    for (std::size_t i = 0; i < count; ++i) {
      if (members[i] >= count_) return Status::kInputOutOfRange;
    }
    // Spread (kNN): the cluster is the k nearest; the nearest trained entry, the newest walk.
    actions::ClusterHint hint;
#if BECKON_WITH_WALK
    if (learner.spread != Spread::kNone) {
      for (std::size_t i = 1; i < count; ++i) {
        const NodeIndex m = members[i];
        if (actions_.trained(m)) {
#if BECKON_WITH_TAUGHT
          const bool tried = AdoptsTaught(learner.spread) &&
                             (actions_.tried(members[0]) >> actions::TaughtCell(actions_.pose(m), learner) & 1U) != 0U;
#else
          const bool tried = false;
#endif
          if (hint.adopt == kNoNode && !tried) hint.adopt = m;
        } else if (actions_.stamp(m) != 0U && (hint.follow == kNoNode || actions_.stamp(m) > actions_.stamp(hint.follow))) {
          hint.follow = m;
        }
      }
    }
#endif
    *out = actions::Propose(actions_.view(), members[0], members, count, hint, learner, rng);
    return Status::kOk;
  }

  void Commit(const Descriptor& /*xi*/, const Decision& d, Reward r, const LearnerConfig& learner, Rng& /*rng*/) {
    actions::Commit(actions_.view(), d, r, learner);
  }

  /// The nearest memory entry of xi, kNoNode when empty (read-only).
  NodeIndex Reference(const Descriptor& xi) const {
    NodeIndex nearest = kNoNode;
    return models::KNearest(memory_, count_, xi, 1, &nearest) == 1 ? nearest : kNoNode;
  }

  const ActionTable<kCapacity>& actions() const { return actions_; }
  std::size_t size() const { return count_; }
  bool alive(std::size_t i) const { return i < count_; }
  const Descriptor& entry(std::size_t i) const { return memory_[i]; }

 private:
  friend struct image::Access;  // the model image reads and restores every member

  Descriptor memory_[kCapacity] = {};
  ActionTable<kCapacity> actions_;
  std::size_t count_ = 0;
};

}  // namespace beckon
