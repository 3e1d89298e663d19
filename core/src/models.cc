#include "beckon/models.h"

#include <cmath>
#include <limits>

namespace beckon {
namespace models {
namespace {

float Distance(const Descriptor& a, const Descriptor& b) {
  float sum = 0.0F;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    const float d = a[k] - b[k];
    sum += d * d;
  }
  return std::sqrt(sum);
}

bool Linked(const GngView& g, std::size_t s, std::size_t j) {
  return j != s && g.alive[j] != 0U && g.age[gng::EdgeIndex(s, j)] != kNoEdge;
}

}  // namespace

std::size_t GngNeighbourhood(const GngView& g, NodeIndex s, Radius radius, NodeIndex* out) {
  std::size_t n = 0;
  out[n++] = s;
  if (radius == Radius::kSmall) return n;
  float mean = 0.0F;
  if (radius == Radius::kMedium) {
    // INTERPRETED (spec §4): mu = mean feature distance of s's linked neighbours from s.
    float sum = 0.0F;
    std::size_t links = 0;
    for (std::size_t j = 0; j < g.capacity; ++j) {
      if (!Linked(g, s, j)) continue;
      sum += Distance(g.weight[j], g.weight[s]);
      ++links;
    }
    if (links == 0) return n;
    mean = sum / static_cast<float>(links);
  }
  for (std::size_t j = 0; j < g.capacity; ++j) {
    if (!Linked(g, s, j)) continue;
    if (radius == Radius::kMedium && Distance(g.weight[j], g.weight[s]) > mean) continue;
    out[n++] = static_cast<NodeIndex>(j);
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
    // Partial distance with early exit against the current k-th best (exact: the sum of
    // squares only grows).
    const float bound = n == k ? dist[k - 1] : std::numeric_limits<float>::infinity();
    float d = 0.0F;
    for (Eigen::Index c = 0; c < xi.size() && d <= bound; ++c) {
      const float e = xi[c] - memory[i][c];
      d += e * e;
    }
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
