# Cortex-M4F (FPv4-SP, hard float), bare metal, newlib-nano; runs on QEMU's mps2-an386.
set(BECKON_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(BECKON_BOARD_QEMU_MACHINE "mps2-an386" CACHE STRING "")
# Goal for one decide + reward cycle, checked by the bench under QEMU -icount (instructions).
set(BECKON_CYCLE_GOAL_INSTRUCTIONS 100000 CACHE STRING "")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
