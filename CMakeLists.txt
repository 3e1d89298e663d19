cmake_minimum_required(VERSION 3.25)
project(beckon VERSION 0.1.0 LANGUAGES C CXX ASM)

# beckon: an allocation-free gesture-learning core (core/), a thin port layer (port/),
# and a host harness (host/). Bare-metal builds (CMAKE_SYSTEM_NAME Generic) build only the
# core, the board port, the target test images and the size-check image.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(BECKON_BARE_METAL ON)
else()
  set(BECKON_BARE_METAL OFF)
endif()

# The port backend is picked by the toolchain file (BECKON_PORT), host by default.
set(BECKON_PORT "host" CACHE STRING "port backend: host | mps2_an386 | ...")
option(BECKON_WERROR "treat warnings as errors" OFF)
option(BECKON_SANITIZE "build with ASan + UBSan (host only)" OFF)
option(BECKON_DCHECK "check the core's preconditions with BECKON_DCHECK (the host-dcheck preset)" OFF)
# Used through add_subdirectory() by a firmware project, beckon builds only its libraries.
option(BECKON_BUILD_HOST "build the host harness and CLI" ${PROJECT_IS_TOP_LEVEL})
option(BECKON_BUILD_TESTS "build the tests" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- shared flag sets (Pigweed-style INTERFACE targets) -----------------------------------
add_library(beckon_warnings INTERFACE)
target_compile_options(beckon_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Wundef
  -Wimplicit-fallthrough $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor>
  $<$<BOOL:${BECKON_WERROR}>:-Werror>)

add_library(beckon_sanitizers INTERFACE)
if(BECKON_SANITIZE AND NOT BECKON_BARE_METAL)
  target_compile_options(beckon_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(beckon_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

if(BECKON_BARE_METAL)
  # Per-function stack use (.su) and call graphs (.ci) beside every object: tools/size_report
  # sums them along the deepest path from the engine entry points.
  add_compile_options($<$<COMPILE_LANGUAGE:C,CXX>:-fstack-usage> $<$<COMPILE_LANGUAGE:C,CXX>:-fcallgraph-info=su>)
  # Link-time optimisation of every firmware image (the size images, the bench and the QEMU
  # test and trace images alike, so what is measured is what the trace tests check): about
  # 2 KiB less flash in the paper image (docs/results.md). The code is generated at link
  # time, in one partition, so each image gets one <image>.elf.ltrans0.ltrans.su / .ci beside
  # it, which tools/size_report reads. The core's floating-point flags go to the link too:
  # the code generated there must round exactly as the host's (the trace tests check it).
  option(BECKON_LTO "link-time optimisation of the firmware images" ON)
  if(BECKON_LTO)
    add_compile_options($<$<COMPILE_LANGUAGE:C,CXX>:-flto>)
    add_link_options(-flto -flto-partition=one -fstack-usage -fcallgraph-info=su -ffp-contract=off -fno-math-errno)
  endif()
endif()

# Before any subdirectory: port/<board>/example registers its QEMU tests too.
if(BECKON_BUILD_TESTS)
  enable_testing()
endif()
# A test that cannot run here (a tool or a data set is missing) is still registered: it
# reports itself skipped with the reason, so the ctest summary shows it.
function(beckon_skipped_test name reason)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${reason}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: ")
endfunction()

add_subdirectory(core)
add_subdirectory(port)

if(BECKON_BARE_METAL)
  add_subdirectory(tools/size)
else()
  if(BECKON_BUILD_HOST)
    add_subdirectory(host)
  endif()
endif()

if(BECKON_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# install() rules and the exported package (find_package(beckon)).
include(${PROJECT_SOURCE_DIR}/core/cmake/BeckonInstall.cmake)
