#pragma once
// Board services of the mps2_an386 port (QEMU mps2-an386 / mps2-an385 and the real MPS2
// FPGA images): console output and exit code through Arm semihosting, a 64-bit tick
// counter on SysTick, and a stack high-water mark. Firmware, size images and target tests
// use these; core never does (core only sees beckon/port/port.h).
//
// Plain C linkage so the C startup and C++ firmware share one definition.

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Processor clock of the MPS2 FPGA images (QEMU's SYSCLK too): SysTick ticks at this rate.
#define BECKON_BOARD_CPU_HZ 25000000U

/// Writes len bytes to the host's stdout (fd 1) or stderr (fd 2). Blocking; other fds are
/// ignored. Safe from fault handlers.
void beckon_board_write(int fd, const char* text, size_t len);

/// Writes a NUL-terminated string to stdout.
void beckon_board_print(const char* text);

/// Ends the program: the host process (QEMU) exits with this code. Does not run atexit
/// handlers or static destructors (exit() does, then calls this).
__attribute__((noreturn)) void beckon_board_exit(int code);

/// Processor clock ticks since reset (SysTick at BECKON_BOARD_CPU_HZ, extended to 64 bit by
/// its wrap interrupt). Under QEMU with -icount shift=0 one instruction is one nanosecond of
/// virtual time, i.e. 1e9 / BECKON_BOARD_CPU_HZ = 40 instructions per tick.
uint64_t beckon_board_ticks(void);

/// Deepest stack use so far, in bytes, found by scanning the stack for the paint pattern
/// written at reset. O(stack size).
size_t beckon_board_stack_high_water(void);

/// Size of the stack region reserved by the linker script, in bytes.
size_t beckon_board_stack_size(void);

#ifdef __cplusplus
}  // extern "C"
#endif
