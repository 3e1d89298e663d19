// Console, exit, ticks and stack watermark of the mps2_an386 board (see board.h).
#include "beckon/board/board.h"

#include <stdint.h>

#include "semihosting.h"

// ---- console ----------------------------------------------------------------------------
// Semihosting has no preopened descriptors: ":tt" opened with mode 4 ("w") is stdout and
// with mode 8 ("a") is stderr (SH_EXT_STDOUT_STDERR). Opened on first use, kept forever.
static intptr_t console_handle[3] = {-1, -1, -1};

static intptr_t ConsoleHandle(int fd) {
  if (console_handle[fd] < 0) {
    const uintptr_t block[3] = {(uintptr_t) ":tt", fd == 1 ? 4U : 8U, 3U};
    console_handle[fd] = beckon_semihosting_call(kSysOpen, block);
  }
  return console_handle[fd];
}

void beckon_board_write(int fd, const char* text, size_t len) {
  if ((fd != 1 && fd != 2) || len == 0U) return;
  const intptr_t handle = ConsoleHandle(fd);
  if (handle < 0) return;
  const uintptr_t block[3] = {(uintptr_t)handle, (uintptr_t)text, (uintptr_t)len};
  (void)beckon_semihosting_call(kSysWrite, block);
}

void beckon_board_print(const char* text) {
  size_t len = 0;
  while (text[len] != '\0') ++len;
  beckon_board_write(1, text, len);
}

void beckon_board_exit(int code) {
  const uintptr_t block[2] = {BECKON_SEMIHOSTING_APPLICATION_EXIT, (uintptr_t)(intptr_t)code};
  for (;;) {
    (void)beckon_semihosting_call(kSysExitExtended, block);
    // Without a debugger or semihosting host the call returns (or traps): stop here.
    __asm__ volatile("bkpt 0x00");
  }
}

// newlib's exit() ends here after atexit handlers and stdio cleanup.
void _exit(int code) { beckon_board_exit(code); }

// ---- ticks --------------------------------------------------------------------------------
#define SYST_CSR (*(volatile uint32_t*)0xE000E010U)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014U)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018U)
#define kSysTickReload 0x00FFFFFFU

static volatile uint32_t systick_wraps;

void beckon_board_start_ticks(void) {
  SYST_RVR = kSysTickReload;
  SYST_CVR = 0U;
  SYST_CSR = 0x7U;  // enable, interrupt on wrap, processor clock
}

void SysTick_Handler(void) { systick_wraps = systick_wraps + 1U; }

uint64_t beckon_board_ticks(void) {
  // Read wraps, counter, wraps again; retry if a wrap happened in between.
  for (;;) {
    const uint32_t wraps = systick_wraps;
    const uint32_t counter = SYST_CVR;
    if (wraps == systick_wraps) {
      return ((uint64_t)wraps << 24U) + (uint64_t)(kSysTickReload - counter);
    }
  }
}

// ---- stack watermark ----------------------------------------------------------------------
extern uint32_t __StackLimit[];
extern uint32_t __StackTop[];
#define kStackPaint 0xC0DEFACEU

void beckon_board_paint_stack(void) {
  // Paint from the limit up to just below the current stack pointer.
  uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __StackLimit; p < sp - 8; ++p) *p = kStackPaint;
}

size_t beckon_board_stack_high_water(void) {
  const uint32_t* p = __StackLimit;
  while (p < __StackTop && *p == kStackPaint) ++p;
  return (size_t)((const char*)__StackTop - (const char*)p);
}

size_t beckon_board_stack_size(void) {
  return (size_t)((const char*)__StackTop - (const char*)__StackLimit);
}
