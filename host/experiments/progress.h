#pragma once
// Progress of a long command (demo, experiment, bench, ...) on stderr: on a terminal one bar
// redrawn in place with the elapsed time and an ETA; otherwise (a log, a pipe, CI) one plain
// line per tenth of the work, so a long run is never silent. Update may be called from several
// threads.
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace beckon::host {

class ProgressBar {
 public:
  /// `unit` names what is counted ("runs"). Writes to stderr, as a bar if it is a terminal.
  explicit ProgressBar(std::string label, std::string unit = "steps");
  /// For tests: writes to `out`, as a bar if `tty`.
  ProgressBar(std::string label, std::string unit, std::FILE* out, bool tty);

  void Update(std::size_t done, std::size_t total);
  /// Clears the bar (terminal); a plain log keeps its lines.
  void Finish();

  /// "12 s", "3 min 05 s", "2 h 10 min", "3.5 days": a duration for a person.
  static std::string Duration(double seconds);

 private:
  std::string label_;
  std::string unit_;
  std::FILE* out_;
  bool tty_;
  double start_s_;
  int last_step_ = -1;  ///< permille on a terminal, tenths otherwise
  std::mutex mutex_;
};

}  // namespace beckon::host
