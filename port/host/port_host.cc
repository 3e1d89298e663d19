// Host backend of the port hooks.
#include <cstdio>
#include <cstdlib>

#include "beckon/port/port.h"

namespace beckon::port {

void AssertFailed(const char* file, int line, const char* expression) {
  std::fprintf(stderr, "%s:%d: beckon assertion failed: %s\n", file, line, expression);
  std::abort();
}

void Log(const char* message) { std::fprintf(stderr, "beckon: %s\n", message); }

}  // namespace beckon::port
