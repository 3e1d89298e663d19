// The terminal view of a teaching session (`beckon teach --tty`): the same state the page
// shows, as plain ASCII text -- a small map of the turtle's world beside the status.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "teach/teach.h"

namespace beckon::host {

namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMapCols = 44;
constexpr int kMapRows = 22;
constexpr int kStatusCols = 80;  ///< room the status wants beside the map

std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

double Num(const json& j, const char* key, double fallback = 0.0) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return fallback;
  return j[key].get<double>();
}

std::string Str(const json& j, const char* key, const std::string& fallback = "") {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return fallback;
  return j[key].get<std::string>();
}

std::string Pad(std::string s, std::size_t n) {
  if (s.size() < n) s.append(n - s.size(), ' ');
  return s;
}

std::string PoseText(const json& p) {
  return "x " + Format("%7.3f", Num(p, "x")) + "   y " + Format("%7.3f", Num(p, "y")) + "   theta " +
         Format("%6.1f", Num(p, "theta") * 180.0 / kPi) + " deg";
}

char HeadingGlyph(double theta) {
  // Eight sectors of 45 degrees, 0 = facing +x.
  static const char kGlyph[8] = {'>', '/', '^', '\\', '<', '/', 'v', '\\'};
  const double sector = std::floor((theta + kPi / 8.0) / (kPi / 4.0));
  const int k = ((static_cast<int>(sector) % 8) + 8) % 8;
  return kGlyph[k];
}

std::vector<std::string> Map(const json& state) {
  const double size = Num(state["world"], "size", 11.0889);
  std::vector<std::string> grid(kMapRows, std::string(kMapCols, ' '));
  auto put = [&](double x, double y, char c) {
    const int col = std::clamp(static_cast<int>(std::floor(x / size * kMapCols)), 0, kMapCols - 1);
    const int row = kMapRows - 1 - std::clamp(static_cast<int>(std::floor(y / size * kMapRows)), 0, kMapRows - 1);
    grid[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)] = c;
  };
  // Each gesture's goal as its key number, in the vocabulary's order (the state's gesture rows).
  const json& goals = state["world"]["goals"];
  int label = 0;
  for (const json& g : state["gestures"]) {
    if (!g["key"].is_string()) continue;  // the unlabelled uploads' row
    ++label;
    const std::string key = g["key"].get<std::string>();
    if (goals.contains(key) && label <= 9) put(Num(goals[key], "abs_x"), Num(goals[key], "abs_y"), static_cast<char>('0' + label));
  }
  const json& last = state["last"];
  if (last.is_object() && last.contains("robot")) {
    for (const json& p : last["robot"]["path"]) put(p[0].get<double>(), p[1].get<double>(), '.');
  }
  put(Num(state["world"]["spawn"], "x"), Num(state["world"]["spawn"], "y"), '+');
  const json& pose = state["robot"]["pose"];
  put(Num(pose, "x"), Num(pose, "y"), HeadingGlyph(Num(pose, "theta")));
  std::vector<std::string> out;
  out.push_back("+" + std::string(kMapCols, '-') + "+");
  for (const std::string& row : grid) out.push_back("|" + row + "|");
  out.push_back("+" + std::string(kMapCols, '-') + "+");
  std::string numbers;  // "1 2 3" for the paper's three
  for (int k = 1; k <= std::min(label, 9); ++k) numbers += (k > 1 ? " " : "") + std::to_string(k);
  out.push_back(" + spawn  " + numbers + " goals  > turtle  . path");
  return out;
}

std::string RewardSign(int r) { return r > 0 ? "+1" : r < 0 ? "-1" : "0"; }

/// Who performed: a person's own press is "you" (the API says "teacher").
std::string By(const std::string& by) { return by == "teacher" ? "you" : by; }

/// `line` folded into lines of at most `width` characters: at spaces where it can, inside a
/// word longer than a line where it must; continuation lines are indented by two spaces.
/// Nothing is cut off, whatever the width (<= 0: the line as it is).
std::vector<std::string> Wrap(const std::string& line, int width) {
  if (width <= 0 || line.size() <= static_cast<std::size_t>(width)) return {line};
  const std::size_t w = static_cast<std::size_t>(width);
  const std::string indent = w > 8 ? "  " : "";
  std::vector<std::string> out;
  std::string rest = line;
  bool first = true;
  while (!rest.empty()) {
    const std::string prefix = first ? "" : indent;
    const std::size_t room = w - prefix.size();
    if (rest.size() <= room) {
      out.push_back(prefix + rest);
      break;
    }
    std::size_t cut = rest.rfind(' ', room);
    if (cut == std::string::npos || cut == 0 || rest.find_first_not_of(' ') >= cut) cut = room;  // a word longer than the line
    std::string head = rest.substr(0, cut);
    while (!head.empty() && head.back() == ' ') head.pop_back();
    out.push_back(prefix + head);
    const std::size_t next = rest.find_first_not_of(' ', cut);
    rest = next == std::string::npos ? "" : rest.substr(next);
    first = false;
  }
  return out;
}

}  // namespace

