#pragma once
// Arm semihosting (the "Angel" interface, v2): a BKPT 0xAB with the operation in r0 and a
// pointer to its parameter block in r1. QEMU implements it with
// -semihosting-config enable=on,target=native. Only the calls the port needs.

#include <stdint.h>

enum {
  kSysOpen = 0x01,
  kSysWrite = 0x05,
  kSysExitExtended = 0x20,  // exit with a status code (SH_EXT_EXIT_EXTENDED; QEMU has it)
};

/// ADP_Stopped_ApplicationExit: the reason code of a normal program exit.
#define BECKON_SEMIHOSTING_APPLICATION_EXIT 0x20026U

static inline intptr_t beckon_semihosting_call(uint32_t operation, const void* block) {
  register uint32_t r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = block;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return (intptr_t)r0;
}
