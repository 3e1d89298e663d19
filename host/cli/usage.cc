#include "usage.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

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

bool AllDigits(const std::string& s, std::size_t from) {
  return s.size() > from && std::all_of(s.begin() + static_cast<std::ptrdiff_t>(from), s.end(),
                                        [](char c) { return c >= '0' && c <= '9'; });
}

/// Drops leading zeros of the digits from `from` on (CLI11 would read "010" as octal 8).
void DropLeadingZeros(std::string& s, std::size_t from) {
  std::size_t first = from;
  while (first + 1 < s.size() && s[first] == '0') ++first;
  s.erase(from, first - from);
}

std::string CheckFloat(std::string& value) {
  const char* begin = value.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  const bool whole = !value.empty() && end == begin + value.size() && value.find_first_of("xXpP") == std::string::npos;
  if (!whole) return value + " is not a number";
  if (!std::isfinite(v)) return value + " is not a finite number";
  return "";
}

std::string CheckInt(std::string& value) {
  const std::size_t from = !value.empty() && (value[0] == '-' || value[0] == '+') ? 1 : 0;
  if (!AllDigits(value, from)) return value + " is not a " + (CheckFloat(value).empty() ? "whole number" : "number");
  DropLeadingZeros(value, from);
  return "";
}

std::string CheckUint(std::string& value) {
  const std::size_t from = !value.empty() && value[0] == '+' ? 1 : 0;
  if (!value.empty() && value[0] == '-' && AllDigits(value, 1)) return value + " is negative (a whole number >= 0 is needed)";
  if (!AllDigits(value, from)) return value + " is not a " + (CheckFloat(value).empty() ? "whole number" : "number");
  DropLeadingZeros(value, from);
  errno = 0;
  (void)std::strtoull(value.c_str(), nullptr, 10);
  if (errno == ERANGE) return value + " is too large (at most 18446744073709551615)";
  return "";
}

void CheckNumbersOf(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    // CLI11's type name, before the descriptions of the option's checks ("INT:INT in [1 - 10]").
    const std::string full = o->get_type_name();
    const std::string type = full.substr(0, full.find(':'));
    if (type == "FLOAT") {
      o->transform(CLI::Validator(CheckFloat, "", "finite number"));
    } else if (type == "INT") {
      o->transform(CLI::Validator(CheckInt, "", "whole number"));
    } else if (type == "UINT") {
      o->transform(CLI::Validator(CheckUint, "", "whole number >= 0"));
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) CheckNumbersOf(*sub);
}

}  // namespace

void CheckNumbers(CLI::App& app) { CheckNumbersOf(app); }

std::vector<std::string> UnknownOptions(const CLI::App& app) {
  std::vector<std::string> unknown;
  for (const std::string& x : app.remaining(true)) {
    if (x.size() > 1 && x[0] == '-' && (x[1] < '0' || x[1] > '9') && x[1] != '.') unknown.push_back(x);
  }
  return unknown;
}

std::string ErrorText(const CLI::App& app, const CLI::Error& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) {
    // An unknown option is the first thing wrong: CLI11 reads the word after it as the next
    // positional ("spot --threads 2 x.csv" took 2 for a file and said "File does not exist:
    // 2"), and checks that before it complains of the option.
    const std::vector<std::string> unknown = UnknownOptions(app);
    if (unknown.empty()) return e.what();
    std::string command = app.get_name();
    for (const CLI::App* sub : app.get_subcommands()) command = sub->get_name();  // the one being parsed
    std::string text = command + " has no option";
    for (std::size_t i = 0; i < unknown.size(); ++i) text += (i == 0 ? " " : ", ") + unknown[i].substr(0, unknown[i].find('='));
    return text;
  }
  const std::vector<std::string> extras = app.remaining(true);
  if (extras.empty()) return e.what();
  std::string text = extras.size() > 1 ? "The following arguments were not expected:" : "The following argument was not expected:";
  for (const std::string& x : extras) text += " " + x;
  return text;
}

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
