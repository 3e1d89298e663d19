# Shared part of the bare-metal Arm toolchain files (GCC arm-none-eabi, newlib-nano, QEMU).
# The including file sets BECKON_CPU_FLAGS and BECKON_BOARD_QEMU_MACHINE first; CPU flags live
# in the toolchain files and nowhere else.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")

set(CMAKE_C_FLAGS_INIT "${BECKON_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${BECKON_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${BECKON_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${BECKON_CPU_FLAGS} -Wl,--gc-sections --specs=nano.specs")

set(BECKON_PORT "mps2_an386" CACHE STRING "" FORCE)
set(CMAKE_CROSSCOMPILING_EMULATOR
  qemu-system-arm;-M;${BECKON_BOARD_QEMU_MACHINE};-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel
  CACHE STRING "run a cross-built image under QEMU")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)  # Eigen is header-only and host-independent
