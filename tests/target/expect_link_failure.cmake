# cmake -DBUILD_DIR=<dir> -DTARGET=<target> -DEXPECT=<regex> -P expect_link_failure.cmake
# Passes if building TARGET fails and the build output matches EXPECT (the heap guard's
# message); fails if it links, or if it fails for another reason.
execute_process(
  COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} linked: the heap guard did not fire")
endif()
string(REGEX MATCH "[^\n]*${EXPECT}[^\n]*" line "${out}")
if(line STREQUAL "")
  message(FATAL_ERROR "${TARGET} failed to build, but not with the heap guard's message (${EXPECT}):\n${out}")
endif()
message(STATUS "the heap guard rejected ${TARGET} as expected:\n  ${line}")
