# Cortex-M0+ (ARMv6-M, no FPU: soft float), bare metal, newlib-nano.
#
# QEMU has no Cortex-M0+ board with room for the engine (microbit, an nRF51 M0, has 16 KiB
# of RAM; one engine needs about 19 KiB), so the images run on mps2-an385, a Cortex-M3 with
# the same memory map as the AN386 port: ARMv6-M code is a subset of ARMv7-M. Two things
# the emulation does not check: an M0+ faults on unaligned accesses and an M3 does not
# (QEMU 7.2 also ignores CCR.UNALIGN_TRP, tried), and M0+ cycle timing. Instruction counts
# are those of the M0+ instruction stream.
set(BECKON_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft")
set(BECKON_BOARD_QEMU_MACHINE "mps2-an385" CACHE STRING "")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
