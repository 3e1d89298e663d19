// Host backend of the port hooks.
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "beckon/port/host/log.h"
#include "beckon/port/port.h"

namespace beckon::port {
namespace {

std::mutex log_mutex;
std::vector<std::string>& Logged() {
  static std::vector<std::string> messages;
  return messages;
}

}  // namespace

void AssertFailed(const char* file, int line, const char* expression) {
  std::fprintf(stderr, "%s:%d: beckon assertion failed: %s\n", file, line, expression);
  std::abort();
}

void Log(const char* message) {
  std::fprintf(stderr, "beckon: %s\n", message);
  const std::lock_guard<std::mutex> lock(log_mutex);
  Logged().emplace_back(message);
}

namespace host {

std::vector<std::string> LoggedMessages() {
  const std::lock_guard<std::mutex> lock(log_mutex);
  return Logged();
}

void ClearLog() {
  const std::lock_guard<std::mutex> lock(log_mutex);
  Logged().clear();
}

}  // namespace host
}  // namespace beckon::port
