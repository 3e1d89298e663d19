// The consumer's port: the two hooks every program that links beckon::core supplies.
#include <cstdio>
#include <cstdlib>

#include "beckon/port/port.h"

namespace beckon::port {

void AssertFailed(const char* file, int line, const char* expression) {
  std::fprintf(stderr, "%s:%d: assertion failed: %s\n", file, line, expression);
  std::abort();
}

void Log(const char* message) { std::fprintf(stderr, "beckon: %s\n", message); }

}  // namespace beckon::port
