// See growing_vocabulary.h.
#include "people/growing_vocabulary.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace beckon::host {

Dataset OnlyFirstGestures(const Dataset& d, std::size_t count, Scaling scaling) {
  Dataset out;
  out.name = d.name + ", its first " + std::to_string(count) + " gesture(s)";
  out.descriptor = d.descriptor;
  out.vocabulary = d.vocabulary;
  for (const Sample& s : d.samples) {
    if (static_cast<std::size_t>(s.type) < count) out.samples.push_back(s);
  }
  if (out.samples.empty()) throw std::runtime_error(d.name + ": no sample of its first " + std::to_string(count) + " gesture(s)");
  std::vector<std::size_t> all(out.samples.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  Rescale(out, scaling, all);
  return out;
}

void CheckAddAfter(int add_after, std::size_t gesture_count) {
  if (add_after < 0 || static_cast<std::size_t>(add_after) >= gesture_count) {
    throw std::invalid_argument("--add-after takes 1 to " + std::to_string(gesture_count - 1) +
                                " (the gestures a session starts with; the others are added one at a time)");
  }
}

}  // namespace beckon::host
