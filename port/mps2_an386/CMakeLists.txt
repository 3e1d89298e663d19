# Board port for the Arm MPS2 AN385/AN386 FPGA images (QEMU: mps2-an385 Cortex-M3,
# mps2-an386 Cortex-M4F). Same memory map and startup for any Cortex-M core the toolchain
# file picks (the M0+ build runs on the AN385 M3, see toolchains/cortex-m0plus.cmake).
#
# Targets
#   beckon_port_mps2_an386 (beckon::port)  the port hooks + startup + linker script + the
#                                          heap guard. Link it into firmware and size images.
#   beckon_mps2_an386_hosted               the same without the heap guard, plus stdio
#                                          system calls and _sbrk: only for the doctest
#                                          runner (doctest allocates).
#   beckon_target_image(<exe> [HOSTED])    makes <exe> a bootable image: links one of the
#                                          two, names it <exe>.elf and writes <exe>.elf.map.

set(BECKON_MPS2_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/ld/mps2_an386.ld)
set(BECKON_HEAP_GUARD_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/ld/heap_guard.ld CACHE INTERNAL "")

# C sources of the port: the C subset of the project's warnings.
add_library(beckon_port_c_warnings INTERFACE)
target_compile_options(beckon_port_c_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wundef -Wstrict-prototypes
                          $<$<BOOL:${BECKON_WERROR}>:-Werror>>)

# Objects every image gets whether or not it references them: the vector table, reset,
# fault handlers, and strong definitions of abort / __assert_func / _exit that keep newlib's
# (heap-using) versions out. Unreferenced functions are still removed by --gc-sections.
add_library(beckon_mps2_an386_runtime OBJECT
  src/startup.c
  src/board.c
  src/port_mps2_an386.cc)
target_sources(beckon_mps2_an386_runtime PRIVATE flash_storage.cc)  # DefaultStorage(): model-image region
# The handlers' assembly branches to its C continuation with a 16-bit `b` (ARMv6-M: +-2 KiB):
# compiled on its own (not with BECKON_LTO), the startup code stays one block, so the branch
# reaches it wherever the link places the rest.
set_source_files_properties(src/startup.c PROPERTIES COMPILE_OPTIONS -fno-lto)
# The hooks' text-length loop stays a loop: GCC otherwise turns it into a call to newlib's
# strlen, 220 B of flash in every image that logs (port::Log: the model store's failures).
set_source_files_properties(src/port_mps2_an386.cc PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
target_include_directories(beckon_mps2_an386_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(beckon_mps2_an386_runtime
  PUBLIC beckon_port_interface
  PRIVATE beckon_warnings beckon_port_c_warnings)
target_link_options(beckon_mps2_an386_runtime INTERFACE
  -nostartfiles "-T${BECKON_MPS2_LINKER_SCRIPT}")
set_property(TARGET beckon_mps2_an386_runtime APPEND PROPERTY
  INTERFACE_LINK_DEPENDS ${BECKON_MPS2_LINKER_SCRIPT})

add_library(beckon_port_mps2_an386 INTERFACE)
add_library(beckon::port ALIAS beckon_port_mps2_an386)
target_link_libraries(beckon_port_mps2_an386 INTERFACE beckon_mps2_an386_runtime)
target_sources(beckon_port_mps2_an386 INTERFACE $<TARGET_OBJECTS:beckon_mps2_an386_runtime>)
# The heap guard: an implicit linker script of ASSERT(!DEFINED(malloc)) and friends.
target_link_options(beckon_port_mps2_an386 INTERFACE ${BECKON_HEAP_GUARD_SCRIPT})
set_property(TARGET beckon_port_mps2_an386 APPEND PROPERTY
  INTERFACE_LINK_DEPENDS ${BECKON_HEAP_GUARD_SCRIPT})

add_library(beckon_mps2_an386_stdio OBJECT src/newlib_syscalls.c src/heap.c)
target_link_libraries(beckon_mps2_an386_stdio PRIVATE beckon_mps2_an386_runtime beckon_port_c_warnings)

add_library(beckon_mps2_an386_hosted INTERFACE)
target_link_libraries(beckon_mps2_an386_hosted INTERFACE beckon_mps2_an386_runtime)
target_sources(beckon_mps2_an386_hosted INTERFACE
  $<TARGET_OBJECTS:beckon_mps2_an386_runtime>
  $<TARGET_OBJECTS:beckon_mps2_an386_stdio>)

function(beckon_target_image target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "HOSTED" "" "")
  if(arg_HOSTED)
    target_link_libraries(${target} PRIVATE beckon_mps2_an386_hosted)
  else()
    target_link_libraries(${target} PRIVATE beckon::port)
  endif()
  set_target_properties(${target} PROPERTIES SUFFIX .elf)
  target_link_options(${target} PRIVATE "-Wl,-Map=$<TARGET_FILE:${target}>.map")
endfunction()

if(BECKON_BUILD_TESTS)
  add_subdirectory(example)
endif()

