#include "beckon/gng.h"

#include "beckon/distance.h"

#include <cmath>
#include <limits>

namespace beckon {

Status GngConfig::Validate() const {
  const bool ok = eps_b > 0.0F && eps_b <= 1.0F && eps_n >= 0.0F && eps_n <= 1.0F && lambda >= 1U &&
                  alpha >= 0.0F && alpha <= 1.0F && beta >= 0.0F && beta < 1.0F && max_age >= 1U &&
                  max_age <= 253U &&
                  (decay == ErrorDecay::kEveryStep || decay == ErrorDecay::kInsertionSteps) &&
                  (removal == IsolatedRemoval::kAll || removal == IsolatedRemoval::kOnePerStep);
  return ok ? Status::kOk : Status::kInvalidConfig;
}

namespace gng {
namespace {

std::uint8_t& Age(const GngView& v, std::size_t a, std::size_t b) { return v.age[EdgeIndex(a, b)]; }

bool HasEdge(const GngView& v, std::size_t a, std::size_t b) { return Age(v, a, b) != kNoEdge; }

bool Isolated(const GngView& v, std::size_t i) {
  bool isolated = true;
  ForEachSlot(v.age, v.capacity, i, [&](std::size_t, std::uint8_t age) { isolated = isolated && age == kNoEdge; });
  return isolated;
}

std::size_t FreeSlot(const GngView& v) {
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] == 0U) return i;
  }
  return v.capacity;
}

void Remove(const GngView& v, std::size_t i) {
  ForEachSlot(v.age, v.capacity, i, [](std::size_t, std::uint8_t& age) { age = kNoEdge; });
  v.alive[i] = 0U;
  v.weight[i].setZero();
  v.error[i] = 0.0F;
  --*v.count;
}

// Fritzke step 7: insert r halfway between q (max error) and f (q's neighbour of max error).
NodeIndex Insert(const GngView& v) {
  const GngConfig& c = *v.config;
  std::size_t q = v.capacity;
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] != 0U && (q == v.capacity || v.error[i] > v.error[q])) q = i;
  }
  if (q == v.capacity) return kNoNode;
  std::size_t f = v.capacity;
  for (std::size_t j = 0; j < v.capacity; ++j) {
    if (j == q || v.alive[j] == 0U || !HasEdge(v, q, j)) continue;
    if (f == v.capacity || v.error[j] > v.error[f]) f = j;
  }
  if (f == v.capacity) return kNoNode;  // q has no neighbour: skip
  const std::size_t r = FreeSlot(v);
  if (r == v.capacity) return kNoNode;
  v.weight[r] = (v.weight[q] + v.weight[f]) * 0.5F;
  Age(v, q, f) = kNoEdge;
  Age(v, q, r) = 0U;
  Age(v, f, r) = 0U;
  v.error[q] *= (1.0F - c.alpha);
  v.error[f] *= (1.0F - c.alpha);
  v.error[r] = (v.error[q] + v.error[f]) * 0.5F;
  v.alive[r] = 1U;
  ++*v.count;
  return static_cast<NodeIndex>(r);
}

}  // namespace

std::size_t EdgeIndex(std::size_t a, std::size_t b) {
  const std::size_t lo = a < b ? a : b;
  const std::size_t hi = a < b ? b : a;
  return hi * (hi - 1U) / 2U + lo;
}

void Clear(const GngView& v) {
  for (std::size_t i = 0; i < v.capacity; ++i) {
    v.weight[i].setZero();
    v.error[i] = 0.0F;
    v.alive[i] = 0U;
  }
  for (std::size_t k = 0; k < EdgeSlots(v.capacity); ++k) v.age[k] = kNoEdge;
  *v.count = 0;
  *v.num_inputs = 0;
}

NodeIndex Seed(const GngView& v, const Descriptor& w) {
  if (*v.count >= 2U) return kNoNode;
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] != 0U && v.weight[i] == w) return kNoNode;  // the two seeds must differ
  }
  const std::size_t r = FreeSlot(v);
  v.weight[r] = w;
  v.error[r] = 0.0F;
  v.alive[r] = 1U;
  ++*v.count;
  return static_cast<NodeIndex>(r);
}

Nearest FindNearest(const GngView& v, const Descriptor& xi) {
  Nearest n;
  float d1 = std::numeric_limits<float>::infinity();
  float d2 = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] == 0U) continue;
    const float d = SquaredDistance(xi, v.weight[i], d2);
    if (d < d1) {
      d2 = d1;
      n.s2 = n.s1;
      d1 = d;
      n.s1 = static_cast<NodeIndex>(i);
    } else if (d < d2) {
      d2 = d;
      n.s2 = static_cast<NodeIndex>(i);
    }
  }
  n.d1_sq = n.s1 != kNoNode ? d1 : 0.0F;
  n.d2_sq = n.s2 != kNoNode ? d2 : 0.0F;
  return n;
}

GngStepResult Step(const GngView& v, const Descriptor& xi, const Nearest& nearest) {
  const GngConfig& c = *v.config;
  GngStepResult result;
  const std::size_t s1 = nearest.s1;
  const std::size_t s2 = nearest.s2;
  if (s1 >= v.capacity || s2 >= v.capacity || s1 == s2 || v.alive[s1] == 0U || v.alive[s2] == 0U) return result;
  ++*v.num_inputs;

  // 2. Connect s1 and s2 (age 0). 3. Accumulate the squared error of the winner.
  Age(v, s1, s2) = 0U;
  v.error[s1] += nearest.d1_sq;

  // 4. Move the winner and its topological neighbours toward xi.
  // 5. Age every edge at s1 (the refreshed one becomes 1). 6. Drop edges older than max_age.
  // (Edges only ever join alive nodes: removal clears a node's row.)
  v.weight[s1] += c.eps_b * (xi - v.weight[s1]);
  bool dropped = false;
  ForEachSlot(v.age, v.capacity, s1, [&](std::size_t j, std::uint8_t& age) {
    if (age == kNoEdge) return;
    v.weight[j] += c.eps_n * (xi - v.weight[j]);
    age = static_cast<std::uint8_t>(age + 1U);
    if (age > c.max_age) {
      age = kNoEdge;
      dropped = true;
    }
  });
  // 6. Remove nodes left without edges. Only s1's former neighbours can become isolated
  // under kAll (there are never isolated nodes otherwise); kOnePerStep scans every node,
  // as DemoGNG does, because isolated nodes may outlive a step there.
  if (c.removal == IsolatedRemoval::kAll) {
    for (std::size_t j = 0; j < v.capacity && dropped; ++j) {
      if (j != s1 && v.alive[j] != 0U && Isolated(v, j)) {
        Remove(v, j);
        ++result.removed;
      }
    }
  } else if (*v.count > 2U) {
    for (std::size_t j = 0; j < v.capacity; ++j) {
      if (v.alive[j] != 0U && Isolated(v, j)) {
        Remove(v, j);
        ++result.removed;
        break;
      }
    }
  }

  // 7. Every lambda inputs, insert a node unless the pool is full.
  const bool insertion_step = (*v.num_inputs % c.lambda) == 0U;
  if (insertion_step && *v.count < v.capacity) result.inserted = Insert(v);

  // 8. Decay all errors (every step by default; the paper's listing: insertion steps only).
  if (c.decay == ErrorDecay::kEveryStep || insertion_step) {
    const float keep = 1.0F - c.beta;
    for (std::size_t i = 0; i < v.capacity; ++i) {
      if (v.alive[i] != 0U) v.error[i] *= keep;
    }
  }
  return result;
}

}  // namespace gng
}  // namespace beckon
