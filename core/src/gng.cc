#include "beckon/gng.h"

#include "beckon/distance.h"
#include "beckon/options.h"
#include "beckon/port/port.h"
#include "gng_lanes.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace beckon {

Status GngConfig::Validate() const {
  using namespace options;  // the values and the bounds the CLI shares (beckon/options.h)
  constexpr auto kAgeLo = static_cast<std::uint8_t>(kMaxAgeBounds.lo);
  constexpr auto kAgeHi = static_cast<std::uint8_t>(kMaxAgeBounds.hi);
  const bool ok = eps_b > 0.0F && eps_b <= 1.0F && eps_n >= 0.0F && eps_n <= 1.0F && lambda >= 1U &&
                  alpha >= 0.0F && alpha <= 1.0F && beta >= 0.0F && beta < 1.0F && max_age >= kAgeLo &&
                  max_age <= kAgeHi && static_cast<unsigned>(decay) <= static_cast<unsigned>(kLastOf<kErrorDecay>) &&
                  static_cast<unsigned>(removal) <= static_cast<unsigned>(kLastOf<kRemoval>) &&
                  static_cast<unsigned>(growth) <= static_cast<unsigned>(kLastOf<kGrowth>);
  if (!ok) return Status::kInvalidConfig;
  return BECKON_WITH_GROWTH || growth == GngGrowth::kNone ? Status::kOk : Status::kUnsupportedFeature;
}

namespace gng {
namespace {

std::uint8_t& Age(const GngView& v, std::size_t a, std::size_t b) { return v.age[EdgeIndex(a, b)]; }

LinkWord* Row(const GngView& v, std::size_t i) { return v.links + i * LinkWords(v.capacity); }

// Every edge change goes through these two, so ages and adjacency bits (or edge counts)
// always agree.
void Link(const GngView& v, std::size_t a, std::size_t b, std::uint8_t age) {
  std::uint8_t& slot = Age(v, a, b);
  if constexpr (kAdjacencyBits) {
    Row(v, a)[b / 32U] |= 1U << (b % 32U);
    Row(v, b)[a / 32U] |= 1U << (a % 32U);
  } else if (slot == kNoEdge) {  // a new edge (Step refreshes an existing one)
    ++*Row(v, a);
    ++*Row(v, b);
  }
  slot = age;
}

void Unlink(const GngView& v, std::size_t a, std::size_t b) {
  std::uint8_t& slot = Age(v, a, b);
  if constexpr (kAdjacencyBits) {
    Row(v, a)[b / 32U] &= ~(1U << (b % 32U));
    Row(v, b)[a / 32U] &= ~(1U << (a % 32U));
  } else if (slot != kNoEdge) {
    --*Row(v, a);
    --*Row(v, b);
  }
  slot = kNoEdge;
  *v.isolation_pending = 1U;  // a or b may have lost its last edge
}

bool Isolated(const GngView& v, std::size_t i) {
  const LinkWord* row = Row(v, i);
  LinkWord any = 0U;
  for (std::size_t w = 0; w < LinkWords(v.capacity); ++w) any |= row[w];
  return any == 0U;
}

std::size_t FreeSlot(const GngView& v) {
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] == 0U) return i;
  }
  return v.capacity;
}

// w_i += rate * (xi - w_i), component by component (the Eigen expression it replaces).
void MoveToward(const GngView& v, std::size_t i, const Descriptor& xi, float rate) {
  float* w = Column(v, i);
  for (std::size_t k = 0; k < kDescriptorDim; ++k) {
    float& wk = w[k * kNodeLanes];
    wk += rate * (xi[static_cast<Eigen::Index>(k)] - wk);
  }
}

