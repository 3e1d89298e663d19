# cmake -DHOST=<host program> -DQEMU="<emulator command>" -DIMAGE=<target image>
#       -DWORK=<dir> -DMIN_STEPS=<n> -P compare_traces.cmake
# Runs the trace program on the host and the trace image under QEMU and requires identical
# output: every decision (reference node, branch, action bits, reward, node count) and the
# final state digest.
if(NOT EXISTS "${HOST}")
  message(FATAL_ERROR "host trace program not found: ${HOST}\n"
    "Build the host preset first (cmake --preset host && cmake --build --preset host), or "
    "point the cache variable BECKON_HOST_TRACE_PROGRAM at a beckon_trace_host binary.")
endif()
separate_arguments(qemu UNIX_COMMAND "${QEMU}")
set(host_out ${WORK}/trace_host.txt)
set(target_out ${WORK}/trace_target.txt)

execute_process(COMMAND ${HOST} OUTPUT_FILE ${host_out} RESULT_VARIABLE host_rc)
execute_process(COMMAND ${qemu} ${IMAGE} OUTPUT_FILE ${target_out} RESULT_VARIABLE target_rc)
if(NOT host_rc EQUAL 0 OR NOT target_rc EQUAL 0)
  message(FATAL_ERROR "trace programs failed: host exit ${host_rc}, target exit ${target_rc}")
endif()

file(STRINGS ${target_out} steps REGEX "^step=")
list(LENGTH steps step_count)
if(step_count LESS MIN_STEPS)
  message(FATAL_ERROR "the target trace has ${step_count} decisions, expected at least ${MIN_STEPS}")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${host_out} ${target_out} RESULT_VARIABLE differs)
if(differs)
  find_program(DIFF diff)
  if(DIFF)
    execute_process(COMMAND ${DIFF} ${host_out} ${target_out} OUTPUT_VARIABLE delta)
    string(SUBSTRING "${delta}" 0 2000 delta)
  endif()
  message(FATAL_ERROR "host and target traces differ (${host_out} vs ${target_out}). "
    "Both programs must be built from the same sources: rebuild the host preset and this one.\n${delta}")
endif()
file(STRINGS ${target_out} spots REGEX "^spot ")
list(LENGTH spots spot_count)
if(spot_count EQUAL 0)
  message(FATAL_ERROR "the target trace has no spotting decisions (continuous mode)")
endif()
file(STRINGS ${target_out} summary REGEX "^(summary|live: tags)")
message(STATUS "host and target traces are identical: ${step_count} decisions, ${spot_count} spots\n  ${summary}")
