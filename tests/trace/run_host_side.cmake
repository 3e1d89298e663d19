# The host preset's trace test: runs the host side of the trace and checks only that it
# completes. The host-versus-target comparison is trace_host_equals_target in the cortex
# presets (compare_traces.cmake), which runs this same program.
execute_process(COMMAND ${HOST} RESULT_VARIABLE rc OUTPUT_VARIABLE trace)
string(REGEX MATCHALL "\n" lines "${trace}")
list(LENGTH lines n)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the host trace program failed (exit ${rc}) after ${n} lines")
endif()
message(STATUS "host side only: ${n} trace lines, exit 0. The comparison with the target runs in the cortex-m4f / cortex-m0plus presets (trace_host_equals_target).")
