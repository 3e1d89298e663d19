// doctest runner for the host's test programs (core_tests, core_paper_build_tests, host_tests;
// tests/CMakeLists.txt: beckon_doctest_main). The target has its own main.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  return context.run();
}
