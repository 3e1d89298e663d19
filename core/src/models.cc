#include "beckon/models.h"

#include "beckon/distance.h"

#include <cmath>
#include <limits>

namespace beckon {
namespace models {
namespace {

// Feature distance of GNG nodes a and b (the order of SquaredDistance(w_a, w_b)).
float NodeDistance(const ConstGngView& g, std::size_t a, std::size_t b) {
  return std::sqrt(SquaredDistanceStrided(gng::Column(g, a), kNodeLanes, gng::Column(g, b), kNodeLanes));
}

}  // namespace

std::size_t GngNeighbourhood(const ConstGngView& g, NodeIndex s, Radius radius, MediumRule medium, NodeIndex* out) {
  std::size_t n = 0;
  out[n++] = s;
  if (radius == Radius::kSmall) return n;
  if (radius == Radius::kLarge) {
    gng::ForEachNeighbour(g, s, [&](NodeIndex j) { out[n++] = j; });
    return n;
  }
  // Spec §4: mu = mean feature distance of s's linked neighbours from s (INTERPRETED), or
  // the mean length of every edge of the network (kEdgeMean). No links: {s} under every rule.
  // The neighbours go to out[1..] with their distances, which the filter then reuses (the
  // first kKept of them: a node with more links computes the rest again, same bits).
  constexpr std::size_t kKept = 16;
  float kept[kKept];
  float sum = 0.0F;
  std::size_t links = 0;
  gng::ForEachNeighbour(g, s, [&](NodeIndex j) {
    const float d = NodeDistance(g, j, s);
    if (links < kKept) kept[links] = d;
    sum += d;
    out[1 + links++] = j;
  });
  if (links == 0) return n;
  float mean = sum / static_cast<float>(links);
  if (medium == MediumRule::kEdgeMean) {
    float total = 0.0F;
    std::size_t edges = 0;
    for (std::size_t i = 0; i < g.capacity; ++i) {
      if (g.alive[i] == 0U) continue;
      gng::ForEachNeighbour(g, i, [&](NodeIndex j) {
        if (j <= i) return;  // each edge once
        total += NodeDistance(g, i, j);
        ++edges;
      });
    }
    mean = total / static_cast<float>(edges);  // edges >= links > 0
  }
  if (medium == MediumRule::kAllWithin) {  // overwrites the neighbour list in out[1..]
    for (std::size_t j = 0; j < g.capacity; ++j) {
      if (j != s && g.alive[j] != 0U && !(NodeDistance(g, j, s) > mean)) out[n++] = static_cast<NodeIndex>(j);
    }
    return n;
  }
  for (std::size_t i = 0; i < links; ++i) {  // in place: n <= 1 + i
    const NodeIndex j = out[1 + i];
    const float d = i < kKept ? kept[i] : NodeDistance(g, j, s);
    if (!(d > mean)) out[n++] = j;
  }
  return n;
}

std::size_t KNearest(const Descriptor* memory, std::size_t count, const Descriptor& xi, std::size_t k,
                     NodeIndex* out) {
  if (k > kMaxK) k = kMaxK;
  if (k > count) k = count;
  float dist[kMaxK];
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i) {
    // Early exit against the current k-th best (exact, see distance.h).
    const float bound = n == k ? dist[k - 1] : std::numeric_limits<float>::infinity();
    const float d = SquaredDistance(xi, memory[i], bound);
    if (n == k && !(d < bound)) continue;  // ties keep the lower index
    std::size_t j = n < k ? n++ : k - 1;
    while (j > 0 && d < dist[j - 1]) {
      dist[j] = dist[j - 1];
      out[j] = out[j - 1];
      --j;
    }
    dist[j] = d;
    out[j] = static_cast<NodeIndex>(i);
  }
  return n;
}

}  // namespace models
}  // namespace beckon
