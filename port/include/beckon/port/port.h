#pragma once
// The hooks core may call. Each backend (port/host, port/mps2_an386, ...) defines them.
// Core never calls anything else on the platform: no clock, no sensor, no file.

#include <cstdint>

namespace beckon::port {

/// Called when a core invariant is violated (a programmer error, never bad input: bad input
/// returns a Status). Must not return. On a microcontroller this traps; on the host it
/// reports file and line and aborts.
[[noreturn]] void AssertFailed(const char* file, int line, const char* expression);

/// Optional diagnostic log of a short message. May do nothing. Never called on hot paths.
void Log(const char* message);

}  // namespace beckon::port

// BECKON_ASSERT checks invariants in every build; BECKON_DCHECK only when
// BECKON_ENABLE_DCHECK is 1 (the host-dcheck preset, which tools/test runs).
// DECIDED (issue 13): the core itself uses only BECKON_DCHECK. Bad input returns a Status, so
// what is left to check is a caller's precondition or an internal invariant, and a shipped
// firmware should not pay flash and a trap for those; BECKON_ASSERT is the DCHECK's body and
// is there for applications and ports.
#define BECKON_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::beckon::port::AssertFailed(__FILE__, __LINE__, #expr))

#ifndef BECKON_ENABLE_DCHECK
#define BECKON_ENABLE_DCHECK 0
#endif
#if BECKON_ENABLE_DCHECK
#define BECKON_DCHECK(expr) BECKON_ASSERT(expr)
#else
#define BECKON_DCHECK(expr) static_cast<void>(0)
#endif
