// doctest runner for the core suites on the target (QEMU, semihosting console). The host
// has its own main (tests/core/host_main.cc). Options cannot come from a command line
// (semihosting arguments are not wired through ctest), so the defaults are set here.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

int main() {
  doctest::Context context;
  context.setOption("no-colors", true);
  context.setOption("no-path-filenames", true);
  return context.run();
}