void Remove(const GngView& v, std::size_t i) {
  ForEachNeighbour(v, i, [&](std::size_t j) { Unlink(v, i, j); });
  v.alive[i] = 0U;
  float* w = Column(v, i);
  for (std::size_t k = 0; k < kDescriptorDim * kNodeLanes; k += kNodeLanes) w[k] = 0.0F;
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
  ForEachNeighbour(v, q, [&](std::size_t j) {
    if (f == v.capacity || v.error[j] > v.error[f]) f = j;
  });
  if (f == v.capacity) return kNoNode;  // q has no neighbour: skip
  const std::size_t r = FreeSlot(v);
  if (r == v.capacity) return kNoNode;
  const float* wq = Column(v, q);
  const float* wf = Column(v, f);
  float* wr = Column(v, r);
  for (std::size_t k = 0; k < kDescriptorDim * kNodeLanes; k += kNodeLanes) wr[k] = (wq[k] + wf[k]) * 0.5F;
  Unlink(v, q, f);
  Link(v, q, r, 0U);
  Link(v, f, r, 0U);
  v.error[q] *= (1.0F - c.alpha);
  v.error[f] *= (1.0F - c.alpha);
  v.error[r] = (v.error[q] + v.error[f]) * 0.5F;
  v.alive[r] = 1U;
  ++*v.count;
  return static_cast<NodeIndex>(r);
}

// s1, s2 from the squared distances of alive nodes, scanned in slot order: the first
// smallest wins a tie. Distances that are not below +inf are never chosen.
struct Best2 {
  Nearest n;
  float d1 = std::numeric_limits<float>::infinity();
  float d2 = std::numeric_limits<float>::infinity();
  void Offer(std::size_t i, float d) {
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
  Nearest Done() {
    n.d1_sq = n.s1 != kNoNode ? d1 : 0.0F;
    n.d2_sq = n.s2 != kNoNode ? d2 : 0.0F;
    return n;
  }
};

#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
static_assert(kNodeLanes == 16 && kDescriptorDim == 20, "gng_lanes.h: blocks of 16 nodes, 20 components");

struct Kernels {
  lanes::Kernel nearest;
  lanes::MoveKernel move;
  lanes::ScaleKernel scale;
  std::size_t width;
};

// The widest kernels this CPU runs, chosen once.
Kernels PickKernels() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return {lanes::Nearest16, lanes::Move16, lanes::Scale16, 16U};
  if (__builtin_cpu_supports("avx2")) return {lanes::Nearest8, lanes::Move8, lanes::Scale8, 8U};
  return {lanes::Nearest4, lanes::Move4, lanes::Scale4, 4U};
}

const Kernels& Kernel() {
  static const Kernels kernels = PickKernels();
  return kernels;
}
#endif

bool IsFrozen(const std::uint32_t* frozen, std::size_t i) {
  if (!BECKON_WITH_GROWTH) return false;  // compiled out: every frozen branch folds away
  return frozen != nullptr && ((frozen[i / 32U] >> (i % 32U)) & 1U) != 0U;
}

// Step 4: s1 moves by eps_b, its neighbours by eps_n (frozen nodes stay). On the host one block
// of 16 nodes at a time; on a Cortex-M the neighbour walk of Step moves the neighbours.
void MoveWinnerAndNeighbours(const GngView& v, std::size_t s1, const Descriptor& xi, const std::uint32_t* frozen) {
  const GngConfig& c = *v.config;
#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
  static_assert(kAdjacencyBits, "the move kernel walks the winner's adjacency row");
  if (frozen == nullptr) {
    Kernel().move(v.weight, xi.data(), Row(v, s1), v.stride, s1, c.eps_b, c.eps_n);
    return;
  }
  // The kernel moves the nodes of a row: give it s1's row without the frozen ones, and a
  // winner past the last slot (no node) when s1 itself is frozen.
  constexpr std::size_t kMaxWords = AdjacencyWords(1000);  // config.h: at most 1000 nodes
  const std::size_t words = LinkWords(v.capacity);
  LinkWord row[kMaxWords];
  const LinkWord* full = Row(v, s1);
  for (std::size_t w = 0; w < words; ++w) row[w] = full[w] & ~frozen[w];
  Kernel().move(v.weight, xi.data(), row, v.stride, IsFrozen(frozen, s1) ? v.stride : s1, c.eps_b, c.eps_n);
#else
  if (!IsFrozen(frozen, s1)) MoveToward(v, s1, xi, c.eps_b);
#endif
}

}  // namespace

