# libFuzzer targets (issue 5): a separate project, built with Debian's clang:
#
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz
#   tools/fuzz [--seconds N] [target ...]      # builds, then runs each target
#
# Everything (core, the stream readers, the host port) is compiled here with coverage and
# ASan + UBSan (-fsanitize=fuzzer-no-link,address,undefined); the targets link libFuzzer's
# main. Entry points live in fuzz_entries.cc and are replayed on the regression inputs in
# tests/fuzz/regressions/ by the normal host suite (tests/host/fuzz_regression_test.cc).
cmake_minimum_required(VERSION 3.25)
project(beckon_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(BECKON_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(BECKON_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-fsanitize=fuzzer-no-link ${BECKON_FUZZ_SANITIZERS}
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Wundef)

file(GLOB BECKON_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${BECKON_ROOT}/core/src/*.cc)
# The nearest-node kernels need their unit's vector flag, as in core/CMakeLists.txt.
set_source_files_properties(${BECKON_ROOT}/core/src/gng_lanes_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f")
set_source_files_properties(${BECKON_ROOT}/core/src/gng_lanes_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
add_library(fuzz_beckon STATIC
  ${BECKON_FUZZ_CORE_SOURCES}
  ${BECKON_ROOT}/port/host/port_host.cc
  ${BECKON_ROOT}/host/formats/streams.cc
  ${BECKON_ROOT}/host/datasets/windows.cc
  fuzz_entries.cc)
target_include_directories(fuzz_beckon PUBLIC
  ${BECKON_ROOT}/core/include ${BECKON_ROOT}/port/include ${BECKON_ROOT}/port/host/include
  ${BECKON_ROOT}/host)
target_link_libraries(fuzz_beckon PUBLIC Eigen3::Eigen)
# The core's numerics settings (core/CMakeLists.txt).
target_compile_definitions(fuzz_beckon PUBLIC
  EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_UNROLLING_LIMIT=0)
target_compile_options(fuzz_beckon PUBLIC -ffp-contract=off -fno-math-errno)

set(BECKON_FUZZ_TARGETS
  msrc12:Msrc12 kinect2:Kinect2 beckon_csv:BeckonCsv model_image:ModelImage engine_calls:EngineCalls)
foreach(pair IN LISTS BECKON_FUZZ_TARGETS)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 entry)
  add_executable(fuzz_${name} fuzz_main.cc)
  target_compile_definitions(fuzz_${name} PRIVATE BECKON_FUZZ_ENTRY=beckon::fuzz::${entry})
  target_link_libraries(fuzz_${name} PRIVATE fuzz_beckon)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${BECKON_FUZZ_SANITIZERS})
endforeach()

# The binary seed corpora (tests/fuzz/corpus/{model_image,engine_calls}) come from here.
add_executable(fuzz_seeds fuzz_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE fuzz_beckon)
target_link_options(fuzz_seeds PRIVATE ${BECKON_FUZZ_SANITIZERS})
