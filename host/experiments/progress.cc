#include "experiments/progress.h"

#include <unistd.h>

#include <chrono>
#include <utility>

namespace beckon::host {
namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::string unit)
    : ProgressBar(std::move(label), std::move(unit), stderr, isatty(STDERR_FILENO) != 0) {}

ProgressBar::ProgressBar(std::string label, std::string unit, std::FILE* out, bool tty)
    : label_(std::move(label)), unit_(std::move(unit)), out_(out), tty_(tty), start_s_(NowS()) {}

std::string ProgressBar::Duration(double s) {
  char text[48];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%.0f s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  } else if (s < 2 * 86400) {
    std::snprintf(text, sizeof text, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  } else {
    std::snprintf(text, sizeof text, "%.1f days", s / 86400);
  }
  return text;
}

void ProgressBar::Update(std::size_t done, std::size_t total) {
  if (total == 0) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (done > total) done = total;
  const int step = tty_ ? static_cast<int>(1000 * done / total) : static_cast<int>(10 * done / total);
  // Off a terminal, also the first finished step: its ETA is the first estimate of the run time.
  if (step == last_step_ && (tty_ || done != 1)) return;
  last_step_ = step;
  const double elapsed = NowS() - start_s_;
  const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  const double percent = 100.0 * static_cast<double>(done) / static_cast<double>(total);
  const std::string left = done == 0 ? "ETA unknown" : done == total ? "done" : "ETA " + Duration(eta);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total);
    std::fprintf(out_, "\r%s [%.*s%*s] %5.1f%%  %zu/%zu %s  %s elapsed, %s ", label_.c_str(), filled,
                 "##############################", kWidth - filled, "", percent, done, total, unit_.c_str(),
                 Duration(elapsed).c_str(), left.c_str());
  } else {
    std::fprintf(out_, "%s: %zu/%zu %s (%.0f %%), %s elapsed, %s\n", label_.c_str(), done, total, unit_.c_str(), percent,
                 Duration(elapsed).c_str(), left.c_str());
  }
  std::fflush(out_);
}

void ProgressBar::Finish() {
  if (!tty_) return;
  std::fprintf(out_, "\r%*s\r", 110, "");
  std::fflush(out_);
}

}  // namespace beckon::host
