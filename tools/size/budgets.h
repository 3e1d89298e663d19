#pragma once
// The engine's budgets (docs/porting.md "Budgets"), in one place: tools/size_report
// reads these three lines, with_engine.cc static_asserts on the RAM one at compile time.
#define BECKON_FLASH_BUDGET 16384  // bytes of flash for the whole engine (Cortex-M4F)
#define BECKON_RAM_BUDGET 24576    // bytes of static RAM for one 100-node engine and its window
#define BECKON_STACK_BUDGET 2048   // bytes of stack of the deepest engine call
