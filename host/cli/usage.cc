#include "usage.h"

#include <algorithm>

namespace beckon::cli {

namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Nearest(const std::string& word, const std::vector<std::string>& known) {
  const std::size_t limit = word.size() >= 4 ? 2 : 1;  // a swapped pair ("dmeo") is two edits
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& k : known) {
    const std::size_t d = EditDistance(word, k);
    if (d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  return best;
}

std::string DidYouMean(const CLI::App& app, const std::vector<std::string>& unexpected) {
  const CLI::App* target = &app;
  for (const CLI::App* sub : app.get_subcommands()) target = sub;  // the one being parsed
  std::vector<std::string> names;
  for (const CLI::Option* o : target->get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  }
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  std::string out;
  for (const std::string& u : unexpected) {
    std::string word = u.substr(0, u.find('='));
    const std::string near = word.rfind("--", 0) == 0 ? Nearest(word, names) : Nearest(word, commands);
    if (!near.empty()) out += (out.empty() ? " (did you mean " : ", ") + near + (word != u ? u.substr(word.size()) : "");
  }
  return out.empty() ? "" : out + "?)";
}

}  // namespace beckon::cli