std::size_t EdgeIndex(std::size_t a, std::size_t b) {
  BECKON_DCHECK(a != b);  // (a, a) would alias another edge's byte
  const std::size_t lo = a < b ? a : b;
  const std::size_t hi = a < b ? b : a;
  return hi * (hi - 1U) / 2U + lo;
}

Descriptor Weight(const ConstGngView& v, std::size_t i) {
  Descriptor w;
  const float* c = Column(v, i);
  for (std::size_t k = 0; k < kDescriptorDim; ++k) w[static_cast<Eigen::Index>(k)] = c[k * kNodeLanes];
  return w;
}

void SetWeight(const GngView& v, std::size_t i, const Descriptor& w) {
  float* c = Column(v, i);
  for (std::size_t k = 0; k < kDescriptorDim; ++k) c[k * kNodeLanes] = w[static_cast<Eigen::Index>(k)];
}

void RebuildAdjacency(const GngView& v) {
  *v.isolation_pending = 1U;  // loaded edges: nothing is known about isolated nodes
  for (std::size_t k = 0; k < v.capacity * LinkWords(v.capacity); ++k) v.links[k] = 0U;
  for (std::size_t hi = 1; hi < v.capacity; ++hi) {
    for (std::size_t lo = 0; lo < hi; ++lo) {
      const std::uint8_t age = Age(v, lo, hi);
      if (age == kNoEdge) continue;
      Age(v, lo, hi) = kNoEdge;  // Link counts an edge it creates
      Link(v, lo, hi, age);
    }
  }
}

void Clear(const GngView& v) {
  for (std::size_t k = 0; k < kDescriptorDim * v.stride; ++k) v.weight[k] = 0.0F;
  for (std::size_t i = 0; i < v.stride; ++i) v.alive[i] = 0U;
  for (std::size_t i = 0; i < v.capacity; ++i) v.error[i] = 0.0F;
  for (std::size_t k = 0; k < EdgeSlots(v.capacity); ++k) v.age[k] = kNoEdge;
  for (std::size_t k = 0; k < v.capacity * LinkWords(v.capacity); ++k) v.links[k] = 0U;
  *v.count = 0;
  *v.num_inputs = 0;
  *v.isolation_pending = 1U;
}

NodeIndex Seed(const GngView& v, const Descriptor& w) {
  if (*v.count >= 2U) return kNoNode;
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] != 0U && Weight(v, i) == w) return kNoNode;  // the two seeds must differ
  }
  const std::size_t r = FreeSlot(v);
  SetWeight(v, r, w);
  v.error[r] = 0.0F;
  v.alive[r] = 1U;
  ++*v.count;
  *v.isolation_pending = 1U;  // a seed has no edge yet
  return static_cast<NodeIndex>(r);
}

Nearest FindNearestScalar(const ConstGngView& v, const Descriptor& xi) {
  Best2 best;
  for (std::size_t i = 0; i < v.capacity; ++i) {
    if (v.alive[i] != 0U) best.Offer(i, SquaredDistanceStrided(xi.data(), 1, Column(v, i), kNodeLanes, best.d2));
  }
  return best.Done();
}

Nearest FindNearest(const ConstGngView& v, const Descriptor& xi, float* scratch) {
#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
  lanes::Result r{};
  Kernel().nearest(xi.data(), v.weight, v.alive, v.stride, scratch, &r);
  Nearest n;
  if (r.s1 >= 0) n = Nearest{static_cast<NodeIndex>(r.s1), kNoNode, r.d1, 0.0F};
  if (r.s2 >= 0) {
    n.s2 = static_cast<NodeIndex>(r.s2);
    n.d2_sq = r.d2;
  }
  return n;
#else
  (void)scratch;
  return FindNearestScalar(v, xi);
#endif
}

std::size_t NearestLanes() {
#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
  return Kernel().width;
#else
  return 1U;
#endif
}

