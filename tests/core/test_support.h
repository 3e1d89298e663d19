#pragma once
// Helpers shared by the core suites (host and target): data generators and invariant checks.

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>

#include "beckon/engine.h"
#include "beckon/gng.h"
#include "beckon/rng.h"
#include "beckon/teacher.h"

namespace beckon::test {

inline Descriptor UniformDescriptor(Rng& rng) {
  Descriptor d;
  for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = rng.Uniform01();
  return d;
}

/// A sample of cluster c of three well separated 20-D clusters (+-5 % multiplicative noise).
inline Descriptor ClusteredDescriptor(Rng& rng, const Descriptor* exemplars, std::size_t c) {
  return NoisyCopy(exemplars[c], 0.05F, rng);
}

/// Every GNG invariant of docs/algorithm.md §2; returns the number of violations found (0 = all
/// hold).
template <std::size_t kCap>
int GngViolations(const Gng<kCap>& g) {
  int bad = 0;
  std::size_t alive = 0;
  for (std::size_t i = 0; i < kCap; ++i) {
    if (!g.alive(i)) continue;
    ++alive;
    if (!(g.error(i) >= 0.0F) || !std::isfinite(g.error(i))) ++bad;
    for (Eigen::Index k = 0; k < g.weight(i).size(); ++k) {
      if (!std::isfinite(g.weight(i)[k])) ++bad;
    }
    for (std::size_t j = 0; j < kCap; ++j) {
      if (j == i) continue;
      if (g.age(i, j) != g.age(j, i)) ++bad;  // symmetric
      if (g.age(i, j) == kNoEdge) continue;
      if (!g.alive(j)) ++bad;                      // no edge to a dead slot
      if (g.age(i, j) > g.config().max_age) ++bad;  // ages bounded
    }
  }
  // The adjacency bit matrix (or the edge counts, gng_view.h: kAdjacencyBits) says exactly
  // what the ages say, in every slot, alive or not; the neighbour walk lists exactly the
  // connected nodes, ascending.
  for (std::size_t i = 0; i < kCap; ++i) {
    if (g.adjacent(i, i)) ++bad;
    std::size_t edges = 0;
    for (std::size_t j = 0; j < kCap; ++j) {
      if (j != i && g.adjacent(i, j) != g.connected(i, j)) ++bad;
      if (g.connected(i, j)) ++edges;
    }
    if (g.degree(i) != edges) ++bad;
    std::size_t walked = 0;
    std::size_t last = kCap;
    g.ForEachNeighbour(i, [&](std::size_t j) {
      if (!g.connected(i, j) || (last != kCap && j <= last)) ++bad;
      last = j;
      ++walked;
    });
    if (walked != edges) ++bad;
  }
  if (alive != g.size()) ++bad;
  if (g.size() > kCap) ++bad;
  return bad;
}

/// Neighbour lists agree both ways (b in N(a) iff a in N(b)).
template <std::size_t kCap>
int NeighbourAsymmetries(const Gng<kCap>& g) {
  int bad = 0;
  for (std::size_t a = 0; a < kCap; ++a) {
    if (!g.alive(a)) continue;
    g.ForEachNeighbour(a, [&](NodeIndex b) {
      bool back = false;
      g.ForEachNeighbour(b, [&](NodeIndex c) { back = back || c == a; });
      if (!back) ++bad;
    });
  }
  return bad;
}

/// An engine config whose scaling is the identity on [0, 1] descriptors.
inline EngineConfig UnitEngineConfig() {
  EngineConfig c;
  for (int a = 0; a < 3; ++a) {
    c.descriptor.ranges.coord_min[a] = 0.0F;
    c.descriptor.ranges.coord_max[a] = 1.0F;
  }
  c.descriptor.ranges.frame_min = 0.0F;
  c.descriptor.ranges.frame_max = 149.0F;
  return c;
}

/// One automatically taught sample (docs/algorithm.md §6): decide, goal reward, commit; returns e.
template <class E>
float TeachOnce(E& engine, const Descriptor& xi, const Goal& goal) {
  Decision d;
  CHECK(engine.DecideOn(xi, &d) == Status::kOk);
  const Reward r = GoalReward(d, goal, engine.config().learner.step_len);
  CHECK(engine.Reward(r) == Status::kOk);
  return GoalError(d.action, goal);
}

/// Mean TeachOnce error of the first and of the last epoch.
struct EpochErrors {
  float first = 0.0F;
  float last = 0.0F;
};
/// `epochs` epochs of `per_epoch` taught samples, cycling the three clusters of `exemplars`
/// (gesture i % 3 with Table I's goals).
template <class E>
EpochErrors TeachEpochs(E& engine, Rng& rng, const Descriptor* exemplars, int epochs, int per_epoch) {
  EpochErrors e;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    float sum = 0.0F;
    for (int i = 0; i < per_epoch; ++i) {
      const auto g = static_cast<std::size_t>(i % 3);
      sum += TeachOnce(engine, ClusteredDescriptor(rng, exemplars, g), kTableIGoals[g]);
    }
    if (epoch == 0) e.first = sum / static_cast<float>(per_epoch);
    e.last = sum / static_cast<float>(per_epoch);
  }
  return e;
}

}  // namespace beckon::test
