// The core's port hooks on the mps2_an386 board, and the C library's assertion and abort
// paths: report through semihosting, then stop with a non-zero exit code. newlib's own
// __assert_func would format with fiprintf and pull in the heap; this one does not.
#include <cstddef>
#include <cstdint>

#include "beckon/board/board.h"
#include "beckon/port/port.h"

namespace {

constexpr int kTrapExitCode = 134;  // what a host shell shows for SIGABRT

std::size_t Length(const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  return n;
}

void WriteError(const char* text) { beckon_board_write(2, text, Length(text)); }

void WriteErrorDecimal(int value) {
  char digits[12];
  std::size_t n = 0;
  auto magnitude = static_cast<std::uint32_t>(value < 0 ? -static_cast<std::int64_t>(value) : value);
  do {
    digits[sizeof digits - 1U - n] = static_cast<char>('0' + magnitude % 10U);
    magnitude /= 10U;
    ++n;
  } while (magnitude != 0U && n < sizeof digits - 1U);
  if (value < 0) digits[sizeof digits - 1U - n++] = '-';
  beckon_board_write(2, digits + sizeof digits - n, n);
}

[[noreturn]] void Trap(const char* what, const char* file, int line, const char* expression) {
  WriteError(file != nullptr ? file : "?");
  WriteError(":");
  WriteErrorDecimal(line);
  WriteError(": ");
  WriteError(what);
  WriteError(expression != nullptr ? expression : "");
  WriteError("\n");
  beckon_board_exit(kTrapExitCode);
}

}  // namespace

namespace beckon::port {

void AssertFailed(const char* file, int line, const char* expression) {
  Trap("beckon assertion failed: ", file, line, expression);
}

void Log(const char* message) {
  WriteError("beckon: ");
  WriteError(message);
  WriteError("\n");
}

}  // namespace beckon::port

extern "C" {

// assert() from <cassert> / <assert.h>.
[[noreturn]] void __assert_func(const char* file, int line, const char* /*function*/, const char* expression) {
  Trap("assertion failed: ", file, line, expression);
}

// std::abort() and the compiler's trap paths; newlib's would go through raise() and _kill.
[[noreturn]] void abort() {
  WriteError("abort()\n");
  beckon_board_exit(kTrapExitCode);
}

}  // extern "C"