std::string RenderTty(const json& state, int width, const std::string& message) {
  std::vector<std::string> text;
  const json& session = state["session"];
  text.push_back("beckon teach - terminal");
  text.push_back("dataset " + Str(session, "dataset") + " (" + std::to_string(session.value("samples", 0)) +
                 " samples) - radius " + Str(session, "radius") + " - seed " + std::to_string(session.value("seed", 0)));
  text.push_back(Str(session, "note"));
  text.push_back("");
  text.push_back("turtle   " + PoseText(state["robot"]["pose"]));

  const json& last = state["last"];
  if (last.is_object()) {
    const json& d = last["decision"];
    text.push_back("last     #" + std::to_string(last.value("seq", 0)) + " " + Str(last, "title") + " (" + By(Str(last, "by")) +
                   ") -> node " + std::to_string(d.value("node", 0)) + ", " + Str(d, "branch"));
    text.push_back("action   " + PoseText(d["action"]) + "   Q " + Format("%.3f", Num(d, "q")));
  } else {
    text.push_back("last     nothing performed yet: press 1, 2 or 3");
    text.push_back("");
  }
  const json& ref = state["reference"];
  if (ref.is_object()) {
    std::string nb;
    for (const json& m : ref["neighbourhood"]) nb += (nb.empty() ? "" : " ") + std::to_string(m.value("node", 0));
    text.push_back("node " + std::to_string(ref.value("node", 0)) + "  Q " + Format("%.3f", Num(ref, "q")) + "  last reward " +
                   Str(ref, "reward") + "  trained " + (ref.value("trained", false) ? "yes" : "no"));
    text.push_back("neighbourhood (" + Str(session, "radius") + "): " + nb);
  } else {
    text.push_back("node     -");
    text.push_back("");
  }
  text.push_back(std::string("pending  ") + (state.value("pending", false) ? "yes: g good, b bad, d done" : "no"));
  text.push_back("");
  {
    char header[160];
    std::snprintf(header, sizeof header, "%s %-14s %5s  %-16s %6s  %5s %4s %4s  %s", " ", "gesture", "node", "action (x, y)", "Q",
                  "good", "bad", "done", "trained");
    text.push_back(header);
  }
  for (const json& g : state["gestures"]) {
    if (g["key"].is_null()) {
      char row[128];
      std::snprintf(row, sizeof row, "  %-14s %5s  %-16s %6s  %5d %4d %4d", "uploads", "-", "-", "-",
                    g.value("good", 0), g.value("bad", 0), g.value("done", 0));
      text.push_back(row);
      continue;
    }
    char row[160];
    const bool has_node = g.contains("node");
    const std::string node = has_node ? std::to_string(g.value("node", 0)) : "-";
    const std::string action = has_node ? "(" + Format("%5.2f", Num(g["action"], "x")) + ", " +
                                              Format("%5.2f", Num(g["action"], "y")) + ")"
                                        : "-";
    std::snprintf(row, sizeof row, "%s %-14s %5s  %-16s %6.3f  %5d %4d %4d  %s", Str(g, "shortcut").c_str(),
                  Str(g, "title").c_str(), node.c_str(), action.c_str(), Num(g, "q"), g.value("good", 0),
                  g.value("bad", 0), g.value("done", 0), g.value("trained", false) ? "yes" : "no");
    text.push_back(row);
  }
  const json& rewards = state["rewards"];
  text.push_back("rewards  good " + std::to_string(rewards.value("good", 0)) + "  bad " + std::to_string(rewards.value("bad", 0)) +
                 "  done " + std::to_string(rewards.value("done", 0)) + "  episodes " +
                 std::to_string(rewards.value("episodes", 0)));
  std::string history;
  const json& h = state["history"];
  const std::size_t first = h.size() > 16 ? h.size() - 16 : 0;
  for (std::size_t i = first; i < h.size(); ++i) history += RewardSign(h[i].value("reward", 0)) + " ";
  text.push_back("history  " + (history.empty() ? std::string("(no rewards yet)") : history + "(newest last)"));
  const json& a = state["auto"];
  text.push_back(std::string("auto     ") + (a.value("on", false) ? "ON" : "off") + "  (" + Format("%.1f", Num(a, "rate_hz")) +
                 " per second, " + std::to_string(a.value("episodes", 0)) + " episodes" +
                 (a.value("finished", false) ? ", finished: every gesture is trained" : "") + ")");
  const json& gng = state["gng"];
  const std::string file = session["model_file"].is_string() ? session["model_file"].get<std::string>() : "none (--model FILE)";
  text.push_back("model    " + std::to_string(gng["nodes"].size()) + " nodes, " + std::to_string(gng.value("trained", 0)) +
                 " trained - file " + file);
  text.push_back("");
  std::string perform_keys;  // "1 2 3" for the paper's three, one key per gesture
  int keys = 0;
  for (const json& g : state["gestures"]) keys += g["key"].is_string() && keys < 9 ? 1 : 0;
  for (int k = 1; k <= keys; ++k) perform_keys += (k > 1 ? " " : "") + std::to_string(k);
  text.push_back("keys     " + perform_keys + " perform - g good - b bad - d done - u undo - a auto - s save - q quit");
  text.push_back("> " + message);

  // The map only where the status fits beside it unfolded (its widest line, the table, is 77
  // columns: the map from 128 on); every line folded to the room it has: nothing is cut.
  std::string out;
  const bool with_map = width >= kMapCols + 4 + kStatusCols;
  const int room = with_map ? width - (kMapCols + 4) : width;
  std::vector<std::string> folded;
  for (const std::string& line : text) {
    for (std::string& part : Wrap(line, room)) folded.push_back(std::move(part));
  }
  if (with_map) {
    const std::vector<std::string> map = Map(state);
    const std::size_t rows = std::max(map.size(), folded.size());
    for (std::size_t i = 0; i < rows; ++i) {
      std::string line = Pad(i < map.size() ? map[i] : "", kMapCols + 4) + (i < folded.size() ? folded[i] : "");
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
  } else {
    for (const std::string& line : folded) out += line + "\n";
  }
  return out;
}

}  // namespace beckon::host
