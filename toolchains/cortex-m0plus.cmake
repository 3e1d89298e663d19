# Cortex-M0+ (ARMv6-M, no FPU: soft float), bare metal, newlib-nano.
# CPU flags live here and nowhere else.
#
# QEMU has no Cortex-M0+ board with room for the engine (microbit, an nRF51 M0, has 16 KiB
# of RAM; one engine needs about 19 KiB), so the images run on mps2-an385, a Cortex-M3 with
# the same memory map as the AN386 port: ARMv6-M code is a subset of ARMv7-M. Two things
# the emulation does not check: an M0+ faults on unaligned accesses and an M3 does not
# (QEMU 7.2 also ignores CCR.UNALIGN_TRP, tried), and M0+ cycle timing. Instruction counts
# are those of the M0+ instruction stream.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")

set(BECKON_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${BECKON_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${BECKON_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${BECKON_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${BECKON_CPU_FLAGS} -Wl,--gc-sections --specs=nano.specs")

set(BECKON_PORT "mps2_an386" CACHE STRING "" FORCE)
set(BECKON_BOARD_QEMU_MACHINE "mps2-an385" CACHE STRING "")
set(CMAKE_CROSSCOMPILING_EMULATOR
  qemu-system-arm;-M;mps2-an385;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel
  CACHE STRING "run a cross-built image under QEMU")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)  # Eigen is header-only and host-independent