GngStepResult Step(const GngView& v, const Descriptor& xi, const Nearest& nearest, const std::uint32_t* frozen) {
  const GngConfig& c = *v.config;
  GngStepResult result;
  const std::size_t s1 = nearest.s1;
  const std::size_t s2 = nearest.s2;
  const bool valid = s1 < v.capacity && s2 < v.capacity && s1 != s2 && v.alive[s1] != 0U && v.alive[s2] != 0U;
  BECKON_DCHECK(valid);  // a caller bug (the models pass FindNearest's pair); release builds skip the step
  if (!valid) return result;
  ++*v.num_inputs;

  // 2. Connect s1 and s2 (age 0). 3. Accumulate the squared error of the winner.
  Link(v, s1, s2, 0U);
  v.error[s1] += nearest.d1_sq;

  // 4. Move the winner and its topological neighbours toward xi.
  // 5. Age every edge at s1 (the refreshed one becomes 1). 6. Drop edges older than max_age,
  // and under kAll remove a node its dropped edge left isolated: only s1's former neighbours
  // can become isolated (there are never isolated nodes otherwise), and whether one is
  // depends on its own edges only, which the rest of this walk does not touch.
  MoveWinnerAndNeighbours(v, s1, xi, frozen);
  ForEachNeighbour(v, s1, [&](std::size_t j) {
    if (kNodeLanes == 1 && !IsFrozen(frozen, j)) MoveToward(v, j, xi, c.eps_n);  // the host moved them all above
    std::uint8_t& age = Age(v, s1, j);
    age = static_cast<std::uint8_t>(age + 1U);
    if (age <= c.max_age) return;
    Unlink(v, s1, j);
    if (c.removal == IsolatedRemoval::kAll && !IsFrozen(frozen, j) && Isolated(v, j)) {
      Remove(v, j);
      ++result.removed;
    }
  });
  // kOnePerStep scans every node, as DemoGNG does: isolated nodes may outlive a step there.
  // Only an edge's death (or a seed, or a load) can isolate a node, so a scan that found none
  // stays true until one of them: the scan is skipped then, with the same result.
  if (c.removal == IsolatedRemoval::kOnePerStep && *v.count > 2U && *v.isolation_pending != 0U) {
    bool found = false;
    bool kept = false;  // a frozen isolated node stays, and may be unfrozen later: scan again
    const std::size_t words = LinkWords(v.capacity);
    const LinkWord* row = v.links;
    const std::uint8_t* alive = v.alive;
    for (std::size_t j = 0; j < v.capacity; ++j, row += words) {
      if (alive[j] == 0U) continue;
      LinkWord any = row[0];
      for (std::size_t w = 1; w < words; ++w) any |= row[w];
      if (any == 0U && IsFrozen(frozen, j)) {
        kept = true;
        continue;
      }
      if (any == 0U) {
        Remove(v, j);
        ++result.removed;
        found = true;
        break;
      }
    }
    if (!found && !kept) *v.isolation_pending = 0U;  // a removal may leave another one: scan again next step
  }

  // 7. Every lambda inputs, insert a node unless the pool is full.
  const bool insertion_step = (*v.num_inputs % c.lambda) == 0U;
  if (insertion_step && *v.count < v.capacity) result.inserted = Insert(v);

  // 8. Decay all errors (every step by default; the paper's listing: insertion steps only).
  // Free slots hold 0, so the loop needs no alive test (and vectorises).
  if (c.decay == ErrorDecay::kEveryStep || insertion_step) {
    const float keep = 1.0F - c.beta;
#if defined(__x86_64__) && !defined(BECKON_SCALAR_DISTANCE)
    Kernel().scale(v.error, v.capacity, keep);
#else
    for (std::size_t i = 0; i < v.capacity; ++i) v.error[i] *= keep;
#endif
  }
  return result;
}

NodeIndex InsertAt(const GngView& v, const Descriptor& w, NodeIndex link) {
  const std::size_t r = FreeSlot(v);
  if (r == v.capacity) return kNoNode;
  SetWeight(v, r, w);
  v.error[r] = 0.0F;
  v.alive[r] = 1U;
  ++*v.count;
  if (link < v.capacity && link != r && v.alive[link] != 0U) {
    Link(v, r, link, 0U);
  } else {
    *v.isolation_pending = 1U;  // r has no edge
  }
  return static_cast<NodeIndex>(r);
}

bool RemoveNode(const GngView& v, std::size_t i) {
  if (i >= v.capacity || v.alive[i] == 0U) return false;
  Remove(v, i);
  return true;
}

}  // namespace gng
}  // namespace beckon
