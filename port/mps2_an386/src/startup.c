// Reset and exception vectors of the mps2_an386 port (Cortex-M0+/M3/M4F/M7 alike).
//
// Reset: FPU on (when the build uses it) before any float instruction, .data copied from
// flash, .bss zeroed, stack painted for the high-water mark, SysTick started, C++ static
// constructors (preinit/init arrays) run, then exit(main()). Faults print the exception and
// the stacked pc through semihosting and exit with 128 + the vector number.
#include <stdint.h>
#include <stdlib.h>

#include "beckon/board/board.h"

extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __StackTop[];
extern void (*__preinit_array_start[])(void);
extern void (*__preinit_array_end[])(void);
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(void);
void beckon_board_start_ticks(void);
void beckon_board_paint_stack(void);
void SysTick_Handler(void);
void Reset_Handler(void);
void beckon_reset_continue(void);
void beckon_fault_report(const uint32_t* frame, uint32_t vector);

// With -nostartfiles nothing defines the DSO handle that static destructors register with.
void* __dso_handle = 0;

__attribute__((naked, noreturn)) void Reset_Handler(void) {
  __asm__ volatile(
#if defined(__ARM_FP)
      // CPACR.CP10/CP11 = full access, then synchronise before the first VFP instruction.
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
#endif
      "b beckon_reset_continue\n");
}

__attribute__((noreturn, used)) void beckon_reset_continue(void) {
  const uint32_t* src = __data_load__;
  for (uint32_t* dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0U;
  beckon_board_paint_stack();
  beckon_board_start_ticks();
  for (void (**f)(void) = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
  exit(main());
}

// ---- faults ---------------------------------------------------------------------------------
static void PutHex(char* out, uint32_t value) {
  static const char kDigits[] = "0123456789abcdef";
  for (int i = 7; i >= 0; --i) {
    out[i] = kDigits[value & 0xFU];
    value >>= 4U;
  }
}

__attribute__((noreturn, used)) void beckon_fault_report(const uint32_t* frame, uint32_t vector) {
  // frame: r0 r1 r2 r3 r12 lr pc xpsr, pushed by the exception entry on the main stack.
  char line[] = "beckon: fault, vector 0x........ pc 0x........ lr 0x........\n";
  PutHex(line + 24, vector);
  PutHex(line + 38, frame[6]);
  PutHex(line + 52, frame[5]);
  beckon_board_write(2, line, sizeof line - 1U);
  beckon_board_exit((int)(128U + vector));
}

#define BECKON_FAULT_HANDLER(name, vector)                 \
  __attribute__((naked)) void name(void) {                 \
    __asm__ volatile("mrs r0, msp\n"                       \
                     "movs r1, #" #vector "\n"             \
                     "b beckon_fault_report\n");           \
  }

BECKON_FAULT_HANDLER(NMI_Handler, 2)
BECKON_FAULT_HANDLER(HardFault_Handler, 3)
BECKON_FAULT_HANDLER(MemManage_Handler, 4)
BECKON_FAULT_HANDLER(BusFault_Handler, 5)
BECKON_FAULT_HANDLER(UsageFault_Handler, 6)
BECKON_FAULT_HANDLER(Unexpected_Handler, 0)

typedef void (*Vector)(void);

// Only the system exceptions: the port enables no peripheral interrupt.
__attribute__((section(".isr_vector"), used)) const Vector __isr_vector[16] = {
    (Vector)(uintptr_t)__StackTop,  // initial main stack pointer
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    Unexpected_Handler,  // SVCall
    Unexpected_Handler,  // DebugMonitor
    0,
    Unexpected_Handler,  // PendSV
    SysTick_Handler,
};
