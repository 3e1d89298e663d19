# cmake -DMODE=package|subdirectory -DBECKON_BUILD_DIR=<configured beckon build>
#       -DBECKON_SOURCE_DIR=<beckon source> -DWORK=<scratch dir> -DGENERATOR=<generator>
#       -DBUILD_TYPE=<config> -P run_consumer.cmake
# package: installs BECKON_BUILD_DIR into WORK/prefix, then configures, builds and runs
# tests/consumer with find_package(beckon). subdirectory: the same with add_subdirectory.
set(consumer_build ${WORK}/${MODE}-build)
file(REMOVE_RECURSE ${consumer_build})
set(configure_args -S ${BECKON_SOURCE_DIR}/tests/consumer -B ${consumer_build} -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DBECKON_CONSUMER_MODE=${MODE})
if(MODE STREQUAL "package")
  set(prefix ${WORK}/prefix)
  file(REMOVE_RECURSE ${prefix})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BECKON_BUILD_DIR} --prefix ${prefix} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install ${BECKON_BUILD_DIR} failed")
  endif()
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix})
else()
  list(APPEND configure_args -DBECKON_SOURCE_DIR=${BECKON_SOURCE_DIR})
endif()
foreach(step IN ITEMS configure build run)
  if(step STREQUAL "configure")
    set(command ${CMAKE_COMMAND} ${configure_args})
  elseif(step STREQUAL "build")
    set(command ${CMAKE_COMMAND} --build ${consumer_build})
  else()
    set(command ${consumer_build}/consumer)
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}) ${step} failed:\n${out}")
  endif()
endforeach()
message(STATUS "consumer (${MODE}): ${out}")
