#pragma once
// The engine's budgets (docs/porting.md "Budgets"), in one place, per size image
// (tools/size/CMakeLists.txt): tools/size_report reads these lines, with_engine.cc
// static_asserts on the RAM ones at compile time. Flash is the Cortex-M4F's.
//   paper  the paper's learner, GNG and descriptor: flash of the engine
//   teach  teach's default learner, the statistics descriptor, the spotter: flash of the
//          engine with the model image and the two-slot store (flash_with_store)
#define BECKON_PAPER_FLASH_BUDGET 8192   // bytes of flash (Cortex-M4F)
#define BECKON_PAPER_RAM_BUDGET 16384    // bytes of static RAM for one 100-node engine and its window
#define BECKON_TEACH_FLASH_BUDGET 12288  // bytes of flash with the model store (Cortex-M4F)
#define BECKON_TEACH_RAM_BUDGET 24576    // bytes of static RAM: engine, both windows, spotter
#define BECKON_STACK_BUDGET 2048         // bytes of stack of the deepest engine call (every image)
